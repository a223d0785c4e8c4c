// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The paper's grain-grain collision test (METHOD.md §4): two wedge maize grains slide down the two plates
// of a mirror-symmetric platform and meet in mid-air (rig mode), or start just before contact (direct mode).
#pragma once

#include "analysis/collision_analysis.hpp"
#include "body/material.hpp"
#include "geometry/clump_template.hpp"
#include "integrate/world.hpp"
#include "io/parameters.hpp"

#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace cordem::scene {

/// Materials and interactions of the test (paper Table 2, data/paper/parameters.toml).
struct CollisionMaterials {
  body::Material grain;
  body::Material plate;
  body::Interaction grain_plate;
  double grain_static_friction = 0.372;
  double grain_rolling_friction = 0.0607;
  double time_step = 9.19e-7;          // s; the paper's 5 % of the Rayleigh step
  double sample_interval = 1e-6;       // s; export interval inside the collision window
  /// The file's grain-grain restitution (interactions.<grain>_<grain>.restitution), when it gives one.
  std::optional<double> grain_restitution;
  std::string grain_grain_table = "interactions.maize_maize";
};

/// Reads the parameters TOML with the one reader (io::read_parameters, docs/collision-test.md "Parameters file"):
/// the materials in the roles grain and plate, their interactions and [simulation]; InputError on problems.
CollisionMaterials read_collision_materials(const std::string& toml_text, const std::string& source_name,
                                            const io::ParameterRules& rules = {});
/// The same from a file already read.
CollisionMaterials collision_materials(const io::Parameters& parameters);

enum class CollisionMode { rig, direct };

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
};

struct CollisionTestConfig {
  CollisionMaterials materials;
  std::shared_ptr<const geometry::ClumpTemplate> grain;
  double input_cor = 0.5;
  CollisionMode mode = CollisionMode::direct;
  double impact_angle_deg = 60;
  double impact_velocity = 0.9;
  RigGeometry rig;              // a and beta found by solve_rig() unless given
  bool rig_solved = false;      // true when rig.a and rig.beta_deg are set
  bool perturb = false;
  Perturbation perturbation;
  std::uint64_t seed = 1;
  CollisionPose pose;
  double direct_gap = 0.2e-3;   // direct mode: surface gap along X at the start (m)
  double post_window = 2e-3;    // camera window after separation for Eq. 37-40 (s)
  /// Centre of the camera window after the grains separate (s): the window is [centre - post_window/2,
  /// centre + post_window/2]. What the paper does not state; the measured calibration identifies it (docs/calibration.md).
  double camera_centre = 1.5e-3;
  bool fast_forward = true;     // free flight in large exact steps (integrate::WorldConfig::fast_forward)
  /// Mass in the grain-grain and grain-plate dashpots (docs/collision-test.md, "Damping of clump contacts").
  contact::DampingMass damping = contact::DampingMass::edem;
};

/// Impact conditions measured just before the first grain-grain contact.
struct ImpactMeasurement {
  Vec3 v1 = Vec3::Zero(), v2 = Vec3::Zero();
  double velocity = 0;   // mean speed of the two grains
  double angle_deg = 0;  // mean angle of their velocities below the horizontal
  double time = 0;
};

/// What the record's PairContact does not carry but cordem's contacts.csv does (docs/formats.md).
struct ContactExtras {
  std::uint32_t sphere_1 = 0, sphere_2 = 0;  // sphere indices in the grain template
  double normal_elastic = 0, normal_damping = 0;
  Vec3 relative_velocity = Vec3::Zero();
};

/// How the element pairs of one grain-grain contact damp it, over one collision (docs/collision-test.md,
/// "Damping of clump contacts"). Means are weighted by max(F_z, 0) dt of each step, F_z the reduced contact's
/// normal force (analysis::reduce_contacts), so they are impulse-weighted.
struct PairDamping {
  int max_pairs = 0;  ///< most grain-grain element pairs in contact at one step
  double mean_pairs = std::numeric_limits<double>::quiet_NaN();
  /// k = sum_k c_n,k / (2 sqrt(5/6) |beta| sqrt(S m_eff)), S = sum_k S_n,k, m_eff the two bodies' effective mass at
  /// the reduced contact point along its normal: the grain-level damping ratio over the input's. NaN for beta = 0.
  double damping_scale_k = std::numeric_limits<double>::quiet_NaN();
  /// Lever arm of the contact normal about each grain's centre of mass, |r x n| (m), impulse-weighted: what turns
  /// the normal impulse into spin (w_Y / dV_X = M h / I for a frictionless contact).
  std::array<double, 2> lever_arm{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
};

/// Accumulates PairDamping over the steps of a collision between bodies 0 and 1 of a world.
class PairDampingMeter {
 public:
  /// beta of the body-body pair (body::damping_ratio_from_restitution of the input COR).
  explicit PairDampingMeter(double damping_ratio) : damping_ratio_(damping_ratio) {}
  /// Adds the world's current contacts as one step of length dt.
  void add_step(const integrate::World& world, double dt);
  PairDamping result() const;

