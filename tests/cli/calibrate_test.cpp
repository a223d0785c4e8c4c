// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// `cordem calibrate` end to end with synthetic models: bad input, --jobs invariance, kill and resume.
#include "support/run_command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <csignal>
#include <chrono>
#include <sys/wait.h>
#include <set>
#include <sstream>
#include <thread>
#include <unistd.h>

namespace cordem::testing {
namespace {

namespace fs = std::filesystem;

const char* kOutputs[] = {"calibration.csv", "trace.csv", "input_vs_calculated.csv", "summary.json", "report.md"};


// Two conditions from the paper's Table 1.
fs::path small_conditions(const fs::path& dir) {
  return write(dir / "conditions.csv",
               "impact_angle_deg,impact_velocity_m_s,kinematic_cor_mean,kinematic_cor_stdev\n"
               "60,0.9,0.438,0.039\n40,0.9,0.304,0.032\n");
}

std::string small_campaign(const fs::path& conditions, const std::string& model, const fs::path& out, int jobs,
                           const std::string& extra = "") {
  return "calibrate --conditions " + conditions.string() + " --model " + model +
         " --repeats 3 --golden-iterations 1 --sweep-points 3 --progress none --jobs " + std::to_string(jobs) +
         " --out " + out.string() + " " + extra;
}

long count_journal_entries(const fs::path& out) {
  long n = 0;
  if (!fs::exists(out / "journal")) return 0;
  for (const auto& e : fs::directory_iterator(out / "journal"))
    if (e.path().extension() == ".sim") ++n;
  return n;
}

void expect_identical_outputs(const fs::path& a, const fs::path& b) {
  for (const char* f : kOutputs) {
    ASSERT_TRUE(fs::exists(a / f)) << a / f;
    EXPECT_EQ(slurp(a / f), slurp(b / f)) << f << " differs between " << a << " and " << b;
  }
}

nlohmann::json timing(const fs::path& out) { return nlohmann::json::parse(slurp(out / "timing.json")); }

// The command line always registers the DEM collision test as the default model (the library's refusal without it
// is ForwardModels.TheDefaultModelWithoutTheDemRegistrationSaysTheDemModelIsMissing).
TEST(CalibrateCli, ListsTheDemModelBesideTheSyntheticOnes) {
  const auto models = run_cordem("calibrate --list-models");
  ASSERT_EQ(models.exit_code, 0) << models.err;
  EXPECT_NE(models.out.find("dem\n"), std::string::npos) << models.out;
  EXPECT_NE(models.out.find("synthetic-affine"), std::string::npos) << models.out;
}

TEST(CalibrateCli, DemDampingRuleEntersTheModelIdentityAndTheTrace) {
  const auto dir = scratch_dir("CalibrateCli.DemDamping");
  const auto c = write(dir / "conditions.csv",
                       "impact_angle_deg,impact_velocity_m_s,kinematic_cor_mean,kinematic_cor_stdev\n60,0.9,0.438,0.039\n");
  // Direct mode, one repeat, one golden iteration: five short collisions per run.
  const auto run = [&](const std::string& model, const fs::path& out) {
    const auto r = run_cordem("calibrate --conditions " + c.string() + " --model " + model +
                              " --repeats 1 --golden-iterations 1 --sweep-points 3 --bootstrap 0 --progress none"
                              " --jobs 1 --out " + out.string());
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(slurp(out / "summary.json"))["model"].get<std::string>();
  };
  const std::string plain = run("dem:mode=direct", dir / "edem");
  const std::string shared = run("dem:mode=direct,damping=contact-point-shared", dir / "shared");
  // The rule is part of the identity, so another rule must change every key.
  EXPECT_NE(plain.find(";damping=edem"), std::string::npos) << plain;
  EXPECT_NE(shared.find(";damping=contact-point-shared"), std::string::npos) << shared;
  // The simulation keys (trace.csv's key column) of the two runs share nothing.
  const auto keys = [](const fs::path& out) {
    std::istringstream in(slurp(out / "trace.csv"));
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line.substr(line.rfind(",steps,key")), ",steps,key,model_variant,pairs_max,damping_scale_k,lever_arm_1,lever_arm_2,cor_note");
    std::set<std::string> found;
    while (std::getline(in, line)) {
      std::vector<std::string> fields;
      std::istringstream row(line);
      for (std::string f; std::getline(row, f, ',');) fields.push_back(f);
      if (!line.empty() && line.back() == ',') fields.emplace_back();  // an empty cor_note
      EXPECT_EQ(fields.size(), 31u) << line;
      if (fields.size() == 31u) {
        found.insert(fields[24]);
        EXPECT_GE(std::stod(fields[26]), 1.0) << "pairs_max of a collision";
      }
    }
    return found;
  };
  const auto a = keys(dir / "edem"), b = keys(dir / "shared");
  EXPECT_FALSE(a.empty());
  for (const auto& k : a) EXPECT_EQ(b.count(k), 0u) << k;
  const auto bad = run_cordem("calibrate --conditions " + c.string() + " --model dem:damping=clump --out " +
                              (dir / "bad").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("unknown rule 'clump'"), std::string::npos) << bad.err;
}

TEST(CalibrateCli, CorOutsideZeroOneExitsTwoNamingFileAndLine) {
  const auto dir = scratch_dir("CalibrateCli.BadCor");
  const auto c = write(dir / "c.csv", "impact_angle_deg,impact_velocity_m_s,kinematic_cor_mean,kinematic_cor_stdev\n"
                                      "60,0.9,0.438,0.039\n60,1.1,1.04,0.03\n");
  const auto r = run_cordem("calibrate --model synthetic-identity --conditions " + c.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(c.string() + ":3: kinematic_cor_mean: a coefficient of restitution must be in (0, 1], got 1.04"),
            std::string::npos)
      << r.err;
}

TEST(CalibrateCli, DuplicateConditionExitsTwo) {
  const auto dir = scratch_dir("CalibrateCli.Duplicate");
  const auto c = write(dir / "c.csv", "impact_angle_deg,impact_velocity_m_s,kinematic_cor_mean,kinematic_cor_stdev\n"
                                      "60,0.9,0.438,0.039\n60,0.90,0.5,0.03\n");
  const auto r = run_cordem("calibrate --model synthetic-identity --conditions " + c.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(c.string() + ":3: duplicate condition (60 deg, 0.9 m/s): already given on line 2"),
            std::string::npos)
      << r.err;
}

TEST(CalibrateCli, EmptyConditionsFileExitsTwo) {
  const auto dir = scratch_dir("CalibrateCli.Empty");
  const auto header_only =
      write(dir / "h.csv", "impact_angle_deg,impact_velocity_m_s,kinematic_cor_mean,kinematic_cor_stdev\n");
  auto r = run_cordem("calibrate --model synthetic-identity --conditions " + header_only.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(header_only.string() + ": no conditions"), std::string::npos) << r.err;
  const auto empty = write(dir / "e.csv", "");
  r = run_cordem("calibrate --model synthetic-identity --conditions " + empty.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(empty.string() + ": no header line (empty CSV file)"), std::string::npos) << r.err;
}

TEST(CalibrateCli, ParametersMissingARequiredValueExitTwo) {
  const auto dir = scratch_dir("CalibrateCli.MissingParameter");
  std::string text = slurp(source_dir() / "data/paper/parameters.toml");
  const auto pos = text.find("time_step = ");
  ASSERT_NE(pos, std::string::npos);
  text.erase(pos, text.find('\n', pos) - pos);
  const auto p = write(dir / "p.toml", text);
  const auto r = run_cordem("calibrate --model synthetic-identity --params " + p.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(p.string() + ":27: simulation.time_step: required value is missing"), std::string::npos) << r.err;
  const auto missing = run_cordem("calibrate --model synthetic-identity --params " + (dir / "nope.toml").string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("nope.toml: cannot open file"), std::string::npos) << missing.err;
}

TEST(CalibrateCli, UnknownModelAndBadOptionsExitTwo) {
  auto r = run_cordem("calibrate --model no-such-model");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown forward model 'no-such-model'"), std::string::npos) << r.err;
  r = run_cordem("calibrate --model synthetic-identity --repeats 0");
  EXPECT_EQ(r.exit_code, 2);
  r = run_cordem("calibrate --model synthetic-identity --method newton");
  EXPECT_EQ(r.exit_code, 2);
}

TEST(CalibrateCli, JobsOneAndTwoGiveByteIdenticalOutputs) {
  const auto dir = scratch_dir("CalibrateCli.Jobs");
  const auto c = small_conditions(dir);
  for (const std::string method : {"paper", "robust"}) {
    const std::string model = "synthetic-quadratic:noise=0.01,jitter=0.002";
    const auto one = run_cordem(small_campaign(c, model, dir / (method + "1"), 1, "--method " + method));
    ASSERT_EQ(one.exit_code, 0) << one.err;
    const auto two = run_cordem(small_campaign(c, model, dir / (method + "2"), 2, "--method " + method));
    ASSERT_EQ(two.exit_code, 0) << two.err;
    expect_identical_outputs(dir / (method + "1"), dir / (method + "2"));
    EXPECT_EQ(timing(dir / (method + "2"))["jobs"], 2);
    EXPECT_NE(slurp(dir / (method + "1") / "calibration.csv").find(",ok,"), std::string::npos);
  }
}

TEST(CalibrateCli, KilledCampaignResumesToByteIdenticalOutputsRunningOnlyWhatWasMissing) {
  const auto dir = scratch_dir("CalibrateCli.KillResume");
  const auto c = small_conditions(dir);
  // delay_ms slows each simulation so the kill lands part-way; it does not change results.
  const std::string model = "synthetic-quadratic:noise=0.01,delay_ms=40";
  const auto reference = run_cordem(small_campaign(c, model, dir / "reference", 2));
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  // 60 deg has a fixed point in its range (verification runs), 40 deg has none (the two diagnosis inputs run):
  // 3 x (1 + 2 + 3 - 1 + 1) + 3 x (1 + 2 + 3 - 1 + 2).
  const long total = timing(dir / "reference")["simulations_run"].get<long>();
  ASSERT_EQ(total, 39);

  const fs::path out = dir / "killed";
  const pid_t pid = spawn_cordem(small_campaign(c, model, out, 2));
  ASSERT_GT(pid, 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (count_journal_entries(out) < 10 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the campaign finished before it could be killed";
  const long finished = count_journal_entries(out);
  ASSERT_GE(finished, 10);
  ASSERT_LT(finished, total);
  EXPECT_FALSE(fs::exists(out / "summary.json"));

  const auto resumed = run_cordem(small_campaign(c, model, out, 2));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find(std::to_string(finished) + " finished simulations in the journal"), std::string::npos)
      << resumed.err;
  const auto t = timing(out);
  EXPECT_EQ(t["simulations_from_journal"], finished);
  EXPECT_EQ(t["simulations_run"], total - finished);
  EXPECT_EQ(t["simulations"], total);
  expect_identical_outputs(dir / "reference", out);
  EXPECT_EQ(count_journal_entries(out), total);
}

TEST(CalibrateCli, ChangedInputInvalidatesTheJournalWithAClearMessage) {
  const auto dir = scratch_dir("CalibrateCli.Invalidate");
  const auto c = small_conditions(dir);
  const std::string model = "synthetic-affine:ratio=1.1";
  ASSERT_EQ(run_cordem(small_campaign(c, model, dir / "out", 2)).exit_code, 0);
  write(c, "impact_angle_deg,impact_velocity_m_s,kinematic_cor_mean,kinematic_cor_stdev\n60,0.9,0.438,0.039\n");
  const auto r = run_cordem(small_campaign(c, model, dir / "out", 2));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("was recorded for different inputs (changed: conditions_sha256)"), std::string::npos) << r.err;
  EXPECT_EQ(timing(dir / "out")["simulations_from_journal"], 0);
  EXPECT_EQ(timing(dir / "out")["journal_invalidated"], true);
}

}  // namespace
}  // namespace cordem::testing

