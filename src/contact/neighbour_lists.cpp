// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "contact/neighbour_lists.hpp"

#include <algorithm>
#include <variant>

namespace cordem::contact {

namespace {
// A body is trusted to be where the lists saw it while it has moved less than this fraction of skin/2; the rest of
// the half skin covers the rounding of the distances compared (ulps of the coordinates).
constexpr double kSkinUse = 0.9;
}  // namespace

bool NeighbourLists::stale(const std::vector<Vec3>& positions, std::size_t wall_count) const {
  if (!built_ || built_position_.size() != positions.size() || built_walls_ != wall_count) return true;
  const double limit = 0.5 * kSkinUse * skin_;
  const double limit2 = limit * limit;
  // Written so that a NaN displacement counts as stale: the rebuild's grid then reports the diverged state. No early
  // exit: the lists are mostly fresh, and a loop without one is vector code.
  const Vec3* const now = positions.data();
  const Vec3* const then = built_position_.data();
  bool fresh = true;
  for (std::size_t b = 0; b < positions.size(); ++b) fresh &= (now[b] - then[b]).squaredNorm() < limit2;
  return !fresh;
}

// Why the lists cannot miss a contact. A pair (i, j) left out had |X_i - X_j| >= B_i + B_j + skin at the build
// (X the centre of mass, B the bounding radius about it). Both bodies have since moved by less than
// kSkinUse skin / 2, so now |X_i - X_j| > B_i + B_j + (1 - kSkinUse) skin: the bounding spheres, which hold every
// sphere of the body whatever its orientation, do not overlap, and the contact search tests no sphere pair of two
// bodies whose bounding spheres do not overlap. Likewise a body left out of a wall's list had its bounding sphere
// grown by skin clear of the wall, so its own bounding sphere still clears it, and so does each of its spheres.
// Rotation needs no criterion of its own for the same reason: the bounding sphere does not depend on it.
void NeighbourLists::build(const std::vector<Vec3>& positions, const std::vector<double>& bounds, double cell_size,
                           const std::vector<body::Wall>& walls,
                           const std::vector<std::unique_ptr<TriangleGrid>>& wall_grids) {
  const std::size_t n = positions.size();
  built_position_.assign(positions.begin(), positions.end());
  // Cells of at least the largest pair reach, 2 B_max + skin: only neighbouring cells can hold a pair.
  grid_.build(positions, cell_size + skin_);
  pairs_.clear();
  grid_.for_each_candidate_pair([&](std::uint32_t bi, std::uint32_t bj) {
    const double reach = bounds[bi] + bounds[bj] + skin_;
    if ((positions[bi] - positions[bj]).squaredNorm() >= reach * reach) return;
    pairs_.emplace_back(std::min(bi, bj), std::max(bi, bj));
  });
  // In (i, j) order the touching sphere pairs of spheres come out sorted: no per-step sort.
  std::sort(pairs_.begin(), pairs_.end());

  thread_local std::vector<WallHit> hits;
  wall_start_.assign(walls.size() + 1, 0);
  wall_near_.clear();
  for (std::size_t w = 0; w < walls.size(); ++w) {
    // A one-sided rectangle touches only spheres in front of it, but one behind may cross to the front: the
    // two-sided rectangle is near every sphere the one-sided one may touch within the skin.
    const body::Wall* probe = &walls[w];
    body::Wall two_sided;
    if (const auto* rect = std::get_if<body::RectangleWall>(&walls[w].geometry); rect && !rect->two_sided) {
      two_sided.material = walls[w].material;
      body::RectangleWall g = *rect;
      g.two_sided = true;
      two_sided.geometry = g;
      probe = &two_sided;
    }
    for (std::uint32_t b = 0; b < n; ++b) {
      hits.clear();
      sphere_wall_contacts(positions[b], bounds[b] + skin_, *probe, wall_grids[w].get(), hits);
      if (!hits.empty()) wall_near_.push_back(b);
    }
    wall_start_[w + 1] = static_cast<std::uint32_t>(wall_near_.size());
  }
  built_walls_ = walls.size();
  built_ = true;
  ++builds_;
}

}  // namespace cordem::contact
