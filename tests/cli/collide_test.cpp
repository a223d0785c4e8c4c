// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "../support/run_command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace cordem::testing {
namespace {

nlohmann::json collide_json(const std::string& flags) {
  const auto r = run_cordem("collide --angle 60 --velocity 0.9 --cor 0.45 --repeats 3 --json " + flags);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  j["run"].erase("wall_s");  // the only number that may differ between runs
  return j;
}

TEST(CollideCli, ParallelRepeatsGiveTheNumbersOfSerialRepeats) {
  const auto serial = collide_json("--jobs 1");
  const auto parallel = collide_json("--jobs 3");
  EXPECT_EQ(serial.dump(), parallel.dump());
  // The repeats are distinct collisions (their seeds differ), not one run copied three times.
  EXPECT_GT(serial["post"]["grain1"]["v"]["sd"][0].get<double>(), 0.0);
}

TEST(CollideCli, JobsBelowOneExitTwo) {
  const auto r = run_cordem("collide --angle 60 --velocity 0.9 --cor 0.45 --jobs 0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--jobs"), std::string::npos) << r.err;
}

TEST(CollideCli, QuietPrintsNothingOnStderr) {
  const auto r = run_cordem("collide --angle 60 --velocity 0.9 --cor 0.45 --quiet");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.err, "");
}

}  // namespace
}  // namespace cordem::testing
