// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The clump template's principal frame: diagonal inertia, right-handed axes, invariance under rigid motion.
#include "geometry/clump_template.hpp"

#include "geometry/mass_properties.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace cordem::geometry {
namespace {

// An asymmetric cluster (distinct principal moments) so the principal frame is unique up to signs.
void asymmetric_cluster(std::vector<Vec3>& c, std::vector<double>& r) {
  std::mt19937_64 rng(2024u);
  std::uniform_real_distribution<double> pos(-1.0, 1.0);
  std::uniform_real_distribution<double> rad(0.3, 0.5);
  c.clear();
  r.clear();
  for (int i = 0; i < 15; ++i) {
    c.emplace_back(2.0 * pos(rng), 1.0 * pos(rng), 0.5 * pos(rng));
    r.push_back(rad(rng));
  }
}

TEST(ClumpTemplate, PrincipalFrameDiagonalisesInertiaAtTheCentreOfMass) {
  std::vector<Vec3> c;
  std::vector<double> r;
  asymmetric_cluster(c, r);
  const ClumpTemplate t = make_clump_template("cluster", c, r);
  // Recompute the mass properties of the template's own spheres: centroid at 0, inertia diagonal.
  const MassProperties local = union_of_spheres(t.local_center, t.radius);
  const double scale = t.principal_inertia_per_density.maxCoeff();
  EXPECT_LT(local.centroid.norm(), 1e-12);
  EXPECT_LT((local.inertia_per_density - Mat3(t.principal_inertia_per_density.asDiagonal())).cwiseAbs().maxCoeff() /
                scale,
            1e-11);
  EXPECT_LT(t.principal_inertia_per_density[0], t.principal_inertia_per_density[1]);
  EXPECT_LT(t.principal_inertia_per_density[1], t.principal_inertia_per_density[2]);
  // The cluster is longest along x: axis 1 (smallest moment) is close to ±x.
  EXPECT_GT(std::abs((t.principal_to_input * Vec3::UnitX()).x()), 0.9);
  EXPECT_NEAR(t.principal_to_input.toRotationMatrix().determinant(), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(t.volume, union_of_spheres(c, r).volume);
}

TEST(ClumpTemplate, MapsBackToTheInputSpheres) {
  std::vector<Vec3> c;
  std::vector<double> r;
  asymmetric_cluster(c, r);
  const ClumpTemplate t = make_clump_template("cluster", c, r);
  ASSERT_EQ(t.local_center.size(), c.size());
  double bound = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    EXPECT_LT((t.principal_to_input * t.local_center[i] + t.input_centroid - c[i]).norm(), 1e-12);
    bound = std::max(bound, (c[i] - t.input_centroid).norm() + r[i]);
  }
  EXPECT_NEAR(t.bounding_radius, bound, 1e-12);
  EXPECT_EQ(t.min_radius(), *std::min_element(r.begin(), r.end()));
  EXPECT_EQ(t.max_radius(), *std::max_element(r.begin(), r.end()));
}

TEST(ClumpTemplate, InvariantUnderTranslationAndRotationOfTheInput) {
  std::vector<Vec3> c;
  std::vector<double> r;
  asymmetric_cluster(c, r);
  const ClumpTemplate a = make_clump_template("a", c, r);
  const Mat3 rot = Eigen::AngleAxisd(2.1, Vec3(0.5, -0.3, 0.8).normalized()).toRotationMatrix();
  std::vector<Vec3> moved;
  for (const Vec3& p : c) moved.push_back(rot * p + Vec3(-4, 7, 1));
  const ClumpTemplate b = make_clump_template("b", moved, r);
  EXPECT_NEAR(b.volume, a.volume, 1e-13 * a.volume);
  EXPECT_LT((b.principal_inertia_per_density - a.principal_inertia_per_density).norm() /
                a.principal_inertia_per_density.norm(),
            1e-11);
  EXPECT_NEAR(b.bounding_radius, a.bounding_radius, 1e-11);
  // The sign rule refers to the input axes, so each principal axis may flip (in pairs: both frames
  // are right-handed); the local coordinates agree up to those flips.
  Vec3 sign;
  for (int k = 0; k < 3; ++k) sign[k] = (b.local_center[0][k] * a.local_center[0][k] < 0) ? -1.0 : 1.0;
  EXPECT_EQ(sign.prod(), 1.0);
  for (std::size_t i = 0; i < c.size(); ++i)
    EXPECT_LT((b.local_center[i] - sign.asDiagonal() * a.local_center[i]).norm(), 1e-10) << i;
}

TEST(ClumpTemplate, PrincipalAxesFollowTheSignRule) {
  std::vector<Vec3> c;
  std::vector<double> r;
  asymmetric_cluster(c, r);
  const Mat3 inertia = union_of_spheres(c, r).inertia_per_density;
  Vec3 moments;
  const Mat3 axes = principal_axes(inertia, moments);
  EXPECT_NEAR(axes.determinant(), 1.0, 1e-13);
  EXPECT_LT((axes.transpose() * axes - Mat3::Identity()).norm(), 1e-13);
  for (int k = 0; k < 2; ++k) {
    Eigen::Index i = 0;
    axes.col(k).cwiseAbs().maxCoeff(&i);
    EXPECT_GT(axes(i, k), 0.0);
  }
  EXPECT_LT((axes.transpose() * inertia * axes - Mat3(moments.asDiagonal())).norm() / moments.norm(), 1e-13);
}

TEST(ClumpTemplate, RejectsInvalidSpheres) {
  const std::vector<Vec3> c{Vec3::Zero()};
  const std::vector<double> r{-1.0};
  EXPECT_THROW(make_clump_template("bad", c, r), std::invalid_argument);
}

TEST(ClumpTemplate, RefusesSpheresWhoseMomentsOfInertiaOverflow) {
  // I ~ r^5: finite up to r ~ 1e61 (DBL_MAX^(1/5) = 1.3e61); a fuzzed template at 2e87 m made every body NaN.
  const std::vector<Vec3> c{Vec3(0, 0, 1), Vec3(3, 0, 0), Vec3(1.5, 2.4, 0)};
  EXPECT_THROW(make_clump_template("huge", c, std::vector<double>{2e87, 2.2, 1.9}), std::invalid_argument);
  // Large but representable spheres are still taken, with finite properties.
  const ClumpTemplate t = make_clump_template("large", c, std::vector<double>{1e40, 2.2, 1.9});
  EXPECT_TRUE(std::isfinite(t.volume));
  EXPECT_TRUE(t.principal_inertia_per_density.allFinite());
  EXPECT_NEAR(t.volume, 4.0 / 3.0 * kPi * 1e120, 1e-12 * t.volume);
}

}  // namespace
}  // namespace cordem::geometry
