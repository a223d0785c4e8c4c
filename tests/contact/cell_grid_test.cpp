// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The broad phase's cell list against a brute-force search over every pair: on random scenes (uniform, dense,
// degenerate, far from the origin, sparse enough to coarsen the grid) the candidate pairs include every pair
// closer than the cell size, each exactly once with i < j, and the touching pairs are exactly the brute force's.
#include "contact/cell_grid.hpp"

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

namespace cordem::contact {
namespace {

using Pair = std::pair<std::uint32_t, std::uint32_t>;

struct Scene {
  std::vector<Vec3> centers;
  std::vector<double> radii;
};

Scene random_scene(std::uint64_t seed, std::size_t n, const Vec3& lo, const Vec3& hi, double r_min, double r_max) {
  std::mt19937_64 rng(seed);
  Scene s;
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 c;
    for (int k = 0; k < 3; ++k) c[k] = std::uniform_real_distribution<double>(lo[k], hi[k])(rng);
    s.centers.push_back(c);
    s.radii.push_back(std::uniform_real_distribution<double>(r_min, r_max)(rng));
  }
  return s;
}

double largest_diameter(const Scene& s) {
  double d = 0;
  for (double r : s.radii) d = std::max(d, 2 * r);
  return d;
}

// Checks one scene; returns how many pairs touch (so a test can insist its scene is not trivially empty).
std::size_t expect_grid_matches_brute_force(const Scene& s, double cell_size, const std::string& what) {
  CellGrid grid;
  grid.build(s.centers, cell_size);
  std::set<Pair> candidates, touching;
  std::size_t calls = 0;
  grid.for_each_candidate_pair([&](std::uint32_t i, std::uint32_t j) {
    ++calls;
    EXPECT_LT(i, j) << what;
    candidates.insert({i, j});
    if ((s.centers[i] - s.centers[j]).norm() < s.radii[i] + s.radii[j]) touching.insert({i, j});
  });
  EXPECT_EQ(calls, candidates.size()) << what << ": a pair was reported twice";
  std::set<Pair> brute_touching;
  for (std::uint32_t i = 0; i < s.centers.size(); ++i)
    for (std::uint32_t j = i + 1; j < s.centers.size(); ++j) {
      const double d = (s.centers[i] - s.centers[j]).norm();
      if (d < cell_size) {
        EXPECT_TRUE(candidates.count({i, j})) << what << ": pair " << i << "," << j << " at " << d << " missed";
      }
      if (d < s.radii[i] + s.radii[j]) brute_touching.insert({i, j});
    }
  EXPECT_EQ(touching, brute_touching) << what;
  return brute_touching.size();
}

TEST(CellGrid, PairsFoundEqualABruteForceSearchOnRandomScenes) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    // Dense: 400 spheres of 0.5-1 mm in a 2 cm cube, many touching.
    const Scene dense = random_scene(seed, 400, Vec3(0, 0, 0), Vec3(0.02, 0.02, 0.02), 5e-4, 1e-3);
    EXPECT_GT(expect_grid_matches_brute_force(dense, largest_diameter(dense), "dense " + std::to_string(seed)), 10u);
    // A larger cell than needed (a clump's bounding diameter), negative coordinates far from the origin.
    const Scene far = random_scene(seed, 300, Vec3(-1e3 - 0.02, 5e2, -3), Vec3(-1e3, 5e2 + 0.02, -3 + 0.01), 4e-4, 9e-4);
    expect_grid_matches_brute_force(far, 3 * largest_diameter(far), "far " + std::to_string(seed));
    // Flat (every z equal) and a line: extents of zero along some axes.
    Scene flat = random_scene(seed, 200, Vec3(0, 0, 0), Vec3(0.01, 0.01, 0), 5e-4, 1e-3);
    expect_grid_matches_brute_force(flat, largest_diameter(flat), "flat " + std::to_string(seed));
    Scene line = random_scene(seed, 100, Vec3(0, 0, 0), Vec3(0.05, 0, 0), 5e-4, 1e-3);
    expect_grid_matches_brute_force(line, largest_diameter(line), "line " + std::to_string(seed));
    // Sparse over a huge box: the grid coarsens its cells (about 8 per sphere at most) and must still find
    // every close pair; a cluster of touching spheres sits in one corner.
    Scene sparse = random_scene(seed, 50, Vec3(0, 0, 0), Vec3(10, 10, 10), 5e-4, 1e-3);
    const Scene cluster = random_scene(seed + 100, 30, Vec3(0, 0, 0), Vec3(0.004, 0.004, 0.004), 5e-4, 1e-3);
    sparse.centers.insert(sparse.centers.end(), cluster.centers.begin(), cluster.centers.end());
    sparse.radii.insert(sparse.radii.end(), cluster.radii.begin(), cluster.radii.end());
    EXPECT_GT(expect_grid_matches_brute_force(sparse, largest_diameter(sparse), "sparse " + std::to_string(seed)), 0u);
  }
}

TEST(CellGrid, CoincidentAndSingleSpheresAndAnEmptySceneAreHandled) {
  Scene same;
  for (int i = 0; i < 5; ++i) {
    same.centers.push_back(Vec3(0.1, 0.2, 0.3));
    same.radii.push_back(1e-3);
  }
  EXPECT_EQ(expect_grid_matches_brute_force(same, 2e-3, "coincident"), 10u);  // all 5 choose 2
  Scene one;
  one.centers.push_back(Vec3(1, 2, 3));
  one.radii.push_back(1e-3);
  EXPECT_EQ(expect_grid_matches_brute_force(one, 2e-3, "one"), 0u);
  EXPECT_EQ(expect_grid_matches_brute_force(Scene{}, 2e-3, "empty"), 0u);
}

TEST(CellGrid, RefusesANonFiniteCentre) {
  CellGrid grid;
  const std::vector<Vec3> centers = {Vec3(0, 0, 0), Vec3(std::nan(""), 0, 0)};
  EXPECT_THROW(grid.build(centers, 1e-3), std::domain_error);
}

}  // namespace
}  // namespace cordem::contact
