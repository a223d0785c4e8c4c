// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The energy budget of whole worlds from the laws' own energy terms (docs/energy.md): kinetic + potential +
// Verlet's half-kick term + stored + dissipated + residual - the rotation integrator's own change stays constant
// to round-off through clump collisions with friction and rolling friction, and the analyser's work integrals of
// the recorded normal force agree with the laws' normal terms.
#include "analysis/collision_analysis.hpp"
#include "scene/collision_config.hpp"
#include "scene/collision_run.hpp"
#include "support/world_builder.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace cordem {
namespace {

const body::Material kMaize = testing::make_material(2 * 1.37e8 * 1.4, 0.4, 1164);

// Tip of one three-sphere clump strikes the side of the other, off its centre of mass, both spinning.
integrate::World eccentric_clumps(double fraction_of_rayleigh, Vec3 gravity, contact::ContactOptions options = {},
                                  contact::ClumpIntegrator integrator = contact::ClumpIntegrator::no_squish) {
  auto shape = testing::clump_shape({Vec3(0, 0, 0), Vec3(0.004, 0, 0), Vec3(0.008, 0.0, 0.001)}, {0.0025, 0.0022, 0.0019});
  body::PairTable pairs(1);
  pairs.set(0, 0, body::make_pair_params(kMaize, kMaize, {0.5, 0.372, 0.0607}));
  integrate::WorldConfig config;
  config.time_step = fraction_of_rayleigh * body::rayleigh_time_step(0.0019, kMaize);
  config.gravity = gravity;
  config.contact = options;
  config.clump_integrator = integrator;
  config.track_energy = true;
  integrate::World world(config, {kMaize}, pairs, {shape});
  world.add_body(0, 0, Vec3(-0.0075, 0.0, 0.0025), Vec3(0.6, 0, -0.2), Quat(Eigen::AngleAxisd(0.4, Vec3::UnitY())),
                 Vec3(5, -30, 12), 0);
  world.add_body(0, 0, Vec3(0.0075, 0, 0), Vec3(-0.6, 0, -0.2), Quat(Eigen::AngleAxisd(2.8, Vec3::UnitZ())),
                 Vec3(-20, 4, 40), 1);
  world.initialize();
  return world;
}

struct BudgetRun {
  double initial_kinetic = 0;
  double worst_drift = 0;  // max |total(t) - total(0)|
  integrate::EnergyBudget end;
  analysis::CollisionResult analysis;
  bool touched = false;
};

// Steps (advance: fast-forward where the world allows it) until the bodies have touched and separated, sampling
// the budget after every advance and recording every step for the analyser.
BudgetRun run_budget(integrate::World& world, long max_steps = 2'000'000) {
  BudgetRun run;
  const integrate::EnergyBudget start = world.energy_budget();
  run.initial_kinetic = start.kinetic;
  analysis::CollisionRecord rec;
  scene::describe_two_bodies(rec, world, 0);
  rec.samples.push_back(scene::collision_sample(world));
  int after = 0;
  while (static_cast<long>(world.steps()) < max_steps && after < 20) {
    const std::uint64_t k = world.advance(1000);
    if (k == 1 || !world.contacts().empty()) rec.samples.push_back(scene::collision_sample(world));
    run.worst_drift = std::max(run.worst_drift, std::abs(world.energy_budget().total() - start.total()));
    if (!world.contacts().empty()) run.touched = true;
    else if (run.touched) ++after;
  }
  run.end = world.energy_budget();
  analysis::AnalysisOptions opt;
  opt.friction_coefficient = 0.372;
  const auto results = analysis::analyze_collisions(rec, opt);
  EXPECT_EQ(results.size(), 1u);
  if (!results.empty()) run.analysis = results.front();
  return run;
}

TEST(EnergyBudget, TwoClumpCollisionWithFrictionAndRollingFrictionClosesToRoundOff) {
  // Both laws and both rotation integrators; gravity on, so the potential takes part.
  contact::ContactOptions liggghts = contact::ContactOptions::liggghts();
  for (const auto& [options, integrator] :
       {std::pair{contact::ContactOptions{}, contact::ClumpIntegrator::no_squish},
        std::pair{liggghts, contact::ClumpIntegrator::richardson}}) {
    auto world = eccentric_clumps(0.02, Vec3(0, 0, -9.81), options, integrator);
    const BudgetRun run = run_budget(world);
    ASSERT_TRUE(run.touched);
    const contact::EnergyAccount& c = run.end.contacts;
    // Every term took part: without them the budget would close trivially.
    EXPECT_GT(c.normal_damping, 1e-3 * run.initial_kinetic);
    EXPECT_GT(c.sliding + c.tangential_damping, 1e-4 * run.initial_kinetic);
    EXPECT_GT(c.rolling, 1e-6 * run.initial_kinetic);
    EXPECT_EQ(c.elastic(), 0.0) << "the bodies have separated";
    // Round-off: a few ulps of the kinetic energy per step over ~1e4 steps.
    EXPECT_LT(run.worst_drift, 1e-9 * run.initial_kinetic);
    // The rotation integrator's own term is a small part, not what closes the budget.
    EXPECT_LT(std::abs(run.end.rotation_integrator), 1e-6 * run.initial_kinetic);
  }
}

TEST(EnergyBudget, TwoGrainCollisionOver42SphereGrainsWithFastForwardClosesToRoundOff) {
  const auto grain = scene::default_grain();
  auto world = testing::make_world({kMaize}, {0.45, 0.372, 0.0607}, {*grain}, 9.19e-7, Vec3::Zero(), {}, 1,
                                   {.track_energy = true});
  world.add_body(0, 0, Vec3(-0.006, 0, 0.001), Vec3(0.9, 0, 0), Quat::Identity(), Vec3(3, -5, 8), 0);
  world.add_body(0, 0, Vec3(0.006, 0, -0.001), Vec3(-0.9, 0.1, 0), Quat(Eigen::AngleAxisd(1.1, Vec3::UnitY())),
                 Vec3(-2, 7, 1), 1);
  world.initialize();
  const BudgetRun run = run_budget(world);
  ASSERT_TRUE(run.touched);
  EXPECT_GT(run.end.contacts.dissipated(), 1e-2 * run.initial_kinetic);
  EXPECT_LT(run.worst_drift, 1e-9 * run.initial_kinetic);
}

TEST(EnergyBudget, HertzResidualIsTheTimeDiscretisationAndFallsWithTheStep) {
  // The closed-form spring energy and the work of the elastic force differ only by the integrator's error.
  double residual[2];
  for (int i = 0; i < 2; ++i) {
    auto world = eccentric_clumps(i == 0 ? 0.04 : 0.02, Vec3::Zero());
    residual[i] = std::abs(run_budget(world).end.contacts.normal_residual);
  }
  const auto world = eccentric_clumps(0.02, Vec3::Zero());
  const double k0 = world.energy_budget().kinetic;
  // Measured: 3.4e-9 J at 0.04 of the Rayleigh step, 8.2e-10 J at 0.02 (1.2e-5 of K0), ratio 4.1.
  EXPECT_LT(residual[1], 1e-4 * k0);
  EXPECT_GT(residual[0], 3.0 * residual[1]) << "halving the step should quarter the residual (O(dt^2))";
}

TEST(EnergyBudget, AnalyserNormalWorkAgreesWithTheLawsNormalTerms) {
  auto world = eccentric_clumps(0.02, Vec3::Zero());
  const BudgetRun run = run_budget(world);
  const auto& w = run.analysis.work;
  // The law's normal terms: minus the work of the normal force is stored + dissipated by the dashpot + residual.
  const double law = -run.end.contacts.normal_total();
  ASSERT_GT(std::abs(w.direct_compression), 0.0);
  const double scale = std::abs(w.direct_compression);
  // The pair-sum integral is the same trapezoid of the same powers: round-off.
  EXPECT_NEAR(w.pair_sum_compression + w.pair_sum_restitution, law, 1e-9 * scale);
  // The direct integral reduces the contact to one normal; with one sphere pair touching it is the pair's.
  ASSERT_EQ(run.analysis.contact.max_pairs, 1);
  EXPECT_NEAR(w.direct_compression + w.direct_restitution, law, 1e-6 * scale);
}

}  // namespace
}  // namespace cordem
