// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The candidate pairs of the contact search: Verlet (skin) lists of the body pairs whose bounding spheres are
// near each other and of the bodies near each wall, rebuilt only when some body has moved far enough since the
// last build for a contact to be missed (the argument is above NeighbourLists::build).
#pragma once

#include "body/wall.hpp"
#include "contact/cell_grid.hpp"
#include "contact/wall_contact.hpp"
#include "core/types.hpp"

#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

namespace cordem::contact {

class NeighbourLists {
 public:
  /// Forgets the lists and sets the skin (m): pairs and walls within it of each other are listed.
  void reset(double skin) {
    skin_ = skin;
    built_ = false;
  }
  double skin() const { return skin_; }
  /// How often the lists have been built.
  std::uint64_t builds() const { return builds_; }
  /// True when a body may have moved far enough since the last build for the lists to miss a contact (or the
  /// bodies or walls have changed, or a position is not finite).
  bool stale(const std::vector<Vec3>& positions, std::size_t wall_count) const;
  /// Lists the body pairs (i < j, sorted) whose bounding spheres (centres positions, radii bounds) are closer than
  /// the skin, using cells of cell_size + skin (cell_size at least the largest bounding diameter), and per wall the
  /// bodies, in order, whose bounding sphere is closer than the skin to it.
  void build(const std::vector<Vec3>& positions, const std::vector<double>& bounds, double cell_size,
             const std::vector<body::Wall>& walls, const std::vector<std::unique_ptr<TriangleGrid>>& wall_grids);
  const std::vector<std::pair<std::uint32_t, std::uint32_t>>& body_pairs() const { return pairs_; }
  std::span<const std::uint32_t> wall_bodies(std::size_t wall) const {
    return std::span(wall_near_).subspan(wall_start_[wall], wall_start_[wall + 1] - wall_start_[wall]);
  }

 private:
  double skin_ = 0;
  bool built_ = false;
  std::uint64_t builds_ = 0;
  std::size_t built_walls_ = 0;
  std::vector<Vec3> built_position_;
  CellGrid grid_;  // over bodies (centre of mass, bounding sphere)
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs_;
  std::vector<std::uint32_t> wall_start_, wall_near_;  // CSR: the bodies near wall w are wall_near_[start_[w]..]
};

}  // namespace cordem::contact
