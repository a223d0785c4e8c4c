// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The portable random numbers: SplitMix64 against its published outputs, and both normal streams against the
// moments of a standard normal.
#include "core/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace cordem {
namespace {

TEST(Random, SplitMix64GivesThePublishedSequence) {
  // The first outputs of Vigna's reference splitmix64.c seeded with 0.
  Rng rng(0);
  EXPECT_EQ(rng.next(), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(rng.next(), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(rng.next(), 0x06c45d188009454fULL);
}

// Mean, variance and the share within one standard deviation of n deviates, each within 5 of its standard errors
// (1/sqrt(n), sqrt(2/n) and sqrt(p (1 - p) / n) with p = erf(1/sqrt 2)): a correct generator fails this about
// once in a million runs, a wrong scale or offset of a few percent always.
template <class Draw>
void expect_standard_normal(Draw draw) {
  const int n = 200000;
  double sum = 0, sum2 = 0;
  int inside = 0;
  for (int i = 0; i < n; ++i) {
    const double x = draw();
    ASSERT_TRUE(std::isfinite(x));
    sum += x;
    sum2 += x * x;
    inside += std::abs(x) < 1.0;
  }
  const double mean = sum / n, variance = sum2 / n - mean * mean;
  const double p = std::erf(1.0 / std::sqrt(2.0));
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(variance, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(static_cast<double>(inside) / n, p, 5.0 * std::sqrt(p * (1 - p) / n));
}

TEST(Random, RngNormalIsStandardNormal) {
  Rng rng(20200101);
  expect_standard_normal([&] { return rng.normal(); });
}

TEST(Random, NormalDeviatesAreStandardNormal) {
  NormalDeviates noise(3);
  expect_standard_normal([&] { return noise.next(); });
}

TEST(Random, NormalDeviatesAreBoxMullerOnTheMersenneTwister) {
  // The collision test's perturbed results depend on this exact stream: two mt19937_64 outputs (a sequence the
  // standard fixes) per deviate, the first shifted by half a unit so its log is finite.
  NormalDeviates noise(7);
  std::mt19937_64 engine(7);
  for (int i = 0; i < 100; ++i) {
    const double u1 = (static_cast<double>(engine() >> 11) + 0.5) / 9007199254740992.0;
    const double u2 = static_cast<double>(engine() >> 11) / 9007199254740992.0;
    EXPECT_EQ(noise.next(), std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2)) << i;
  }
}

}  // namespace
}  // namespace cordem