namespace cordem::testing {
namespace {

// The measured calibration with the DEM model at the paper's 60 deg / 0.9 m/s: its summary names the `cordem collide`
// line of its verification, and that line must give back the campaign's energetic COR (issue 14 asks 0.005; the
// same seeds make it the same bits) and the camera velocities of measured_comparison.csv.
TEST(CalibrateCli, MeasuredCalibrationIsRerunByItsCollideCommand) {
  const auto dir = scratch_dir("CalibrateCli.MeasuredRerun");
  const auto c = write(dir / "conditions.csv",
                       "impact_angle_deg,impact_velocity_m_s,kinematic_cor_mean,kinematic_cor_stdev\n60,0.9,0.438,0.039\n");
  const auto r = run_cordem("calibrate --method measured --conditions " + c.string() +
                            " --progress none --jobs 2 --out " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = nlohmann::json::parse(slurp(dir / "out" / "summary.json"));
  const auto& m = summary["conditions"][0]["measured"];
  const std::string command = m["collide_command"].get<std::string>();
  ASSERT_EQ(command.rfind("cordem ", 0), 0u) << command;
  const auto rerun = run_cordem(command.substr(7) + " --json");
  ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
  const auto j = nlohmann::json::parse(rerun.out);
  EXPECT_NEAR(j["cor"]["energetic"]["mean"].get<double>(), m["energetic_cor"].get<double>(), 0.005);
  EXPECT_EQ(j["cor"]["energetic"]["mean"].get<double>(), m["energetic_cor"].get<double>());
  // The campaign compares mean magnitudes; V_X and w_Y keep one sign over these repeats, so |mean| is that.
  std::istringstream rows(slurp(dir / "out" / "measured_comparison.csv"));
  std::string line;
  std::getline(rows, line);
  int compared = 0;
  while (std::getline(rows, line)) {
    std::vector<std::string> f;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) f.push_back(cell);
    ASSERT_EQ(f.size(), 10u) << line;
    const std::string grain = "grain" + f[2];
    const double simulated = std::stod(f[4]);
    double rerun_value = std::nan("");
    if (f[3] == "vx") rerun_value = std::abs(j["post"][grain]["v"]["mean"][0].get<double>());
    if (f[3] == "vz") rerun_value = std::abs(j["post"][grain]["v"]["mean"][2].get<double>());
    if (f[3] == "wy") rerun_value = std::abs(j["post"][grain]["w"]["mean"][1].get<double>());
    if (f[3] == "vy") continue;  // the campaign averages |V_Y| per repeat, collide.json signed values
    EXPECT_NEAR(rerun_value, simulated, 1e-9 * std::max(1.0, simulated)) << line;
    ++compared;
  }
  EXPECT_EQ(compared, 6);
  // 8 values of this condition; the paper's EDEM run reached 65 of 72 over all nine, cordem's campaign 69.
  EXPECT_GE(m["values_inside"].get<int>(), 7);
}

}  // namespace
}  // namespace cordem::testing
