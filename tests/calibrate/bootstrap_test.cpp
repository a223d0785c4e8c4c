// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Bootstrap over repeats: deterministic resampling and intervals that reflect the repeat noise.
#include "calibrate/bootstrap.hpp"
#include "calibrate/random.hpp"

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

TEST(Bootstrap, IntervalScalesWithTheRepeatNoise) {
  // Root of the mean: e* = fixed + mean(offset) / (1 - slope); its spread ~ sd / sqrt(R) / 0.7.
  for (bool sweep : {true, false}) {
    const auto quiet = affine_points(0.47, 0.3, 0.002, 10, 7, 6);
    const auto loud = affine_points(0.47, 0.3, 0.02, 10, 7, 6);
    auto ci = [&](const std::vector<RepeatedPoint>& p, double est) {
      return sweep ? bootstrap_sweep(p, est, 500, 11) : bootstrap_points(p, est, 500, 11);
    };
    const auto q = ci(quiet, 0.47), l = ci(loud, 0.47);
    EXPECT_EQ(q.failed, 0);
    EXPECT_EQ(q.resamples, 500);
    EXPECT_GT(l.high - l.low, 5.0 * (q.high - q.low));
    const double expected_width = 2 * 1.96 * 0.02 / std::sqrt(10.0) / 0.7;
    EXPECT_NEAR(l.high - l.low, expected_width, 0.6 * expected_width);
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
