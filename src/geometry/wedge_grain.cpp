// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Wedge grain generator: rows of overlapping spheres on the kernel's mid-plane (docs/grain.md).
//
// Algorithm. The kernel is the solid swept by a sphere whose centre covers a trapezoid in the
// mid-plane z = 0 and whose radius varies linearly along the height:
//   rows at x_j from x_a = T/2 to x_b = H - t/2 (end rows tangent to the end planes x = 0 and x = H),
//   radius r(x) from T/2 to t/2 (so the thickness is T at the lower shoulder, t at the upper one),
//   centres across the row from -c(x) to +c(x), c(x) from (W - T)/2 to (w - t)/2 (so the width,
//   2 (c + r), is W at the lower shoulder and w at the upper one).
// The outline is a truncated wedge with its edges and ends rounded by the spheres. The number of
// rows R makes the spacing along x about the same as across (R (R - 1) (c_a + c_b) / L + R = N with
// L = x_b - x_a); every row gets its two edge spheres, and the other N - 2R spheres go to the rows in
// proportion to their width (largest remainder, ties to the lower row), evenly spaced in the row.
// Everything is mirror-symmetric in y and z, so the principal axes are the x, y, z axes.
#include "geometry/wedge_grain.hpp"

#include "geometry/mass_properties.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

