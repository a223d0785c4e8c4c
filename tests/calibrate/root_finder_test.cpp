// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The robust bracketing solver: convergence, expansion, the stopping rule and plain failure reports.
#include "calibrate/root_finder.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace cordem::calibrate {
namespace {

// g(e) = F(e) - e for a deterministic F, with a fixed standard error attached.
NoisyFunction counted(std::function<double(double)> g, double se, int& calls) {
  return [g, se, &calls](const std::vector<double>& inputs) {
    std::vector<NoisyValue> out;
    for (double e : inputs) {
      ++calls;
      out.push_back({g(e), se});
    }
    return out;
  };
}

TEST(RobustRootFinder, FindsTheFixedPointOfACurvedModelToTolerance) {
  int calls = 0;
  // The paper's quadratic: fixed point 0.47382 in [0.3285, 0.5475].
  auto g = counted([](double e) { return 11.41 * e * e - 12.0 * e + 3.598 - e; }, 0.0, calls);
  RobustOptions o;
  const RobustResult r = find_fixed_point({0.3285, 0.5475}, g, o);
  ASSERT_EQ(r.status, CalibrationStatus::ok) << r.message;
  EXPECT_NEAR(r.value, (13.0 - std::sqrt(169.0 - 4 * 11.41 * 3.598)) / (2 * 11.41), 2e-4);
  EXPECT_LE(r.bracket.width(), o.tolerance);
  EXPECT_LE(calls, 8);  // bisection would need 2 + 8 to reach the tolerance
  EXPECT_EQ(static_cast<int>(r.steps.size()), calls);
}

TEST(RobustRootFinder, ExpandsTowardARootOutsideTheStartRange) {
  int calls = 0;
  auto g = counted([](double e) { return 0.5 * (0.8 - e); }, 0.0, calls);
  const RobustResult r = find_fixed_point({0.2, 0.3}, g, RobustOptions{});
  ASSERT_EQ(r.status, CalibrationStatus::ok) << r.message;
  EXPECT_NEAR(r.value, 0.8, 1e-3);
  bool expanded = false;
  for (const auto& s : r.steps) expanded = expanded || s.stage == "expand";
  EXPECT_TRUE(expanded);
}

TEST(RobustRootFinder, ExpansionDoesNotJumpOverAPairOfRoots) {
  int calls = 0;
  // The paper's quadratic from the 40 deg start range [0.228, 0.380]: roots 0.474 and 0.666.
  auto g = counted([](double e) { return 11.41 * e * e - 13.0 * e + 3.598; }, 0.0, calls);
  const RobustResult r = find_fixed_point({0.228, 0.380}, g, RobustOptions{});
  ASSERT_EQ(r.status, CalibrationStatus::ok) << r.message;
  EXPECT_NEAR(r.value, 0.4738, 1e-3);
}

TEST(RobustRootFinder, ReportsNoFixedPointWhenTheSignNeverChanges) {
  int calls = 0;
  auto g = counted([](double e) { return 1.0 - 0.5 * e; }, 0.001, calls);  // F = 1 + 0.5 e - e... > 0 on (0, 1]
  const RobustResult r = find_fixed_point({0.3, 0.5}, g, RobustOptions{});
  EXPECT_EQ(r.status, CalibrationStatus::no_fixed_point);
  EXPECT_TRUE(std::isnan(r.value));
  EXPECT_NE(r.message.find("positive at every evaluated input from 0.3000 to 1.0000"), std::string::npos) << r.message;
  EXPECT_DOUBLE_EQ(r.steps.back().input, 1.0);  // it searched up to the limit
}

TEST(RobustRootFinder, ReportsNotIdentifiableWhenGIsWithinNoiseAtBothEnds) {
  int calls = 0;
  auto identity = counted([](double) { return 0.0; }, 0.0, calls);
  EXPECT_EQ(find_fixed_point({0.3, 0.5}, identity, RobustOptions{}).status, CalibrationStatus::not_identifiable);
  auto noisy = counted([](double e) { return 0.004 * (e - 0.41); }, 0.01, calls);
  const RobustResult r = find_fixed_point({0.3, 0.5}, noisy, RobustOptions{});
  EXPECT_EQ(r.status, CalibrationStatus::not_identifiable);
  EXPECT_NE(r.message.find("within the noise"), std::string::npos) << r.message;
}

TEST(RobustRootFinder, StopsEarlyWhenTheBracketIsBelowTheRootsNoise) {
  int quiet_calls = 0, noisy_calls = 0;
  auto quiet = counted([](double e) { return 0.6 * (0.47 - e) + 0.3 * std::sin(20 * e); }, 0.0, quiet_calls);
  auto noisy = counted([](double e) { return 0.6 * (0.47 - e) + 0.3 * std::sin(20 * e); }, 0.02, noisy_calls);
  RobustOptions o;
  o.tolerance = 1e-6;
  const RobustResult a = find_fixed_point({0.3285, 0.5475}, quiet, o);
  const RobustResult b = find_fixed_point({0.3285, 0.5475}, noisy, o);
  ASSERT_EQ(a.status, CalibrationStatus::ok) << a.message;
  ASSERT_EQ(b.status, CalibrationStatus::ok) << b.message;
  EXPECT_LT(noisy_calls, quiet_calls);
  EXPECT_NE(b.message.find("standard error"), std::string::npos) << b.message;
  // The root, independently: g is continuous and changes sign on the start bracket; 200 bisections reach the
  // last bit. g'(e) = -0.6 + 6 cos(20 e).
  const auto g = [](double e) { return 0.6 * (0.47 - e) + 0.3 * std::sin(20 * e); };
  double lo = 0.3285, hi = 0.5475;
  ASSERT_LT(g(lo) * g(hi), 0.0);  // one root inside: g rises to e = 0.39, then falls through zero once
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) > 0) == (g(lo) > 0) ? lo = mid : hi = mid;
  }
  const double root = 0.5 * (lo + hi), slope = -0.6 + 6 * std::cos(20 * root);
  // Without noise the bracket closes to the tolerance around the root.
  EXPECT_NEAR(a.value, root, o.tolerance);
  // With it, the solver stops once half the bracket is below noise_fraction of the root's standard error
  // SE / |slope| (root_finder.hpp), and both the root and the value lie inside that bracket, so they differ by
  // less than its width, 2 noise_fraction SE / |slope|. The slope the solver uses is a secant across the
  // bracket, within max|g''| = 120 times its width (< 0.0015) of g'(root) = -6.6, i.e. within 3 %: a factor
  // 1.1 covers it.
  EXPECT_TRUE(b.bracket.contains(root)) << root;
  EXPECT_NEAR(b.value, root, 1.1 * 2 * o.noise_fraction * 0.02 / std::abs(slope));
}

