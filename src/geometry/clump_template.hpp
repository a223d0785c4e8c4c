// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// A rigid multi-sphere shape stored once, in its principal frame at the centre of mass.
#pragma once

#include "core/types.hpp"

#include <span>
#include <string>
#include <vector>

namespace cordem::geometry {

struct ClumpTemplate {
  std::string name;
  std::vector<Vec3> local_center;  ///< sphere centres in the principal frame, origin at the centre of mass
  std::vector<double> radius;
  double volume = 0;  ///< of the union of the spheres
  /// Ascending: axis 1 has the smallest moment (the long axis of an elongated grain).
  Vec3 principal_inertia_per_density = Vec3::Zero();
  Quat principal_to_input = Quat::Identity();  ///< rotation: principal-frame vector -> input-frame vector
  Vec3 input_centroid = Vec3::Zero();          ///< centre of mass in the input frame
  double bounding_radius = 0;                  ///< max(|local_center| + radius)

  double min_radius() const;
  double max_radius() const;
};

/// Principal axes of a symmetric inertia tensor: columns of the returned rotation, moments ascending.
/// Sign rule: axes 1 and 2 have their largest-magnitude component positive (the first one on a tie),
/// axis 3 = axis 1 x axis 2, so the frame is right-handed (det +1).
Mat3 principal_axes(const Mat3& inertia, Vec3& moments_ascending);

/// Extent of the spheres (centre ± radius) along each principal axis: length, width, thickness of a grain.
Vec3 principal_extent(const ClumpTemplate& clump);

/// Two spheres of a template and the distance between their centres.
struct SpherePairDistance {
  std::size_t first = 0, second = 0;  ///< sphere indices, first < second
  double distance = 0;                ///< m
  double ratio = 0;                   ///< distance / the smaller radius
};

/// Sphere pairs whose centres lie closer than `fraction` of the smaller radius, in index order. A body that
/// touches the clump there meets two element pairs at once (docs/grain.md, "Near-coincident spheres").
std::vector<SpherePairDistance> near_coincident_spheres(const ClumpTemplate& clump, double fraction);

/// The pair of spheres with the closest centres relative to the smaller radius (the smallest ratio); for fewer
/// than two spheres, none (second == first).
SpherePairDistance closest_sphere_pair(const ClumpTemplate& clump);

/// Builds the template of the union of the given spheres (mass properties by union_of_spheres).
/// Throws std::invalid_argument on invalid spheres (see union_of_spheres).
ClumpTemplate make_clump_template(std::string name, std::span<const Vec3> centers, std::span<const double> radii);

}  // namespace cordem::geometry
