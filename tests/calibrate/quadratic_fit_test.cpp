// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The single-factor step: least squares with standard errors, and the roots of fit(e) = e.
#include "calibrate/quadratic_fit.hpp"
#include "core/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace cordem::calibrate {
namespace {

QuadraticFit given(double k2, double k1, double k0) {
  QuadraticFit f;
  f.k = {k0, k1, k2};
  return f;
}

TEST(QuadraticFit, PapersFitGivesFixedPoint0474) {
  // Wang et al. 2020, Section 4.2.1: 11.41 e^2 - 12 e + 3.598 in [0.443, 0.4956].
  const FixedPointReport r = fixed_points_in_range(given(11.41, -12.0, 3.598), {0.443, 0.4956});
  ASSERT_EQ(r.status, CalibrationStatus::ok) << r.message;
  EXPECT_NEAR(r.value, 0.474, 5e-4);
  ASSERT_EQ(r.roots.size(), 2u);  // the second root, 0.666, lies outside the range and is listed
  EXPECT_NEAR(r.roots[1], 0.6656, 1e-3);
  EXPECT_EQ(r.roots_in_range.size(), 1u);
}

TEST(QuadraticFit, RecoversKnownCoefficientsWithinTheirStandardErrors) {
  const std::array<double, 3> truth = {3.598, -12.0, 11.41};
  Rng rng(2020);
  std::vector<double> x, y;
  for (int i = 0; i <= 40; ++i) {
    const double e = 0.40 + 0.15 * i / 40.0;
    x.push_back(e);
    y.push_back(truth[0] + truth[1] * e + truth[2] * e * e + 0.004 * rng.normal());
  }
  const QuadraticFit fit = fit_quadratic(x, y);
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    EXPECT_GT(fit.standard_error[k], 0.0);
    EXPECT_LE(std::abs(fit.k[k] - truth[k]), 2.0 * fit.standard_error[k]) << "k" << i;
  }
  // r^2 and the residual SD from the residual sum of squares, computed here independently: the least-squares
  // quadratic through (x, y) in long double by Gram-Schmidt on 1, e, e^2 (no normal equations).
  const std::size_t n = x.size();
  std::vector<std::vector<long double>> basis;
  for (int power = 0; power < 3; ++power) {
    std::vector<long double> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = std::pow(static_cast<long double>(x[i]), power);
    for (const auto& u : basis) {
      long double dot = 0;
      for (std::size_t i = 0; i < n; ++i) dot += u[i] * v[i];
      for (std::size_t i = 0; i < n; ++i) v[i] -= dot * u[i];
    }
    long double norm = 0;
    for (long double c : v) norm += c * c;
    for (long double& c : v) c /= std::sqrt(norm);
    basis.push_back(v);
  }
  std::vector<long double> residual(y.begin(), y.end());
  for (const auto& u : basis) {
    long double dot = 0;
    for (std::size_t i = 0; i < n; ++i) dot += u[i] * residual[i];
    for (std::size_t i = 0; i < n; ++i) residual[i] -= dot * u[i];
  }
  long double ss_res = 0, mean = 0, ss_tot = 0;
  for (long double r : residual) ss_res += r * r;
  for (double v : y) mean += v;
  mean /= static_cast<long double>(n);
  for (double v : y) ss_tot += (v - mean) * (v - mean);
  // The fit is on double data with a condition number near 1e6: 1e-9 relative is far above its rounding.
  EXPECT_NEAR(fit.r_squared, static_cast<double>(1 - ss_res / ss_tot), 1e-9);
  const double dof = static_cast<double>(n) - 3;
  EXPECT_NEAR(fit.residual_sd, static_cast<double>(std::sqrt(ss_res / dof)), 1e-9 * 0.004);
  // And against the noise put in: SS_res / sigma^2 is chi-square with 38 degrees of freedom, whose 0.1 % and
  // 99.9 % quantiles (Wilson-Hilferty: k (1 - 2/(9k) +- z sqrt(2/(9k)))^3, z = 3.09) bound residual_sd / sigma.
  const auto chi2_quantile = [dof](double z) {
    const double a = 2.0 / (9.0 * dof);
    return dof * std::pow(1 - a + z * std::sqrt(a), 3);
  };
  EXPECT_GT(fit.residual_sd, 0.004 * std::sqrt(chi2_quantile(-3.09) / dof));
  EXPECT_LT(fit.residual_sd, 0.004 * std::sqrt(chi2_quantile(3.09) / dof));
}

