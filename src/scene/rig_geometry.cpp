// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "scene/rig_geometry.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>

namespace cordem::scene {

namespace {

// Body-frame reflection that maps the template's sphere set onto itself, so a mirrored grain is the same
// rigid template rotated (M R S is a rotation). None for a chiral template.
std::optional<Mat3> template_reflection(const geometry::ClumpTemplate& t) {
  for (int axis = 0; axis < 3; ++axis) {
    Mat3 s = Mat3::Identity();
    s(axis, axis) = -1;
    bool ok = true;
    for (std::size_t i = 0; i < t.radius.size() && ok; ++i) {
      const Vec3 image = s * t.local_center[i];
      bool found = false;
      for (std::size_t j = 0; j < t.radius.size() && !found; ++j)
        found = (t.local_center[j] - image).norm() < 1e-9 * t.bounding_radius && std::abs(t.radius[j] - t.radius[i]) < 1e-12;
      ok = found;
    }
    if (ok) return s;
  }
  return std::nullopt;
}

body::Wall solid_box(const std::string& name, body::MaterialId material, const Vec3& center, const Mat3& axes,
                     const Vec3& size) {
  body::Wall w;
  w.name = name;
  w.material = material;
  w.geometry = body::SolidBoxWall{center, Quat(axes), 0.5 * size};
  return w;
}

}  // namespace

GrainAttitude CollisionPose::second() const {
  GrainAttitude a = grain1;
  if (mirror) return a;
  if (grain2.yaw_deg) a.yaw_deg = *grain2.yaw_deg;
  if (grain2.roll_deg) a.roll_deg = *grain2.roll_deg;
  if (grain2.pitch_deg) a.pitch_deg = *grain2.pitch_deg;
  if (grain2.lateral_offset) a.lateral_offset = *grain2.lateral_offset;
  if (grain2.narrow_end_first) a.narrow_end_first = *grain2.narrow_end_first;
  return a;
}

PlateFrame left_plate(const RigGeometry& rig) {
  const double beta = rig.beta_deg * kDeg;
  PlateFrame f;
  f.downhill = Vec3(std::cos(beta), 0, -std::sin(beta));
  f.normal = Vec3(std::sin(beta), 0, std::cos(beta));
  f.lower_end = Vec3(-0.5 * rig.b, 0, 0) + rig.c * f.downhill;  // top surface passes through the shaft axis
  return f;
}

// Body axis 1 points from the broad to the narrow end, so it points downhill when the narrow end leads.
Mat3 resting_pose(const PlateFrame& f, bool narrow_end_first) {
  Mat3 r;
  const Vec3 e1 = narrow_end_first ? f.downhill : Vec3(-f.downhill), e3 = f.normal;
  r.col(0) = e1;
  r.col(1) = e3.cross(e1);
  r.col(2) = e3;
  return r;
}

double height_above(const geometry::ClumpTemplate& t, const Mat3& r, const Vec3& n) {
  double lowest = 1e300;
  for (std::size_t k = 0; k < t.radius.size(); ++k) lowest = std::min(lowest, (r * t.local_center[k]).dot(n) - t.radius[k]);
  return -lowest;
}

double extent_along(const geometry::ClumpTemplate& t, const Mat3& r, const Vec3& dir) {
  double most = -1e300;
  for (std::size_t k = 0; k < t.radius.size(); ++k) most = std::max(most, (r * t.local_center[k]).dot(dir) + t.radius[k]);
  return most;
}

std::vector<body::Wall> platform_walls(const RigGeometry& rig, double grain_bounding_radius,
                                       body::MaterialId plate_material) {
  std::vector<body::Wall> walls;
  const PlateFrame f = left_plate(rig);
  const double plate_length = rig.a + 2.0 * grain_bounding_radius + 0.02;
  for (int side = 0; side < 2; ++side) {
    const Mat3 mirror = side == 0 ? Mat3(Mat3::Identity()) : kMirror;
    const Vec3 u = mirror * f.downhill, n = mirror * f.normal;
    Mat3 axes;
    axes.col(0) = u;
    axes.col(2) = n;
    axes.col(1) = n.cross(u);
    const Vec3 lower_end = mirror * f.lower_end;
    const Vec3 center = lower_end - 0.5 * plate_length * u - 0.5 * rig.d * n;
    walls.push_back(solid_box(side == 0 ? "plate_left" : "plate_right", plate_material, center, axes,
                              Vec3(plate_length, rig.plate_width, rig.d)));
    // Shaft: a 10 mm square bar under the plate at the rotation axis.
    const Vec3 shaft = mirror * Vec3(-0.5 * rig.b, 0, 0) - (rig.d + 0.005) * n;
    walls.push_back(solid_box(side == 0 ? "shaft_left" : "shaft_right", plate_material, shaft, axes,
                              Vec3(0.01, rig.plate_width + 0.02, 0.01)));
  }
  // Trestle: well below the flight path, so the grains reach it only after the measurement.
  const double top = f.lower_end.z() - 0.1;
  walls.push_back(solid_box("trestle", plate_material, Vec3(0, 0, top - 0.01), Mat3::Identity(),
                            Vec3(rig.b + 0.02, rig.plate_width, 0.02)));
  return walls;
}

PoseDraw draw_scatter(const Perturbation& p, NormalDeviates* noise) {
  PoseDraw d;
  if (!noise) return d;
  d.along = p.position_sd * noise->next();
  d.across = p.position_sd * noise->next();
  d.yaw_deg = p.yaw_sd_deg * noise->next();
  d.roll_deg = p.tilt_sd_deg * noise->next();
  d.pitch_deg = p.pitch_sd_deg * noise->next();
  return d;
}

Mat3 attitude_rotation(const RigGeometry& rig, const GrainAttitude& a, const PoseDraw& d, bool with_pitch) {
  RigGeometry tilted = rig;
  if (with_pitch) tilted.beta_deg = (std::isfinite(a.pitch_deg) ? a.pitch_deg : rig.beta_deg) + d.pitch_deg;
  const PlateFrame f = left_plate(tilted);
  const Mat3 rest = resting_pose(f, a.narrow_end_first);
  return Eigen::AngleAxisd((a.yaw_deg + d.yaw_deg) * kDeg, f.normal).toRotationMatrix() * rest *
         Eigen::AngleAxisd((a.roll_deg + d.roll_deg) * kDeg, Vec3::UnitX()).toRotationMatrix();
}

Mat3 second_grain_rotation(const CollisionPose& pose, const geometry::ClumpTemplate& grain, const Mat3& r) {
  if (!pose.mirror) return kHalfTurn * r;
  const auto s = template_reflection(grain);
  if (!s)
    throw InputError("--template", 0, "",
                     "the grain template has no mirror symmetry, so the two grains cannot be mirror images "
                     "(pose them independently)");
  return kMirror * r * *s;
}

Pose rig_start_pose(const RigGeometry& rig, const geometry::ClumpTemplate& shape, const CollisionPose& pose, int grain,
                    const PoseDraw& d) {
  const PlateFrame f = left_plate(rig);
  const GrainAttitude a = pose.of(grain);
  const Mat3 r = attitude_rotation(rig, a, d, false);
  const double h = height_above(shape, r, f.normal);
  Vec3 position = f.lower_end - (rig.a - d.along) * f.downhill + h * f.normal;
  if (grain == 1)
    return {kMirror * position + (a.lateral_offset + d.across) * Vec3::UnitY(), second_grain_rotation(pose, shape, r)};
  return {position + (a.lateral_offset + d.across) * Vec3::UnitY(), r};
}

}  // namespace cordem::scene
