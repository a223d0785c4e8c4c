// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Free-flight fast-forward (World::advance): the flight between contacts without contact detection, bit-identical
// to fixed steps, with far fewer steps taken.
#include "support/world_builder.hpp"

#include <gtest/gtest.h>

namespace cordem {
namespace {

using testing::make_material;

const body::Material kGrain = make_material(1e8, 0.3, 1200);

body::Shape asymmetric_clump() {
  return testing::clump_shape({Vec3(0, 0, 0), Vec3(0.003, 0.001, 0), Vec3(-0.001, 0.0025, 0.0015)},
                              {0.002, 0.0018, 0.0015});
}

double time_step() { return 0.05 * body::rayleigh_time_step(0.0015, kGrain); }

integrate::World clump_world(bool fast_forward, Vec3 gravity, bool ground) {
  auto world = testing::make_world({kGrain, testing::rigid_material(0.3)}, {0.5, 0.4, 0.02}, {asymmetric_clump()},
                                   time_step(), gravity, {}, 1, {.fast_forward = fast_forward});
  if (ground) testing::add_ground(world, 1);
  return world;
}

TEST(FastForward, FreeFlightIsAParabolaWithTorqueFreeRotation) {
  const Vec3 g(0, 0, -9.81), x0(0.01, -0.02, 0.3), v0(0.4, 0.1, 1.2), w0(10, -20, 30);
  auto world = clump_world(true, g, false);
  world.add_body(0, 0, x0, v0, Quat(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized())), w0, 0);
  world.initialize();
  const double e0 = world.bodies().rotational_energy(0);
  const Vec3 l0 = world.bodies().angular_momentum(0);
  world.run_until(0.05);
  const double t = world.time();
  EXPECT_LE(world.steps_taken(), 2u);
  EXPECT_NEAR(t, 0.05, world.config().time_step);
  // Velocity Verlet is exact for a parabola: what is left is round-off over ~4e4 steps.
  EXPECT_LT((world.bodies().position[0] - (x0 + t * v0 + 0.5 * t * t * g)).norm(), 1e-11);
  EXPECT_LT((world.bodies().velocity[0] - (v0 + t * g)).norm(), 1e-11);
  EXPECT_NEAR(world.bodies().rotational_energy(0), e0, 1e-8 * e0);
  EXPECT_LT((world.bodies().angular_momentum(0) - l0).norm(), 1e-12 * l0.norm());

  // Fixed steps take 1e4 times more steps to the same bits.
  auto fixed = clump_world(false, g, false);
  fixed.add_body(0, 0, x0, v0, Quat(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized())), w0, 0);
  fixed.initialize();
  fixed.run_until(0.05);
  EXPECT_EQ(fixed.steps_taken(), fixed.steps());
  EXPECT_EQ(fixed.state_hash(), world.state_hash());
}

// Steps until the first contact exists; returns the clock's step count there.
std::uint64_t first_contact_step(integrate::World& world) {
  while (world.contacts().empty()) world.advance(1'000'000);
  return world.steps();
}

TEST(FastForward, ResumesFixedStepsBeforeTheFirstWallContact) {
  const Vec3 g(0, 0, -9.81);
  auto ff = clump_world(true, g, true), fixed = clump_world(false, g, true);
  for (auto* w : {&ff, &fixed}) {
    w->add_body(0, 0, Vec3(0, 0, 0.05), Vec3(0.2, 0, 0), Quat::Identity(), Vec3(5, 10, -3), 0);
    w->initialize();
  }
  const std::uint64_t contact_ff = first_contact_step(ff), contact_fixed = first_contact_step(fixed);
  EXPECT_EQ(contact_ff, contact_fixed);
  EXPECT_LT(ff.steps_taken() * 20, fixed.steps_taken());
  EXPECT_EQ(ff.state_hash(), fixed.state_hash());

  // Bounce and fly on: the whole run agrees too.
  ff.run_until(0.25);
  fixed.run_until(0.25);
  EXPECT_EQ(ff.steps(), fixed.steps());
  EXPECT_LT(ff.steps_taken() * 5, fixed.steps_taken());
  EXPECT_EQ(ff.state_hash(), fixed.state_hash());
}

TEST(FastForward, TwoClumpsHeadOnCollideAsWithFixedSteps) {
  auto ff = clump_world(true, Vec3::Zero(), false), fixed = clump_world(false, Vec3::Zero(), false);
  for (auto* w : {&ff, &fixed}) {
    w->add_body(0, 0, Vec3(-0.02, 0.0005, 0.0003), Vec3(0.5, 0.02, 0), Quat::Identity(), Vec3(10, -20, 5), 0);
    w->add_body(0, 0, Vec3(0.02, -0.0004, 0.0), Vec3(-0.5, 0, 0.01),
                Quat(Eigen::AngleAxisd(1.0, Vec3(1, 2, 3).normalized())), Vec3(-5, 8, 30), 1);
    w->initialize();
    w->run_until(0.1);
  }
  EXPECT_EQ(ff.steps(), fixed.steps());
  // Steps are taken one by one while the bounding spheres overlap, before and after the contact.
  EXPECT_LT(ff.steps_taken() * 3, fixed.steps_taken());
  // They did collide: the x velocities reversed.
  EXPECT_LT(fixed.bodies().velocity[0].x(), 0.0);
  EXPECT_EQ(ff.state_hash(), fixed.state_hash());
}

TEST(FastForward, OffMeansEveryStepIsTaken) {
  auto fixed = clump_world(false, Vec3(0, 0, -9.81), false);
  fixed.add_body(0, 0, Vec3::Zero(), Vec3::Zero(), Quat::Identity(), Vec3::Zero(), 0);
  fixed.initialize();
  EXPECT_EQ(fixed.advance(1000), 1u);
  fixed.run_until(0.001);
  EXPECT_EQ(fixed.steps_taken(), fixed.steps());
}

}  // namespace
}  // namespace cordem
