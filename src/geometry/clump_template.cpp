// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Principal frame and template construction for multi-sphere clumps.
#include "geometry/clump_template.hpp"

#include "geometry/mass_properties.hpp"

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cordem::geometry {

namespace {

// Flip v so that its largest-magnitude component is positive; ties go to the lowest index so the
// choice is deterministic.
Vec3 canonical_sign(const Vec3& v) {
  int best = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(v[k]) > std::abs(v[best])) best = k;
  return v[best] < 0 ? Vec3(-v) : v;
}

}  // namespace

double ClumpTemplate::min_radius() const {
  return radius.empty() ? 0.0 : *std::min_element(radius.begin(), radius.end());
}

double ClumpTemplate::max_radius() const {
  return radius.empty() ? 0.0 : *std::max_element(radius.begin(), radius.end());
}

Mat3 principal_axes(const Mat3& inertia, Vec3& moments_ascending) {
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(0.5 * (inertia + inertia.transpose()));
  moments_ascending = eig.eigenvalues();  // Eigen sorts them ascending
  const Vec3 e1 = canonical_sign(eig.eigenvectors().col(0).normalized());
  Vec3 e2 = eig.eigenvectors().col(1);
  e2 = canonical_sign((e2 - e1 * e1.dot(e2)).normalized());  // re-orthogonalise against rounding
  Mat3 axes;
  axes.col(0) = e1;
  axes.col(1) = e2;
  axes.col(2) = e1.cross(e2);
  return axes;
}

Vec3 principal_extent(const ClumpTemplate& clump) {
  Vec3 lo = Vec3::Constant(HUGE_VAL);
  Vec3 hi = Vec3::Constant(-HUGE_VAL);
  for (std::size_t i = 0; i < clump.radius.size(); ++i) {
    lo = lo.cwiseMin(clump.local_center[i] - Vec3::Constant(clump.radius[i]));
    hi = hi.cwiseMax(clump.local_center[i] + Vec3::Constant(clump.radius[i]));
  }
  return clump.radius.empty() ? Vec3::Zero() : Vec3(hi - lo);
}

namespace {
SpherePairDistance pair_distance(const ClumpTemplate& clump, std::size_t i, std::size_t j) {
  const double d = (clump.local_center[i] - clump.local_center[j]).norm();
  return {i, j, d, d / std::min(clump.radius[i], clump.radius[j])};
}
}  // namespace

std::vector<SpherePairDistance> near_coincident_spheres(const ClumpTemplate& clump, double fraction) {
  std::vector<SpherePairDistance> out;
  for (std::size_t i = 0; i < clump.radius.size(); ++i)
    for (std::size_t j = i + 1; j < clump.radius.size(); ++j)
      if (const auto p = pair_distance(clump, i, j); p.ratio < fraction) out.push_back(p);
  return out;
}

SpherePairDistance closest_sphere_pair(const ClumpTemplate& clump) {
  SpherePairDistance best;
  best.ratio = HUGE_VAL;
  for (std::size_t i = 0; i < clump.radius.size(); ++i)
    for (std::size_t j = i + 1; j < clump.radius.size(); ++j)
      if (const auto p = pair_distance(clump, i, j); p.ratio < best.ratio) best = p;
  return best;
}

ClumpTemplate make_clump_template(std::string name, std::span<const Vec3> centers, std::span<const double> radii) {
  const MassProperties mp = union_of_spheres(centers, radii);
  ClumpTemplate t;
  t.name = std::move(name);
  t.volume = mp.volume;
  t.input_centroid = mp.centroid;
  const Mat3 axes = principal_axes(mp.inertia_per_density, t.principal_inertia_per_density);
  t.principal_to_input = Quat(axes).normalized();
  t.local_center.reserve(centers.size());
  t.radius.assign(radii.begin(), radii.end());
  for (std::size_t i = 0; i < centers.size(); ++i) {
    t.local_center.push_back(axes.transpose() * (centers[i] - mp.centroid));
    t.bounding_radius = std::max(t.bounding_radius, t.local_center.back().norm() + radii[i]);
  }
  // Moments of inertia grow as r^5: spheres beyond ~1e61 (in any unit) overflow them, and a body would run on NaN.
  if (!std::isfinite(t.volume) || !t.principal_inertia_per_density.allFinite() || !std::isfinite(t.bounding_radius) ||
      !t.principal_to_input.coeffs().allFinite())
    throw std::invalid_argument(fmt::format("the union's volume {:g} or moments of inertia per density ({:g}, {:g}, {:g}) "
                                            "are beyond double precision (spheres too large)",
                                            t.volume, t.principal_inertia_per_density.x(),
                                            t.principal_inertia_per_density.y(), t.principal_inertia_per_density.z()));
  return t;
}

}  // namespace cordem::geometry
