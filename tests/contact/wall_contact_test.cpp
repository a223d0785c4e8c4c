// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "contact/hertz_mindlin.hpp"
#include "contact/wall_contact.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

namespace cordem::contact {
namespace {

// A flat 2 x 2 grid of squares (8 triangles) in z = 0, plus a convex ridge and a valley for edge cases.
body::Wall grid_floor(double z_of_middle_row = 0.0) {
  std::vector<std::array<Vec3, 3>> soup;
  auto p = [&](int i, int j) { return Vec3(i - 1.0, j - 1.0, (i == 1) ? z_of_middle_row : 0.0); };
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      soup.push_back({p(i, j), p(i + 1, j), p(i + 1, j + 1)});
      soup.push_back({p(i, j), p(i + 1, j + 1), p(i, j + 1)});
    }
  body::Wall w;
  w.geometry = body::MeshWall{std::make_shared<geometry::TriangleMesh>(geometry::weld_triangle_soup(soup, 0.0)), "grid"};
  return w;
}

TEST(MeshContact, SphereOnSharedVertexOfFlatRegionGetsOneContact) {
  const body::Wall w = grid_floor();
  std::vector<WallHit> hits;
  sphere_wall_contacts(Vec3(0, 0, 0.09), 0.1, w, nullptr, hits);  // above the vertex shared by 6 triangles
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_NEAR(hits[0].overlap, 0.01, 1e-12);
  EXPECT_NEAR(hits[0].normal.z(), 1.0, 1e-12);
}

TEST(MeshContact, SphereOnSharedEdgeOrFaceGetsOneContact) {
  const body::Wall w = grid_floor();
  for (const Vec3& c : {Vec3(0.5, 0.5, 0.09), Vec3(-0.3, 0.0, 0.05), Vec3(0.2, 0.3, 0.05), Vec3(0.001, 0.3, 0.08)}) {
    std::vector<WallHit> hits;
    sphere_wall_contacts(c, 0.1, w, nullptr, hits);
    ASSERT_EQ(hits.size(), 1u) << c.transpose();
    EXPECT_NEAR(hits[0].overlap, 0.1 - c.z(), 1e-12);
  }
}

TEST(MeshContact, SphereInValleyTouchesBothFaces) {
  // Middle row lowered: a valley along x = 0; a sphere sitting in it touches both slopes.
  const body::Wall w = grid_floor(-0.5);
  std::vector<WallHit> hits;
  sphere_wall_contacts(Vec3(0, 0.5, -0.2), 0.4, w, nullptr, hits);
  EXPECT_EQ(hits.size(), 2u);
}

TEST(MeshContact, GridQueryFindsTheSameContactsAsBruteForce) {
  const body::Wall w = grid_floor(0.3);
  const auto& mesh = *std::get<body::MeshWall>(w.geometry).mesh;
  TriangleGrid grid(mesh, 0.25);
  for (double x = -1.2; x <= 1.2; x += 0.17)
    for (double y = -1.2; y <= 1.2; y += 0.23) {
      std::vector<WallHit> a, b;
      sphere_wall_contacts(Vec3(x, y, 0.1), 0.2, w, nullptr, a);
      sphere_wall_contacts(Vec3(x, y, 0.1), 0.2, w, &grid, b);
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].element, b[k].element);
    }
}

TEST(MeshContact, GridOfAHugeFlatMeshStaysSmallAndFarQueriesFindNothing) {
  // A flat square 1e9 on a side: with a 1e-3 cell that would be 1e12 cells along x and y, and a product of
  // extents that is zero (the mesh is flat) must not hide that.
  const double side = 1e9;
  const std::vector<std::array<Vec3, 3>> soup = {{Vec3(0, 0, 0), Vec3(side, 0, 0), Vec3(side, side, 0)},
                                                 {Vec3(0, 0, 0), Vec3(side, side, 0), Vec3(0, side, 0)}};
  body::Wall w;
  w.geometry = body::MeshWall{std::make_shared<geometry::TriangleMesh>(geometry::weld_triangle_soup(soup, 0.0)), "square"};
  const auto& mesh = *std::get<body::MeshWall>(w.geometry).mesh;
  const TriangleGrid grid(mesh, 1e-3);
  for (const Vec3& c : {Vec3(0.7, 0.2, 0.05), Vec3(7e8, 2e8, 0.05), Vec3(2e8, 7e8, 0.05)}) {
    std::vector<WallHit> a, b;
    sphere_wall_contacts(c, 0.1, w, nullptr, a);
    sphere_wall_contacts(c, 0.1, w, &grid, b);
    ASSERT_EQ(a.size(), 1u) << c.transpose();
    ASSERT_EQ(b.size(), 1u) << c.transpose();
    EXPECT_NEAR(b[0].overlap, 0.05, 1e-6);
  }
  // Centres far outside the grid (beyond int range in cells) and NaN are no candidates, not an overflow.
  for (const Vec3& c : {Vec3(-1e30, 0.5, 0), Vec3(0.5, 1e30, 0), Vec3(std::nan(""), 0.5, 0)}) {
    std::vector<std::uint32_t> candidates;
    grid.query(c, 0.1, candidates);
    EXPECT_TRUE(candidates.empty()) << c.transpose();
  }
  std::vector<std::uint32_t> all;
  grid.query(Vec3(0.5 * side, 0.5 * side, 0), 1e14, all);  // a query box far larger than the grid
  EXPECT_EQ(all.size(), 2u);
}

