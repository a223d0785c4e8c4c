// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// A bulk scene (thousands of spheres and some clumps settling in a box) ends in the same bits for 1, 2 and 4 threads.
#include "support/world_builder.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

namespace cordem {
namespace {

constexpr double kRadius = 0.001;

struct BulkRun {
  std::uint64_t hash = 0;
  std::uint64_t initial_hash = 0;
  std::size_t max_contacts = 0;
  std::size_t max_wall_contacts = 0;
  integrate::EnergyBudget energy, energy_at_start;  // with track_energy
};

// A slightly overlapping lattice of spheres with random velocities in a box of five planes, and dumbbell clumps
// dropped on top: from the first step there are thousands of contacts, so the contact loop runs in parallel
// (it does so above 256 contacts).
BulkRun run_bulk(int threads, int steps, bool nudge_one_velocity = false,
               contact::DampingMass damping = contact::DampingMass::edem, bool track_energy = false) {
  const auto m = testing::make_material(5e7, 0.3, 1200);
  const auto wall = testing::make_material(2e9, 0.3, 7800, "steel");
  const std::vector<Vec3> dumbbell = {Vec3(-0.6 * kRadius, 0, 0), Vec3(0.6 * kRadius, 0, 0)};
  contact::ContactOptions options;
  options.damping_mass = damping;
  auto world = testing::make_world({m, wall}, {0.5, 0.4, 0.01},
                                   {testing::sphere_shape(kRadius), testing::clump_shape(dumbbell, {kRadius, kRadius})},
                                   0.1 * body::rayleigh_time_step(kRadius, m), Vec3(0, 0, -9.81), options, threads,
                                   {.track_energy = track_energy});
  constexpr int nx = 16, ny = 16, nz = 12;
  const double spacing = 1.99 * kRadius;
  const double side = nx * spacing;
  const auto plane = [&](const char* name, Vec3 point, Vec3 normal) {
    body::Wall w;
    w.name = name;
    w.material = 1;
    w.geometry = body::PlaneWall{point, normal};
    world.add_wall(w);
  };
  plane("floor", Vec3::Zero(), Vec3::UnitZ());
  plane("x0", Vec3::Zero(), Vec3::UnitX());
  plane("x1", Vec3(side, 0, 0), -Vec3::UnitX());
  plane("y0", Vec3::Zero(), Vec3::UnitY());
  plane("y1", Vec3(0, side, 0), -Vec3::UnitY());

  // Reproducible within this process is all that is needed: every thread count sees the same draws.
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  std::int64_t id = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const Vec3 x((i + 0.5) * spacing, (j + 0.5) * spacing, 0.995 * kRadius + k * spacing);
        world.add_body(0, 0, x, Vec3(u(rng), u(rng), u(rng)), Quat::Identity(), Vec3(u(rng), u(rng), u(rng)) / kRadius,
                       id++);
      }
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 6; ++i) {
      const Vec3 x((i + 1.5) * 2.6 * kRadius, (j + 1.5) * 2.6 * kRadius, (nz + 1) * spacing);
      const Quat q(Eigen::AngleAxisd(0.3 * (i + j), Vec3(u(rng), u(rng), 1).normalized()));
      world.add_body(1, 0, x, Vec3(0, 0, -0.2), q, Vec3(u(rng), u(rng), u(rng)) / kRadius, id++);
    }
  double& vx = world.bodies().velocity[0].x();
  if (nudge_one_velocity) vx = std::nextafter(vx, 1.0);
  world.initialize();

  BulkRun run;
  run.initial_hash = world.state_hash();
  if (track_energy) run.energy_at_start = world.energy_budget();
  for (int s = 0; s < steps; ++s) {
    world.step();
    const auto wall_contacts = static_cast<std::size_t>(
        std::count_if(world.contacts().begin(), world.contacts().end(), [](const auto& c) { return c.is_wall(); }));
    run.max_contacts = std::max(run.max_contacts, world.contacts().size());
    run.max_wall_contacts = std::max(run.max_wall_contacts, wall_contacts);
  }
  run.hash = world.state_hash();
  if (track_energy) run.energy = world.energy_budget();
  return run;
}

TEST(Determinism, BulkSceneStateHashIsTheSameForOneTwoAndFourThreads) {
  constexpr int kSteps = 150;
  const BulkRun one = run_bulk(1, kSteps);
  ASSERT_GT(one.max_contacts, 4u * 256u) << "too few contacts for the parallel contact loop";
  ASSERT_GT(one.max_wall_contacts, 500u);
  ASSERT_NE(one.hash, one.initial_hash);
  for (const int threads : {2, 4}) {
    const BulkRun many = run_bulk(threads, kSteps);
    EXPECT_EQ(many.hash, one.hash) << threads << " threads";
    EXPECT_EQ(many.max_contacts, one.max_contacts) << threads << " threads";
  }
}

TEST(Determinism, SharedContactPointDampingIsTheSameForOneTwoAndFourThreads) {
  // contact-point-shared sums each body pair's stiffness in a pass of its own, between the two parallel loops.
  constexpr int kSteps = 60;
  const auto shared = contact::DampingMass::contact_point_shared;
  const BulkRun one = run_bulk(1, kSteps, false, shared);
  ASSERT_GT(one.max_contacts, 4u * 256u) << "too few contacts for the parallel contact loop";
  EXPECT_NE(one.hash, run_bulk(1, kSteps).hash) << "the rule should change the run";
  for (const int threads : {2, 4}) EXPECT_EQ(run_bulk(threads, kSteps, false, shared).hash, one.hash) << threads << " threads";
}

TEST(Determinism, EnergyAccountIsTheSameForOneTwoAndFourThreadsAndChangesNothing) {
  // The account is advanced in the parallel contact loop (each contact its own record) and summed serially.
  constexpr int kSteps = 60;
  const BulkRun plain = run_bulk(1, kSteps);
  const BulkRun one = run_bulk(1, kSteps, false, contact::DampingMass::edem, true);
  EXPECT_EQ(one.hash, plain.hash) << "keeping the account must not change the run";
  ASSERT_GT(one.energy.contacts.dissipated(), 0.0);
  // Thousands of sphere-sphere and sphere-wall contacts starting, ending and sliding: the budget still closes
  // to round-off (docs/energy.md).
  EXPECT_NEAR(one.energy.total(), one.energy_at_start.total(), 1e-9 * one.energy_at_start.kinetic);
  for (const int threads : {2, 4}) {
    const BulkRun many = run_bulk(threads, kSteps, false, contact::DampingMass::edem, true);
    EXPECT_EQ(many.hash, one.hash) << threads << " threads";
    EXPECT_EQ(many.energy.total(), one.energy.total()) << threads << " threads";
    EXPECT_EQ(many.energy.contacts.dissipated(), one.energy.contacts.dissipated()) << threads << " threads";
    EXPECT_EQ(many.energy.contacts.elastic(), one.energy.contacts.elastic()) << threads << " threads";
  }
}

TEST(Determinism, StateHashSeesALastBitChangeInOneVelocity) {
  // The comparison above is only meaningful if the hash tells apart states that differ by an ulp.
  const BulkRun base = run_bulk(1, 2);
  const BulkRun nudged = run_bulk(1, 2, true);
  EXPECT_NE(base.hash, nudged.hash);
}

}  // namespace
}  // namespace cordem
