// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Union-of-spheres mass properties against closed forms (V12, lens formula) and an independent sampler.
#include "geometry/mass_properties.hpp"

#include "sampled_mass_properties.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace cordem::geometry {
namespace {

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

// Max |A - B| relative to the largest entry of B (inertia tensors have near-zero off-diagonals).
double tensor_rel(const Mat3& a, const Mat3& b) { return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff(); }

// Two equal spheres of radius r at (±d/2, 0, 0), by disc integration along x (the V12 derivation):
// for x ≥ 0 the section is the disc of the sphere at +d/2, radius² ρ² = r² - (x - d/2)².
// The integrands are polynomials of degree ≤ 4, so 3-point Gauss-Legendre is exact.
struct TwoSphereExact {
  double volume, ixx, iyy;
};
TwoSphereExact two_sphere_disc_integration(double r, double d) {
  const std::array<double, 3> node{-std::sqrt(0.6), 0.0, std::sqrt(0.6)};
  const std::array<double, 3> weight{5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  const double a = 0.0;
  const double b = d / 2 + r;
  TwoSphereExact out{0, 0, 0};
  for (std::size_t q = 0; q < 3; ++q) {
    const double x = 0.5 * (a + b) + 0.5 * (b - a) * node[q];
    const double w = 0.5 * (b - a) * weight[q];
    const double rho2 = r * r - (x - d / 2) * (x - d / 2);
    out.volume += 2 * w * kPi * rho2;
    out.ixx += 2 * w * 0.5 * kPi * rho2 * rho2;                      // disc: (1/2) m ρ²
    out.iyy += 2 * w * (0.25 * kPi * rho2 * rho2 + kPi * rho2 * x * x);  // disc: (1/4) m ρ² + m x²
  }
  return out;
}

TEST(UnionOfSpheres, SingleSphereIsFourThirdsPiRCubedAndTwoFifthsMRSquared) {
  const std::vector<Vec3> c{Vec3(0.3, -1.2, 2.5)};
  const std::vector<double> r{0.7};
  const MassProperties mp = union_of_spheres(c, r);
  const double v = 4.0 / 3.0 * kPi * std::pow(0.7, 3);
  EXPECT_LT(rel(mp.volume, v), 1e-12);
  EXPECT_LT((mp.centroid - c[0]).norm(), 1e-12);
  EXPECT_LT(tensor_rel(mp.inertia_per_density, Mat3::Identity() * 0.4 * v * 0.49), 1e-12);
}

TEST(UnionOfSpheres, TwoEqualSpheresMatchV12Table) {
  // verification-cases.md V12: d/r, V, I_xx, I_yy = I_zz for r = 1, density 1.
  struct Row {
    double d, v, ixx, iyy;
  };
  const std::array<Row, 3> table{{{2.0, 8.377580, 3.351032, 11.728613},
                                  {1.0, 7.068583, 3.004148, 5.213080},
                                  {0.5, 5.726862, 2.428803, 3.131877}}};
  for (const Row& row : table) {
    const std::vector<Vec3> c{Vec3(-row.d / 2, 0, 0), Vec3(row.d / 2, 0, 0)};
    const std::vector<double> r{1.0, 1.0};
    const MassProperties mp = union_of_spheres(c, r);
    // The table has 7 significant digits: 1e-6 relative is its own precision.
    EXPECT_LT(rel(mp.volume, row.v), 1e-6) << "d/r = " << row.d;
    EXPECT_LT(rel(mp.inertia_per_density(0, 0), row.ixx), 1e-6) << "d/r = " << row.d;
    EXPECT_LT(rel(mp.inertia_per_density(1, 1), row.iyy), 1e-6) << "d/r = " << row.d;
    EXPECT_LT(rel(mp.inertia_per_density(2, 2), row.iyy), 1e-6) << "d/r = " << row.d;
    // And against the exact disc integration, far below the table's rounding.
    const TwoSphereExact exact = two_sphere_disc_integration(1.0, row.d);
    EXPECT_LT(rel(mp.volume, exact.volume), 1e-12) << "d/r = " << row.d;
    EXPECT_LT(rel(mp.inertia_per_density(0, 0), exact.ixx), 1e-12) << "d/r = " << row.d;
    EXPECT_LT(rel(mp.inertia_per_density(1, 1), exact.iyy), 1e-12) << "d/r = " << row.d;
    EXPECT_LT(mp.centroid.norm(), 1e-12);
    EXPECT_LT(std::abs(mp.inertia_per_density(0, 1)) + std::abs(mp.inertia_per_density(1, 2)) +
                  std::abs(mp.inertia_per_density(0, 2)),
              1e-12);
  }
}

TEST(UnionOfSpheres, UnequalSpheresMatchLensFormula) {
  // V = V1 + V2 - lens, lens = π (R + r - d)² (d² + 2dr - 3r² + 2dR + 6rR - 3R²) / (12 d).
  const double big = 1.3;
  const double small = 0.6;
  for (double d : {0.75, 1.0, 1.5, 1.85}) {
    const std::vector<Vec3> c{Vec3(0.1, 0.2, 0.3), Vec3(0.1, 0.2, 0.3) + d * Vec3(1, 2, -2) / 3.0};
    const std::vector<double> r{big, small};
    const double lens = kPi * std::pow(big + small - d, 2) *
                        (d * d + 2 * d * small - 3 * small * small + 2 * d * big + 6 * small * big - 3 * big * big) /
                        (12 * d);
    const double v = 4.0 / 3.0 * kPi * (std::pow(big, 3) + std::pow(small, 3)) - lens;
    EXPECT_LT(rel(union_of_spheres(c, r).volume, v), 1e-12) << "d = " << d;
  }
}

TEST(UnionOfSpheres, TouchingSpheresAddUp) {
  const std::vector<Vec3> c{Vec3(0, 0, 0), Vec3(0, 0.5 + 0.25, 0)};
  const std::vector<double> r{0.5, 0.25};
  const double v = 4.0 / 3.0 * kPi * (0.125 + 0.015625);
  EXPECT_LT(rel(union_of_spheres(c, r).volume, v), 1e-12);
}

TEST(UnionOfSpheres, SphereInsideAnotherGivesTheOuterOne) {
  const std::vector<Vec3> outer_c{Vec3(1, 2, 3)};
  const std::vector<double> outer_r{2.0};
  const MassProperties outer = union_of_spheres(outer_c, outer_r);
  // Strictly inside, internally tangent, and concentric.
  for (const Vec3& inner : {Vec3(1.5, 2, 3), Vec3(1, 2, 4.5), Vec3(1, 2, 3)}) {
    const std::vector<Vec3> c{inner, Vec3(1, 2, 3)};
    const std::vector<double> r{0.5, 2.0};
    const MassProperties mp = union_of_spheres(c, r);
    EXPECT_LT(rel(mp.volume, outer.volume), 1e-13);
    EXPECT_LT((mp.centroid - outer.centroid).norm(), 1e-12);
    EXPECT_LT(tensor_rel(mp.inertia_per_density, outer.inertia_per_density), 1e-12);
  }
}

TEST(UnionOfSpheres, IdenticalDuplicatesCountOnce) {
  const std::vector<Vec3> one_c{Vec3(0, 0, 0), Vec3(1.2, 0, 0)};
  const std::vector<double> one_r{1.0, 0.8};
  const std::vector<Vec3> dup_c{Vec3(0, 0, 0), Vec3(1.2, 0, 0), Vec3(0, 0, 0), Vec3(1.2, 0, 0), Vec3(0, 0, 0)};
  const std::vector<double> dup_r{1.0, 0.8, 1.0, 0.8, 1.0};
  const MassProperties a = union_of_spheres(one_c, one_r);
  const MassProperties b = union_of_spheres(dup_c, dup_r);
  EXPECT_LT(rel(b.volume, a.volume), 1e-13);
  EXPECT_LT(tensor_rel(b.inertia_per_density, a.inertia_per_density), 1e-12);
}

TEST(UnionOfSpheres, ThreeOverlappingSpheresMatchSampledEstimate) {
  const std::vector<Vec3> c{Vec3(0, 0, 0), Vec3(0.9, 0.1, 0), Vec3(0.4, 0.8, 0.3)};
  const std::vector<double> r{0.7, 0.6, 0.5};
  const MassProperties mp = union_of_spheres(c, r);
  const auto mc = testing::sample_union_of_spheres(c, r, 160, 12345u);
  EXPECT_LT(rel(mp.volume, mc.volume), 5e-3);
  EXPECT_LT((mp.centroid - mc.centroid).norm() / 0.7, 5e-3);
  EXPECT_LT(tensor_rel(mp.inertia_per_density, mc.inertia_per_density), 5e-3);
  // The three pairwise overlaps share a common region: the union is less than any pairwise estimate.
  double sum = 0;
  for (double ri : r) sum += 4.0 / 3.0 * kPi * ri * ri * ri;
  EXPECT_LT(mp.volume, sum);
}

std::vector<Vec3> random_cluster(std::vector<double>& radii, unsigned seed, int n) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pos(-1.0, 1.0);
  std::uniform_real_distribution<double> rad(0.35, 0.6);
  std::vector<Vec3> c;
  radii.clear();
  for (int i = 0; i < n; ++i) {
    c.emplace_back(1.5 * pos(rng), pos(rng), 0.6 * pos(rng));
    radii.push_back(rad(rng));
  }
  return c;
}

TEST(UnionOfSpheres, FortyTwoSphereClusterMatchesSampledEstimate) {
  std::vector<double> r;
  const std::vector<Vec3> c = random_cluster(r, 42u, 42);
  const MassProperties mp = union_of_spheres(c, r);
  const auto mc = testing::sample_union_of_spheres(c, r, 160, 777u);
  EXPECT_LT(rel(mp.volume, mc.volume), 5e-3);
  EXPECT_LT((mp.centroid - mc.centroid).norm() / 1.5, 5e-3);
  EXPECT_LT(tensor_rel(mp.inertia_per_density, mc.inertia_per_density), 5e-3);
}

TEST(UnionOfSpheres, RigidMotionMovesCentroidAndRotatesInertia) {
  // The θ breakpoints and quadrature nodes all change under a rotation, so agreement to ~1e-13 shows
  // the integration has converged to rounding, not merely to a consistent approximation.
  std::vector<double> r;
  const std::vector<Vec3> c = random_cluster(r, 7u, 42);
  const MassProperties a = union_of_spheres(c, r);
  const Mat3 rot = Eigen::AngleAxisd(1.234, Vec3(-0.2, 0.9, 0.4).normalized()).toRotationMatrix();
  const Vec3 shift(3.0, -1.0, 0.5);
  std::vector<Vec3> moved;
  for (const Vec3& p : c) moved.push_back(rot * p + shift);
  const MassProperties b = union_of_spheres(moved, r);
  EXPECT_LT(rel(b.volume, a.volume), 1e-13);
  EXPECT_LT((b.centroid - (rot * a.centroid + shift)).norm(), 1e-11);
  EXPECT_LT(tensor_rel(b.inertia_per_density, rot * a.inertia_per_density * rot.transpose()), 1e-11);
}

TEST(UnionOfSpheres, ScalesAsLengthCubedAndFifthPower) {
  std::vector<double> r;
  const std::vector<Vec3> c = random_cluster(r, 11u, 12);
  const MassProperties a = union_of_spheres(c, r);
  const double k = 2.5e-3;  // a millimetre-sized grain
  std::vector<Vec3> cs;
  std::vector<double> rs;
  for (std::size_t i = 0; i < c.size(); ++i) {
    cs.push_back(k * c[i]);
    rs.push_back(k * r[i]);
  }
  const MassProperties b = union_of_spheres(cs, rs);
  EXPECT_LT(rel(b.volume, a.volume * k * k * k), 1e-12);
  EXPECT_LT(tensor_rel(b.inertia_per_density, a.inertia_per_density * std::pow(k, 5)), 1e-11);
}

TEST(UnionOfSpheres, RejectsInvalidSpheres) {
  const std::vector<Vec3> none;
  const std::vector<double> no_r;
  EXPECT_THROW(union_of_spheres(none, no_r), std::invalid_argument);
  const std::vector<Vec3> one{Vec3::Zero()};
  const std::vector<double> two{1.0, 1.0};
  EXPECT_THROW(union_of_spheres(one, two), std::invalid_argument);
  for (double bad : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    const std::vector<double> r{bad};
    EXPECT_THROW(union_of_spheres(one, r), std::invalid_argument) << bad;
  }
  const std::vector<Vec3> nan_c{Vec3(0, std::nan(""), 0)};
  const std::vector<double> r1{1.0};
  EXPECT_THROW(union_of_spheres(nan_c, r1), std::invalid_argument);
  // Beyond a million radii apart the cancelling surface terms leave no digits worth having.
  const std::vector<Vec3> far{Vec3::Zero(), Vec3(2.2e117, 2.4, 0)};
  const std::vector<double> r2{2.5e-3, 1.9e-3};
  EXPECT_THROW(union_of_spheres(far, r2), std::invalid_argument);
  // More spheres than any grain model uses: refused before the ~n² work starts.
  const std::vector<Vec3> many(kMaxUnionSpheres + 1, Vec3::Zero());
  const std::vector<double> many_r(kMaxUnionSpheres + 1, 1.0);
  EXPECT_THROW(union_of_spheres(many, many_r), std::invalid_argument);
}

TEST(UnionOfSpheresFar, DistantSphereAddsItsOwnVolumeAndParallelAxisInertia) {
  // A lens pair plus a lone sphere 1e5 radii away: the volume is the lens-formula volume plus
  // 4/3 π R³, and the inertia follows from the parallel-axis theorem about the joint centroid.
  // The distant sphere's surface terms are 1e5 times its own volume: the integration must stop on
  // its own accuracy, not on the far larger rounding of those terms.
  const double r = 1.0;
  const double d = 1.2;
  const Vec3 lone_centre(1e5, 0, 0);
  const std::vector<Vec3> pair_c{Vec3(-d / 2, 0, 0), Vec3(d / 2, 0, 0)};
  const std::vector<double> pair_r{r, r};
  const MassProperties pair = union_of_spheres(pair_c, pair_r);
  const TwoSphereExact exact = two_sphere_disc_integration(r, d);
  ASSERT_LT(rel(pair.volume, exact.volume), 1e-12);

  const std::vector<Vec3> c{pair_c[0], pair_c[1], lone_centre};
  const std::vector<double> radii{r, r, 0.5};
  const MassProperties all = union_of_spheres(c, radii);
  const double v_lone = 4.0 / 3.0 * kPi * 0.125;
  const double v = exact.volume + v_lone;
  const Vec3 centroid = v_lone / v * lone_centre;
  // x-axis inertia needs no transfer (all centres on x); y transfers both bodies to the centroid.
  const double ixx = exact.ixx + 0.4 * v_lone * 0.25;
  const double iyy = exact.iyy + exact.volume * centroid.squaredNorm() + 0.4 * v_lone * 0.25 +
                     v_lone * (lone_centre - centroid).squaredNorm();
  // Relative error ~ ε · span / r from the cancelling terms: about 1e-11 here.
  EXPECT_LT(rel(all.volume, v), 1e-10);
  EXPECT_LT((all.centroid - centroid).norm(), 1e-10 * lone_centre.norm());
  EXPECT_LT(tensor_rel(all.inertia_per_density, Vec3(ixx, iyy, iyy).asDiagonal().toDenseMatrix()), 1e-10);
}

}  // namespace
}  // namespace cordem::geometry
