// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Exact volume, centroid and inertia of a union of overlapping spheres (the body of a multi-sphere clump).
#pragma once

#include "core/types.hpp"

#include <cstddef>
#include <span>

namespace cordem::geometry {

/// Mass properties of a solid for density 1 (multiply by the density for mass and inertia).
struct MassProperties {
  double volume = 0;           ///< m^3
  Vec3 centroid = Vec3::Zero();  ///< centre of mass, input frame
  Mat3 inertia_per_density = Mat3::Zero();  ///< inertia tensor about the centroid, input-frame axes, m^5
};

/// The most spheres union_of_spheres takes: its cost grows about as n² (2000 spheres take ~20 s), and
/// multi-sphere grain models use tens to a few hundred.
inline constexpr std::size_t kMaxUnionSpheres = 5000;

/// Mass properties of the union of spheres (overlaps counted once), to near machine precision.
/// Throws std::invalid_argument for an empty list, more than kMaxUnionSpheres, mismatched sizes, a radius that is not
/// positive and finite, a centre that is not finite, or centres more than a million (smallest) radii
/// apart, where rounding would leave the result without precision.
MassProperties union_of_spheres(std::span<const Vec3> centers, std::span<const double> radii);

}  // namespace cordem::geometry
