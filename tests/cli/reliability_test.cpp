// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Issue 8 at the level of the command: campaign outputs that do not depend on --jobs (1, 2, 4) with the DEM
// model, and a campaign killed with SIGKILL again and again that still ends byte-identical, never leaving a
// partial file under a final name.
#include "support/run_command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <csignal>
#include <fstream>
#include <functional>
#include <string>
#include <map>
#include <random>
#include <thread>
#include <vector>

namespace cordem::testing {
namespace {

namespace fs = std::filesystem;


std::string campaign(const fs::path& conditions, const std::string& model, const fs::path& out, int jobs,
                     const std::string& extra = "") {
  return "calibrate --conditions " + conditions.string() + " --model " + model +
         " --golden-iterations 1 --sweep-points 3 --progress none --bootstrap 50 --jobs " + std::to_string(jobs) +
         " --out " + out.string() + " " + extra;
}

// write_file_atomic's temporaries carry ".tmp." in their name; everything else is under its final name.
bool is_temporary(const fs::path& p) { return p.filename().string().find(".tmp.") != std::string::npos; }

/// Every file under a final name, by path relative to dir.
std::map<std::string, std::string> final_files(const fs::path& dir) {
  std::map<std::string, std::string> files;
  if (!fs::exists(dir)) return files;  // killed before it wrote anything
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && !is_temporary(e.path()))
      files[fs::relative(e.path(), dir).string()] = slurp(e.path());
  return files;
}

// timing.json holds wall times and what this invocation computed: the one output allowed to differ.
constexpr const char* kTiming = "timing.json";

void expect_same_results(const std::map<std::string, std::string>& expected,
                         const std::map<std::string, std::string>& actual, const std::string& what) {
  for (const auto& [name, content] : expected) {
    if (name == kTiming) continue;
    const auto found = actual.find(name);
    if (found == actual.end()) {
      ADD_FAILURE() << what << ": " << name << " is missing";
      continue;
    }
    EXPECT_TRUE(found->second == content) << what << ": " << name << " differs";
  }
  for (const auto& [name, content] : actual)
    EXPECT_TRUE(expected.count(name)) << what << ": unexpected file " << name;
}

TEST(CampaignDeterminism, DemModelOutputsAreByteIdenticalForOneTwoAndFourJobs) {
  const auto dir = scratch_dir("CampaignDeterminism.Dem");
  const auto conditions = write(dir / "conditions.csv",
                                "impact_angle_deg,impact_velocity_m_s,kinematic_cor_mean,kinematic_cor_stdev\n"
                                "60,0.9,0.438,0.039\n40,0.9,0.304,0.032\n");
  std::map<std::string, std::string> reference;
  for (const int jobs : {1, 2, 4}) {
    const fs::path out = dir / ("jobs" + std::to_string(jobs));
    const auto r = run_cordem(campaign(conditions, "dem:mode=direct", out, jobs, "--repeats 2"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto files = final_files(out);
    const auto timing = nlohmann::json::parse(files.at(kTiming));
    EXPECT_EQ(timing["jobs"], jobs);
    EXPECT_EQ(timing["simulations_from_journal"], 0);
    if (jobs == 1) {
      reference = files;
      // Real simulations ran: the trace holds DEM step counts, not the synthetic models' placeholders.
      ASSERT_GT(timing["simulations_run"].get<long>(), 10);
      ASSERT_TRUE(files.count("calibration.csv") && files.count("trace.csv") && files.count("summary.json"));
    } else {
      expect_same_results(reference, files, std::to_string(jobs) + " jobs");
    }
  }
}

// Checks, right after a kill, that every file under a final name is complete: the bytes of the uninterrupted run
// (journal entries and manifest included: their names and contents depend only on the inputs), or for timing.json
// a whole JSON document.
void expect_no_partial_file(const fs::path& out, const std::map<std::string, std::string>& reference,
                            const std::string& when) {
  for (const auto& [name, content] : final_files(out)) {
    if (name == kTiming) {
      EXPECT_TRUE(nlohmann::json::accept(content)) << when << ": " << name << " is not whole";
      continue;
    }
    const auto expected = reference.find(name);
    if (expected == reference.end()) {
      ADD_FAILURE() << when << ": unexpected file " << name;
    } else {
      EXPECT_TRUE(content == expected->second) << when << ": " << name << " is partial or wrong (" << content.size()
                                               << " of " << expected->second.size() << " bytes)";
    }
  }
}

long journal_entries(const fs::path& out) {
  long n = 0;
  if (!fs::exists(out / "journal")) return 0;
  for (const auto& e : fs::directory_iterator(out / "journal"))
    if (e.path().extension() == ".sim" && !is_temporary(e.path())) ++n;
  return n;
}

const char* const kKillConditions =
    "impact_angle_deg,impact_velocity_m_s,kinematic_cor_mean,kinematic_cor_stdev\n"
    "60,0.9,0.438,0.039\n40,0.9,0.304,0.032\n";

void expect_no_temporary_left(const fs::path& out, const std::string& when) {
  ASSERT_TRUE(fs::exists(out)) << when;
  for (const auto& e : fs::recursive_directory_iterator(out))
    EXPECT_FALSE(is_temporary(e.path())) << when << ": left behind: " << e.path();
}

TEST(KillAndResume, CampaignKilledAtTwentyRandomPointsResumesByteIdenticalWithNoTemporaryLeft) {
  const auto dir = scratch_dir("KillAndResume.Campaign");
  const auto conditions = write(dir / "conditions.csv", kKillConditions);
  // delay_ms makes each simulation last long enough for the kills to land part-way; it is not in the results.
  const std::string model = "synthetic-quadratic:noise=0.01,delay_ms=25";
  const std::string extra = "--repeats 3";
  const auto done = run_cordem(campaign(conditions, model, dir / "reference", 2, extra));
  ASSERT_EQ(done.exit_code, 0) << done.err;
  const auto reference = final_files(dir / "reference");
  const long total = nlohmann::json::parse(reference.at(kTiming))["simulations_run"].get<long>();
  ASSERT_EQ(total, 39);  // as CalibrateCli.KilledCampaignResumes...: 60 deg verifies, 40 deg is diagnosed

  // Twenty random kill points (a fixed seed: the same on every run of the test). Seventeen come as the number of
  // journal entries the running campaign must have written, drawn from 1..38 and sorted, so the campaign gets
  // further with each run; three come after the first final output appears, inside the final writes. Each kill
  // then waits a further random 0-25 ms (one simulation), so it lands anywhere in a simulation or a write.
  const fs::path out = dir / "killed";
  std::mt19937_64 random(20261220);
  std::vector<long> entries(17);
  for (long& e : entries) e = std::uniform_int_distribution<long>(1, total - 1)(random);
  std::sort(entries.begin(), entries.end());
  std::vector<std::pair<std::string, std::function<bool()>>> kill_points;
  for (long e : entries)
    kill_points.emplace_back(std::to_string(e) + " journal entries", [&out, e] { return journal_entries(out) >= e; });
  for (int k = 0; k < 3; ++k)
    kill_points.emplace_back("the first final output", [&out] { return fs::exists(out / "calibration.csv"); });
  std::uniform_int_distribution<long> extra_us(0, 25000);
  int killed_running = 0;
  pid_t last_pid = 0;
  for (const auto& [name, reached] : kill_points) {
    const long extra_delay = extra_us(random);
    const pid_t pid = spawn_cordem(campaign(conditions, model, out, 2, extra));
    last_pid = pid;
    ASSERT_GT(pid, 0);
    int status = 0;
    bool exited = false;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (!reached() && std::chrono::steady_clock::now() < deadline) {
      if (::waitpid(pid, &status, WNOHANG) == pid) {
        exited = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    if (!exited) {
      std::this_thread::sleep_for(std::chrono::microseconds(extra_delay));
      if (::waitpid(pid, &status, WNOHANG) != pid) {
        ::kill(pid, SIGKILL);
        ::waitpid(pid, &status, 0);
      }
    }
    if (WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) ++killed_running;
    expect_no_partial_file(out, reference, "killed at " + name + " + " + std::to_string(extra_delay) + " us");
  }
  // The journal points fall inside the simulations whatever the machine's speed; a run that reaches the final
  // outputs may finish them within the extra delay.
  EXPECT_GE(killed_running, 17);

  // A kill inside write_file_atomic leaves a temporary beside the outputs; whether one of the kills
  // above did depends on timing (KillAndResume.KilledAtEveryWrite... does it for every write), so one is
  // planted under the PID of the last, reaped, run.
  const fs::path planted = out / ("calibration.csv.tmp." + std::to_string(last_pid) + ".0");
  std::ofstream(planted) << "partial";
  const auto resumed = run_cordem(campaign(conditions, model, out, 2, extra));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  expect_same_results(reference, final_files(out), "after the last resume");
  expect_no_temporary_left(out, "after the last resume");
}

// Every write of a campaign (journal manifest and entries, outputs, timing) is killed once, by a preloaded rename
// (tests/support/kill_at_rename.cpp) just before it publishes its temporary: the complete temporary is on disk and
// the final name not yet written. Each killed run leaves only whole files under final names, and the next start
// resumes to the uninterrupted bytes with no temporary left anywhere in the folder.
TEST(KillAndResume, KilledAtEveryWriteTheCampaignResumesByteIdenticalWithNoTemporaryLeft) {
  const auto dir = scratch_dir("KillAndResume.EveryWrite");
  // One condition and two repeats keep it to about 20 writes, each killed and resumed: some 40 runs.
  const auto conditions = write(dir / "conditions.csv",
                                "impact_angle_deg,impact_velocity_m_s,kinematic_cor_mean,kinematic_cor_stdev\n"
                                "60,0.9,0.438,0.039\n");
  const std::string model = "synthetic-quadratic:noise=0.01";
  const std::string args = campaign(conditions, model, dir / "out", 1, "--repeats 2");
  ASSERT_EQ(run_cordem(campaign(conditions, model, dir / "reference", 1, "--repeats 2")).exit_code, 0);
  const auto reference = final_files(dir / "reference");
  // A sanitizer runtime wants to be the first library; the preloaded one is not sanitized and only wraps rename.
  const char* asan = std::getenv("ASAN_OPTIONS");
  const std::string preload = "LD_PRELOAD=" + std::string(CORDEM_KILL_AT_RENAME_LIBRARY) + " ASAN_OPTIONS='" +
                              (asan ? std::string(asan) + ":" : std::string()) + "verify_asan_link_order=0' ";
  long writes = 0;
  for (long n = 1;; ++n) {
    ASSERT_LT(n, 1000) << "the campaign never ran to the end";
    fs::remove_all(dir / "out");
    const std::string what = "killed at write " + std::to_string(n);
    const auto killed = run_shell(preload + "CORDEM_TEST_KILL_AT_RENAME=" + std::to_string(n) + " " +
                                  cordem_binary().string() + " " + args);
    if (killed.exit_code == 0) {  // fewer than n writes: every one has been killed
      writes = n - 1;
      break;
    }
    ASSERT_EQ(killed.exit_code, 128 + SIGKILL) << what << ": " << killed.err;
    expect_no_partial_file(dir / "out", reference, what);
    const auto resumed = run_cordem(args);
    ASSERT_EQ(resumed.exit_code, 0) << what << ": " << resumed.err;
    expect_same_results(reference, final_files(dir / "out"), what + ", resumed");
    expect_no_temporary_left(dir / "out", what + ", resumed");
    if (::testing::Test::HasFailure()) return;
  }
  // Manifest, one journal entry per simulation, the outputs and timing.json, at least once each.
  EXPECT_GE(writes, static_cast<long>(reference.size()));
}

}  // namespace
}  // namespace cordem::testing