TEST(RobustRootFinder, ReportsNotConvergedWhenTheBudgetRunsOut) {
  int calls = 0;
  auto g = counted([](double e) { return std::cbrt(0.47 - e); }, 0.0, calls);  // infinite slope at the root
  RobustOptions o;
  o.tolerance = 1e-12;
  o.max_evaluations = 6;
  const RobustResult r = find_fixed_point({0.3, 0.6}, g, o);
  EXPECT_EQ(r.status, CalibrationStatus::not_converged);
  EXPECT_EQ(calls, 6);
  EXPECT_TRUE(r.bracket.contains(0.47));
  EXPECT_TRUE(r.bracket.contains(r.value));
}

TEST(RobustRootFinder, NeverLeavesTheBracketOnANonSmoothFunction) {
  int calls = 0;
  // A staircase with a jump through zero at 0.45: no root, but a sign change the bracket keeps.
  auto g = counted([](double e) { return e < 0.45 ? 0.05 : -0.05; }, 0.0, calls);
  const RobustResult r = find_fixed_point({0.3, 0.6}, g, RobustOptions{});
  EXPECT_EQ(r.status, CalibrationStatus::ok);
  EXPECT_NEAR(r.value, 0.45, 1e-3);
}

}  // namespace
}  // namespace cordem::calibrate
