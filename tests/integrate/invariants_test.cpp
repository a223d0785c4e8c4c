// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The per-step invariant checks fire on a corrupted state and name the body or contact that broke.
#include "integrate/invariants.hpp"
#include "support/world_builder.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>

namespace cordem {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Two touching spheres on the ground: three contacts, so contact checks have something to look at.
integrate::World resting_pair() {
  const double r = 0.005;
  const auto m = testing::make_material(1e8, 0.3, 1200);
  auto world = testing::make_world({m}, {}, {testing::sphere_shape(r)}, 0.1 * body::rayleigh_time_step(r, m),
                                   Vec3(0, 0, -9.81));
  testing::add_ground(world, 0);
  world.add_body(0, 0, Vec3(0, 0, 0.999 * r), Vec3::Zero(), Quat::Identity(), Vec3::Zero(), 11);
  world.add_body(0, 0, Vec3(1.998 * r, 0, 0.999 * r), Vec3::Zero(), Quat::Identity(), Vec3::Zero(), 12);
  world.initialize();
  return world;
}

std::string violation(const integrate::World& world) {
  try {
    integrate::check_invariants(world);
  } catch (const std::logic_error& e) {
    return e.what();
  }
  return "";
}

TEST(Invariants, HoldForAPhysicalState) {
  auto world = resting_pair();
  for (int s = 0; s < 20; ++s) world.step();
  ASSERT_EQ(world.contacts().size(), 3u);
  EXPECT_EQ(violation(world), "");
}

TEST(Invariants, NaNVelocityIsNamedWithBodyAndStep) {
  auto world = resting_pair();
  for (int s = 0; s < 3; ++s) world.step();
  world.bodies().velocity[1].y() = kNaN;
  const std::string what = violation(world);
  EXPECT_NE(what.find("after step 3"), std::string::npos) << what;
  EXPECT_NE(what.find("body 1 (id 12): velocity is not finite"), std::string::npos) << what;
}

TEST(Invariants, NonUnitQuaternionIsReported) {
  auto world = resting_pair();
  world.bodies().orientation[0].coeffs() *= 1.001;
  const std::string what = violation(world);
  EXPECT_NE(what.find("body 0 (id 11): |q| = 1.001"), std::string::npos) << what;
}

TEST(Invariants, OverflowingKineticEnergyIsReportedThoughVelocityIsFinite) {
  auto world = resting_pair();
  world.bodies().angular_velocity[0] = Vec3(1e200, 0, 0);
  const std::string what = violation(world);
  EXPECT_NE(what.find("body 0 (id 11): rotational kinetic energy is not finite"), std::string::npos) << what;
}

TEST(Invariants, NaNTorqueIsReported) {
  auto world = resting_pair();
  world.bodies().torque[1].z() = std::numeric_limits<double>::infinity();
  EXPECT_NE(violation(world).find("body 1 (id 12): torque is not finite"), std::string::npos) << violation(world);
}

// A NaN velocity makes the position NaN in the first half-step; the broad phase refuses it in every build.
TEST(Invariants, MovingBodyWithANaNVelocityIsAnErrorNotAHang) {
  auto world = resting_pair();
  world.step();
  world.bodies().velocity[1].x() = kNaN;
  EXPECT_THROW(world.step(), std::domain_error);
}

#ifdef CORDEM_VALIDATE
// In validating builds World::step runs the checks itself. The NaN goes into a fixed body's velocity: that body does
// not move, so the NaN reaches the contact forces of this step without first making a position NaN (the broad
// phase refuses a NaN position in every build: MovingBodyWithANaNVelocityIsAnErrorNotAHang).
TEST(Invariants, StepThrowsOnANaNVelocityInjectedThroughBodies) {
  auto world = resting_pair();
  world.step();
  world.bodies().fixed[0] = 1;
  world.bodies().velocity[0].x() = kNaN;
  try {
    world.step();
    FAIL() << "step() accepted a NaN velocity";
  } catch (const std::logic_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("after step 2"), std::string::npos) << what;
    EXPECT_NE(what.find("body 0 (id 11): velocity is not finite"), std::string::npos) << what;
  }
}
#endif

}  // namespace
}  // namespace cordem
