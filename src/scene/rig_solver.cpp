// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "scene/rig_solver.hpp"

#include "core/error.hpp"
#include "scene/collision_run.hpp"
#include "scene/collision_world.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cordem::scene {

namespace {

// The unperturbed rig is mirror-symmetric until the grains touch, so grain 1 alone, stopped just before it would
// touch its mirror image, gives the impact of both at half the cost (the rig search runs several approaches).
ImpactMeasurement mirrored_impact(const CollisionTestConfig& config) {
  auto world = make_world(config);
  add_platform(*world, config);
  const Pose p1 = rig_start_pose(config.rig, *config.grain, config.pose, 0, PoseDraw{});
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