 private:
  double damping_ratio_;
  int max_pairs_ = 0;
  double weight_ = 0, weighted_pairs_ = 0, weighted_k_ = 0;
  std::array<double, 2> weighted_lever_{0, 0};
};

/// k of the current state of bodies 0 and 1 (PairDamping::damping_scale_k at one instant); NaN when they do not
/// touch. normal_force, if given, receives the reduced contact's F_z.
double damping_scale_k(const integrate::World& world, double damping_ratio, double* normal_force = nullptr);

struct CollisionTestResult {
  ImpactMeasurement impact;
  std::vector<std::vector<ContactExtras>> contact_extras;  // parallel to record.samples[i].contacts
  analysis::CollisionResult collision;
  analysis::CollisionRecord record;  // the sampled collision (for reports and exports)
  Vec3 post_v1, post_w1, post_v2, post_w2;  // camera-style (Eq. 37-40 analogue) over post_window
  int camera_axis1 = 1, camera_axis2 = 1;   // body principal axis whose front-view angle gave post_w1, post_w2
  double simulated_s = 0;
  std::uint64_t steps = 0;
  double wall_s = 0;
  RigGeometry rig;
  // Grain-grain element pairs and their damping, step by step over the collision (PairDamping).
  int max_pairs = 0;
  double mean_pairs = std::numeric_limits<double>::quiet_NaN();
  std::array<double, 2> lever_arm{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};  // PairDamping
  double damping_scale_k = std::numeric_limits<double>::quiet_NaN();
  std::shared_ptr<const geometry::ClumpTemplate> grain;  // both grains' template
  std::vector<body::Wall> walls;                          // rig mode: the plates, shafts and trestle
};

/// State of both grains just before their first contact; independent of the grain-grain COR, so it is
/// computed once per condition and repeat and reused for every input COR (issue 7's approach reuse).
struct Approach {
  integrate::WorldState state;
  ImpactMeasurement impact;
  std::uint64_t steps = 0;
};

/// Finds a and beta so the unperturbed rig gives the requested impact velocity and angle (b, c, d fixed):
/// a ballistic first guess, then DEM runs of the approach corrected by secant steps. InputError when
/// the target cannot be reached with this b (says why).
/// on_slide, if given, is called after each DEM slide of the search (for progress displays).
RigGeometry solve_rig(const CollisionTestConfig& config, const std::function<void()>& on_slide = {});

/// Runs the approach (rig slide + flight, or the direct start) up to just before the first grain-grain contact.
Approach run_approach(const CollisionTestConfig& config);

/// Runs the collision from an approach with config.input_cor and analyses it.
CollisionTestResult run_collision(const CollisionTestConfig& config, const Approach& approach);

/// The same test in one world from start to end, with no stored approach: what run_collision from a stored
/// approach reproduces bit for bit (tested), and the campaign's "no reuse" mode.
CollisionTestResult run_collision_unsplit(const CollisionTestConfig& config);

/// run_approach + run_collision.
CollisionTestResult run_collision_test(const CollisionTestConfig& config);

/// Interval between the camera frames at which the post-collision window follows each grain's front-view
/// angle (s): a 4000 frames/s camera. Half a turn between two frames would take 12,600 rad/s (grains leave a
/// collision at ~100), so the angle change unwraps frame by frame without a 2 pi or pi ambiguity.
inline constexpr double kCameraFrameInterval = 0.25e-3;

/// The body principal axis (1, 2 or 3) whose front-view angle a camera window that starts at `orientation`
/// follows: the long axis (1), as the paper measures, while its projection on the XZ plane has at least the
/// length sqrt(2/3) that the best of the three always reaches; otherwise the axis with the longest projection.
/// A short projection makes the angle ill-conditioned (docs/collision-test.md, "What is measured").
int camera_axis(const Quat& orientation);

/// w_Y as a front-view camera measures it (Eq. 39-40, w_Y = -d alpha/dt): alpha is the angle of the
/// camera_axis(frames.front()) axis in the XZ plane (from +X towards +Z), followed over the frames (the first
/// and last span `span` seconds; consecutive ones less than half a turn apart) and unwrapped frame by frame.
struct CameraSpin {
  double angular_velocity_y = 0;  // rad/s
  int axis = 1;                   // the body principal axis followed
};
CameraSpin camera_angular_velocity_y(const std::vector<Quat>& frames, double span);

/// One analyser sample of a two-body world (bodies 0 and 1) with their body-body element contacts; the
/// contact normals point from body 1's sphere into body 0's. extras, if given, receives what the sample lacks.
analysis::Sample collision_sample(const integrate::World& world, std::vector<ContactExtras>* extras = nullptr);

/// Writes the sampled collision as a cordem simulation export (body_properties.csv, bodies.csv, contacts.csv),
/// readable by `cordem analyze` and `cordem report`, with its geometry (shapes.csv, walls.csv) for `cordem view`.
void write_collision_export(const CollisionTestResult& result, const std::filesystem::path& dir);

/// Writes the sampled collision as ParaView frames into dir (scene::VtkSeries: spheres, bodies, contacts, the rig's
/// walls as surfaces, frames.pvd and the state frames.pvsm): what `collide --vtk` adds to the export.
void write_collision_vtk(const CollisionTestResult& result, const std::filesystem::path& dir);

/// The default grain: the wedge maize kernel of docs/grain.md (42 spheres, r_min 1.9 mm).
std::shared_ptr<const geometry::ClumpTemplate> default_grain();

}  // namespace cordem::scene
