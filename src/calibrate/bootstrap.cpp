// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Seeded, deterministic bootstrap over repeats for both calibration methods.
#include "calibrate/bootstrap.hpp"

#include "calibrate/quadratic_fit.hpp"
#include "core/random.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cordem::calibrate {

namespace {

// Mean over the drawn repeats that have a value (the campaign's valid-repeat rule); NaN if none has.
double resampled_mean(const std::vector<double>& values, const std::vector<int>& idx) {
  double sum = 0.0;
  int valid = 0;
  for (int i : idx) {
    const double v = values[static_cast<std::size_t>(i)];
    if (!std::isfinite(v)) continue;
    sum += v;
    ++valid;
  }
  return valid > 0 ? sum / static_cast<double>(valid) : std::numeric_limits<double>::quiet_NaN();
}

double quantile_sorted(const std::vector<double>& sorted, double p) {
  const double h = (static_cast<double>(sorted.size()) - 1.0) * p;
  const auto i = static_cast<std::size_t>(std::floor(h));
  if (i + 1 >= sorted.size()) return sorted.back();
  return sorted[i] + (h - static_cast<double>(i)) * (sorted[i + 1] - sorted[i]);
}

bool usable(const std::vector<RepeatedPoint>& points, double estimate) {
  if (!std::isfinite(estimate) || points.empty()) return false;
  for (const auto& p : points)
    if (p.values.size() < 2 || p.values.size() != points.front().values.size()) return false;
  return true;
}

}  // namespace

std::vector<std::vector<int>> draw_resamples(int repeats, int count, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<std::vector<int>> out(static_cast<std::size_t>(count), std::vector<int>(static_cast<std::size_t>(repeats)));
  for (auto& sample : out)
    for (int& i : sample) i = static_cast<int>(rng.below(static_cast<std::uint64_t>(repeats)));
  return out;
}

BootstrapInterval percentile_interval(std::vector<double> values, int resamples, int failed, double level) {
  BootstrapInterval ci;
  ci.resamples = resamples;
  ci.failed = failed;
  if (values.empty()) return ci;
  std::sort(values.begin(), values.end());
  ci.low = quantile_sorted(values, 0.5 * (1.0 - level));
  ci.high = quantile_sorted(values, 1.0 - 0.5 * (1.0 - level));
  return ci;
}

BootstrapInterval bootstrap_sweep(const std::vector<RepeatedPoint>& sweep, double estimate, int count,
                                  std::uint64_t seed, double level) {
  if (!usable(sweep, estimate) || count <= 0) return {};
  const int repeats = static_cast<int>(sweep.front().values.size());
  std::vector<double> x, y, roots_found;
  int failed = 0;
  for (const auto& idx : draw_resamples(repeats, count, seed)) {
    // An input whose drawn repeats all lack a value leaves this resample's fit, as in the estimate's.
    x.clear();
    y.clear();
    for (const auto& p : sweep) {
      const double m = resampled_mean(p.values, idx);
      if (!std::isfinite(m)) continue;
      x.push_back(p.input);
      y.push_back(m);
    }
    try {
      const auto roots = quadratic_fixed_points(fit_quadratic(x, y).k);
      if (roots.empty()) {
        ++failed;
        continue;
      }
      double best = roots.front();
      for (double r : roots)
        if (std::abs(r - estimate) < std::abs(best - estimate)) best = r;
      roots_found.push_back(best);
    } catch (const std::domain_error&) {
      ++failed;
    } catch (const std::invalid_argument&) {
      ++failed;  // fewer than 3 inputs with a value in this resample
    }
  }
  return percentile_interval(std::move(roots_found), count, failed, level);
}

BootstrapInterval bootstrap_points(const std::vector<RepeatedPoint>& points, double estimate, int count,
                                   std::uint64_t seed, double level) {
  if (!usable(points, estimate) || count <= 0) return {};
  std::vector<RepeatedPoint> sorted = points;
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.input < b.input; });
  const int repeats = static_cast<int>(sorted.front().values.size());
  std::vector<double> g, e, roots_found;
  int failed = 0;
  for (const auto& idx : draw_resamples(repeats, count, seed)) {
    // Inputs whose drawn repeats all lack a value drop out; the sign changes are read across the rest.
    g.clear();
    e.clear();
    for (const auto& p : sorted) {
      const double m = resampled_mean(p.values, idx);
      if (!std::isfinite(m)) continue;
      g.push_back(m - p.input);
      e.push_back(p.input);
    }
    double best = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t j = 0; j + 1 < g.size(); ++j) {
      const double e0 = e[j], e1 = e[j + 1];
      double root;
      if (g[j] == 0.0)
        root = e0;
      else if ((g[j] > 0) != (g[j + 1] > 0) && g[j + 1] != 0.0)
        root = e0 - g[j] * (e1 - e0) / (g[j + 1] - g[j]);
      else
        continue;
      if (!std::isfinite(best) || std::abs(root - estimate) < std::abs(best - estimate)) best = root;
    }
    if (!g.empty() && g.back() == 0.0 &&
        (!std::isfinite(best) || std::abs(e.back() - estimate) < std::abs(best - estimate)))
      best = e.back();
    if (std::isfinite(best))
      roots_found.push_back(best);
    else
      ++failed;
  }
  return percentile_interval(std::move(roots_found), count, failed, level);
}

}  // namespace cordem::calibrate
