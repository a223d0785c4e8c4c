// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// A build without MPI, started as several processes by a launcher, refuses to run N copies into
// the same files and says why (docs/cluster.md).
#include "support/run_command.hpp"

#include <gtest/gtest.h>

namespace cordem::testing {
namespace {

// What mpirun and srun put in each process's environment (rank 1 of 2).
const char* kLauncherEnvironments[] = {"OMPI_COMM_WORLD_SIZE=2 OMPI_COMM_WORLD_RANK=1",
                                       "PMIX_RANK=1", "SLURM_STEP_NUM_TASKS=2 SLURM_PROCID=0"};

TEST(NoMpiBuild, SeveralLaunchedProcessesAreRefusedWithAClearMessage) {
  const auto dir = scratch_dir("NoMpiBuild.Refused");
  for (const std::string env : kLauncherEnvironments) {
    for (const std::string& command : {"calibrate --model synthetic-identity --progress none --out " + (dir / "c").string(),
                                      "sweep " + (source_dir() / "examples/sweep/angle_cor.toml").string() +
                                          " --out " + (dir / "s").string()}) {
      const auto r = run_shell("env " + env + " " + cordem_binary().string() + " " + command);
      EXPECT_EQ(r.exit_code, 1) << env << ": " << r.err;
      EXPECT_NE(r.err.find("was started by an MPI launcher"), std::string::npos) << env << ": " << r.err;
      EXPECT_NE(r.err.find("built without MPI"), std::string::npos) << r.err;
      EXPECT_FALSE(std::filesystem::exists(dir / "c")) << env;
      EXPECT_FALSE(std::filesystem::exists(dir / "s")) << env;
    }
  }
  // One process under a launcher is an ordinary run.
  const auto one = run_shell("env OMPI_COMM_WORLD_SIZE=1 OMPI_COMM_WORLD_RANK=0 " + cordem_binary().string() +
                             " sweep " + (source_dir() / "examples/sweep/angle_cor.toml").string() +
                             " --progress none --out " + (dir / "one").string());
  EXPECT_EQ(one.exit_code, 0) << one.err;
}

}  // namespace
}  // namespace cordem::testing