TEST(MeshContact, GridSizeFollowsTheTriangleCountAndFindsWhatBruteForceFinds) {
  // A two-triangle floor under spheres a thousandth of its size: before the cap by triangle count the grid took
  // the 4e6 cells a huge mesh may use, and allocated and cleared them for every scene.
  const std::vector<std::array<Vec3, 3>> floor = {{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0)},
                                                  {Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)}};
  const geometry::TriangleMesh two = geometry::weld_triangle_soup(floor, 0.0);
  EXPECT_LE(TriangleGrid(two, 1e-3).cell_count(), 64u);

  // A bumpy 20 x 20 surface (800 triangles) with a cell far below its size: at most 16 cells per triangle, and
  // the grid's candidates give exactly the brute-force contacts.
  std::vector<std::array<Vec3, 3>> soup;
  const auto height = [](int i, int j) { return 0.05 * std::sin(0.9 * i) * std::cos(1.3 * j); };
  const auto p = [&](int i, int j) { return Vec3(0.1 * i, 0.1 * j, height(i, j)); };
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) {
      soup.push_back({p(i, j), p(i + 1, j), p(i + 1, j + 1)});
      soup.push_back({p(i, j), p(i + 1, j + 1), p(i, j + 1)});
    }
  body::Wall w;
  w.geometry = body::MeshWall{std::make_shared<geometry::TriangleMesh>(geometry::weld_triangle_soup(soup, 0.0)), "bumps"};
  const auto& mesh = *std::get<body::MeshWall>(w.geometry).mesh;
  const TriangleGrid grid(mesh, 1e-4);
  EXPECT_LE(grid.cell_count(), 16u * mesh.triangles.size());
  int touching = 0;
  for (double x = -0.05; x <= 2.05; x += 0.037)
    for (double y = -0.05; y <= 2.05; y += 0.041) {
      const Vec3 c(x, y, 0.02);
      std::vector<WallHit> a, b;
      sphere_wall_contacts(c, 0.04, w, nullptr, a);
      sphere_wall_contacts(c, 0.04, w, &grid, b);
      ASSERT_EQ(a.size(), b.size()) << c.transpose();
      for (std::size_t k = 0; k < a.size(); ++k) {
        EXPECT_EQ(a[k].element, b[k].element);
        EXPECT_EQ(a[k].overlap, b[k].overlap);
      }
      touching += a.empty() ? 0 : 1;
    }
  EXPECT_GT(touching, 100);  // the scan does test contacts, not only empty space
}

TEST(BoxContact, CornerEdgeAndFaceDistances) {
  body::Wall w;
  w.geometry = body::SolidBoxWall{Vec3::Zero(), Quat::Identity(), Vec3(1, 1, 1)};
  std::vector<WallHit> hits;
  sphere_wall_contacts(Vec3(1.1, 1.1, 1.1), 0.2, w, nullptr, hits);
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_NEAR(hits[0].overlap, 0.2 - std::sqrt(3 * 0.01), 1e-12);
  hits.clear();
  sphere_wall_contacts(Vec3(0.3, 0.2, 1.15), 0.2, w, nullptr, hits);
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_NEAR(hits[0].normal.z(), 1.0, 1e-12);
  EXPECT_NEAR(hits[0].overlap, 0.05, 1e-12);
}

