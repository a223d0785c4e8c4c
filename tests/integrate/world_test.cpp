// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// World directly: one body in free flight against the analytic ballistic solution, contact pairing against the
// geometry (hand-placed spheres and a brute-force search on random scenes), and a checkpoint round trip through
// JSON text that continues bit-identically.
#include "support/world_builder.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <tuple>

namespace cordem {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

const body::Material kMaize = testing::make_material(3.836e8, 0.4, 1164.0, "maize");

integrate::World one_sphere_world(bool fast_forward, bool exact_free_flight = false) {
  return testing::make_world({kMaize}, {0.5, 0.4, 0.0}, {testing::sphere_shape(2e-3)}, 1e-5, Vec3(0, 0, -9.81), {}, 1,
                             {.fast_forward = fast_forward, .exact_free_flight = exact_free_flight});
}

TEST(World, OneSphereInFreeFlightFollowsTheBallisticSolution) {
  const Vec3 x0(0.1, 0.2, 0.3), v0(0.3, -0.2, 1.5), w0(5, -3, 10), g(0, 0, -9.81);
  constexpr std::uint64_t steps = 20000;  // 0.2 s: up and past the top
  auto stepped = one_sphere_world(false);
  stepped.add_body(0, 0, x0, v0, Quat::Identity(), w0, 1);
  stepped.initialize();
  for (std::uint64_t s = 0; s < steps; ++s) stepped.step();
  const double t = static_cast<double>(steps) * 1e-5;
  EXPECT_EQ(stepped.steps(), steps);
  EXPECT_NEAR(stepped.time(), t, steps * kEps * t);
  // Velocity Verlet is exact for a constant force: x = x0 + v0 t + g t^2 / 2, v = v0 + g t. What is left is
  // rounding, at most about one ulp of the largest |x| (resp. |v|) per step and update.
  const Vec3 x = x0 + v0 * t + 0.5 * g * t * t, v = v0 + g * t;
  const auto& b = stepped.bodies();
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(b.position[0][k], x[k], 2.0 * steps * kEps * 0.4) << k;  // |x| < 0.4 m throughout
    EXPECT_NEAR(b.velocity[0][k], v[k], 2.0 * steps * kEps * 1.6) << k;  // |v| < 1.6 m/s
  }
  // No torque: the spin stays exactly, and the orientation is the rotation by |w| t about w (rounding of one
  // quaternion product and normalisation per step, a few ulp each).
  EXPECT_EQ(b.angular_velocity[0], w0);
  const Quat exact_orientation(Eigen::AngleAxisd(w0.norm() * t, w0.normalized()));
  EXPECT_NEAR(std::abs(b.orientation[0].dot(exact_orientation)), 1.0, 8.0 * steps * kEps);
  EXPECT_NEAR(b.orientation[0].angularDistance(exact_orientation), 0.0, 1e-9);

  // The same flight by fast-forwards, in far fewer force evaluations.
  const auto fast_forwarded = [&](bool exact_free_flight) {
    auto world = one_sphere_world(true, exact_free_flight);
    world.add_body(0, 0, x0, v0, Quat::Identity(), w0, 1);
    world.initialize();
    while (world.steps() < steps) world.advance(steps - world.steps());
    EXPECT_EQ(world.steps(), steps);
    EXPECT_LT(world.steps_taken(), steps / 10);
    return world;
  };
  // Replayed step by step, the body is moved by the same updates: the same bits.
  const auto fast = fast_forwarded(false);
  EXPECT_EQ(fast.bodies().position[0], b.position[0]);
  EXPECT_EQ(fast.bodies().velocity[0], b.velocity[0]);
  EXPECT_EQ(fast.state_hash(), stepped.state_hash());

  // In one exact step per fast-forward (the default): the parabola itself, nearer the analytic solution than the
  // steps' accumulated rounding, and the rotation by |w| t about w.
  const auto exact = fast_forwarded(true);
  const auto& e = exact.bodies();
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(e.position[0][k], x[k], 64 * kEps * 0.4) << k;
    EXPECT_NEAR(e.velocity[0][k], v[k], 64 * kEps * 1.6) << k;
  }
  EXPECT_EQ(e.angular_velocity[0], w0);
  EXPECT_NEAR(e.orientation[0].angularDistance(exact_orientation), 0.0, 1e-9);
}

