// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Fast-forward on the real gap between sphere sets (World::free_flight_steps): fuzzed poses, speeds and spins,
// aimed at near misses, never start a contact at another step than fixed steps do, and end bit-identical.
#include "support/world_builder.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

namespace cordem {
namespace {

using testing::make_material;

const body::Material kGrain = make_material(1e8, 0.3, 1200);
constexpr double kEps = std::numeric_limits<double>::epsilon();

// A clump of 2-6 spheres (0.8-2 mm) scattered over a few millimetres: elongated, flat or compact by chance.
body::Shape random_clump(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> count(2, 6);
  std::uniform_real_distribution<double> offset(-0.003, 0.003), radius(0.0008, 0.002);
  std::vector<Vec3> centres;
  std::vector<double> radii;
  for (int k = count(rng); k > 0; --k) {
    centres.emplace_back(offset(rng), offset(rng), 0.5 * offset(rng));
    radii.push_back(radius(rng));
  }
  return testing::clump_shape(centres, radii);
}

Quat random_orientation(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  return Quat(n(rng), n(rng), n(rng), n(rng)).normalized();
}

Vec3 random_direction(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  return Vec3(n(rng), n(rng), n(rng)).normalized();
}

struct Case {
  body::Shape shape_a, shape_b;
  Vec3 xa, xb, va, vb, wa, wb;
  Quat qa, qb;
  bool b_fixed = false;
  bool ground = false;
  Vec3 gravity = Vec3::Zero();
  contact::ClumpIntegrator integrator = contact::ClumpIntegrator::no_squish;
};

// exact_free_flight false: the per-step replay, which must give fixed steps' bits; true: the exact step, which must
// start every contact at the same step and agree to round-off.
integrate::World build(const Case& c, bool fast_forward, bool exact_free_flight = false) {
  body::PairTable pairs(2);
  const body::Material wall = testing::rigid_material(0.3);
  for (body::MaterialId a = 0; a < 2; ++a)
    for (body::MaterialId b = a; b < 2; ++b)
      pairs.set(a, b, body::make_pair_params(a == 0 ? kGrain : wall, b == 0 ? kGrain : wall, {0.5, 0.4, 0.02}));
  integrate::WorldConfig config;
  config.time_step = 0.05 * body::rayleigh_time_step(std::min(c.shape_a.min_radius(), c.shape_b.min_radius()), kGrain);
  config.gravity = c.gravity;
  config.fast_forward = fast_forward;
  config.exact_free_flight = exact_free_flight;
  config.clump_integrator = c.integrator;
  integrate::World world(config, {kGrain, wall}, pairs, {c.shape_a, c.shape_b});
  world.add_body(0, 0, c.xa, c.va, c.qa, c.wa, 0);
  const std::size_t b = world.add_body(1, 0, c.xb, c.vb, c.qb, c.wb, 1);
  world.bodies().fixed[b] = c.b_fixed ? 1 : 0;
  if (c.ground) testing::add_ground(world, 1);
  world.initialize();
  return world;
}

// Body a flies at body b with an aim offset up to the sum of their bounding radii: hits, grazes and near misses.
Case random_case(std::mt19937_64& rng, int index) {
  Case c;
  c.shape_a = random_clump(rng);
  c.shape_b = random_clump(rng);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double reach = c.shape_a.bounding_radius + c.shape_b.bounding_radius;
  // A quarter of the cases also fall onto a plane under gravity: a flight across it, both just above it.
  c.ground = index % 4 == 3;
  Vec3 line = random_direction(rng);
  if (c.ground) line = Vec3(line.x(), line.y(), 0).normalized();
  const Vec3 side = c.ground ? Vec3(-line.y(), line.x(), 0) : Vec3(line.cross(random_direction(rng)).normalized());
  c.xa = Vec3(0.01, -0.02, 0.03);
  if (c.ground) c.xa.z() = std::max(c.shape_a.bounding_radius, c.shape_b.bounding_radius) + 0.001 + 0.003 * u(rng);
  c.xb = c.xa + (reach + 0.001 + 0.01 * u(rng)) * line + reach * u(rng) * side;
  const double speed = 1.0 + 2.0 * u(rng);
  c.va = speed * line + 0.05 * speed * random_direction(rng);
  c.vb = -0.3 * speed * u(rng) * line;
  // Spins up to 300 rad/s: a sphere 3 mm out moves up to about 1 m/s by rotation alone.
  c.wa = 300.0 * u(rng) * random_direction(rng);
  c.wb = 300.0 * u(rng) * random_direction(rng);
  c.qa = random_orientation(rng);
  c.qb = random_orientation(rng);
  // A quarter spin slowly enough (under 0.3 rad/s) for the exact free flight to rotate them in one step.
  if (index % 4 == 1) c.wa *= 1e-3, c.wb *= 1e-3;
  c.b_fixed = index % 5 == 4;
  if (c.b_fixed) c.vb = c.wb = Vec3::Zero();
  if (c.ground) {
    c.gravity = Vec3(0, 0, -9.81);
    c.va.z() -= 0.5;
  }
  if (index % 3 == 2) c.integrator = contact::ClumpIntegrator::richardson;
  return c;
}

// The step at which the first contact exists (0: none within max_steps).
std::uint64_t first_contact_step(integrate::World& world, std::uint64_t max_steps) {
  while (world.contacts().empty() && world.steps() < max_steps) world.advance(max_steps - world.steps());
  return world.contacts().empty() ? 0 : world.steps();
}

TEST(FastForwardGap, FuzzedNearMissesStartEveryContactAtTheFixedStepsStep) {
  std::mt19937_64 rng(20261220);
  int touched = 0, missed = 0, exact_flights = 0;
  std::uint64_t taken_ff = 0, taken_fixed = 0;
  for (int index = 0; index < 120; ++index) {
    const Case c = random_case(rng, index);
    auto ff = build(c, true), fixed = build(c, false);
    const std::uint64_t horizon = 12000;
    const std::uint64_t contact_ff = first_contact_step(ff, horizon), contact_fixed = first_contact_step(fixed, horizon);
    ASSERT_EQ(contact_ff, contact_fixed) << "case " << index;
    ASSERT_EQ(ff.state_hash(), fixed.state_hash()) << "case " << index;
    (contact_fixed ? touched : missed) += 1;
    // The exact free flight (one step per fast-forward) misses no contact either and starts it at the same step,
    // the bodies where fixed steps have them to round-off (4 ulps of the coordinates per step). Positions and
    // orientations only: the velocities already hold the first half kick of the new contact, whose force at an
    // overlap of nanometres magnifies any round-off of the positions.
    auto exact = build(c, true, true);
    ASSERT_EQ(first_contact_step(exact, horizon), contact_fixed) << "case " << index;
    const double steps = static_cast<double>(fixed.steps()), ulps = 4.0 * steps * kEps;
    for (std::size_t b = 0; b < 2; ++b) {
      const auto& e = exact.bodies();
      const auto& f = fixed.bodies();
      ASSERT_LE((e.position[b] - f.position[b]).norm(), ulps * (f.position[b].norm() + 0.1)) << "case " << index;
      ASSERT_LE(std::min((e.orientation[b].coeffs() - f.orientation[b].coeffs()).norm(),
                         (e.orientation[b].coeffs() + f.orientation[b].coeffs()).norm()), ulps)
          << "case " << index;
    }
    exact_flights += exact.steps_taken() < fixed.steps_taken() / 4 && contact_fixed != 1;
    // Through the contact (if any) and on to the end: the same bits.
    ff.run_until(horizon * ff.config().time_step);
    fixed.run_until(horizon * fixed.config().time_step);
    ASSERT_EQ(ff.steps(), fixed.steps()) << "case " << index;
    ASSERT_EQ(ff.state_hash(), fixed.state_hash()) << "case " << index;
    taken_ff += ff.steps_taken();
    taken_fixed += fixed.steps_taken();
  }
  // The fuzz covers both outcomes, and fast-forward did skip most of the flight.
  EXPECT_GT(touched, 20);
  EXPECT_GT(missed, 20);
  EXPECT_LT(taken_ff * 3, taken_fixed);
  EXPECT_GT(exact_flights, 20);
}

TEST(FastForwardGap, ClumpsSideBySideWithOverlappingBoundsFlyWithoutContactDetection) {
  // Two elongated clumps flying in parallel, 0.5 mm apart at their closest, their bounding spheres overlapping by
  // millimetres: no contact can ever start, and the whole flight is a few fast-forwards.
  const body::Shape rod = testing::clump_shape({Vec3(-0.004, 0, 0), Vec3(0, 0, 0), Vec3(0.004, 0, 0)}, {0.001, 0.001, 0.001});
  Case c;
  c.shape_a = c.shape_b = rod;
  c.xa = Vec3(0, 0, 0);
  c.xb = Vec3(0, 0.0025, 0);
  c.va = c.vb = Vec3(0.8, 0.1, -0.3);
  c.wa = Vec3(1, 0, 0);  // about the rod's own axis: its spheres stay where they are
  c.wb = Vec3(-1, 0, 0);
  c.qa = c.qb = Quat::Identity();
  auto ff = build(c, true), fixed = build(c, false);
  ASSERT_LT((ff.bodies().position[0] - ff.bodies().position[1]).norm(), 2 * rod.bounding_radius);
  ff.run_until(0.01);
  fixed.run_until(0.01);
  EXPECT_EQ(ff.steps(), fixed.steps());
  EXPECT_GT(fixed.steps(), 5000u);
  EXPECT_LT(ff.steps_taken(), 20u);
  EXPECT_TRUE(fixed.contacts().empty());
  EXPECT_EQ(ff.state_hash(), fixed.state_hash());
}

TEST(FastForwardGap, ClumpsMeetingBroadsideFlyApartWithoutContactDetection) {
  // Two rods meet broadside: their bounding spheres (about 10 mm across) overlap from the start and still do when
  // the run ends, so only the real gap lets the approach and the flight apart skip contact detection.
  const body::Shape rod = testing::clump_shape({Vec3(-0.004, 0, 0), Vec3(0, 0, 0), Vec3(0.004, 0.0005, 0)},
                                               {0.001, 0.0012, 0.0009});
  Case c;
  c.shape_a = c.shape_b = rod;
  c.xa = Vec3(0, 0, 0);
  c.xb = Vec3(0.0003, 0.003, 0);
  c.va = Vec3(0, 0.5, 0);
  c.vb = Vec3(0, -0.5, 0);
  c.wa = c.wb = Vec3::Zero();
  c.qa = c.qb = Quat::Identity();
  auto ff = build(c, true), fixed = build(c, false);
  const double end = 0.006;
  ff.run_until(end);
  fixed.run_until(end);
  EXPECT_LT(fixed.bodies().velocity[0].y(), 0.0);  // they did bounce
  EXPECT_GT(fixed.bodies().velocity[1].y(), 0.0);
  EXPECT_LT((fixed.bodies().position[0] - fixed.bodies().position[1]).norm(), 2 * rod.bounding_radius);
  EXPECT_EQ(ff.state_hash(), fixed.state_hash());
  EXPECT_GT(fixed.steps_taken(), 6000u);
  EXPECT_LT(ff.steps_taken() * 8, fixed.steps_taken());
}

}  // namespace
}  // namespace cordem