TEST(BoxContact, ManySpheresAtOnceGiveTheBitsOfOneAtATime) {
  // spheres_wall_contacts tests a box's spheres in vector lanes; each hit must be sphere_wall_contacts's, bit for
  // bit: random boxes and spheres around them (faces, edges, corners, misses, a few centres inside).
  std::mt19937_64 rng(50);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), size(0.001, 0.05);
  std::size_t hits_seen = 0, inside_seen = 0;
  for (int trial = 0; trial < 200; ++trial) {
    body::Wall w;
    const Quat q = Quat(unit(rng), unit(rng), unit(rng), unit(rng)).normalized();
    const Vec3 half(size(rng), size(rng), size(rng));
    const Vec3 centre(unit(rng), unit(rng), unit(rng));
    w.geometry = body::SolidBoxWall{centre, q, half};
    const std::size_t n = 1 + static_cast<std::size_t>(trial % 130);  // one lane block and more
    std::vector<Vec3> c(n);
    std::vector<double> r(n);
    for (std::size_t s = 0; s < n; ++s) {
      const Vec3 local(unit(rng) * 1.4 * half.x(), unit(rng) * 1.4 * half.y(), unit(rng) * 1.4 * half.z());
      c[s] = centre + q * local;
      r[s] = 0.3 * size(rng);
    }
    std::vector<std::pair<std::uint32_t, WallHit>> many;
    spheres_wall_contacts(c, r, w, nullptr, many);
    std::vector<std::pair<std::uint32_t, WallHit>> one_by_one;
    for (std::uint32_t s = 0; s < n; ++s) {
      std::vector<WallHit> hits;
      sphere_wall_contacts(c[s], r[s], w, nullptr, hits);
      for (const WallHit& h : hits) one_by_one.emplace_back(s, h);
      const Vec3 local = q.conjugate() * (c[s] - centre);
      inside_seen += (local.cwiseAbs().array() < half.array()).all();
    }
    ASSERT_EQ(many.size(), one_by_one.size()) << "trial " << trial;
    for (std::size_t k = 0; k < many.size(); ++k) {
      ASSERT_EQ(many[k].first, one_by_one[k].first) << "trial " << trial;
      ASSERT_EQ(many[k].second.element, one_by_one[k].second.element);
      ASSERT_EQ(many[k].second.normal, one_by_one[k].second.normal) << "trial " << trial << " hit " << k;
      ASSERT_EQ(many[k].second.overlap, one_by_one[k].second.overlap) << "trial " << trial << " hit " << k;
    }
    hits_seen += many.size();
  }
  EXPECT_GT(hits_seen, 1000u);
  EXPECT_GT(inside_seen, 100u);
}

TEST(HertzMindlin, ForcesFollowTheEdemFormulas) {
  body::Material m{"m", 2500, 0.3, 3e9};
  const auto pair = body::make_pair_params(m, m, {0.5, 0.4, 0.0});
  Vec3 history = Vec3::Zero();
  const double r_eff = 0.005, m_eff = 0.01, delta = 1e-5;
  const HertzMindlinInput in{Vec3::UnitZ(), delta, Vec3(0.01, 0, -0.2), r_eff, m_eff};
  const auto out = hertz_mindlin(pair, in, history, 1e-7, ContactOptions{});
  const double e_star = m.shear_modulus / (1 - m.poisson_ratio);  // identical materials: E* = G/(1-nu)
  EXPECT_NEAR(pair.effective_youngs, e_star, 1e-6 * e_star);
  EXPECT_NEAR(out.normal_elastic, 4.0 / 3.0 * e_star * std::sqrt(r_eff) * std::pow(delta, 1.5), 1e-9);
  const double beta = std::log(0.5) / std::sqrt(std::log(0.5) * std::log(0.5) + kPi * kPi);
  const double s_n = 2 * e_star * std::sqrt(r_eff * delta);
  // Dashpot c_n = 2 sqrt(5/6) |beta| sqrt(S_n m*) opposing the approach: force -c_n v_n along n (spec §2.3).
  const double c_n = 2 * std::sqrt(5.0 / 6.0) * std::abs(beta) * std::sqrt(s_n * m_eff);
  EXPECT_NEAR(out.normal_damping, -c_n * -0.2, 1e-9);
  EXPECT_GT(out.normal_damping, 0.0);
  EXPECT_NEAR(history.x(), 0.01 * 1e-7, 1e-20);
  EXPECT_FALSE(out.sliding);
}

}  // namespace
}  // namespace cordem::contact
