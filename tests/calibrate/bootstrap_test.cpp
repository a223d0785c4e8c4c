// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Bootstrap over repeats: deterministic resampling and intervals that reflect the repeat noise.
#include "calibrate/bootstrap.hpp"
#include "core/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace cordem::calibrate {
namespace {

// Points e_j with repeat values F_r(e_j) = fixed + slope (e_j - fixed) + sd z_r (one offset per
// repeat, the same at every input: common random numbers).
std::vector<RepeatedPoint> affine_points(double fixed, double slope, double sd, int repeats, std::uint64_t seed,
                                         int count) {
  Rng rng(seed);
  std::vector<double> offset;
  for (int r = 0; r < repeats; ++r) offset.push_back(sd * rng.normal());
  std::vector<RepeatedPoint> out;
  for (int j = 0; j < count; ++j) {
    RepeatedPoint p;
    p.input = 0.40 + 0.14 * j / (count - 1);
    for (int r = 0; r < repeats; ++r) p.values.push_back(fixed + slope * (p.input - fixed) + offset[static_cast<std::size_t>(r)]);
    out.push_back(p);
  }
  return out;
}

TEST(Bootstrap, ResamplesAreSeededAndInRange) {
  const auto a = draw_resamples(5, 100, 42), b = draw_resamples(5, 100, 42), c = draw_resamples(5, 100, 43);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  for (const auto& s : a)
    for (int i : s) EXPECT_TRUE(i >= 0 && i < 5);
}

TEST(Bootstrap, PercentileIntervalUsesType7Quantiles) {
  std::vector<double> v;
  for (int i = 0; i <= 100; ++i) v.push_back(i);
  const auto ci = percentile_interval(v, 101, 0, 0.9);
  EXPECT_DOUBLE_EQ(ci.low, 5.0);
  EXPECT_DOUBLE_EQ(ci.high, 95.0);
}

// The offsets affine_points gives its repeats (the same draws from the same seed).
std::vector<double> repeat_offsets(double sd, int repeats, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> offset;
  for (int r = 0; r < repeats; ++r) offset.push_back(sd * rng.normal());
  return offset;
}

TEST(Bootstrap, IntervalIsThePercentileIntervalOfTheResampledRootsComputedInClosedForm) {
  // For F_r(e) = fixed + slope (e - fixed) + z_r, the resampled mean is affine too, so its fixed point is exact:
  // e*_b = fixed + mean_{i in b}(z_i) / (1 - slope). Both methods fit the resampled means exactly (a quadratic
  // or a line through affine data), so each resample's root must equal e*_b up to the rounding of the fit:
  // the normal equations of a quadratic on inputs in [0.40, 0.54] have a condition number near 1e6, which
  // turns 1e-16 relative rounding into about 1e-10 in the root; 1e-9 leaves a margin of 10.
  constexpr double fixed = 0.47, slope = 0.3, sd = 0.02;
  constexpr int repeats = 10, resamples = 500;
  constexpr std::uint64_t seed = 11;
  const auto points = affine_points(fixed, slope, sd, repeats, 7, 6);
  const auto offset = repeat_offsets(sd, repeats, 7);
  std::vector<double> roots;
  for (const auto& idx : draw_resamples(repeats, resamples, seed)) {
    double sum = 0;
    for (int i : idx) sum += offset[static_cast<std::size_t>(i)];
    roots.push_back(fixed + sum / static_cast<double>(idx.size()) / (1 - slope));
  }
  const BootstrapInterval expected = percentile_interval(roots, resamples, 0, 0.95);
  for (bool sweep : {true, false}) {
    const auto ci = sweep ? bootstrap_sweep(points, fixed, resamples, seed) : bootstrap_points(points, fixed, resamples, seed);
    EXPECT_EQ(ci.failed, 0);
    EXPECT_EQ(ci.resamples, resamples);
    EXPECT_NEAR(ci.low, expected.low, 1e-9) << sweep;
    EXPECT_NEAR(ci.high, expected.high, 1e-9) << sweep;
  }
}

TEST(Bootstrap, IntervalScalesWithTheRepeatNoise) {
  // The offsets scale with sd and everything else is affine in them, so the interval about the fixed point
  // scales exactly: sd 0.02 gives ten times the interval of sd 0.002 (same seeds), up to rounding (as above).
  for (bool sweep : {true, false}) {
    const auto quiet = affine_points(0.47, 0.3, 0.002, 10, 7, 6);
    const auto loud = affine_points(0.47, 0.3, 0.02, 10, 7, 6);
    auto ci = [&](const std::vector<RepeatedPoint>& p, double est) {
      return sweep ? bootstrap_sweep(p, est, 500, 11) : bootstrap_points(p, est, 500, 11);
    };
    const auto q = ci(quiet, 0.47), l = ci(loud, 0.47);
    EXPECT_EQ(q.failed, 0);
    EXPECT_EQ(q.resamples, 500);
    EXPECT_NEAR(l.low - 0.47, 10.0 * (q.low - 0.47), 1e-8) << sweep;
    EXPECT_NEAR(l.high - 0.47, 10.0 * (q.high - 0.47), 1e-8) << sweep;
    EXPECT_EQ(ci(loud, 0.47).low, l.low);  // deterministic
  }
}

TEST(Bootstrap, RepeatsWithoutAValueAreLeftOutOfEachResampledMean) {
  // Repeat 3 blanked at every input: a resample fails only if it draws repeat 3 alone ((1/8)^8), the others give
  // the interval of the valid repeats instead of NaN.
  for (bool sweep : {true, false}) {
    auto points = affine_points(0.47, 0.3, 0.01, 8, 5, 6);
    for (auto& p : points) p.values[3] = std::numeric_limits<double>::quiet_NaN();
    const auto ci = sweep ? bootstrap_sweep(points, 0.47, 400, 3) : bootstrap_points(points, 0.47, 400, 3);
    EXPECT_TRUE(std::isfinite(ci.low) && std::isfinite(ci.high));
    EXPECT_LT(ci.low, ci.high);
    EXPECT_EQ(ci.failed, 0);
    // Half the inputs without any valid repeat: they drop out of every resample, the rest still brackets.
    for (std::size_t j = 0; j < points.size(); j += 2)
      for (double& v : points[j].values) v = std::numeric_limits<double>::quiet_NaN();
    const auto half = sweep ? bootstrap_sweep(points, 0.47, 400, 3) : bootstrap_points(points, 0.47, 400, 3);
    EXPECT_TRUE(std::isfinite(half.low)) << sweep;
  }
}

TEST(Bootstrap, NeedsTwoRepeatsAndAnEstimate) {
  const auto one = affine_points(0.47, 0.3, 0.01, 1, 7, 5);
  EXPECT_TRUE(std::isnan(bootstrap_points(one, 0.47, 100, 1).low));
  const auto two = affine_points(0.47, 0.3, 0.01, 2, 7, 5);
  EXPECT_TRUE(std::isnan(bootstrap_sweep(two, std::nan(""), 100, 1).low));
}

}  // namespace
}  // namespace cordem::calibrate
