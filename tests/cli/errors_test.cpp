// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Mistakes a user makes first: a misspelt command, flag or key is named, with the valid name nearest to it,
// before anything it caused (a "required" value that is missing because it was misspelt).
#include "../support/run_command.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>

namespace cordem::testing {
namespace {

::testing::AssertionResult mentions(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << part << "' not in: " << text;
}

TEST(CliErrors, MisspeltCommandIsNamedWithTheNearestCommand) {
  const auto r = run_cordem("simualte scene.toml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(mentions(r.err, "unknown command 'simualte'"));
  EXPECT_TRUE(mentions(r.err, "did you mean 'simulate'?"));
}

TEST(CliErrors, MisspeltFlagIsReportedBeforeTheRequiredFlagItHides) {
  const auto r = run_cordem("collide --angle 60 --velcity 0.9");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(mentions(r.err, "unknown flag --velcity"));
  EXPECT_TRUE(mentions(r.err, "did you mean '--velocity'?"));
  EXPECT_FALSE(mentions(r.err, "is required"));
  const auto with_value = run_cordem("collide --angle 60 --velocity 0.9 --repaets=2");
  EXPECT_EQ(with_value.exit_code, 2);
  EXPECT_TRUE(mentions(with_value.err, "unknown flag --repaets"));
  EXPECT_TRUE(mentions(with_value.err, "'--repeats'"));
}

TEST(CliErrors, AFlagFarFromEveryValidOneGetsNoSuggestion) {
  const auto r = run_cordem("collide --angle 60 --velocity 0.9 --zzzzzzzzzz 3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(mentions(r.err, "unknown flag --zzzzzzzzzz"));
  EXPECT_FALSE(mentions(r.err, "did you mean"));
}

std::filesystem::path scene_with(const std::string& name, const std::string& from, const std::string& to) {
  std::string text = slurp(source_dir() / "examples" / "sphere_on_plane.toml");
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos);
  text.replace(at, from.size(), to);
  const auto path = scratch_dir(name) / "scene.toml";
  std::ofstream(path) << text;
  return path;
}

long line_of(const std::filesystem::path& file, const std::string& text) {
  std::ifstream in(file);
  std::string line;
  for (long n = 1; std::getline(in, line); ++n)
    if (line.find(text) != std::string::npos) return n;
  return 0;
}

TEST(CliErrors, MisspeltRequiredKeyIsNamedAtItsLineNotReportedMissing) {
  const auto scene = scene_with("misspelt_required", "duration = 0.05", "duraton = 0.05");
  const auto r = run_cordem("simulate " + scene.string() + " --out " + (scene.parent_path() / "out").string());
  EXPECT_EQ(r.exit_code, 2);
  const std::string where = scene.string() + ":" + std::to_string(line_of(scene, "duraton"));
  EXPECT_TRUE(mentions(r.err, where + ": simulation.duraton: unknown key (did you mean 'duration'?)"));
  EXPECT_FALSE(mentions(r.err, "missing"));
}

TEST(CliErrors, MisspeltOptionalKeyGetsTheNearestValidKey) {
  const auto scene = scene_with("misspelt_optional", "rolling_friction = 0.01", "rolling_fricton = 0.01");
  const auto r = run_cordem("simulate " + scene.string() + " --out " + (scene.parent_path() / "out").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(mentions(r.err, "rolling_fricton: unknown key (did you mean 'rolling_friction'?)"));
}

TEST(CliErrors, ASphereTooLargeForDoublePrecisionIsRefusedAtItsRadius) {
  // Moments of inertia grow as rho r^5: 3e61 m overflows them once multiplied by the density, 1e62 m already per
  // unit density. Before, the first ran on infinite inertia and the second ended in "the state has diverged".
  for (const std::string radius : {"3e61", "1e62"}) {
    const auto scene = scene_with("huge_sphere_" + radius, "radius = 0.004", "radius = " + radius);
    const auto r = run_cordem("simulate " + scene.string() + " --out " + (scene.parent_path() / "out").string());
    EXPECT_EQ(r.exit_code, 2) << r.err;
    const std::string where = scene.string() + ":" + std::to_string(line_of(scene, "radius = " + radius));
    EXPECT_TRUE(mentions(r.err, where + ": bodies.0.radius:")) << r.err;
    EXPECT_TRUE(mentions(r.err, "beyond double precision")) << r.err;
  }
}

TEST(CliErrors, ACsvTemplateRefusedForItsSpheresIsBlamedOnItsCsvKey) {
  // The user wrote csv = "...", not spheres = [...]: the message must name the key they wrote.
  const auto dir = scratch_dir("csv_template_refused");
  std::ofstream(dir / "grain.csv") << "x,y,z,r\n0,0,0,1e62\n";
  std::string text = slurp(source_dir() / "examples" / "sphere_on_plane.toml");
  text += "\n[templates.huge]\ncsv = \"grain.csv\"\n";
  const auto at = text.find("radius = 0.004");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, std::string("radius = 0.004").size(), "template = \"huge\"");
  std::ofstream(dir / "scene.toml") << text;
  const auto r = run_cordem("simulate " + (dir / "scene.toml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(mentions(r.err, "templates.huge.csv: ")) << r.err;
  EXPECT_TRUE(mentions(r.err, "beyond double precision")) << r.err;
}

TEST(CliErrors, BadValueFromSetIsBlamedOnTheFlagNotOnTheFile) {
  const auto scene = source_dir() / "examples" / "sphere_on_plane.toml";
  const auto out = scratch_dir("set_blame") / "out";
  const auto r = run_cordem("simulate " + scene.string() + " --out " + out.string() + " --set simulation.duration=-1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(mentions(r.err, "--set: simulation.duration: must be positive"));
  EXPECT_FALSE(mentions(r.err, scene.filename().string()));
}

}  // namespace
}  // namespace cordem::testing
