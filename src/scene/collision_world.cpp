// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "scene/collision_world.hpp"

#include "core/error.hpp"
#include "core/random.hpp"

#include <cmath>
#include <stdexcept>

namespace cordem::scene {

namespace {

void add_grains(integrate::World& world, const Pose& p1, const Pose& p2,
                const Vec3& v1, const Vec3& w1, const Vec3& v2, const Vec3& w2) {
  world.add_body(0, kGrainMaterial, p1.position, v1, Quat(p1.rotation), w1, 1);
  world.add_body(0, kGrainMaterial, p2.position, v2, Quat(p2.rotation), w2, 2);
}

}  // namespace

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
  wc.exact_free_flight = config.exact_free_flight;
  wc.gravity = Vec3(0, 0, -kGravity);
  wc.contact.damping_mass = config.damping;
  return std::make_unique<integrate::World>(wc, std::vector<body::Material>{m.grain, m.plate}, pairs,
                                            std::vector<body::Shape>{*config.grain});
}

void add_platform(integrate::World& world, const CollisionTestConfig& config) {
  for (body::Wall& wall : platform_walls(config.rig, config.grain->bounding_radius, kPlateMaterial))
    world.add_wall(std::move(wall));
}

std::unique_ptr<integrate::World> start_world(const CollisionTestConfig& config) {
  if (config.mode == CollisionMode::rig && !config.rig_solved)
    throw std::logic_error("run_approach: rig geometry not solved (call solve_rig)");
  if (config.pose.mirror && config.pose.grain2.any())
    throw InputError("--pose", 0, "", "grain 2's own attitude (yaw2, roll2, pitch2, lead2, offset2) needs --pose independent");
  auto world = make_world(config);
  NormalDeviates noise1(config.seed * 2 + 1), noise2(config.seed * 2 + 2);
  const geometry::ClumpTemplate& shape = *config.grain;
  if (config.mode == CollisionMode::rig) {
    add_platform(*world, config);
    const Pose p1 = rig_start_pose(config.rig, shape, config.pose, 0,
                                   draw_scatter(config.perturbation, config.perturb ? &noise1 : nullptr));
    const Pose p2 = rig_start_pose(config.rig, shape, config.pose, 1,
                                   draw_scatter(config.perturbation, config.perturb ? &noise2 : nullptr));
    add_grains(*world, p1, p2, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero());
  } else {
    const double th = config.impact_angle_deg * kDeg;
    RigGeometry pose_rig = config.rig;
    if (!config.rig_solved) pose_rig.beta_deg = config.impact_angle_deg;
    const PoseDraw d1 = draw_scatter(config.perturbation, config.perturb ? &noise1 : nullptr);
    const PoseDraw d2 = draw_scatter(config.perturbation, config.perturb ? &noise2 : nullptr);
    const GrainAttitude a1 = config.pose.of(0), a2 = config.pose.of(1);
    const Mat3 r1 = attitude_rotation(pose_rig, a1, d1, true);
    const Mat3 r2 = second_grain_rotation(config.pose, shape, attitude_rotation(pose_rig, a2, d2, true));
    const double reach1 = extent_along(shape, r1, Vec3::UnitX());
    const double reach2 = extent_along(shape, r2, Vec3(-Vec3::UnitX()));
    const double half_gap = 0.5 * config.direct_gap;
    const double y1 = a1.lateral_offset + d1.across, y2 = a2.lateral_offset + d2.across;
    const Pose p1{Vec3(-(reach1 + half_gap), y1, 0), r1};
    const Pose p2{Vec3(reach2 + half_gap, y2, 0), r2};
    const double v = config.impact_velocity;
    add_grains(*world, p1, p2, v * Vec3(std::cos(th), 0, -std::sin(th)), Vec3::Zero(),
               v * Vec3(-std::cos(th), 0, -std::sin(th)), Vec3::Zero());
  }
  world->initialize();
  return world;
}

}  // namespace cordem::scene