TEST(World, ContactsPairExactlyTheOverlappingSpheresOfDifferentBodiesAndTheWall) {
  const double r = 2e-3;
  auto world = testing::make_world({kMaize}, {0.5, 0.4, 0.0},
                                   {testing::sphere_shape(r), testing::clump_shape({Vec3(-1e-3, 0, 0), Vec3(1e-3, 0, 0)}, {r, r})},
                                   1e-6);
  testing::add_ground(world, 0);
  world.add_body(0, 0, Vec3(0, 0, 0.01), Vec3::Zero(), Quat::Identity(), Vec3::Zero(), 10);       // A
  world.add_body(0, 0, Vec3(3.9e-3, 0, 0.01), Vec3::Zero(), Quat::Identity(), Vec3::Zero(), 11);  // B: 0.1 mm into A
  world.add_body(0, 0, Vec3(8.1e-3, 0, 0.01), Vec3::Zero(), Quat::Identity(), Vec3::Zero(), 12);  // C: 0.2 mm off B
  // A clump whose two spheres overlap each other (never a contact) and each sink 0.5 mm into the ground.
  // A body's orientation turns its principal frame; principal_to_input lines the template's own frame up with the
  // world's, so the dumbbell lies along x.
  world.add_body(1, 0, Vec3(0, 0.02, 1.5e-3), Vec3::Zero(), world.shapes()[1].principal_to_input, Vec3::Zero(), 13);
  world.initialize();
  ASSERT_NEAR(world.sphere_center(3).z(), 1.5e-3, 1e-15);
  ASSERT_NEAR(world.sphere_center(4).z(), 1.5e-3, 1e-15);
  std::set<std::tuple<std::uint32_t, std::uint32_t, std::int32_t>> found;
  for (const auto& c : world.contacts()) {
    if (c.is_wall()) {
      found.insert({c.sphere_a, 0, c.wall});
      EXPECT_NEAR(c.overlap, 0.5e-3, 1e-15);
      EXPECT_NEAR(c.normal.dot(Vec3::UnitZ()), 1.0, 1e-15);
      continue;
    }
    found.insert({std::min(c.sphere_a, c.sphere_b), std::max(c.sphere_a, c.sphere_b), -1});
    EXPECT_NEAR(c.overlap, 0.1e-3, 1e-15);
    // The normal points from b into a, along the line of centres.
    const Vec3 ab = world.sphere_center(c.sphere_a) - world.sphere_center(c.sphere_b);
    EXPECT_NEAR(c.normal.dot(ab.normalized()), 1.0, 1e-15);
    // Hertz (spec §2.3): F = 4/3 E* sqrt(R*) delta^(3/2) with E* = E / (2 (1 - nu^2)) and R* = r / 2.
    const double estar = 3.836e8 / (2 * (1 - 0.16));
    EXPECT_NEAR(c.normal_elastic, 4.0 / 3.0 * estar * std::sqrt(r / 2) * std::pow(0.1e-3, 1.5), 1e-12);
  }
  // Spheres 0-2 are A, B, C; 3 and 4 the clump's.
  const std::set<std::tuple<std::uint32_t, std::uint32_t, std::int32_t>> expected = {{0, 1, -1}, {3, 0, 0}, {4, 0, 0}};
  EXPECT_EQ(found, expected);
}

