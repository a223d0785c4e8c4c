// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// `cordem sweep`: the example's table has one row per point and repeat and agrees with single
// `cordem collide` runs; scene sweeps; resume; bad specs exit 2 naming file, line and key.
#include "support/run_command.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace cordem::testing {
namespace {

namespace fs = std::filesystem;

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    return static_cast<std::size_t>(it - header.begin());
  }
  double number(std::size_t row, const std::string& name) const { return std::stod(rows[row][column(name)]); }
};

Table read_table(const fs::path& p) {
  Table t;
  std::istringstream in(slurp(p));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
    if (!line.empty() && line.back() == ',') fields.emplace_back();  // getline drops an empty last field
    if (t.header.empty()) t.header = fields;
    else t.rows.push_back(fields);
  }
  return t;
}


const fs::path kExample = source_dir() / "examples/sweep/angle_cor.toml";

TEST(SweepCli, ExampleTableHasOneRowPerGridPointAndRepeatInGridOrder) {
  const auto dir = scratch_dir("SweepCli.Example");
  const auto r = run_cordem("sweep " + kExample.string() + " --progress none --jobs 2 --out " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Table t = read_table(dir / "out" / "sweep.csv");
  const std::vector<double> angles{30, 45, 60}, cors{0.3, 0.5, 0.7};
  const int repeats = 3;
  ASSERT_EQ(t.rows.size(), angles.size() * cors.size() * repeats);
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const std::size_t point = i / repeats;
    EXPECT_EQ(t.number(i, "point"), static_cast<double>(point));
    EXPECT_EQ(t.number(i, "repeat"), static_cast<double>(i % repeats));
    EXPECT_EQ(t.number(i, "seed"), static_cast<double>(1 + i % repeats));
    EXPECT_EQ(t.number(i, "angle"), angles[point / cors.size()]);  // the first grid key varies slowest
    EXPECT_EQ(t.number(i, "cor"), cors[point % cors.size()]);
    ASSERT_EQ(t.rows[i].size(), t.header.size()) << "row " << i;
    // The impulse-form e_E is empty (not available) where the analyser cannot split the impulse.
    for (const char* c : {"energetic_direct_work", "kinematic", "kinetic", "v1x", "w2y", "steps"}) {
      EXPECT_TRUE(std::isfinite(t.number(i, c))) << c << " row " << i;
    }
    // ... and then says why in the same row.
    if (t.rows[i][t.column("energetic")].empty()) {
      EXPECT_NE(t.rows[i][t.column("cor_note")].find("energetic: "), std::string::npos) << "row " << i;
    }
  }
}

// cordem collide runs the same collision test on its own path (run_collision_test, no cached
// approach), repeats seeded seed, seed + 1, ...: its mean and sd over the repeats must be the
// sweep's over the point's rows.
TEST(SweepCli, RowsAgreeWithCollideRunsOfTheSamePoints) {
  const auto dir = scratch_dir("SweepCli.AgreesWithCollide");
  const auto r = run_cordem("sweep " + kExample.string() + " --progress none --out " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Table t = read_table(dir / "out" / "sweep.csv");
  for (const std::size_t point : {std::size_t{1}, std::size_t{8}}) {
    const double angle = t.number(point * 3, "angle"), cor = t.number(point * 3, "cor");
    const auto c = run_cordem(
        fmt::format("collide --mode direct --velocity 0.9 --repeats 3 --seed 1 --json --angle {} --cor {}", angle, cor));
    ASSERT_EQ(c.exit_code, 0) << c.err;
    const auto j = nlohmann::json::parse(c.out);
    for (const char* name : {"energetic", "energetic_direct_work", "kinematic", "kinetic"}) {
      std::vector<double> v;
      for (int rep = 0; rep < 3; ++rep) v.push_back(t.number(point * 3 + static_cast<std::size_t>(rep), name));
      const double mean = (v[0] + v[1] + v[2]) / 3;
      double ss = 0;
      for (double x : v) ss += (x - mean) * (x - mean);
      EXPECT_NEAR(mean, j["cor"][name]["mean"].get<double>(), 1e-12) << name << " at point " << point;
      EXPECT_NEAR(std::sqrt(ss / 2), j["cor"][name]["sd"].get<double>(), 1e-12) << name << " at point " << point;
    }
    const double v1x = (t.number(point * 3, "v1x") + t.number(point * 3 + 1, "v1x") + t.number(point * 3 + 2, "v1x")) / 3;
    EXPECT_NEAR(v1x, j["post"]["grain1"]["v"]["mean"][0].get<double>(), 1e-12);
  }
}

TEST(SweepCli, SecondRunTakesEveryRowFromTheJournalAndWritesTheSameTable) {
  const auto dir = scratch_dir("SweepCli.Resume");
  const std::string args = "sweep " + kExample.string() + " --progress none --out " + (dir / "out").string();
  ASSERT_EQ(run_cordem(args).exit_code, 0);
  const std::string first = slurp(dir / "out" / "sweep.csv");
  const auto again = run_cordem(args);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("run by rank: 0;"), std::string::npos) << again.out;
  EXPECT_EQ(slurp(dir / "out" / "sweep.csv"), first);
}

