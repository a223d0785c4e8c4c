// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "scene/collision_run.hpp"

#include "scene/camera.hpp"
#include "scene/collision_world.hpp"
#include "scene/pair_damping.hpp"
#include "scene/rig_solver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace cordem::scene {

void describe_two_bodies(analysis::CollisionRecord& record, const integrate::World& world, long first_id) {
  for (int i = 0; i < 2; ++i) {
    record.body[i].id = first_id + i;
    record.body[i].mass = world.bodies().mass[i];
    record.body[i].principal_moments = world.bodies().principal_inertia[i];
  }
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

bool grains_touch(const integrate::World& world) {
  for (const auto& c : world.contacts())
    if (!c.is_wall()) return true;
  return false;
}

double bounding_gap(const integrate::World& world) {
  const auto& b = world.bodies();
  return (b.position[0] - b.position[1]).norm() - 2.0 * world.shapes()[0].bounding_radius;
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
  result.grain_material = config.materials.grain.name;
  result.walls = world.walls();
  auto& rec = result.record;
  rec.body_source = rec.contact_source = "collision test";
  describe_two_bodies(rec, world, 1);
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

}  // namespace cordem::scene