namespace cordem::geometry {

WedgeGrainDims default_wedge_grain_dims() {
  // docs/grain.md gives the sources; w is the one tuned to reach the paper's 265.5 mm^3.
  return WedgeGrainDims{12.0e-3, 8.4e-3, 4.4e-3, 4.8e-3, 3.8e-3};
}

std::vector<GrainInputProblem> validate_wedge_grain(const WedgeGrainDims& d, int spheres, double rmin) {
  std::vector<GrainInputProblem> out;
  auto mm = [](double v) { return fmt::format("{:.6g} mm", v * 1e3); };
  const std::pair<const char*, double> dims[] = {{"H", d.height},
                                                 {"W", d.lower_width},
                                                 {"w", d.upper_width},
                                                 {"T", d.lower_thickness},
                                                 {"t", d.upper_thickness}};
  bool all_positive = true;
  for (const auto& [name, value] : dims) {
    if (!std::isfinite(value) || !(value > 0)) {
      out.push_back({name, fmt::format("{} is not a positive length", std::isfinite(value) ? mm(value) : "value")});
      all_positive = false;
    }
  }
  if (!std::isfinite(rmin) || !(rmin > 0)) {
    out.push_back({"rmin", "the smallest sphere radius must be positive"});
    all_positive = false;
  }
  if (spheres < 4)
    out.push_back({"spheres", fmt::format("{} spheres: a wedge grain needs at least 4 (two rows of two)", spheres)});
  if (spheres > static_cast<int>(kMaxUnionSpheres))
    out.push_back({"spheres", fmt::format("{} spheres: at most {} (the exact mass properties cost ~n²)", spheres,
                                          kMaxUnionSpheres)});
  if (!all_positive) return out;
  if (d.upper_width > d.lower_width)
    out.push_back({"w", fmt::format("upper width w = {} exceeds lower width W = {} (the lower end is the broad one)",
                                    mm(d.upper_width), mm(d.lower_width))});
  if (d.upper_thickness > d.lower_thickness)
    out.push_back({"t", fmt::format("upper thickness t = {} exceeds lower thickness T = {}", mm(d.upper_thickness),
                                    mm(d.lower_thickness))});
  if (d.lower_width < d.lower_thickness)
    out.push_back({"W", fmt::format("lower width W = {} is less than lower thickness T = {}", mm(d.lower_width),
                                    mm(d.lower_thickness))});
  if (d.upper_width < d.upper_thickness)
    out.push_back({"w", fmt::format("upper width w = {} is less than upper thickness t = {}", mm(d.upper_width),
                                    mm(d.upper_thickness))});
  if (!(d.height > 0.5 * (d.lower_thickness + d.upper_thickness)))
    out.push_back({"H", fmt::format("height H = {} leaves no room between the end rows: it must exceed (T + t)/2 = {}",
                                    mm(d.height), mm(0.5 * (d.lower_thickness + d.upper_thickness)))});
  if (d.upper_thickness < 2 * rmin * (1 - 1e-12))
    out.push_back({"t", fmt::format("upper thickness t = {} is less than 2 rmin = {}: no sphere of radius >= rmin fits",
                                    mm(d.upper_thickness), mm(2 * rmin))});
  return out;
}

void wedge_grain_spheres(const WedgeGrainDims& d, int spheres, double rmin, std::vector<Vec3>& centers,
                         std::vector<double>& radii) {
  const auto problems = validate_wedge_grain(d, spheres, rmin);
  if (!problems.empty()) {
    std::string msg;
    for (const auto& p : problems) msg += (msg.empty() ? "" : "; ") + p.field + ": " + p.message;
    throw std::invalid_argument(msg);
  }
  const double x_a = 0.5 * d.lower_thickness;
  const double x_b = d.height - 0.5 * d.upper_thickness;
  const double length = x_b - x_a;
  const double c_a = 0.5 * (d.lower_width - d.lower_thickness);
  const double c_b = 0.5 * (d.upper_width - d.upper_thickness);

  // Rows: R (R - 1) (c_a + c_b) / L + R = N, rounded, with 2 <= R <= N / 2.
  const double k = (c_a + c_b) / length;
  const double n = spheres;
  const double rows_real = k > 0 ? (-(1 - k) + std::sqrt((1 - k) * (1 - k) + 4 * k * n)) / (2 * k) : n / 2;
  const int rows = std::clamp(static_cast<int>(std::lround(rows_real)), 2, spheres / 2);

  std::vector<double> row_x(static_cast<std::size_t>(rows));
  std::vector<double> row_c(static_cast<std::size_t>(rows));
  std::vector<double> row_r(static_cast<std::size_t>(rows));
  for (int j = 0; j < rows; ++j) {
    const double f = static_cast<double>(j) / (rows - 1);
    row_x[static_cast<std::size_t>(j)] = x_a + f * length;
    row_c[static_cast<std::size_t>(j)] = c_a + f * (c_b - c_a);
    row_r[static_cast<std::size_t>(j)] = 0.5 * (d.lower_thickness + f * (d.upper_thickness - d.lower_thickness));
  }

  // Two edge spheres per row; the rest in proportion to the row width, by largest remainder.
  std::vector<int> count(static_cast<std::size_t>(rows), 2);
  const int extra = spheres - 2 * rows;
  const double width_sum = std::accumulate(row_c.begin(), row_c.end(), 0.0);
  std::vector<double> remainder(static_cast<std::size_t>(rows));
  int assigned = 0;
  for (std::size_t j = 0; j < row_c.size(); ++j) {
    const double quota = width_sum > 0 ? extra * row_c[j] / width_sum : static_cast<double>(extra) / rows;
    const int whole = static_cast<int>(std::floor(quota));
    count[j] += whole;
    assigned += whole;
    remainder[j] = quota - whole;
  }
  std::vector<std::size_t> order(row_c.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return remainder[a] > remainder[b]; });
  for (int i = 0; i < extra - assigned; ++i) ++count[order[static_cast<std::size_t>(i)]];

  centers.clear();
  radii.clear();
  for (std::size_t j = 0; j < row_c.size(); ++j) {
    const int m = count[j];
    for (int i = 0; i < m; ++i) {
      // Evenly spaced, symmetric about y = 0 (computed from both ends so that mirror pairs are exact).
      const double y = row_c[j] * (2.0 * i - (m - 1)) / (m - 1);
      centers.emplace_back(row_x[j], y, 0.0);
      radii.push_back(row_r[j]);
    }
  }
}

ClumpTemplate wedge_maize_grain(const WedgeGrainDims& dims, int spheres, double rmin) {
  std::vector<Vec3> centers;
  std::vector<double> radii;
  wedge_grain_spheres(dims, spheres, rmin, centers, radii);
  return make_clump_template(
      fmt::format("wedge maize grain H={:.4g} W={:.4g} w={:.4g} T={:.4g} t={:.4g} mm, {} spheres", dims.height * 1e3,
                  dims.lower_width * 1e3, dims.upper_width * 1e3, dims.lower_thickness * 1e3,
                  dims.upper_thickness * 1e3, spheres),
      centers, radii);
}

}  // namespace cordem::geometry