TEST(QuadraticFit, StandardErrorsHaveNominalCoverage) {
  // Over many noisy data sets, |k - truth| <= 1 SE should hold about 68% of the time (t with
  // 8 dof: 65%); a wrong covariance formula would miss this by far.
  const std::array<double, 3> truth = {3.598, -12.0, 11.41};
  int inside = 0, total = 0;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    Rng rng(seed);
    std::vector<double> x, y;
    for (int i = 0; i < 11; ++i) {
      const double e = 0.443 + 0.0526 * i / 10.0;
      x.push_back(e);
      y.push_back(truth[0] + truth[1] * e + truth[2] * e * e + 0.01 * rng.normal());
    }
    const QuadraticFit fit = fit_quadratic(x, y);
    for (std::size_t k = 0; k < 3; ++k, ++total)
      if (std::abs(fit.k[k] - truth[k]) <= fit.standard_error[k]) ++inside;
  }
  const double coverage = static_cast<double>(inside) / total;
  EXPECT_GT(coverage, 0.59);
  EXPECT_LT(coverage, 0.71);
}

TEST(QuadraticFit, ExactDataHasUnitRSquaredAndThreePointsHaveNoStandardErrors) {
  const std::vector<double> x = {0.3, 0.4, 0.5, 0.6};
  std::vector<double> y;
  for (double e : x) y.push_back(2.0 * e * e - e + 0.5);
  const QuadraticFit fit = fit_quadratic(x, y);
  EXPECT_NEAR(fit.k[2], 2.0, 1e-9);
  EXPECT_NEAR(fit.r_squared, 1.0, 1e-12);
  const QuadraticFit three = fit_quadratic(std::vector<double>{0.3, 0.4, 0.5}, std::vector<double>{1.0, 2.0, 1.5});
  EXPECT_TRUE(std::isnan(three.standard_error[0]));
  EXPECT_THROW(fit_quadratic(std::vector<double>{0.3, 0.3, 0.5}, std::vector<double>{1, 2, 3}), std::invalid_argument);
}

TEST(QuadraticFit, FixedPointsOfLinearAndRootlessEquations) {
  EXPECT_EQ(quadratic_fixed_points({0.2, 0.5, 0.0}), std::vector<double>{0.4});  // 0.2 + 0.5 e = e
  EXPECT_TRUE(quadratic_fixed_points({1.0, 1.0, 1.0}).empty());                   // e^2 + 1 = 0
  EXPECT_THROW(quadratic_fixed_points({0.0, 1.0, 0.0}), std::domain_error);       // identity
  const auto double_root = quadratic_fixed_points({0.25, 0.0, 1.0});              // (e - 0.5)^2 = 0
  ASSERT_EQ(double_root.size(), 1u);
  EXPECT_DOUBLE_EQ(double_root[0], 0.5);
}

TEST(QuadraticFit, IdentityIsReportedNotIdentifiable) {
  const std::vector<double> x = {0.3, 0.35, 0.4, 0.45, 0.5};
  const FixedPointReport r = fixed_points_in_range(fit_quadratic(x, x), {0.3, 0.5});
  EXPECT_EQ(r.status, CalibrationStatus::not_identifiable);
  EXPECT_TRUE(std::isnan(r.value));
  EXPECT_NE(r.message.find("every input"), std::string::npos) << r.message;
}

TEST(QuadraticFit, RepeatNoiseWidensTheIdentifiabilityBand) {
  // fit(e) - e = 0.002 everywhere: identifiable with no noise, not with a repeat SE of 0.002.
  const QuadraticFit f = given(0.0, 1.0, 0.002);
  EXPECT_EQ(fixed_points_in_range(f, {0.3, 0.5}).status, CalibrationStatus::no_fixed_point);
  EXPECT_EQ(fixed_points_in_range(f, {0.3, 0.5}, 0.002).status, CalibrationStatus::not_identifiable);
}

TEST(QuadraticFit, NoRootInRangeListsTheRootsOutside) {
  const FixedPointReport r = fixed_points_in_range(given(0.0, 0.5, 1.0), {0.3, 0.5});  // root at 2
  EXPECT_EQ(r.status, CalibrationStatus::no_fixed_point);
  ASSERT_EQ(r.roots.size(), 1u);
  EXPECT_DOUBLE_EQ(r.roots[0], 2.0);
  EXPECT_NE(r.message.find("2.0000"), std::string::npos) << r.message;
}

TEST(QuadraticFit, TwoRootsInRangeAreBothReportedAndNoneChosen) {
  // fit(e) - e = 30 (e - 0.42)(e - 0.46)
  const FixedPointReport r = fixed_points_in_range(given(30.0, 1.0 - 30.0 * 0.88, 30.0 * 0.42 * 0.46), {0.33, 0.55});
  EXPECT_EQ(r.status, CalibrationStatus::multiple_fixed_points);
  EXPECT_TRUE(std::isnan(r.value));
  ASSERT_EQ(r.roots_in_range.size(), 2u);
  EXPECT_NEAR(r.roots_in_range[0], 0.42, 1e-12);
  EXPECT_NEAR(r.roots_in_range[1], 0.46, 1e-12);
  EXPECT_NE(r.message.find("0.4200, 0.4600"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace cordem::calibrate
