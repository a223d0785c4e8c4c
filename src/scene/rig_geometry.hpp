// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Geometry of the paper's collision rig (METHOD.md §4, docs/collision-test.md): the mirror-symmetric platform's
// walls, and each grain's attitude and start pose, lying on its plate (rig mode) or just before contact (direct).
#pragma once

#include "body/wall.hpp"
#include "core/random.hpp"
#include "core/types.hpp"
#include "geometry/clump_template.hpp"

#include <optional>
#include <string>
#include <vector>

namespace cordem::scene {

inline constexpr double kDeg = kPi / 180.0;

/// X -> -X: the platform's symmetry plane.
inline const Mat3 kMirror = Vec3(-1, 1, 1).asDiagonal();
/// Rotation by pi about the vertical Z axis.
inline const Mat3 kHalfTurn = Vec3(-1, -1, 1).asDiagonal();

/// The platform (METHOD.md §4), lengths in metres, beta in degrees. See docs/collision-test.md.
struct RigGeometry {
  double a = 0;          // grain start (centre of mass, along the plate) to the plate's lower end
  double b = 0.13;       // trestle width: distance between the two rotation shafts
  double c = 0.072;      // plate's lower end to its rotation shaft, along the plate
  double d = 0.012;      // plate thickness
  double beta_deg = 0;   // plate angle to the horizontal
  double plate_width = 0.06;
};

/// Seeded scatter of each grain's start pose, drawn independently per grain (docs/collision-test.md).
struct Perturbation {
  double position_sd = 0.5e-3;  // m, along the plate and across it
  double yaw_sd_deg = 1.0;      // rotation about the plate normal
  double tilt_sd_deg = 0.5;     // rotation about the grain's long axis
  double pitch_sd_deg = 0.0;    // direct mode: rotation of the long axis in the front view (about Y)
};

/// Mean attitude of one grain at its start (rig: lying on its plate; direct: just before contact), expressed in
/// its own plate's frame so that equal numbers on both grains give mirror images (docs/collision-test.md, "Pose").
struct GrainAttitude {
  double yaw_deg = 0;         // about the plate normal: 0 = long axis along the slope, 90 = across it
  double roll_deg = 0;        // about the grain's long axis, from lying on its broad face
  /// Direct mode only: angle of the long axis below the horizontal in the front view (deg); NaN = the plate angle.
  double pitch_deg = 17.0;
  bool narrow_end_first = true;  // which end leads down the plate (and so meets the other grain)
  double lateral_offset = 0;  // m, across the plate (along Y)
};

/// How the two grains are posed. Mirrored: grain 2 is grain 1's mirror image in X = 0 (attitude and scatter
/// mirrored; a mirrored collision is frictionless, METHOD.md section 8). Independent: grain 2 takes its own
/// attitude, applied with the same sense of rotation in space as grain 1's, so equal yaws are a half turn of
/// each other about the vertical, not mirror images.
struct CollisionPose {
  GrainAttitude grain1;
  /// Grain 2's own values when posed independently; what is not given is grain 1's.
  struct Overrides {
    std::optional<double> yaw_deg, roll_deg, pitch_deg, lateral_offset;
    std::optional<bool> narrow_end_first;
    bool any() const { return yaw_deg || roll_deg || pitch_deg || lateral_offset || narrow_end_first; }
  } grain2;
  bool mirror = false;
  /// Grain 2's attitude: grain 1's, with the overrides applied unless mirrored.
  GrainAttitude second() const;
  /// Grain `grain`'s attitude (0: grain 1, 1: grain 2).
  GrainAttitude of(int grain) const { return grain == 0 ? grain1 : second(); }
};

/// The left plate's frame: its downhill direction, its top surface's normal and the middle of its lower edge.
struct PlateFrame {
  Vec3 downhill, normal, lower_end;
};
PlateFrame left_plate(const RigGeometry& rig);

/// Lying on the broad face (body axis 3 along the plate normal), long axis along the slope.
Mat3 resting_pose(const PlateFrame& f, bool narrow_end_first);

/// Distance from the centre of mass to the lowest surface point along n, for orientation r.
double height_above(const geometry::ClumpTemplate& t, const Mat3& r, const Vec3& n);
/// Distance from the centre of mass to the farthest surface point along dir, for orientation r.
double extent_along(const geometry::ClumpTemplate& t, const Mat3& r, const Vec3& dir);

/// The platform's walls in the order they are added to a world: both plates and shafts (left, then right), then
/// the trestle, all of material `plate_material`. The plates reach past the grain's start by its bounding
/// sphere's diameter and 20 mm.
std::vector<body::Wall> platform_walls(const RigGeometry& rig, double grain_bounding_radius,
                                       body::MaterialId plate_material);

/// One grain's scatter draw. Draws are taken in a fixed order (along, across, yaw, roll, pitch) so a pose option
/// never shifts the others' deviates.
struct PoseDraw {
  double along = 0, across = 0, yaw_deg = 0, roll_deg = 0, pitch_deg = 0;
};
/// No scatter when noise is null.
PoseDraw draw_scatter(const Perturbation& p, NormalDeviates* noise);

/// One grain's rotation from its attitude, in the frame of its own (left-hand) plate: lying on the broad face,
/// yawed about the plate normal, rolled about the long axis and, with_pitch (direct mode), laid on a virtual
/// plate at its pitch angle instead of the real plate's.
Mat3 attitude_rotation(const RigGeometry& rig, const GrainAttitude& a, const PoseDraw& d, bool with_pitch);

/// Grain 2's rotation from a rotation built in the left plate's frame: the mirror image (pose.mirror), or the half
/// turn about Z, which looks mirrored in the front view but keeps the sense of yaw and roll. InputError when a
/// mirror image is asked of a template without mirror symmetry.
Mat3 second_grain_rotation(const CollisionPose& pose, const geometry::ClumpTemplate& grain,
                           const Mat3& left_frame_rotation);

struct Pose {
  Vec3 position;
  Mat3 rotation;
};

/// Start pose of grain `grain` (0 left, 1 right) lying on its plate in the rig, scattered by `draw`.
Pose rig_start_pose(const RigGeometry& rig, const geometry::ClumpTemplate& shape, const CollisionPose& pose, int grain,
                    const PoseDraw& draw);

}  // namespace cordem::scene