TEST(World, ContactsOfRandomScenesEqualABruteForceSearch) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    auto world = testing::make_world({kMaize}, {0.5, 0.4, 0.0}, {testing::sphere_shape(1e-3), testing::sphere_shape(0.6e-3)},
                                     1e-6);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 0.012);
    constexpr int n = 300;
    for (int i = 0; i < n; ++i)
      world.add_body(static_cast<body::TemplateId>(i % 2), 0, Vec3(u(rng), u(rng), u(rng)), Vec3::Zero(), Quat::Identity(),
                     Vec3::Zero(), i);
    world.initialize();
    std::set<std::pair<std::uint32_t, std::uint32_t>> found, expected;
    for (const auto& c : world.contacts()) {
      ASSERT_FALSE(c.is_wall());
      EXPECT_TRUE(found.insert({std::min(c.sphere_a, c.sphere_b), std::max(c.sphere_a, c.sphere_b)}).second)
          << "a pair twice";
    }
    for (std::uint32_t i = 0; i < n; ++i)
      for (std::uint32_t j = i + 1; j < n; ++j)
        if ((world.sphere_center(i) - world.sphere_center(j)).norm() < world.sphere_radius(i) + world.sphere_radius(j))
          expected.insert({i, j});
    EXPECT_GT(expected.size(), 50u) << seed;
    EXPECT_EQ(found, expected) << seed;
  }
}

// Spheres and lying dumbbells resting on the ground, one sphere on another, all sliding and spinning, with
// friction and rolling friction: contacts with tangential history at the moment of the checkpoint. The overlaps
// are near the static Hertz ones (60 nm for a 2 mm maize sphere on steel, 120 nm on maize), so nothing hops off.
integrate::World rolling_pile() {
  const double r = 2e-3, sink = 6e-8, on_maize = 1.2e-7;
  const std::vector<Vec3> dumbbell = {Vec3(-1.2e-3, 0, 0), Vec3(1.2e-3, 0, 0)};
  auto world = testing::make_world({kMaize, testing::make_material(2e11, 0.28, 7850, "steel")}, {0.5, 0.4, 0.01},
                                   {testing::sphere_shape(r), testing::clump_shape(dumbbell, {r, r})}, 2e-6,
                                   Vec3(0, 0, -9.81));
  testing::add_ground(world, 1);
  const Quat lying = world.shapes()[1].principal_to_input;
  for (int i = 0; i < 4; ++i) {
    world.add_body(0, 0, Vec3(6e-3 * i, 0, r - sink), Vec3(0.1, 0.02 * i, 0), Quat::Identity(), Vec3(0, 0, 20.0 * i), i);
    world.add_body(1, 0, Vec3(8e-3 * i, 1e-2, r - sink), Vec3(-0.05, 0.1, 0), lying, Vec3(0, 0, 10.0 - 5 * i), 10 + i);
  }
  world.add_body(0, 0, Vec3(0, 0, 3 * r - sink - on_maize), Vec3(0.1, 0, 0), Quat::Identity(), Vec3(0, 30, 0), 20);
  world.initialize();
  return world;
}

TEST(World, CheckpointRoundTripThroughJsonTextContinuesBitIdentically) {
  auto original = rolling_pile();
  for (int s = 0; s < 3000; ++s) original.step();
  ASSERT_GT(original.contacts().size(), 3u) << "no contacts to carry over";
  bool history = false;
  for (const auto& c : original.contacts()) history = history || !c.tangential_overlap.isZero(0.0);
  ASSERT_TRUE(history) << "no tangential history to carry over";
  const std::string text = io::checkpoint_json(original.checkpoint()).dump();
  const std::uint64_t at_checkpoint = original.state_hash();
  for (int s = 0; s < 3000; ++s) original.step();

  auto restored = rolling_pile();
  restored.restore(io::parse_checkpoint(nlohmann::json::parse(text)));
  EXPECT_EQ(restored.state_hash(), at_checkpoint);
  EXPECT_EQ(io::checkpoint_json(restored.checkpoint()).dump(), text);
  for (int s = 0; s < 3000; ++s) restored.step();
  EXPECT_EQ(restored.steps(), original.steps());
  EXPECT_EQ(restored.state_hash(), original.state_hash());
  EXPECT_EQ(io::checkpoint_json(restored.checkpoint()).dump(), io::checkpoint_json(original.checkpoint()).dump());

  // A checkpoint of another scene is refused, not half-applied.
  auto other = one_sphere_world(false);
  other.add_body(0, 0, Vec3::Zero(), Vec3::Zero(), Quat::Identity(), Vec3::Zero(), 1);
  EXPECT_THROW(other.restore(io::parse_checkpoint(nlohmann::json::parse(text))), std::invalid_argument);
}

}  // namespace
}  // namespace cordem
