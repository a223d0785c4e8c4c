// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "contact/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cordem::contact {

std::size_t CellGrid::cell_of(const Vec3& p) const {
  const auto coord = [&](double v, double o, std::int64_t n) {
    return std::clamp(static_cast<std::int64_t>(std::floor((v - o) / cell_)), std::int64_t{0}, n - 1);
  };
  return static_cast<std::size_t>((coord(p.z(), origin_.z(), nz_) * ny_ + coord(p.y(), origin_.y(), ny_)) * nx_ +
                                  coord(p.x(), origin_.x(), nx_));
}

void CellGrid::build(const std::vector<Vec3>& centers, double cell_size) {
  centers_ = &centers;
  const std::size_t n = centers.size();
  cell_ = cell_size;
  if (n == 0) {
    cell_start_.assign(2, 0);
    sorted_.clear();
    cell_index_.clear();
    nx_ = ny_ = nz_ = 1;
    return;
  }
  Vec3 lo = centers.front(), hi = lo;
  for (const Vec3& c : centers) {
    // A NaN or infinite position has no cell (and would make the grid's sizing loop endless).
    if (!c.allFinite())
      throw std::domain_error("broad phase: a body position is not finite (NaN or infinite); the state has diverged");
    lo = lo.cwiseMin(c), hi = hi.cwiseMax(c);
  }
  // A few scattered spheres over a huge box would make a huge grid: coarsen cells past ~8 per sphere.
  const double cell_limit = 8.0 * static_cast<double>(n) + 64.0;
  for (;;) {
    const Vec3 ext = (hi - lo) / cell_;
    if ((ext.array() + 1.0).prod() <= cell_limit) break;
    cell_ *= 1.5;
  }
  origin_ = lo;
  nx_ = static_cast<std::int64_t>(std::floor((hi.x() - lo.x()) / cell_)) + 1;
  ny_ = static_cast<std::int64_t>(std::floor((hi.y() - lo.y()) / cell_)) + 1;
  nz_ = static_cast<std::int64_t>(std::floor((hi.z() - lo.z()) / cell_)) + 1;
  const std::size_t ncell = static_cast<std::size_t>(nx_ * ny_ * nz_);
  cell_start_.assign(ncell + 1, 0);
  cell_index_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    cell_index_[i] = static_cast<std::uint32_t>(cell_of(centers[i]));
    ++cell_start_[cell_index_[i] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  sorted_.resize(n);
  // Reuse cell_index_ ordering: stable fill keeps spheres in index order inside each cell (determinism).
  std::vector<std::uint32_t>& fill = fill_;
  fill.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) sorted_[fill[cell_index_[i]]++] = static_cast<std::uint32_t>(i);
}

}  // namespace cordem::contact
