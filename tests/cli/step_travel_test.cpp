// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// `cordem simulate` refuses a body that travels more than 1 % of its smallest sphere radius in one step (exit 2,
// the key and the limit named); the limit is recomputed here from the example's numbers.
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <string>

namespace cordem::testing {
namespace {

std::string example() { return (source_dir() / "examples" / "two_clumps.toml").string(); }

// examples/two_clumps.toml: maize (rho 1164, nu 0.4, G 1.37e8), the triplet's smallest sphere 1.9 mm, its sphere
// centres at most |(1.5, 2.4, 0) mm - centre of mass| from it, time_step_fraction 0.05 of the Rayleigh step.
constexpr double kSmallestRadius = 1.9e-3;
double time_step() {
  const double rayleigh = std::numbers::pi * kSmallestRadius * std::sqrt(1164.0 / 1.37e8) / (0.1631 * 0.4 + 0.8766);
  return 0.05 * rayleigh;
}
double travel_limit() { return 0.01 * kSmallestRadius; }

CommandResult simulate(const std::string& name, const std::string& sets) {
  const auto out = scratch_dir("step_travel_" + name);
  return run_cordem("simulate " + example() + " --out " + (out / "run").string() +
                    " --quiet --set simulation.duration=2e-5 --set output.vtk=false " + sets);
}

TEST(StepTravel, AFastBodyFromSetIsRefusedNamingTheKeyAndTheLimit) {
  // Without its spin, body 0's sphere centres travel by its translation alone.
  const CommandResult r = simulate("fast", "--set 'bodies.0.angular_velocity=[0,0,0]' --set 'bodies.0.velocity=[-5e9,0,0]'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("--set: bodies.0.velocity: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("1 %"), std::string::npos) << r.err;
  // The limit in metres (1 % of 1.9 mm), and the speed it allows at this step.
  EXPECT_NE(r.err.find("limit of 1.9e-05 m"), std::string::npos) << r.err;
  const double allowed = travel_limit() / time_step();
  const auto at = r.err.find(" m/s at this step");
  ASSERT_NE(at, std::string::npos) << r.err;
  const auto open = r.err.rfind('(', at);
  EXPECT_NEAR(std::stod(r.err.substr(open + 1, at - open - 1)), allowed, 1e-4 * allowed) << r.err;
}

TEST(StepTravel, TheLimitSeparatesARunFromARefusal) {
  const double allowed = travel_limit() / time_step();
  const auto velocity = [](double v) { return "--set 'bodies.1.velocity=[" + std::to_string(-v) + ",0,0]'"; };
  const CommandResult below = simulate("below", velocity(0.98 * allowed));
  EXPECT_EQ(below.exit_code, 0) << below.err;
  const CommandResult above = simulate("above", velocity(1.02 * allowed));
  EXPECT_EQ(above.exit_code, 2) << above.err;
  EXPECT_NE(above.err.find("bodies.1.velocity"), std::string::npos) << above.err;
}

TEST(StepTravel, AFastSpinIsRefusedNamingTheAngularVelocity) {
  // 1e6 rad/s turns the outermost sphere centre (a few mm out) by millimetres per step.
  const CommandResult r = simulate("spin", "--set 'bodies.0.angular_velocity=[0,1e6,0]'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("bodies.0.angular_velocity"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("rad/s at this step"), std::string::npos) << r.err;
}

TEST(StepTravel, AFastBodyInTheFileIsRefusedWithItsLine) {
  const auto dir = scratch_dir("step_travel_file");
  std::ifstream in(example());
  std::ofstream scene(dir / "fast.toml");
  std::string line;
  int number = 0, velocity_line = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line == "velocity = [-0.5, 0.0, 0.0]") {
      line = "velocity = [-500.0, 0.0, 0.0]";
      velocity_line = number;
    }
    scene << line << "\n";
  }
  scene.close();
  ASSERT_GT(velocity_line, 0) << "the example's second body no longer has velocity = [-0.5, 0.0, 0.0]";
  const CommandResult r =
      run_cordem("simulate " + (dir / "fast.toml").string() + " --out " + (dir / "run").string() + " --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("fast.toml:" + std::to_string(velocity_line) + ": bodies.1.velocity"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace cordem::testing
