// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// `cordem calibrate` and `cordem sweep` under mpirun: the same bytes as one process, every rank
// works, and a killed distributed run resumes with another number of ranks.
#include "support/run_command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <csignal>
#include <fcntl.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace cordem::testing {
namespace {

namespace fs = std::filesystem;

const char* kOutputs[] = {"calibration.csv", "trace.csv", "input_vs_calculated.csv", "verification.csv",
                          "summary.json",    "report.md"};

// Open MPI refuses root without --allow-run-as-root, and 3 ranks on a 2-core machine without
// --oversubscribe; one OpenMP thread per rank keeps the ranks from fighting over the cores.
std::string mpirun(int ranks) {
  std::string cmd = "env OMP_NUM_THREADS=1 " + std::string(CORDEM_MPIEXEC) + " -np " + std::to_string(ranks) + " --oversubscribe";
  if (::geteuid() == 0) cmd += " --allow-run-as-root";
  return cmd;
}

fs::path small_conditions(const fs::path& dir) {
  const fs::path p = dir / "conditions.csv";
  std::ofstream(p) << "impact_angle_deg,impact_velocity_m_s,kinematic_cor_mean,kinematic_cor_stdev\n"
                      "60,0.9,0.438,0.039\n40,0.9,0.304,0.032\n";
  return p;
}

// delay_ms makes each simulation take long enough that every rank gets some; it is not part of
// the results (docs/calibration.md).
std::string campaign_args(const fs::path& conditions, const fs::path& out, int delay_ms) {
  return "calibrate --conditions " + conditions.string() +
         " --model synthetic-quadratic:noise=0.01,jitter=0.002,delay_ms=" + std::to_string(delay_ms) +
         " --repeats 3 --golden-iterations 1 --sweep-points 3 --progress none --jobs 1 --out " + out.string();
}

void expect_identical_outputs(const fs::path& a, const fs::path& b) {
  for (const char* f : kOutputs) {
    ASSERT_TRUE(fs::exists(b / f)) << b / f;
    EXPECT_EQ(slurp(a / f), slurp(b / f)) << f << " differs between " << a << " and " << b;
  }
}

nlohmann::json timing(const fs::path& out) { return nlohmann::json::parse(slurp(out / "timing.json")); }

long journal_entries(const fs::path& out) {
  long n = 0;
  if (!fs::exists(out / "journal")) return 0;
  for (const auto& e : fs::directory_iterator(out / "journal"))
    if (e.path().extension() == ".sim") ++n;
  return n;
}

TEST(MpiCalibrate, OneTwoAndThreeRanksWriteTheSingleProcessBytesAndEveryRankComputes) {
  const auto dir = scratch_dir("MpiCalibrate.Ranks");
  const auto c = small_conditions(dir);
  const auto single = run_cordem(campaign_args(c, dir / "single", 5));
  ASSERT_EQ(single.exit_code, 0) << single.err;
  const long total = timing(dir / "single")["simulations_run"].get<long>();
  for (int ranks : {1, 2, 3}) {
    const fs::path out = dir / ("np" + std::to_string(ranks));
    const auto r = run_shell(mpirun(ranks) + " " + cordem_binary().string() + " " + campaign_args(c, out, 5));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    expect_identical_outputs(dir / "single", out);
    const auto t = timing(out);
    EXPECT_EQ(t["processes"], ranks);
    ASSERT_EQ(t["ranks"].size(), static_cast<std::size_t>(ranks));
    long sum = 0;
    for (const auto& rank : t["ranks"]) {
      EXPECT_GT(rank["simulations_run"].get<long>(), 0) << "rank " << rank["rank"] << " did no work: " << t.dump();
      sum += rank["simulations_run"].get<long>();
    }
    EXPECT_EQ(sum, total);
    EXPECT_EQ(t["simulations_run"], total);
  }
}

TEST(MpiCalibrate, BadInputUnderMpirunExitsTwoWithOneMessage) {
  const auto dir = scratch_dir("MpiCalibrate.BadInput");
  const fs::path c = dir / "c.csv";
  std::ofstream(c) << "impact_angle_deg,impact_velocity_m_s,kinematic_cor_mean,kinematic_cor_stdev\n60,0.9,1.5,0.03\n";
  const auto r = run_shell(mpirun(2) + " " + cordem_binary().string() + " " + campaign_args(c, dir / "out", 0));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const std::string message = c.string() + ":2: kinematic_cor_mean:";
  const auto first = r.err.find(message);
  ASSERT_NE(first, std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(message, first + 1), std::string::npos) << "printed by more than one rank:\n" << r.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "summary.json"));
}

// Starts a shell command as the leader of a new session (as a batch system starts a job), its
// output discarded; kill_session then stops mpirun and every rank it started, whatever their
// process groups (Open MPI gives each rank its own).
pid_t spawn_session(const std::string& command) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setsid();
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execl("/bin/sh", "sh", "-c", ("exec " + command).c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

void kill_session(pid_t session) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string line;
    if (!std::getline(stat, line)) continue;
    // Fields after the parenthesised command: state, ppid, pgrp, session.
    std::istringstream rest(line.substr(line.rfind(')') + 2));
    std::string state;
    long ppid = 0, pgrp = 0, sid = 0;
    rest >> state >> ppid >> pgrp >> sid;
    if (sid == session) ::kill(static_cast<pid_t>(std::stol(name)), SIGKILL);
  }
}

TEST(MpiCalibrate, KilledDistributedRunResumesWithOtherRanksToTheSameBytes) {
  const auto dir = scratch_dir("MpiCalibrate.KillResume");
  const auto c = small_conditions(dir);
  const auto reference = run_cordem(campaign_args(c, dir / "reference", 0));
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  const long total = timing(dir / "reference")["simulations_run"].get<long>();

  const fs::path out = dir / "killed";
  const pid_t pid = spawn_session(mpirun(3) + " " + cordem_binary().string() + " " + campaign_args(c, out, 40));
  ASSERT_GT(pid, 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (journal_entries(out) < 10 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  kill_session(pid);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the campaign finished before it could be killed";
  // The ranks were killed too: nothing may write into the journal after this point.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const long finished = journal_entries(out);
  ASSERT_GE(finished, 10);
  ASSERT_LT(finished, total);
  EXPECT_FALSE(fs::exists(out / "summary.json"));

  const auto resumed = run_shell(mpirun(2) + " " + cordem_binary().string() + " " + campaign_args(c, out, 0));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  const auto t = timing(out);
  EXPECT_EQ(t["simulations_from_journal"], finished);
  EXPECT_EQ(t["simulations_run"], total - finished);
  expect_identical_outputs(dir / "reference", out);
  EXPECT_EQ(journal_entries(out), total);
}

TEST(MpiSweep, ExampleUnderTwoRanksWritesTheSingleProcessTable) {
  const auto dir = scratch_dir("MpiSweep.Example");
  const std::string spec = (source_dir() / "examples/sweep/angle_cor.toml").string();
  const auto single = run_cordem("sweep " + spec + " --progress none --jobs 1 --out " + (dir / "single").string());
  ASSERT_EQ(single.exit_code, 0) << single.err;
  const auto two = run_shell(mpirun(2) + " " + cordem_binary().string() + " sweep " + spec +
                             " --progress none --jobs 1 --out " + (dir / "np2").string());
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(slurp(dir / "single" / "sweep.csv"), slurp(dir / "np2" / "sweep.csv"));
  EXPECT_NE(two.out.find("27 rows (9 points x 3 repeats)"), std::string::npos) << two.out;
}

}  // namespace
}  // namespace cordem::testing
