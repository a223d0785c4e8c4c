// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The paper's golden-section step on the input COR (Wang et al. 2020, Section 4.2; METHOD.md section 5).
#pragma once

namespace cordem::calibrate {

/// The paper's golden ratio, as printed (0.618, not (sqrt 5 - 1)/2).
inline constexpr double kPaperGoldenRatio = 0.618;

/// A closed interval of input CORs [low, high].
struct Interval {
  double low = 0.0;
  double high = 0.0;
  double width() const { return high - low; }
  bool contains(double e) const { return e >= low && e <= high; }
};

/// The two interior points of one golden-section iteration.
struct GoldenPoints {
  double a = 0.0;  ///< B - phi (B - A), the lower point
  double b = 0.0;  ///< A + phi (B - A), the upper point
};

/// The paper's initial range [0.75 e_K, 1.25 e_K], clipped to (0, 1] (a COR above 1 is not physical).
Interval initial_range(double kinematic_cor);

/// a = B - phi (B - A), b = A + phi (B - A).
GoldenPoints golden_points(Interval range, double phi = kPaperGoldenRatio);

/// The paper's rule: the goal is the input whose F is closest to itself, so
/// if |F(a) - a| > |F(b) - b| the new range is [a, B], else [A, b] (a tie keeps [A, b]).
/// An F that is NaN (no valid repeat) counts as the farther one: a point without a value cannot
/// be the one closest to itself (both NaN: a tie).
Interval golden_next(Interval range, GoldenPoints points, double f_a, double f_b);

}  // namespace cordem::calibrate
