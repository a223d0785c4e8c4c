// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The one reader of the parameters TOML: the paper's file, free material names in roles, unknown keys refused, every
// problem reported at once.
#include "core/error.hpp"
#include "io/parameters.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace cordem::io {
namespace {

std::string paper() { return testing::slurp(testing::source_dir() / "data/paper/parameters.toml"); }

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) text.replace(at, from.size(), to);
  return text;
}

std::string error_of(const std::string& text, const ParameterRules& rules = {}) {
  try {
    read_parameters(text, "p.toml", rules);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Parameters, ThePapersFileGivesTable2) {
  const Parameters p = read_parameters(paper(), "p.toml");
  EXPECT_EQ(p.grain.name, "maize");
  EXPECT_EQ(p.plate.name, "galvanized_steel");
  EXPECT_EQ(p.grain.density, 1164.0);
  EXPECT_EQ(p.grain.poisson_ratio, 0.4);
  EXPECT_EQ(p.grain.shear_modulus, 1.37e8);
  EXPECT_EQ(p.plate.shear_modulus, 8.10e10);
  EXPECT_EQ(p.grain_static_friction, 0.372);
  EXPECT_EQ(p.grain_rolling_friction, 0.0607);
  EXPECT_EQ(p.grain_plate.restitution, 0.613);
  EXPECT_EQ(p.grain_plate.static_friction, 0.549);
  EXPECT_EQ(p.grain_plate.rolling_friction, 0.0311);
  EXPECT_EQ(p.simulation.time_step, 9.19e-7);
  EXPECT_FALSE(p.grain_restitution);
  ASSERT_TRUE(p.grain_restitution_range);
  EXPECT_EQ((*p.grain_restitution_range)[1], 0.438);
  EXPECT_EQ(p.grain_grain_table, "interactions.maize_maize");
}

TEST(Parameters, FreeNamesMappedToRolesReadTheSameValues) {
  std::string text = replaced(replaced(paper(), "maize", "wheat"), "galvanized_steel", "steel");
  // Without [roles] the default names are looked for: every missing piece is reported at once.
  const std::string missing = error_of(text);
  EXPECT_NE(missing.find("p.toml:5: materials.maize: required table is missing"), std::string::npos) << missing;
  EXPECT_NE(missing.find("materials.galvanized_steel: required table is missing"), std::string::npos) << missing;
  EXPECT_NE(missing.find("materials.wheat: not used"), std::string::npos) << missing;
  EXPECT_NE(missing.find("interactions.maize_maize: required table is missing"), std::string::npos) << missing;
  text = "[roles]\ngrain = \"wheat\"\nplate = \"steel\"\n\n" + text;
  const Parameters named = read_parameters(text, "p.toml");
  const Parameters original = read_parameters(paper(), "p.toml");
  EXPECT_EQ(named.grain.name, "wheat");
  EXPECT_EQ(named.plate.name, "steel");
  EXPECT_EQ(named.grain.density, original.grain.density);
  EXPECT_EQ(named.plate.poisson_ratio, original.plate.poisson_ratio);
  EXPECT_EQ(named.grain_plate.restitution, original.grain_plate.restitution);
  EXPECT_EQ(named.grain_static_friction, original.grain_static_friction);
  EXPECT_EQ(named.grain_plate_table, "interactions.wheat_steel");
  // The grain-plate pair may be named in either order.
  const Parameters reversed = read_parameters(replaced(text, "[interactions.wheat_steel]", "[interactions.steel_wheat]"), "p.toml");
  EXPECT_EQ(reversed.grain_plate.static_friction, original.grain_plate.static_friction);
  EXPECT_EQ(reversed.grain_plate_table, "interactions.steel_wheat");
}

TEST(Parameters, UnknownKeysAndEveryOtherProblemAreReportedTogether) {
  std::string text = replaced(paper(), "density = 1164.0", "densty = 1164.0");
  text = replaced(text, "restitution = 0.613", "restitution = 1.613");
  text += "\n[plates]\nwidth = 0.06\n";
  const std::string e = error_of(text);
  // The first problem in the usual file:line: key: message form, the others on their own lines after it.
  // A misspelt key leads (it is why the right one is missing).
  EXPECT_EQ(e.rfind("p.toml:6: materials.maize.densty: unknown key", 0), 0u) << e;
  EXPECT_NE(e.find("p.toml:5: materials.maize.density: required value is missing"), std::string::npos) << e;
  EXPECT_NE(e.find("p.toml:6: materials.maize.densty: unknown key (did you mean 'density'? valid here: density, poisson_ratio, shear_modulus)"),
            std::string::npos) << e;
  EXPECT_NE(e.find("interactions.maize_galvanized_steel.restitution: must be in (0, 1], got 1.613"), std::string::npos) << e;
  EXPECT_NE(e.find("plates: unknown key"), std::string::npos) << e;
  EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 3) << e;
}

TEST(Parameters, GrainRestitutionIsReadOrRefusedByRule) {
  std::string text = paper();
  text.insert(text.find("static_friction = 0.372"), "restitution = 0.45\n");
  const Parameters p = read_parameters(text, "p.toml");
  ASSERT_TRUE(p.grain_restitution);
  EXPECT_EQ(*p.grain_restitution, 0.45);
  ParameterRules campaign;
  campaign.grain_restitution_allowed = false;
  EXPECT_NE(error_of(text, campaign).find("interactions.maize_maize.restitution: is the calibrated quantity"), std::string::npos);
}

TEST(Parameters, TimeStepIsCheckedAgainstTheRayleighStepOfTheGrainsSmallestSphere) {
  // T_R = pi R sqrt(rho / G) / (0.1631 nu + 0.8766), computed here from Table 2.
  const auto rayleigh = [](double r) { return M_PI * r * std::sqrt(1164.0 / 1.37e8) / (0.1631 * 0.4 + 0.8766); };
  EXPECT_NEAR(9.19e-7 / rayleigh(1.9e-3), 0.05, 1e-3);  // the paper's 5 %
  ParameterRules small;
  small.smallest_sphere_radius = 0.03e-3;  // 9.19e-7 s is above this sphere's Rayleigh step
  EXPECT_NE(error_of(paper(), small).find("simulation.time_step: 9.19e-07 s is above the Rayleigh time step"),
            std::string::npos) << error_of(paper(), small);
  // Required: no default could suit every grain.
  EXPECT_NE(error_of(replaced(paper(), "time_step = 9.19e-7", "")).find("p.toml:27: simulation.time_step: required value is missing"),
            std::string::npos);
}

}  // namespace
}  // namespace cordem::io
