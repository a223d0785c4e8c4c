// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// exact_free_flight: a fast-forward as one exact step (parabola; torque-free rotation of a slowly spinning clump)
// agrees with fixed steps to round-off in free flight, replays faster clumps, and changes a collision by round-off.
#include "support/world_builder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace cordem {
namespace {

using testing::make_material;

const body::Material kGrain = make_material(1e8, 0.3, 1200);
constexpr double kEps = std::numeric_limits<double>::epsilon();

body::Shape asymmetric_clump() {
  return testing::clump_shape({Vec3(0, 0, 0), Vec3(0.003, 0.001, 0), Vec3(-0.001, 0.0025, 0.0015)},
                              {0.002, 0.0018, 0.0015});
}

integrate::World world(bool fast_forward, bool exact, Vec3 gravity) {
  body::PairTable pairs(1);
  pairs.set(0, 0, body::make_pair_params(kGrain, kGrain, {0.5, 0.4, 0.02}));
  integrate::WorldConfig config;
  config.time_step = 0.05 * body::rayleigh_time_step(0.0015, kGrain);
  config.gravity = gravity;
  config.fast_forward = fast_forward;
  config.exact_free_flight = exact;
  return integrate::World(config, {kGrain}, pairs, {asymmetric_clump()});
}

double quat_distance(const Quat& a, const Quat& b) {
  return std::min((a.coeffs() - b.coeffs()).norm(), (a.coeffs() + b.coeffs()).norm());
}

TEST(ExactFreeFlight, ASlowlySpinningClumpFliesAsWithFixedStepsToRoundOff) {
  // |omega| dt about 5e-8: NO_SQUISH's own error per step (~(|omega| dt)^3) is far below round-off.
  const Vec3 g(0, 0, -9.81), x0(0.01, -0.02, 0.3), v0(0.4, 0.1, 1.2), w0(0.02, -0.04, 0.03);
  const Quat q0(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
  auto exact = world(true, true, g), fixed = world(false, false, g);
  for (auto* w : {&exact, &fixed}) {
    w->add_body(0, 0, x0, v0, q0, w0, 0);
    w->initialize();
    w->run_until(0.05);
  }
  ASSERT_EQ(exact.steps(), fixed.steps());
  EXPECT_LE(exact.steps_taken(), 2u);
  // Round-off: fixed steps add about one ulp of the coordinates per step (positions, velocities) and per
  // normalisation (orientation); allow 4 ulps per step.
  const double n = static_cast<double>(fixed.steps());
  const auto& e = exact.bodies();
  const auto& f = fixed.bodies();
  EXPECT_LT((e.position[0] - f.position[0]).norm(), 4 * n * kEps * f.position[0].norm());
  EXPECT_LT((e.velocity[0] - f.velocity[0]).norm(), 4 * n * kEps * f.velocity[0].norm());
  EXPECT_LT(quat_distance(e.orientation[0], f.orientation[0]), 4 * n * kEps);
  EXPECT_LT((e.angular_velocity[0] - f.angular_velocity[0]).norm(), 4 * n * kEps * w0.norm());
  // And both are the torque-free motion: angular momentum conserved.
  EXPECT_LT((e.angular_momentum(0) - f.angular_momentum(0)).norm(), 1e-9 * f.angular_momentum(0).norm());
}

TEST(ExactFreeFlight, AFastSpinningClumpIsReplayedStepByStep) {
  // |omega| dt about 5e-5: above 1e-6 the clump is replayed by the integrator's own steps, bit for bit.
  const Vec3 g(0, 0, -9.81), x0(0.01, -0.02, 0.3), v0(0.4, 0.1, 1.2), w0(10, -20, 30);
  const Quat q0(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
  auto exact = world(true, true, g), fixed = world(false, false, g);
  for (auto* w : {&exact, &fixed}) {
    w->add_body(0, 0, x0, v0, q0, w0, 0);
    w->initialize();
    w->run_until(0.05);
  }
  EXPECT_LE(exact.steps_taken(), 2u);
  EXPECT_EQ(exact.bodies().orientation[0].coeffs(), fixed.bodies().orientation[0].coeffs());
  EXPECT_EQ(exact.bodies().angular_velocity[0], fixed.bodies().angular_velocity[0]);
  EXPECT_EQ(exact.bodies().position[0], fixed.bodies().position[0]);
}

TEST(ExactFreeFlight, AHeadOnCollisionChangesByRoundOffOnly) {
  // Two clumps head on without spin: the approach and the flight apart are exact steps. The contact starts from
  // positions that differ by round-off (~1e-17 m); a single smooth contact changes the outcome by about that
  // over its overlap scale (~1e-5 m), 1e-12 relative: 1e-9 leaves room.
  auto exact = world(true, true, Vec3::Zero()), fixed = world(false, false, Vec3::Zero());
  for (auto* w : {&exact, &fixed}) {
    w->add_body(0, 0, Vec3(-0.008, 0.0005, 0.0003), Vec3(0.5, 0, 0), Quat::Identity(), Vec3::Zero(), 0);
    w->add_body(0, 0, Vec3(0.008, -0.0004, 0.0), Vec3(-0.5, 0, 0), Quat(Eigen::AngleAxisd(kPi, Vec3::UnitZ())),
                Vec3::Zero(), 1);
    w->initialize();
    w->run_until(0.03);
  }
  ASSERT_EQ(exact.steps(), fixed.steps());
  const auto& e = exact.bodies();
  const auto& f = fixed.bodies();
  ASSERT_LT(f.velocity[0].x(), 0.0);  // they bounced
  EXPECT_LT(exact.steps_taken() * 20, fixed.steps_taken());
  for (std::size_t b = 0; b < 2; ++b) {
    EXPECT_LT((e.velocity[b] - f.velocity[b]).norm(), 1e-9 * f.velocity[b].norm()) << b;
    EXPECT_LT((e.angular_velocity[b] - f.angular_velocity[b]).norm(), 1e-9 * f.angular_velocity[b].norm() + 1e-12) << b;
    EXPECT_LT((e.position[b] - f.position[b]).norm(), 1e-12) << b;
  }
}

}  // namespace
}  // namespace cordem