// A scene's end time and step count follow from its duration and time step: a sweep over the
// duration must report exactly those, in the listed order.
TEST(SweepCli, SceneSweepCollectsSummaryValuesPerPoint) {
  const auto dir = scratch_dir("SweepCli.Scene");
  const auto spec = write(dir / "spec.toml", "[sweep]\ntarget = \"scene\"\n[scene]\nfile = \"" +
                                                 (source_dir() / "examples/sphere_on_plane.toml").string() +
                                                 "\"\ncollect = [\"end_time\", \"steps\"]\n"
                                                 "[[points]]\n\"simulation.duration\" = 0.004\n"
                                                 "[[points]]\n\"simulation.duration\" = 0.002\n");
  const auto r = run_cordem("sweep " + spec.string() + " --progress none --out " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Table t = read_table(dir / "out" / "sweep.csv");
  ASSERT_EQ(t.rows.size(), 2u);
  const double dt = 2e-6;  // examples/sphere_on_plane.toml
  for (std::size_t i = 0; i < 2; ++i) {
    const double duration = t.number(i, "simulation.duration");
    EXPECT_EQ(duration, i == 0 ? 0.004 : 0.002);
    EXPECT_NEAR(t.number(i, "end_time"), duration, dt / 2);
    EXPECT_EQ(t.number(i, "steps"), std::round(duration / dt));
  }
}

TEST(SweepCli, BadSpecsExitTwoNamingFileLineAndKey) {
  const auto dir = scratch_dir("SweepCli.Bad");
  const std::string head = "[sweep]\ntarget = \"collide\"\n[collide]\nmode = \"direct\"\nvelocity = 0.9\n";
  const auto expect_error = [&](const std::string& name, const std::string& text, const std::string& message) {
    const auto spec = write(dir / (name + ".toml"), text);
    const auto r = run_cordem("sweep " + spec.string() + " --progress none --out " + (dir / name).string());
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.err;
    EXPECT_NE(r.err.find(spec.string() + message), std::string::npos) << name << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / name / "sweep.csv")) << name;
  };
  expect_error("unknown", head + "[grid]\nangle = [30]\ncor = [0.5]\nspin = [1]\n",
               ":9: grid.spin: not a collision-test parameter");
  expect_error("range", head + "[grid]\nangle = [30, 95]\ncor = [0.5]\n", ":7: grid.angle: 95 is outside (0, 90)");
  expect_error("cor", head + "[[points]]\nangle = 30\ncor = 1.5\n", ":8: points[0].cor: 1.5 is outside (0, 1]");
  expect_error("both", head + "[grid]\nangle = [30]\ncor = [0.5]\n[[points]]\nangle = 30\ncor = 0.5\n",
               ": grid: give exactly one of [grid] and [[points]]");
  expect_error("missing", head + "[grid]\nangle = [30]\n", ": collide.cor: required");
  expect_error("steps", head + "[grid]\nangle = [30]\ncor = { from = 0.3, to = 0.7, steps = 1 }\n",
               ":8: grid.cor.steps: a range needs at least 2 steps");
  expect_error("twice", head + "[grid]\nvelocity = [1]\nangle = [30]\ncor = [0.5]\n", ":5: collide.velocity: also swept");
  expect_error("damping", head + "[grid]\nangle = [30]\ncor = [0.5]\ndamping = [\"edem\", \"clump\"]\n",
               ":9: grid.damping: unknown rule 'clump' (known: edem, contact-point");
}

