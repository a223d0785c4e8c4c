// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The energetic-COR analyser on collisions simulated by the engine: for central sphere collisions Stronge's,
// Poisson's and Newton's definitions coincide and equal the contact law's e; e_E converges with the time step.
#include "analysis/collision_analysis.hpp"
#include "body/material.hpp"
#include "scene/collision_run.hpp"
#include "support/world_builder.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace cordem {
namespace {

// Steps the world through one collision, sampling every step, and analyses it.
analysis::CollisionResult simulate_and_analyse(integrate::World& world, double friction) {
  world.initialize();
  analysis::CollisionRecord rec;
  scene::describe_two_bodies(rec, world, 0);
  rec.samples.push_back(scene::collision_sample(world));
  bool touched = false;
  for (int s = 0; s < 10'000'000; ++s) {
    world.step();
    rec.samples.push_back(scene::collision_sample(world));
    if (!world.contacts().empty()) touched = true;
    else if (touched) break;
  }
  analysis::AnalysisOptions opt;
  opt.friction_coefficient = friction;
  const auto results = analysis::analyze_collisions(rec, opt);
  EXPECT_EQ(results.size(), 1u);
  return results.front();
}

TEST(AnalyserOnEngine, CentralSphereCollisionsGiveTheInputRestitutionForEveryDefinition) {
  const double r = 0.004;
  const auto maize = testing::make_material(2 * 1.37e8 * 1.4, 0.4, 1164);
  for (double mu : {0.0, 0.372}) {
    for (double e : {0.3, 0.5, 0.8}) {
      auto world = testing::make_world({maize}, {e, mu, 0.0}, {testing::sphere_shape(r)},
                                       0.01 * body::rayleigh_time_step(r, maize));
      // Oblique approach with sliding, so friction acts; the line of centres stays through both centres.
      world.add_body(0, 0, Vec3(-r, 0, 0), Vec3(0.5, 0.3, -0.1), Quat::Identity(), Vec3(0, 20, 0), 0);
      world.add_body(0, 0, Vec3(r, 0, 0), Vec3(-0.5, 0, 0.1), Quat::Identity(), Vec3::Zero(), 1);
      const auto res = simulate_and_analyse(world, mu);
      const auto& c = res.cor;
      for (double v : {c.energetic, c.energetic_direct_work, c.energetic_recorded_ratio, c.kinematic,
                       c.kinematic_centroid, c.kinetic})
        EXPECT_NEAR(v, e, 0.005 * e) << "mu=" << mu << " e=" << e;
    }
  }
}

double eccentric_clump_energetic(double fraction_of_rayleigh) {
  const auto maize = testing::make_material(2 * 1.37e8 * 1.4, 0.4, 1164);
  auto shape = testing::clump_shape({Vec3(0, 0, 0), Vec3(0.004, 0, 0), Vec3(0.008, 0.0, 0.001)}, {0.0025, 0.0022, 0.0019});
  auto world = testing::make_world({maize}, {0.5, 0.372, 0.0607}, {shape},
                                   fraction_of_rayleigh * body::rayleigh_time_step(0.0019, maize));
  // Tip of one clump strikes the side of the other, off its centre of mass.
  world.add_body(0, 0, Vec3(-0.0075, 0.0, 0.0025), Vec3(0.6, 0, -0.2), Quat(Eigen::AngleAxisd(0.4, Vec3::UnitY())), Vec3::Zero(), 0);
  world.add_body(0, 0, Vec3(0.0075, 0, 0), Vec3(-0.6, 0, -0.2), Quat(Eigen::AngleAxisd(2.8, Vec3::UnitZ())), Vec3::Zero(), 1);
  return simulate_and_analyse(world, 0.372).cor.energetic;
}

TEST(AnalyserOnEngine, EnergeticCorConvergesWithTheTimeStep) {
  const double fine = eccentric_clump_energetic(0.01), coarse = eccentric_clump_energetic(0.05);
  EXPECT_GT(fine, 0.05);
  EXPECT_NEAR(coarse, fine, 0.005 * fine);
}

}  // namespace
}  // namespace cordem
