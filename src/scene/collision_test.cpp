// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "scene/collision_test.hpp"

#include "analysis/impulse_velocity.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/csv.hpp"
#include "geometry/wedge_grain.hpp"
#include "scene/frames.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace cordem::scene {

namespace {

constexpr double kDeg = kPi / 180.0;
constexpr body::MaterialId kGrainMaterial = 0;
constexpr body::MaterialId kPlateMaterial = 1;

// Platform-independent normal deviates (std::normal_distribution's algorithm is not specified by the
// standard, and results must be reproducible across standard libraries): Box-Muller on 53-bit uniforms.
class NormalDeviates {
 public:
  explicit NormalDeviates(std::uint64_t seed) : rng_(seed) {}
  double next() {
    const double u1 = (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = static_cast<double>(rng_() >> 11) * 0x1.0p-53;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  }

 private:
  std::mt19937_64 rng_;
};

const Mat3 kMirror = Vec3(-1, 1, 1).asDiagonal();  // X -> -X, the platform's symmetry plane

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

struct PlateFrame {
  Vec3 downhill, normal, lower_end;
};

PlateFrame left_plate(const RigGeometry& rig) {
  const double beta = rig.beta_deg * kDeg;
  PlateFrame f;
  f.downhill = Vec3(std::cos(beta), 0, -std::sin(beta));
  f.normal = Vec3(std::sin(beta), 0, std::cos(beta));
  f.lower_end = Vec3(-0.5 * rig.b, 0, 0) + rig.c * f.downhill;  // top surface passes through the shaft axis
  return f;
}

// Lying on the broad face (body axis 3 along the plate normal), long axis along the slope. Body axis 1 points
// from the broad to the narrow end, so it points downhill when the narrow end leads.
Mat3 resting_pose(const PlateFrame& f, bool narrow_end_first) {
  Mat3 r;
  const Vec3 e1 = narrow_end_first ? f.downhill : Vec3(-f.downhill), e3 = f.normal;
  r.col(0) = e1;
  r.col(1) = e3.cross(e1);
  r.col(2) = e3;
  return r;
}

// Distance from the centre of mass to the lowest surface point along n, for orientation r.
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

body::Wall solid_box(const std::string& name, const Vec3& center, const Mat3& axes, const Vec3& size) {
  body::Wall w;
  w.name = name;
  w.material = kPlateMaterial;
  w.geometry = body::SolidBoxWall{center, Quat(axes), 0.5 * size};
  return w;
}

std::unique_ptr<integrate::World> make_world(const CollisionTestConfig& config) {
  const CollisionMaterials& m = config.materials;
  body::PairTable pairs(2);
  pairs.set(kGrainMaterial, kGrainMaterial,
            body::make_pair_params(m.grain, m.grain,
                                   {config.input_cor, m.grain_static_friction, m.grain_rolling_friction}));
  pairs.set(kGrainMaterial, kPlateMaterial, body::make_pair_params(m.grain, m.plate, m.grain_plate));
  pairs.set(kPlateMaterial, kPlateMaterial, body::make_pair_params(m.plate, m.plate, m.grain_plate));
  integrate::WorldConfig wc;
  wc.time_step = m.time_step;
  wc.fast_forward = config.fast_forward;
  wc.gravity = Vec3(0, 0, -kGravity);
  wc.contact.damping_mass = config.damping;
  return std::make_unique<integrate::World>(wc, std::vector<body::Material>{m.grain, m.plate}, pairs,
                                            std::vector<body::Shape>{*config.grain});
}

void add_platform(integrate::World& world, const CollisionTestConfig& config) {
  const RigGeometry& rig = config.rig;
  const PlateFrame f = left_plate(rig);
  const double plate_length = rig.a + 2.0 * config.grain->bounding_radius + 0.02;
  for (int side = 0; side < 2; ++side) {
    const Mat3 mirror = side == 0 ? Mat3(Mat3::Identity()) : kMirror;
    const Vec3 u = mirror * f.downhill, n = mirror * f.normal;
    Mat3 axes;
    axes.col(0) = u;
    axes.col(2) = n;
    axes.col(1) = n.cross(u);
    const Vec3 lower_end = mirror * f.lower_end;
    const Vec3 center = lower_end - 0.5 * plate_length * u - 0.5 * rig.d * n;
    world.add_wall(solid_box(side == 0 ? "plate_left" : "plate_right", center, axes,
                             Vec3(plate_length, rig.plate_width, rig.d)));
    // Shaft: a 10 mm square bar under the plate at the rotation axis.
    const Vec3 shaft = mirror * Vec3(-0.5 * rig.b, 0, 0) - (rig.d + 0.005) * n;
    world.add_wall(solid_box(side == 0 ? "shaft_left" : "shaft_right", shaft, axes,
                             Vec3(0.01, rig.plate_width + 0.02, 0.01)));
  }
  // Trestle: well below the flight path, so the grains reach it only after the measurement.
  const double top = f.lower_end.z() - 0.1;
  world.add_wall(solid_box("trestle", Vec3(0, 0, top - 0.01), Mat3::Identity(), Vec3(rig.b + 0.02, rig.plate_width, 0.02)));
}

struct Pose {
  Vec3 position;
  Mat3 rotation;
};

// One grain's rotation from its attitude, in the frame of its own (left-hand) plate: lying on the broad face, yawed
// about the plate normal, rolled about the long axis and, in direct mode, pitched about Y. Scatter draws are taken
// in a fixed order (along, across, yaw, roll, pitch) so a pose option never shifts the others' deviates.
struct PoseDraw {
  double along = 0, across = 0, yaw_deg = 0, roll_deg = 0, pitch_deg = 0;
};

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

// Direct mode (with_pitch) lays the grain on a virtual plate at its pitch angle instead of the real plate's.
Mat3 attitude_rotation(const RigGeometry& rig, const GrainAttitude& a, const PoseDraw& d, bool with_pitch) {
  RigGeometry tilted = rig;
  if (with_pitch) tilted.beta_deg = (std::isfinite(a.pitch_deg) ? a.pitch_deg : rig.beta_deg) + d.pitch_deg;
  const PlateFrame f = left_plate(tilted);
  const Mat3 rest = resting_pose(f, a.narrow_end_first);
  return Eigen::AngleAxisd((a.yaw_deg + d.yaw_deg) * kDeg, f.normal).toRotationMatrix() * rest *
         Eigen::AngleAxisd((a.roll_deg + d.roll_deg) * kDeg, Vec3::UnitX()).toRotationMatrix();
}

const Mat3 kHalfTurn = Vec3(-1, -1, 1).asDiagonal();  // rotation by pi about the vertical Z axis

// Grain 2's rotation from a rotation built in the left plate's frame: the mirror image, or (posed on its own) the
// half turn about Z, which looks mirrored in the front view but keeps the sense of yaw and roll.
Mat3 second_grain_rotation(const CollisionTestConfig& config, const Mat3& left_frame_rotation);

GrainAttitude attitude_of(const CollisionTestConfig& config, int grain) {
  return grain == 0 ? config.pose.grain1 : config.pose.second();
}

// Start pose of grain `grain` (0 left, 1 right) lying on its plate in the rig, with its scatter draw when asked.
Pose rig_start_pose(const CollisionTestConfig& config, int grain, NormalDeviates* noise) {
  const PlateFrame f = left_plate(config.rig);
  const GrainAttitude a = attitude_of(config, grain);
  const PoseDraw d = draw_scatter(config.perturbation, noise);
  const Mat3 r = attitude_rotation(config.rig, a, d, false);
  const double h = height_above(*config.grain, r, f.normal);
  Vec3 position = f.lower_end - (config.rig.a - d.along) * f.downhill + h * f.normal;
  if (grain == 1) return {kMirror * position + (a.lateral_offset + d.across) * Vec3::UnitY(), second_grain_rotation(config, r)};
  return {position + (a.lateral_offset + d.across) * Vec3::UnitY(), r};
}

void add_grains(integrate::World& world, const Pose& p1, const Pose& p2,
                const Vec3& v1, const Vec3& w1, const Vec3& v2, const Vec3& w2) {
  world.add_body(0, kGrainMaterial, p1.position, v1, Quat(p1.rotation), w1, 1);
  world.add_body(0, kGrainMaterial, p2.position, v2, Quat(p2.rotation), w2, 2);
}

Mat3 second_grain_rotation(const CollisionTestConfig& config, const Mat3& r) {
  if (!config.pose.mirror) return kHalfTurn * r;
  const auto s = template_reflection(*config.grain);
  if (!s)
    throw InputError("--template", 0, "",
                     "the grain template has no mirror symmetry, so the two grains cannot be mirror images "
                     "(pose them independently)");
  return kMirror * r * *s;
}

bool grains_touch(const integrate::World& world) {
  for (const auto& c : world.contacts())
    if (!c.is_wall()) return true;
  return false;
}

double bounding_gap(const integrate::World& world) {
  const auto& b = world.bodies();
  return (b.position[0] - b.position[1]).norm() - 2.0 * world.shapes()[0].bounding_radius;
}

// Angle in the front view (XZ plane, from +X towards +Z) of body principal axis `axis` (1, 2 or 3).
double front_view_angle(const Quat& q, int axis) {
  const Vec3 e = q.normalized().toRotationMatrix().col(axis - 1);
  return std::atan2(e.z(), e.x());
}

}  // namespace

int camera_axis(const Quat& orientation) {
  const Mat3 r = orientation.normalized().toRotationMatrix();
  // The squared XZ projections of the three axes add up to 2 (their Y components to 1), so the longest is at
  // least sqrt(2/3) long: the long axis is kept whenever it does as well as that guarantee, and the paper's
  // measurement is changed only where it would be ill-conditioned. Always taking the longest would switch
  // between the long axis and the face normal from one repeat to the next when both lie near the XZ plane.
  const auto projection = [&](int k) { return std::hypot(r(0, k), r(2, k)); };
  if (projection(0) >= std::sqrt(2.0 / 3.0) * (1.0 - 1e-12)) return 1;
  int best = 0;
  for (int k = 1; k < 3; ++k)
    if (projection(k) > projection(best)) best = k;
  return best + 1;
}

CameraSpin camera_angular_velocity_y(const std::vector<Quat>& frames, double span) {
  if (frames.size() < 2 || !(span > 0))
    throw std::invalid_argument("camera_angular_velocity_y: needs two frames or more over a positive span");
  CameraSpin spin;
  spin.axis = camera_axis(frames.front());
  double turned = 0;
  double previous = front_view_angle(frames.front(), spin.axis);
  for (std::size_t k = 1; k < frames.size(); ++k) {
    const double now = front_view_angle(frames[k], spin.axis);
    turned += std::remainder(now - previous, 2.0 * kPi);  // frames less than half a turn apart
    previous = now;
  }
  // alpha grows from +X towards +Z, which is a rotation about -Y.
  spin.angular_velocity_y = -turned / span;
  return spin;
}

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

analysis::Sample collision_sample(const integrate::World& world, std::vector<ContactExtras>* extras) {
  analysis::Sample s;
  s.time = world.time();
  const auto& b = world.bodies();
  for (int i = 0; i < 2; ++i) {
    s.body[i].position = b.position[i];
    s.body[i].orientation = b.orientation[i];
    s.body[i].velocity = b.velocity[i];
    s.body[i].angular_velocity = b.angular_velocity[i];
  }
  for (const auto& c : world.contacts()) {
    if (c.is_wall()) continue;
    analysis::PairContact pc;
    pc.point = c.point;
    pc.normal = c.normal;  // from b (grain 2, higher sphere index) into a (grain 1)
    pc.normal_force = c.normal_elastic + c.normal_damping;
    pc.tangential_force = c.tangential;
    pc.overlap = c.overlap;
    s.contacts.push_back(pc);
    if (extras)
      extras->push_back({world.sphere_local(c.sphere_a), world.sphere_local(c.sphere_b), c.normal_elastic,
                         c.normal_damping, c.relative_velocity});
  }
  return s;
}

namespace {

struct PairState {
  int pairs = 0;
  double k = std::numeric_limits<double>::quiet_NaN();
  double normal_force = 0;
  std::array<double, 2> lever{0, 0};
};

PairState pair_state(const integrate::World& world, double damping_ratio) {
  thread_local std::vector<analysis::PairContact> pairs;
  pairs.clear();
  double damping = 0, stiffness = 0;
  for (const auto& c : world.contacts()) {
    if (c.is_wall() || world.sphere_body(c.sphere_a) != 0 || world.sphere_body(c.sphere_b) != 1) continue;
    analysis::PairContact pc;
    pc.point = c.point;
    pc.normal = c.normal;
    pc.normal_force = c.normal_elastic + c.normal_damping;
    pc.tangential_force = c.tangential;
    pc.overlap = c.overlap;
    pairs.push_back(pc);
    damping += c.normal_damping_coefficient;
    stiffness += c.normal_stiffness;
  }
  PairState out;
  out.pairs = static_cast<int>(pairs.size());
  if (pairs.empty()) return out;
  // The grain-level contact is the analyser's reduced one (METHOD.md §2): force-weighted mean point and normal.
  const analysis::ReducedContact reduced = analysis::reduce_contacts(pairs);
  out.normal_force = reduced.normal_force;
  const auto& b = world.bodies();
  std::array<analysis::RigidBodyAtContact, 2> body;
  for (std::size_t i = 0; i < 2; ++i) {
    body[i].mass = b.mass[i];
    body[i].inertia = b.space_inertia(i);
    body[i].lever = reduced.point - b.position[i];
    out.lever[i] = body[i].lever.cross(reduced.normal).norm();
  }
  // n^T m n = 1/m_eff along the normal: the impulse-velocity matrix of Eq. 16-20, not the engine's own formula.
  const double mass = 1.0 / reduced.normal.dot(analysis::impulse_velocity_matrix(body[0], body[1]) * reduced.normal);
  const double single = 2.0 * std::sqrt(5.0 / 6.0) * std::abs(damping_ratio) * std::sqrt(stiffness * mass);
  if (single > 0.0) out.k = damping / single;
  return out;
}

}  // namespace

double damping_scale_k(const integrate::World& world, double damping_ratio, double* normal_force) {
  const PairState p = pair_state(world, damping_ratio);
  if (normal_force) *normal_force = p.normal_force;
  return p.k;
}

void PairDampingMeter::add_step(const integrate::World& world, double dt) {
  const PairState p = pair_state(world, damping_ratio_);
  if (p.pairs == 0) return;
  max_pairs_ = std::max(max_pairs_, p.pairs);
  // The attractive end of a damped contact (F_z < 0) carries no weight: the means are over the impulse.
  const double w = std::max(p.normal_force, 0.0) * dt;
  weight_ += w;
  weighted_pairs_ += w * p.pairs;
  weighted_k_ += w * p.k;
  for (int i = 0; i < 2; ++i) weighted_lever_[i] += w * p.lever[i];
}

PairDamping PairDampingMeter::result() const {
  PairDamping out;
  out.max_pairs = max_pairs_;
  if (weight_ > 0.0) {
    out.mean_pairs = weighted_pairs_ / weight_;
    out.damping_scale_k = weighted_k_ / weight_;  // NaN when beta = 0: no damping to scale
    for (int i = 0; i < 2; ++i) out.lever_arm[i] = weighted_lever_[i] / weight_;
  }
  return out;
}

CollisionMaterials collision_materials(const io::Parameters& p) {
  CollisionMaterials m;
  m.grain = p.grain;
  m.plate = p.plate;
  m.grain_plate = p.grain_plate;
  m.grain_static_friction = p.grain_static_friction;
  m.grain_rolling_friction = p.grain_rolling_friction;
  m.time_step = p.simulation.time_step;
  m.sample_interval = p.simulation.sample_interval_collision;
  m.grain_restitution = p.grain_restitution;
  m.grain_grain_table = p.grain_grain_table;
  return m;
}

CollisionMaterials read_collision_materials(const std::string& toml_text, const std::string& source_name,
                                            const io::ParameterRules& rules) {
  return collision_materials(io::read_parameters(toml_text, source_name, rules));
}

std::shared_ptr<const geometry::ClumpTemplate> default_grain() {
  static const auto grain = std::make_shared<const geometry::ClumpTemplate>(
      geometry::wedge_maize_grain(geometry::default_wedge_grain_dims()));
  return grain;
}

namespace {

// The world of the whole test with both grains at their start poses (rig: at rest on the plates; direct: just
// apart, flying at the impact velocity). The grain-grain pair uses config.input_cor.
std::unique_ptr<integrate::World> start_world(const CollisionTestConfig& config) {
  if (config.mode == CollisionMode::rig && !config.rig_solved)
    throw std::logic_error("run_approach: rig geometry not solved (call solve_rig)");
  if (config.pose.mirror && config.pose.grain2.any())
    throw InputError("--pose", 0, "", "grain 2's own attitude (yaw2, roll2, pitch2, lead2, offset2) needs --pose independent");
  auto world = make_world(config);
  NormalDeviates noise1(config.seed * 2 + 1), noise2(config.seed * 2 + 2);
  if (config.mode == CollisionMode::rig) {
    add_platform(*world, config);
    const Pose p1 = rig_start_pose(config, 0, config.perturb ? &noise1 : nullptr);
    const Pose p2 = rig_start_pose(config, 1, config.perturb ? &noise2 : nullptr);
    add_grains(*world, p1, p2, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero());
  } else {
    const double th = config.impact_angle_deg * kDeg;
    RigGeometry pose_rig = config.rig;
    if (!config.rig_solved) pose_rig.beta_deg = config.impact_angle_deg;
    const PoseDraw d1 = draw_scatter(config.perturbation, config.perturb ? &noise1 : nullptr);
    const PoseDraw d2 = draw_scatter(config.perturbation, config.perturb ? &noise2 : nullptr);
    const Mat3 r1 = attitude_rotation(pose_rig, attitude_of(config, 0), d1, true);
    const Mat3 r2 = second_grain_rotation(config, attitude_rotation(pose_rig, attitude_of(config, 1), d2, true));
    const double reach1 = extent_along(*config.grain, r1, Vec3::UnitX());
    const double reach2 = extent_along(*config.grain, r2, Vec3(-Vec3::UnitX()));
    const double half_gap = 0.5 * config.direct_gap;
    const double y1 = attitude_of(config, 0).lateral_offset + d1.across, y2 = attitude_of(config, 1).lateral_offset + d2.across;
    const Pose p1{Vec3(-(reach1 + half_gap), y1, 0), r1};
    const Pose p2{Vec3(reach2 + half_gap, y2, 0), r2};
    const double v = config.impact_velocity;
    add_grains(*world, p1, p2, v * Vec3(std::cos(th), 0, -std::sin(th)), Vec3::Zero(),
               v * Vec3(-std::cos(th), 0, -std::sin(th)), Vec3::Zero());
  }
  world->initialize();
  return world;
}

ImpactMeasurement measure_impact(const integrate::World& world) {
  ImpactMeasurement m;
  m.v1 = world.bodies().velocity[0];
  m.v2 = world.bodies().velocity[1];
  m.velocity = 0.5 * (m.v1.norm() + m.v2.norm());
  const auto angle = [](const Vec3& v) { return std::atan2(-v.z(), std::hypot(v.x(), v.y())) / kDeg; };
  m.angle_deg = 0.5 * (angle(m.v1) + angle(m.v2));
  m.time = world.time();
  return m;
}

// Steps until the grains touch. on_close(world) sees every state, before its step, in which the bounding spheres
// are less than a few steps of travel apart: the state just before the first contact is the last one it sees.
template <class OnClose>
void step_to_first_contact(integrate::World& world, const CollisionTestConfig& config, OnClose on_close) {
  const double give_up = world.time() + 3.0;
  const double dt = world.config().time_step;
  while (true) {
    const auto& b = world.bodies();
    const double closing_per_step = (b.velocity[0].norm() + b.velocity[1].norm()) * dt;
    const bool close = bounding_gap(world) < 4.0 * closing_per_step;
    if (close) on_close(world);
    // Fast-forwarding (free flight only) stops well before the bounding spheres can overlap, so no close state
    // is skipped; close states are stepped one by one.
    const bool stepped_one = close ? (world.step(), true)
                                   : world.advance(static_cast<std::uint64_t>(std::max(1.0, (give_up - world.time()) / dt))) == 1;
    if (grains_touch(world)) {
      if (!close && stepped_one) throw std::logic_error("collision test: contact state lost");
      break;
    }
    if (world.time() > give_up)
      throw std::runtime_error(fmt::format("the grains did not meet within 3 s (rig a = {} m, beta = {} deg)",
                                           config.rig.a, config.rig.beta_deg));
  }
}

using Clock = std::chrono::steady_clock;

// Samples the collision from the state just before first contact (first_sample) to separation, runs the camera
// window and analyses it. contact_step_done: the world has already taken the step into the first contact.
CollisionTestResult finish_collision(integrate::World& world, const CollisionTestConfig& config,
                                     const ImpactMeasurement& impact, std::uint64_t approach_steps,
                                     analysis::Sample first_sample, std::vector<ContactExtras> first_extras,
                                     bool contact_step_done, Clock::time_point start) {
  CollisionTestResult result;
  result.impact = impact;
  result.rig = config.rig;
  result.grain = config.grain;
  result.walls = world.walls();
  auto& rec = result.record;
  rec.body_source = rec.contact_source = "collision test";
  for (int i = 0; i < 2; ++i) {
    rec.body[i].id = i + 1;
    rec.body[i].mass = world.bodies().mass[i];
    rec.body[i].principal_moments = world.bodies().principal_inertia[i];
  }
  const double dt = world.config().time_step;
  const double interval = config.materials.sample_interval;
  double next_sample = first_sample.time;
  result.contact_extras.push_back(std::move(first_extras));
  rec.samples.push_back(std::move(first_sample));
  next_sample += interval;
  double last_contact = world.time();
  bool touched = false;
  // The record runs to the camera window's start; at least 0.1 ms past separation so the analyser sees it end.
  const double settle_after = std::max(1e-4, config.camera_centre - 0.5 * config.post_window);
  const double give_up = world.time() + 0.05;
  PairDampingMeter meter(body::damping_ratio_from_restitution(config.input_cor));
  for (bool stepped = contact_step_done;; stepped = false) {
    if (!stepped) world.step();
    meter.add_step(world, dt);
    const bool touching = grains_touch(world);
    if (touching) touched = true, last_contact = world.time();
    if (world.time() + 1e-9 * dt >= next_sample || touching != !rec.samples.back().contacts.empty()) {
      result.contact_extras.emplace_back();
      rec.samples.push_back(collision_sample(world, &result.contact_extras.back()));
      next_sample = (std::floor(world.time() / interval + 1e-9) + 1.0) * interval;
    }
    if (touched && !touching && world.time() - last_contact >= settle_after) break;
    if (world.time() > give_up) throw std::runtime_error("the collision did not end within 50 ms");
  }
  // Camera: positions at the window's ends, front-view angles at every frame (Eq. 37-40). Running to each frame
  // reaches the same steps as one run to the end (the free flight is bit-identical however it is split).
  const integrate::WorldState at_start = world.state();
  const double t0 = world.time(), t_end = t0 + config.post_window;
  std::array<std::vector<Quat>, 2> frames;
  const auto film = [&] {
    for (std::size_t i = 0; i < 2; ++i) frames[i].push_back(world.bodies().orientation[i]);
  };
  film();
  for (int k = 1;; ++k) {
    const double t = std::min(t0 + k * kCameraFrameInterval, t_end);
    world.run_until(t);
    film();
    if (t >= t_end) break;
  }
  const double span = world.time() - t0;
  const auto& b0 = at_start.bodies;
  const auto& b1 = world.bodies();
  result.post_v1 = (b1.position[0] - b0.position[0]) / span;
  result.post_v2 = (b1.position[1] - b0.position[1]) / span;
  const CameraSpin spin1 = camera_angular_velocity_y(frames[0], span);
  const CameraSpin spin2 = camera_angular_velocity_y(frames[1], span);
  result.post_w1 = Vec3(0, spin1.angular_velocity_y, 0);
  result.post_w2 = Vec3(0, spin2.angular_velocity_y, 0);
  result.camera_axis1 = spin1.axis;
  result.camera_axis2 = spin2.axis;
  result.steps = approach_steps + world.steps_taken();
  result.simulated_s = world.time();
  const PairDamping pairs = meter.result();
  result.max_pairs = pairs.max_pairs;
  result.mean_pairs = pairs.mean_pairs;
  result.damping_scale_k = pairs.damping_scale_k;
  result.lever_arm = pairs.lever_arm;

  analysis::AnalysisOptions options;
  options.friction_coefficient = config.materials.grain_static_friction;
  const auto collisions = analysis::analyze_collisions(rec, options);
  if (collisions.empty()) throw std::runtime_error("the analyser found no collision in the record");
  result.collision = collisions.front();
  result.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace

Approach run_approach(const CollisionTestConfig& config) {
  auto world = start_world(config);
  // States are copied only once the bounding spheres overlap, so the long slide costs no copies.
  Approach a;
  step_to_first_contact(*world, config, [&](const integrate::World& w) {
    a.state = w.state();
    a.impact = measure_impact(w);
    a.steps = w.steps_taken();
  });
  return a;
}

CollisionTestResult run_collision(const CollisionTestConfig& config, const Approach& approach) {
  const auto start = Clock::now();
  auto world = make_world(config);
  if (config.mode == CollisionMode::rig) add_platform(*world, config);
  // Bodies must exist before restoring; their initial values are overwritten by the approach state.
  world->add_body(0, kGrainMaterial, Vec3(-1, 0, 0), Vec3::Zero(), Quat::Identity(), Vec3::Zero(), 1);
  world->add_body(0, kGrainMaterial, Vec3(1, 0, 0), Vec3::Zero(), Quat::Identity(), Vec3::Zero(), 2);
  world->initialize();
  world->restore(approach.state);
  std::vector<ContactExtras> extras;
  analysis::Sample first = collision_sample(*world, &extras);
  return finish_collision(*world, config, approach.impact, approach.steps, std::move(first), std::move(extras),
                          false, start);
}

CollisionTestResult run_collision_unsplit(const CollisionTestConfig& config) {
  const auto start = Clock::now();
  auto world = start_world(config);
  analysis::Sample before;
  std::vector<ContactExtras> before_extras;
  ImpactMeasurement impact;
  step_to_first_contact(*world, config, [&](const integrate::World& w) {
    before_extras.clear();
    before = collision_sample(w, &before_extras);
    impact = measure_impact(w);
  });
  // The steps of the approach are counted by the same world; finish_collision adds none twice.
  return finish_collision(*world, config, impact, 0, std::move(before), std::move(before_extras), true, start);
}

CollisionTestResult run_collision_test(const CollisionTestConfig& config) {
  const auto start = Clock::now();
  CollisionTestConfig c = config;
  if (c.mode == CollisionMode::rig && !c.rig_solved) {
    c.rig = solve_rig(c);
    c.rig_solved = true;
  }
  const Approach a = run_approach(c);
  CollisionTestResult r = run_collision(c, a);
  r.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  return r;
}

namespace {

// The grain under the template name the export's body_properties.csv gives it.
geometry::ClumpTemplate export_grain(const CollisionTestResult& result) {
  if (!result.grain) throw std::logic_error("collision export: the result has no grain template");
  geometry::ClumpTemplate grain = *result.grain;
  grain.name = "grain";
  return grain;
}

// The grains' path over the record: what the pictures frame.
ViewRegion collision_region(const CollisionTestResult& result) {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  const double r = result.grain->bounding_radius;
  for (const auto& s : result.record.samples)
    for (const auto& b : s.body) {
      lo = lo.cwiseMin(b.position - Vec3::Constant(r));
      hi = hi.cwiseMax(b.position + Vec3::Constant(r));
    }
  ViewRegion region;
  if (lo.x() > hi.x()) return region;
  region.centre = 0.5 * (lo + hi);
  region.half_extent = 0.75 * (hi - lo).maxCoeff();
  return region;
}

}  // namespace

void write_collision_export(const CollisionTestResult& result, const std::filesystem::path& dir) {
  using io::format_double;
  const auto& rec = result.record;
  std::string props = "id,template,material,mass,i1,i2,i3,radius_bound\n";
  for (const auto& b : rec.body)
    props += io::csv_line({std::to_string(b.id), "grain", "maize", format_double(b.mass), format_double(b.principal_moments.x()),
                           format_double(b.principal_moments.y()), format_double(b.principal_moments.z()), "0"});
  std::string bodies = "t,id,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,ke_trans,ke_rot\n";
  std::string contacts = "t,body_a,body_b,sphere_a,sphere_b,cx,cy,cz,nx,ny,nz,overlap,fn_elastic,fn_damping,ftx,fty,ftz,vrx,vry,vrz\n";
  for (std::size_t i = 0; i < rec.samples.size(); ++i) {
    const auto& s = rec.samples[i];
    const std::string t = format_double(s.time);
    for (int k = 0; k < 2; ++k) {
      const auto& b = s.body[k];
      bodies += io::csv_line({t, std::to_string(rec.body[k].id), format_double(b.position.x()), format_double(b.position.y()),
                              format_double(b.position.z()), format_double(b.orientation.w()), format_double(b.orientation.x()),
                              format_double(b.orientation.y()), format_double(b.orientation.z()), format_double(b.velocity.x()),
                              format_double(b.velocity.y()), format_double(b.velocity.z()), format_double(b.angular_velocity.x()),
                              format_double(b.angular_velocity.y()), format_double(b.angular_velocity.z()),
                              format_double(analysis::translational_energy(rec, s, k)),
                              format_double(analysis::rotational_energy(rec, s, k))});
    }
    for (std::size_t c = 0; c < s.contacts.size(); ++c) {
      const auto& p = s.contacts[c];
      const auto& x = result.contact_extras[i][c];
      contacts += io::csv_line({t, std::to_string(rec.body[0].id), std::to_string(rec.body[1].id), std::to_string(x.sphere_1),
                                std::to_string(x.sphere_2), format_double(p.point.x()), format_double(p.point.y()),
                                format_double(p.point.z()), format_double(p.normal.x()), format_double(p.normal.y()),
                                format_double(p.normal.z()), format_double(p.overlap), format_double(x.normal_elastic),
                                format_double(x.normal_damping), format_double(p.tangential_force.x()),
                                format_double(p.tangential_force.y()), format_double(p.tangential_force.z()),
                                format_double(x.relative_velocity.x()), format_double(x.relative_velocity.y()),
                                format_double(x.relative_velocity.z())});
    }
  }
  write_file_atomic(dir / "body_properties.csv", props);
  write_file_atomic(dir / "bodies.csv", bodies);
  write_file_atomic(dir / "contacts.csv", contacts);
  const geometry::ClumpTemplate grain = export_grain(result);
  write_scene_geometry(dir, {&grain}, result.walls, collision_region(result));
}

void write_collision_vtk(const CollisionTestResult& result, const std::filesystem::path& dir) {
  const geometry::ClumpTemplate grain = export_grain(result);
  const auto& rec = result.record;
  VtkSeries series(dir, result.walls, collision_region(result));
  for (std::size_t i = 0; i < rec.samples.size(); ++i) {
    const auto& s = rec.samples[i];
    Frame f;
    f.time = s.time;
    for (int k = 0; k < 2; ++k)
      f.bodies.push_back({rec.body[k].id, &grain, s.body[k].position, s.body[k].orientation, s.body[k].velocity,
                          s.body[k].angular_velocity, rec.body[k].mass, analysis::translational_energy(rec, s, k),
                          analysis::rotational_energy(rec, s, k)});
    for (std::size_t c = 0; c < s.contacts.size(); ++c) {
      const auto& p = s.contacts[c];
      const auto& x = result.contact_extras[i][c];
      f.contacts.push_back({rec.body[0].id, rec.body[1].id, x.sphere_1, x.sphere_2, p.point, p.normal, p.overlap,
                            x.normal_elastic, x.normal_damping, p.tangential_force});
    }
    series.write(f);
  }
  series.finish();
}

namespace {

// The unperturbed rig is mirror-symmetric until the grains touch, so grain 1 alone, stopped just before it would
// touch its mirror image, gives the impact of both at half the cost (the rig search runs several approaches).
ImpactMeasurement mirrored_impact(const CollisionTestConfig& config) {
  auto world = make_world(config);
  add_platform(*world, config);
  const Pose p1 = rig_start_pose(config, 0, nullptr);
  world->add_body(0, kGrainMaterial, p1.position, Vec3::Zero(), Quat(p1.rotation), Vec3::Zero(), 1);
  world->initialize();
  const geometry::ClumpTemplate& shape = *config.grain;
  const auto spheres = static_cast<std::uint32_t>(shape.radius.size());
  // Distance of the bounding sphere from the mirror plane x = 0 (the grain starts on the left plate, x < 0).
  const auto plane_gap = [&] { return -(world->bodies().position[0].x() + shape.bounding_radius); };
  const auto touches_mirror = [&] {
    if (plane_gap() > 0.0) return false;
    for (std::uint32_t i = 0; i < spheres; ++i)
      for (std::uint32_t j = 0; j < spheres; ++j) {
        const double reach = shape.radius[i] + shape.radius[j];
        if ((world->sphere_center(i) - kMirror * world->sphere_center(j)).squaredNorm() < reach * reach) return true;
      }
    return false;
  };
  const double dt = world->config().time_step, give_up = world->time() + 3.0;
  ImpactMeasurement before;
  while (true) {
    const Vec3 v = world->bodies().velocity[0];
    before.v1 = v;
    before.v2 = kMirror * v;
    before.velocity = v.norm();
    before.angle_deg = std::atan2(-v.z(), std::hypot(v.x(), v.y())) / kDeg;
    before.time = world->time();
    // The mirror image is no body of the world, so a fast-forward is bounded by the time to reach its plane.
    const double gap = plane_gap(), speed = v.norm();
    const double reach_time = gap > 0.0 ? 2.0 * gap / (speed + std::sqrt(speed * speed + 2.0 * kGravity * gap)) : 0.0;
    world->advance(static_cast<std::uint64_t>(std::max(1.0, std::floor(reach_time / dt) - 16.0)));
    if (touches_mirror()) return before;
    if (world->time() > give_up)
      throw std::runtime_error(fmt::format("the grains did not meet within 3 s (rig a = {} m, beta = {} deg)",
                                           config.rig.a, config.rig.beta_deg));
  }
}

}  // namespace

RigGeometry solve_rig(const CollisionTestConfig& config, const std::function<void()>& on_slide) {
  const double th = config.impact_angle_deg * kDeg, v = config.impact_velocity;
  const double mu = config.materials.grain_plate.static_friction;
  RigGeometry rig = config.rig;
  const double beta_min = std::atan(mu) / kDeg + 1.0;
  // Ballistic first guess: flight from the plate's lower end to the point where the grains touch.
  const auto residual = [&](double beta_deg) {
    RigGeometry g = rig;
    g.beta_deg = beta_deg;
    const PlateFrame f = left_plate(g);
    const Mat3 r = attitude_rotation(g, config.pose.grain1, PoseDraw{}, false);
    const double h = height_above(*config.grain, r, f.normal);
    const double front = extent_along(*config.grain, r, Vec3::UnitX());
    const double flight_x = -(f.lower_end.x() + h * f.normal.x()) - front;
    const double beta = beta_deg * kDeg;
    return std::tan(beta) - (std::tan(th) - kGravity * flight_x / (v * v * std::cos(th) * std::cos(th)));
  };
  double lo = beta_min, hi = std::min(config.impact_angle_deg, 85.0);
  if (residual(lo) > 0 || residual(hi) < 0)
    throw InputError("--angle", 0, "",
                     fmt::format("{} deg at {} m/s cannot be reached with trestle width b = {} mm: the plates would "
                                 "need an angle outside ({:.1f}, {:.1f}) deg (grain-steel friction needs more than "
                                 "{:.1f} deg to slide); use --mode direct or another b",
                                 config.impact_angle_deg, v, rig.b * 1e3, beta_min, hi, beta_min - 1.0));
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (residual(mid) > 0 ? hi : lo) = mid;
  }
  rig.beta_deg = 0.5 * (lo + hi);
  const auto slide_a = [&](double beta_deg, double speed) {
    const double b = beta_deg * kDeg;
    return speed * speed / (2 * kGravity * (std::sin(b) - mu * std::cos(b)));
  };
  rig.a = slide_a(rig.beta_deg, v * std::cos(th) / std::cos(rig.beta_deg * kDeg));
  // DEM correction: the real grain tips over the plate's edge, rolls a little and loses energy to damping.
  CollisionTestConfig trial = config;
  trial.perturb = false;
  trial.rig_solved = true;
  for (int iter = 0; iter < 12; ++iter) {
    trial.rig = rig;
    const ImpactMeasurement impact = mirrored_impact(trial);
    if (on_slide) on_slide();
    const double dv = impact.velocity / v - 1.0, dth = impact.angle_deg - config.impact_angle_deg;
    if (std::abs(dv) < 0.004 && std::abs(dth) < 0.2) return rig;
    rig.beta_deg -= dth;
    rig.a *= std::pow(v / impact.velocity, 2.0);
    if (rig.beta_deg < beta_min || rig.beta_deg > 85 || !(rig.a > 0))
      throw InputError("--angle", 0, "", fmt::format("{} deg at {} m/s: the rig search left the reachable range "
                                                     "(beta {:.2f} deg, a {:.1f} mm)", config.impact_angle_deg, v,
                                                     rig.beta_deg, rig.a * 1e3));
  }
  throw InputError("--angle", 0, "", fmt::format("{} deg at {} m/s: the rig search did not converge in 12 DEM runs",
                                                 config.impact_angle_deg, v));
}

}  // namespace cordem::scene