TEST(SweepCli, DampingRuleIsASweepParameterWithItsOwnColumns) {
  const auto dir = scratch_dir("SweepCli.Damping");
  const auto spec = write(dir / "damping.toml",
                          "[sweep]\ntarget = \"collide\"\n[collide]\nmode = \"direct\"\nangle = 60\nvelocity = 0.9\n"
                          "cor = 0.474\n[grid]\ndamping = [\"edem\", \"contact-point-shared\"]\n");
  const auto r = run_cordem("sweep " + spec.string() + " --progress none --jobs 1 --out " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = slurp(dir / "out" / "sweep.csv");
  std::istringstream in(csv);
  std::string header, edem, shared;
  std::getline(in, header);
  std::getline(in, edem);
  std::getline(in, shared);
  // The forward model's fields in journal order: the pair fields and lever arms come after steps, then the COR note.
  EXPECT_EQ(header.substr(header.rfind(",steps")), ",steps,pairs_max,damping_scale_k,lever_arm_1,lever_arm_2,cor_note");
  EXPECT_EQ(header.substr(0, header.find(",energetic")), "point,repeat,seed,damping");
  const auto fields = [](const std::string& row) {
    std::vector<std::string> out;
    std::stringstream ss(row);
    for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
    return out;
  };
  const auto names = fields(header);
  const auto k_column = static_cast<std::size_t>(std::find(names.begin(), names.end(), "damping_scale_k") - names.begin());
  const auto last = [&](const std::string& row) { return std::stod(fields(row).at(k_column)); };
  // One repeat is perturbed (seed 1), so the exact k differs from the unperturbed one; its size does not:
  // the body-mass rule over-damps the eccentric tip contact, the shared contact-point rule does not.
  EXPECT_GT(last(edem), 1.3) << edem;
  EXPECT_NEAR(last(shared), 1.0, 0.05) << shared;
}

// A scene sweep of sphere_on_plane.toml over its duration: one simulate child per point.
fs::path scene_spec(const fs::path& dir, const std::vector<double>& durations) {
  std::string text = "[sweep]\ntarget = \"scene\"\n[scene]\nfile = \"" +
                     (source_dir() / "examples/sphere_on_plane.toml").string() + "\"\ncollect = [\"end_time\", \"steps\"]\n";
  for (double d : durations) text += fmt::format("[[points]]\n\"simulation.duration\" = {}\n", d);
  return write(dir / "spec.toml", text);
}

TEST(SweepCli, AChildKilledByASignalIsReportedWithItsSignal) {
  const auto dir = scratch_dir("SweepCli.KilledChild");
  // 10 s of simulated time at 2 us steps: minutes of work, so the child is still running when it is killed.
  const auto spec = scene_spec(dir, {10.0});
  const pid_t sweep = spawn_cordem_logged("sweep " + spec.string() + " --progress none --jobs 1 --out " +
                                              (dir / "out").string(),
                                          dir / "stderr.txt");
  ASSERT_GT(sweep, 0);
  std::vector<pid_t> children;
  for (int i = 0; i < 3000 && children.empty(); ++i) {
    children = children_of(sweep);
    if (children.empty()) ::usleep(10000);
  }
  ASSERT_EQ(children.size(), 1u) << "no simulate child appeared within 30 s";
  ASSERT_EQ(::kill(children.front(), SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(sweep, &status, 0), sweep);
  ASSERT_TRUE(WIFEXITED(status)) << "the sweep itself died";
  EXPECT_NE(WEXITSTATUS(status), 0);
  const std::string err = slurp(dir / "stderr.txt");
  EXPECT_NE(err.find(fmt::format("(pid {}) was killed by signal {}", children.front(), SIGKILL)), std::string::npos)
      << err;
  EXPECT_FALSE(fs::exists(dir / "out" / "sweep.csv"));
}

// Started with SIGCHLD ignored, waitpid could only fail (ECHILD) and the old wait loop spun for ever; the sweep
// reaps its own children and gets each point's result.
TEST(SweepCli, SceneSweepStartedWithSigchldIgnoredStillReapsItsChildren) {
  const auto dir = scratch_dir("SweepCli.IgnoredSigchld");
  const auto spec = scene_spec(dir, {0.002, 0.004});
  const pid_t sweep = spawn_cordem_logged("sweep " + spec.string() + " --progress none --jobs 2 --out " +
                                              (dir / "out").string(),
                                          dir / "stderr.txt", true);
  int status = 0;
  ASSERT_EQ(::waitpid(sweep, &status, 0), sweep);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0) << slurp(dir / "stderr.txt");
  const Table t = read_table(dir / "out" / "sweep.csv");
  ASSERT_EQ(t.rows.size(), 2u);
  const double dt = 2e-6;  // examples/sphere_on_plane.toml
  for (std::size_t i = 0; i < 2; ++i)
    EXPECT_EQ(t.number(i, "steps"), std::round(t.number(i, "simulation.duration") / dt));
}

}  // namespace
}  // namespace cordem::testing
