// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Pair properties of the contact law against the Hertz-Mindlin spec (E*, G* of §2.1, beta of §2.3, T_R of §2.8),
// with the maize and steel of the paper's scene (G = 1.37e8 Pa, nu = 0.4; G = 8.1e10 Pa, nu = 0.28).
#include "body/material.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace cordem::body {
namespace {

Material material(const char* name, double density, double poisson, double shear) {
  Material m;
  m.name = name;
  m.density = density;
  m.poisson_ratio = poisson;
  m.shear_modulus = shear;
  return m;
}

const Material kMaize = material("maize", 1164.0, 0.4, 1.37e8);
const Material kSteel = material("steel", 7850.0, 0.28, 8.1e10);

// The code writes E* and G* with shear moduli only; the spec's defining forms use E = 2 G (1 + nu). The two agree
// algebraically, so only rounding separates them: a few ulp, 1e-14 relative is ample.
constexpr double kRelative = 1e-14;

TEST(Materials, YoungsModulusIsTwoGOnePlusNu) {
  EXPECT_NEAR(kMaize.youngs_modulus(), 3.836e8, 3.836e8 * kRelative);     // 2 * 1.37e8 * 1.4
  EXPECT_NEAR(kSteel.youngs_modulus(), 2.0736e11, 2.0736e11 * kRelative);  // 2 * 8.1e10 * 1.28
}

TEST(Materials, EffectiveModuliMatchTheSpecsDefiningFormsAndHandValues) {
  const PairParams same = make_pair_params(kMaize, kMaize, {});
  const PairParams mixed = make_pair_params(kMaize, kSteel, {});
  // Identical materials (spec §2.1): E* = G / (1 - nu) = 1.37e8 / 0.6, G* = G / (2 (2 - nu)) = 1.37e8 / 3.2.
  EXPECT_NEAR(same.effective_youngs, 228333333.33333333, 228333333.3 * kRelative);
  EXPECT_NEAR(same.effective_shear, 42812500.0, 42812500.0 * kRelative);
  // Maize on steel, by hand: 1/E* = 0.84 / 3.836e8 + 0.9216 / 2.0736e11, 1/G* = 1.6 / 1.37e8 + 1.72 / 8.1e10.
  EXPECT_NEAR(mixed.effective_youngs, 455741679.84978636, 455741679.8 * kRelative);
  EXPECT_NEAR(mixed.effective_shear, 85469598.332168271, 85469598.3 * kRelative);
  // The defining forms, evaluated here.
  const auto inverse_youngs = [](const Material& m) { return (1 - m.poisson_ratio * m.poisson_ratio) / m.youngs_modulus(); };
  const auto inverse_shear = [](const Material& m) { return (2 - m.poisson_ratio) / m.shear_modulus; };
  EXPECT_NEAR(mixed.effective_youngs, 1 / (inverse_youngs(kMaize) + inverse_youngs(kSteel)), 4.6e8 * kRelative);
  EXPECT_NEAR(mixed.effective_shear, 1 / (inverse_shear(kMaize) + inverse_shear(kSteel)), 8.6e7 * kRelative);
  // Symmetric in the two materials.
  const PairParams swapped = make_pair_params(kSteel, kMaize, {});
  EXPECT_EQ(swapped.effective_youngs, mixed.effective_youngs);
  EXPECT_EQ(swapped.effective_shear, mixed.effective_shear);
}

TEST(Materials, DampingRatioFromRestitutionMatchesHandValuesAndItsInverse) {
  // beta = ln e / sqrt(ln^2 e + pi^2) (spec §2.3), by hand to 17 digits; the double evaluation (log, sqrt, a
  // division) may be off by a few ulp, 4e-16 at these sizes.
  EXPECT_NEAR(damping_ratio_from_restitution(0.5), -0.21545376196624678, 4e-16);
  EXPECT_NEAR(damping_ratio_from_restitution(0.613), -0.15392139544692857, 4e-16);
  EXPECT_NEAR(damping_ratio_from_restitution(0.4), -0.27999799333504158, 4e-16);
  EXPECT_NEAR(damping_ratio_from_restitution(0.1), -0.59115503379889751, 4e-16);
  // The limits the spec fixes: no damping at e = 1, beta = -1 at e = 0 (and beyond the range).
  EXPECT_EQ(damping_ratio_from_restitution(1.0), 0.0);
  EXPECT_EQ(damping_ratio_from_restitution(0.0), -1.0);
  EXPECT_EQ(damping_ratio_from_restitution(-0.2), -1.0);
  EXPECT_EQ(damping_ratio_from_restitution(1.5), 0.0);
  // Inverting: e = exp(pi beta / sqrt(1 - beta^2)), the restitution of the linear damped oscillator the ratio
  // comes from; a relative error of a few ulp in beta moves e by about as much, so 1e-14.
  for (double e = 0.01; e < 1.0; e += 0.01) {
    const double beta = damping_ratio_from_restitution(e);
    EXPECT_NEAR(std::exp(std::numbers::pi * beta / std::sqrt(1 - beta * beta)), e, 1e-14) << e;
  }
  const PairParams p = make_pair_params(kMaize, kSteel, {0.613, 0.549, 0.0311});
  EXPECT_EQ(p.damping_ratio, damping_ratio_from_restitution(0.613));
  EXPECT_EQ(p.restitution, 0.613);
  EXPECT_EQ(p.static_friction, 0.549);
  EXPECT_EQ(p.rolling_friction, 0.0311);
}

TEST(Materials, RayleighTimeStepMatchesTheHandValue) {
  // T_R = pi R sqrt(rho / G) / (0.1631 nu + 0.8766) (spec §2.8) for a maize sphere of R = 1.95 mm:
  // pi 1.95e-3 sqrt(1164 / 1.37e8) / 0.94184 = 18.9593550494461 us.
  EXPECT_NEAR(rayleigh_time_step(1.95e-3, kMaize), 1.89593550494461e-5, 1.9e-5 * kRelative);
}

TEST(Materials, PairTableIsSymmetricAndKnowsWhichPairsAreDefined) {
  PairTable table(3);
  const PairParams p = make_pair_params(kMaize, kSteel, {0.613, 0.549, 0.0311});
  table.set(0, 2, p);
  EXPECT_TRUE(table.defined(0, 2));
  EXPECT_TRUE(table.defined(2, 0));
  EXPECT_FALSE(table.defined(0, 1));
  EXPECT_FALSE(table.defined(1, 1));
  EXPECT_EQ(table.get(2, 0).effective_youngs, p.effective_youngs);
  EXPECT_EQ(table.material_count(), 3u);
}

}  // namespace
}  // namespace cordem::body
