// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The Verlet neighbour lists never miss a contact: a fast, crowded scene of spheres and spinning clumps against
// every kind of wall finds, step by step, the same contacts in the same order (and ends in the same bits) as with
// the lists rebuilt every step, as with a skin large enough that they are rebuilt rarely, and as a brute-force
// search over all sphere pairs and all sphere-wall pairs. The same scene checks that contact results computed on
// request are those kept every step.
#include "support/world_builder.hpp"

#include "contact/wall_contact.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <memory>
#include <random>
#include <set>
#include <tuple>
#include <vector>

namespace cordem {
namespace {

constexpr double kSpacing = 4.4e-3;  // of the lattice the bodies start on
constexpr int kSites = 6;
constexpr double kBox = kSites * kSpacing;
constexpr double kRadius = 1e-3, kSmall = 0.7e-3;

body::Wall wall(const char* name, auto geometry) {
  body::Wall w;
  w.name = name;
  w.material = 1;
  w.geometry = geometry;
  return w;
}

// Spheres and clumps at up to 1 m/s and 300 rad/s in a box: a floor and three sides of planes, the x = 0 side a
// one-sided rectangle with three spheres starting behind it and crossing it, a two-triangle mesh shelf, a solid box
// obstacle, and a fixed sphere and a fixed clump; gravity. Soft spheres keep the crossing of the side tame.
integrate::World crowded_box(double skin, int threads, bool results_on_request = false,
                             body::Interaction interaction = {0.5, 0.4, 0.02}) {
  const auto m = testing::make_material(1e7, 0.3, 1200);
  const auto steel = testing::make_material(1e8, 0.3, 7800, "steel");
  const std::vector<Vec3> dumbbell = {Vec3(-0.8 * kRadius, 0, 0), Vec3(0.8 * kRadius, 0, 0)};
  const std::vector<Vec3> triangle = {Vec3(kRadius, 0, 0), Vec3(-0.5 * kRadius, 0.9 * kRadius, 0),
                                      Vec3(-0.5 * kRadius, -0.9 * kRadius, 0)};
  auto world = testing::make_world(
      {m, steel}, interaction,
      {testing::sphere_shape(kRadius), testing::sphere_shape(kSmall), testing::clump_shape(dumbbell, {kRadius, kRadius}),
       testing::clump_shape(triangle, {kSmall, kSmall, kRadius})},
      0.05 * body::rayleigh_time_step(kSmall, m), Vec3(0, 0, -9.81), {}, threads,
      {.fast_forward = false, .neighbour_skin = skin, .contact_results_on_request = results_on_request});
  world.add_wall(wall("floor", body::PlaneWall{Vec3::Zero(), Vec3::UnitZ()}));
  world.add_wall(wall("x1", body::PlaneWall{Vec3(kBox, 0, 0), -Vec3::UnitX()}));
  world.add_wall(wall("y0", body::PlaneWall{Vec3::Zero(), Vec3::UnitY()}));
  world.add_wall(wall("y1", body::PlaneWall{Vec3(0, kBox, 0), -Vec3::UnitY()}));
  body::RectangleWall side;
  side.center = Vec3(0, 0.5 * kBox, 0.5 * kBox);
  side.normal = Vec3::UnitX();
  side.axis_u = Vec3::UnitY();
  side.axis_v = Vec3::UnitZ();
  side.half_u = side.half_v = 0.5 * kBox;
  side.two_sided = false;
  world.add_wall(wall("x0", side));
  const double z = 0.35 * kBox;
  const std::vector<std::array<Vec3, 3>> soup = {
      {Vec3(0.5 * kBox, 0, z), Vec3(kBox, 0, z), Vec3(kBox, kBox, z + 0.002)},
      {Vec3(0.5 * kBox, 0, z), Vec3(kBox, kBox, z + 0.002), Vec3(0.5 * kBox, kBox, z + 0.002)}};
  world.add_wall(wall("shelf", body::MeshWall{std::make_shared<geometry::TriangleMesh>(geometry::weld_triangle_soup(soup, 0.0)),
                                              "shelf"}));
  world.add_wall(wall("block", body::SolidBoxWall{Vec3(0.25 * kBox, 0.5 * kBox, 0.15 * kBox),
                                                  Quat(Eigen::AngleAxisd(0.4, Vec3::UnitZ())), Vec3(2e-3, 3e-3, 3e-3)}));

  // Bodies on a jittered lattice of sites 4.4 mm apart (a bounding diameter is at most 4.1 mm), none touching a
  // wall or another at the start; a site where a body would touch a wall stays empty.
  std::mt19937_64 rng(20261223);
  std::uniform_real_distribution<double> jitter(-0.1e-3, 0.1e-3), vel(-0.6, 0.6), spin(-300.0, 300.0);
  constexpr double spacing = kSpacing;
  constexpr int sites = kSites;
  std::int64_t id = 0;
  std::vector<contact::WallHit> hits;
  for (int k = 0; k < sites; ++k)
    for (int j = 0; j < sites; ++j)
      for (int i = 0; i < sites; ++i) {
        const Vec3 x = Vec3(i + 0.5, j + 0.5, k + 0.5) * spacing + Vec3(jitter(rng), jitter(rng), jitter(rng));
        const auto shape = static_cast<body::TemplateId>(id % 4);
        hits.clear();
        for (const auto& w : world.walls())
          contact::sphere_wall_contacts(x, world.shapes()[shape].bounding_radius, w, nullptr, hits);
        if (!hits.empty()) continue;
        const Quat q(Eigen::AngleAxisd(0.2 * static_cast<double>(id), Vec3(vel(rng), vel(rng), 1.0).normalized()));
        world.add_body(shape, 0, x, Vec3(vel(rng), vel(rng), vel(rng)), q, Vec3(spin(rng), spin(rng), spin(rng)), id++);
      }
  // Behind the one-sided side, heading through it: the centres cross it near step 1700, where the side pushes a
  // sphere out with the overlap of its radius (a hard kick that makes the lists be rebuilt every step from then).
  for (int i = 0; i < 3; ++i)
    world.add_body(1, 0, Vec3(-2.1e-3, (i + 0.5) * spacing, (i + 1.5) * spacing), Vec3(0.6, 0, 0),
                   Quat::Identity(), Vec3::Zero(), id++);
  // The last sphere and clump of the lattice stay where they are.
  const std::size_t n = world.bodies().size() - 3;
  world.bodies().fixed[n - 1] = world.bodies().fixed[n - 2] = 1;
  world.initialize();
  return world;
}

using Key = std::tuple<std::int32_t, std::uint32_t, std::uint32_t>;  // (wall, sphere a, sphere b or element)

std::vector<Key> keys(const integrate::World& world) {
  std::vector<Key> out;
  for (const auto& c : world.contacts()) out.emplace_back(c.wall, c.sphere_a, c.sphere_b);
  return out;
}

// Every overlapping sphere pair of two bodies not both fixed, and every sphere-wall contact of a free body, by
// testing them all.
std::set<Key> brute_force(const integrate::World& world) {
  std::set<Key> out;
  std::uint32_t total = 0;
  for (std::size_t b = 0; b < world.bodies().size(); ++b)
    total += static_cast<std::uint32_t>(world.shapes()[world.bodies().shape[b]].radius.size());
  const auto& fixed = world.bodies().fixed;
  for (std::uint32_t i = 0; i < total; ++i) {
    const std::uint32_t bi = world.sphere_body(i);
    for (std::uint32_t j = i + 1; j < total; ++j) {
      const std::uint32_t bj = world.sphere_body(j);
      if (bi == bj || (fixed[bi] && fixed[bj])) continue;
      const double reach = world.sphere_radius(i) + world.sphere_radius(j);
      if ((world.sphere_center(i) - world.sphere_center(j)).squaredNorm() < reach * reach) out.emplace(-1, i, j);
    }
    if (fixed[bi]) continue;
    for (std::size_t w = 0; w < world.walls().size(); ++w) {
      std::vector<contact::WallHit> hits;
      // The mesh's triangle grid only speeds up the search: without it every triangle is tested.
      contact::sphere_wall_contacts(world.sphere_center(i), world.sphere_radius(i), world.walls()[w], nullptr, hits);
      for (const auto& h : hits) out.emplace(static_cast<std::int32_t>(w), i, h.element);
    }
  }
  return out;
}

TEST(NeighbourList, FindsTheContactsOfARebuildEveryStepAndOfABruteForceSearch) {
  constexpr int steps = 2000;
  auto lists = crowded_box(-1, 1);       // the default skin, a tenth of the smallest radius
  auto every_step = crowded_box(0, 1);   // skin 0: rebuilt every step, the search without lists
  auto wide = crowded_box(5e-3, 1);      // 5 mm: far more candidates, rebuilt rarely
  auto threads = crowded_box(-1, 2);
  ASSERT_DOUBLE_EQ(lists.neighbour_skin(), 0.1 * kSmall);
  std::vector<std::size_t> wall_contacts(lists.walls().size(), 0);
  std::size_t checked = 0;
  for (int s = 0; s < steps; ++s) {
    for (auto* w : {&lists, &every_step, &wide, &threads}) w->step();
    const auto found = keys(lists);
    ASSERT_EQ(found, keys(every_step)) << "step " << s;
    ASSERT_EQ(found, keys(wide)) << "step " << s;
    ASSERT_EQ(found, keys(threads)) << "step " << s;
    for (const auto& [w, a, b] : found)
      if (w >= 0) ++wall_contacts[static_cast<std::size_t>(w)];
    if (s % 7 == 0) {
      ASSERT_EQ(std::set<Key>(found.begin(), found.end()), brute_force(lists)) << "step " << s;
      ++checked;
    }
  }
  EXPECT_EQ(lists.state_hash(), every_step.state_hash());
  EXPECT_EQ(lists.state_hash(), wide.state_hash());
  EXPECT_EQ(lists.state_hash(), threads.state_hash());
  // The test means something: the lists were reused and rebuilt many times, and every wall was touched.
  EXPECT_EQ(every_step.neighbour_builds(), static_cast<std::uint64_t>(steps) + 1);
  EXPECT_GT(lists.neighbour_builds(), 10u);
  EXPECT_LT(lists.neighbour_builds(), static_cast<std::uint64_t>(steps) / 4);
  EXPECT_LT(wide.neighbour_builds(), lists.neighbour_builds());
  for (std::size_t w = 0; w < wall_contacts.size(); ++w) EXPECT_GT(wall_contacts[w], 0u) << lists.walls()[w].name;
  EXPECT_GT(checked, 280u);
}


std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

void expect_same_bits(const Vec3& a, const Vec3& b, const char* what, std::size_t k) {
  for (int i = 0; i < 3; ++i) EXPECT_EQ(bits(a[i]), bits(b[i])) << what << " of contact " << k;
}

// Results computed on request (WorldConfig::contact_results_on_request: the evaluation writes only the histories,
// contacts() evaluates again from the saved velocities and histories) against results kept every step: every
// field of every contact, bit for bit, at every 5th step of 2,000 of the crowded box (sliding and sticking contacts with
// rolling friction, every wall kind), and after the state is restored into a fresh world.
TEST(ContactResults, OnRequestAreTheBitsOfResultsKeptEveryStep) {
  auto kept = crowded_box(-1, 1);
  auto on_request = crowded_box(-1, 1, true);
  integrate::WorldState saved;
  int compared = 0, sliding = 0;
  for (int step = 0; step < 2000; ++step) {
    kept.step();
    on_request.step();
    ASSERT_EQ(kept.state_hash(), on_request.state_hash()) << "step " << step;
    if (step == 1500) saved = on_request.state();
    if (step % 5 != 0) continue;
    const auto& a = kept.contacts();
    const auto& b = on_request.contacts();
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(a[k].sphere_a, b[k].sphere_a);
      EXPECT_EQ(a[k].sphere_b, b[k].sphere_b);
      EXPECT_EQ(a[k].wall, b[k].wall);
      expect_same_bits(a[k].tangential_overlap, b[k].tangential_overlap, "history", k);
      expect_same_bits(a[k].normal, b[k].normal, "normal", k);
      expect_same_bits(a[k].point, b[k].point, "point", k);
      expect_same_bits(a[k].tangential, b[k].tangential, "tangential force", k);
      expect_same_bits(a[k].relative_velocity, b[k].relative_velocity, "relative velocity", k);
      expect_same_bits(a[k].torque_a, b[k].torque_a, "torque a", k);
      expect_same_bits(a[k].torque_b, b[k].torque_b, "torque b", k);
      EXPECT_EQ(bits(a[k].overlap), bits(b[k].overlap));
      EXPECT_EQ(bits(a[k].normal_elastic), bits(b[k].normal_elastic));
      EXPECT_EQ(bits(a[k].normal_damping), bits(b[k].normal_damping));
      EXPECT_EQ(bits(a[k].normal_stiffness), bits(b[k].normal_stiffness));
      EXPECT_EQ(bits(a[k].normal_damping_coefficient), bits(b[k].normal_damping_coefficient));
      EXPECT_EQ(bits(a[k].damping_mass), bits(b[k].damping_mass));
      EXPECT_EQ(a[k].sliding, b[k].sliding);
      sliding += a[k].sliding ? 1 : 0;
      ++compared;
    }
  }
  EXPECT_GT(compared, 1000);
  EXPECT_GT(sliding, 10);
  // The saved state brings what recomputing needs: a fresh world restored from it shows the contacts of step 1500.
  auto restored = crowded_box(-1, 1, true);
  restored.restore(saved);
  auto replay = crowded_box(-1, 1);
  for (int step = 0; step <= 1500; ++step) replay.step();
  ASSERT_EQ(restored.contacts().size(), replay.contacts().size());
  for (std::size_t k = 0; k < replay.contacts().size(); ++k) {
    expect_same_bits(restored.contacts()[k].normal, replay.contacts()[k].normal, "normal after restore", k);
    expect_same_bits(restored.contacts()[k].tangential, replay.contacts()[k].tangential, "force after restore", k);
    expect_same_bits(restored.contacts()[k].torque_a, replay.contacts()[k].torque_a, "torque after restore", k);
  }
}

// The rows of contacts() are recomputed in a block kept per thread, for every World the thread steps: one World's
// pair parameters must not stay in it for the next (whose table may sit at the freed one's address).
TEST(ContactResults, OnRequestUseTheirOwnWorldsParameters) {
  for (int round = 0; round < 3; ++round) {
    {
      auto first = crowded_box(-1, 1, true, {0.5, 0.1, 0.0});
      for (int step = 0; step < 300; ++step) first.step();
      ASSERT_FALSE(first.contacts().empty());
    }
    auto on_request = crowded_box(-1, 1, true, {0.3, 0.9, 0.05});  // first: it may get the freed table's place
    auto kept = crowded_box(-1, 1, false, {0.3, 0.9, 0.05});
    for (int step = 0; step < 300; ++step) kept.step(), on_request.step();
    const auto& a = kept.contacts();
    const auto& b = on_request.contacts();
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      expect_same_bits(a[k].tangential, b[k].tangential, "tangential force", k);
      EXPECT_EQ(bits(a[k].normal_damping), bits(b[k].normal_damping));
      expect_same_bits(a[k].torque_a, b[k].torque_a, "torque a", k);
    }
  }
}

}  // namespace
}  // namespace cordem
