// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Golden-section points and range update exactly as the paper states them.
#include "calibrate/golden_section.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cordem::calibrate {

Interval initial_range(double kinematic_cor) {
  return Interval{0.75 * kinematic_cor, std::min(1.0, 1.25 * kinematic_cor)};
}

GoldenPoints golden_points(Interval range, double phi) {
  const double step = phi * (range.high - range.low);
  return GoldenPoints{range.high - step, range.low + step};
}

Interval golden_next(Interval range, GoldenPoints points, double f_a, double f_b) {
  // The paper re-simulates both points in every iteration (its Table 3 lists F(0.463) and
  // F(0.464) separately); cordem does the same rather than reusing the old interior point,
  // which with phi = 0.618 is close to, but not exactly, the new one.
  const auto distance = [](double f, double e) {
    return std::isnan(f) ? std::numeric_limits<double>::infinity() : std::abs(f - e);
  };
  if (distance(f_a, points.a) > distance(f_b, points.b)) return Interval{points.a, range.high};
  return Interval{range.low, points.b};
}

}  // namespace cordem::calibrate
