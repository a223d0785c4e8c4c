// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Sphere-wall narrow phase: for one sphere and one wall, the element contacts with their normals and overlaps.
#pragma once

#include "body/wall.hpp"
#include "core/types.hpp"

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace cordem::contact {

struct WallHit {
  std::uint32_t element = 0;  // triangle index for meshes, 0 otherwise
  Vec3 normal;                // unit, from the wall into the sphere
  double overlap = 0;         // radius - distance of the centre to the wall, > 0
};

/// Grid of a mesh's triangles by bounding box, built once per mesh (meshes are static).
class TriangleGrid {
 public:
  TriangleGrid() = default;
  TriangleGrid(const geometry::TriangleMesh& mesh, double cell_size);
  /// Triangles whose bounding box, grown by radius, may contain the point; sorted, unique.
  void query(const Vec3& center, double radius, std::vector<std::uint32_t>& out) const;
  /// Cells of the grid: at most 16 per triangle (and at least 64 allowed), 4e6 in all.
  std::size_t cell_count() const { return cell_start_.empty() ? 0 : cell_start_.size() - 1; }

 private:
  double cell_ = 1;
  Vec3 origin_ = Vec3::Zero();
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> items_;
};

/// Appends the contacts of a sphere with a wall. For meshes, a sphere touching a flat or convex region where
/// triangles meet gets one contact, not one per triangle: edge and vertex contacts are dropped when a triangle
/// sharing that edge or vertex already has a face contact, and duplicates of the same edge or vertex are merged.
void sphere_wall_contacts(const Vec3& center, double radius, const body::Wall& wall, const TriangleGrid* grid,
                          std::vector<WallHit>& out);

/// The contacts of several spheres (a body's) with one wall, as (index into centers, hit) in sphere order: the same
/// as sphere_wall_contacts sphere by sphere, with a box's rotation computed once.
void spheres_wall_contacts(std::span<const Vec3> centers, std::span<const double> radii, const body::Wall& wall,
                           const TriangleGrid* grid, std::vector<std::pair<std::uint32_t, WallHit>>& out);

}  // namespace cordem::contact
