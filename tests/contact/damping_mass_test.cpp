// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The dashpot mass of clump contacts (contact::DampingMass): each rule's mass against a hand computation, the
// grain-level damping scale k against its closed form, the COR that k predicts, and the mirrored wedge collision
// in which friction does no work.
#include "analysis/collision_analysis.hpp"
#include "analysis/impulse_velocity.hpp"
#include "body/material.hpp"
#include "calibrate/inputs.hpp"
#include "scene/collision_config.hpp"
#include "scene/collision_run.hpp"
#include "scene/pair_damping.hpp"
#include "support/world_builder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace cordem {
namespace {

using contact::DampingMass;

constexpr DampingMass kRules[] = {DampingMass::edem, DampingMass::contact_point, DampingMass::contact_point_shared,
                                  DampingMass::element, DampingMass::sphere_share};
constexpr double kRadius = 0.002;
constexpr double kDensity = 1200;
constexpr double kRestitution = 0.5;

body::Material grain_material() { return testing::make_material(1e8, 0.3, kDensity); }

double sphere_mass() { return kDensity * 4.0 / 3.0 * kPi * kRadius * kRadius * kRadius; }

// COR of one EDEM Hertz contact whose damping ratio is k beta: the inverse of beta = ln e / sqrt(ln^2 e + pi^2)
// (spec §2.3), since the law's COR depends on beta alone (V3).
double cor_for_scaled_damping(double k, double e) {
  const double beta = k * body::damping_ratio_from_restitution(e);
  return std::exp(kPi * beta / std::sqrt(1.0 - beta * beta));
}

integrate::World make_world(const std::vector<body::Shape>& shapes, DampingMass rule, int threads = 1) {
  contact::ContactOptions opt;
  opt.damping_mass = rule;
  const auto m = grain_material();
  // Frictionless and without rolling friction: the tests are about the normal dashpot.
  return testing::make_world({m, testing::rigid_material(0.3)}, {kRestitution, 0.0, 0.0}, shapes,
                             0.01 * body::rayleigh_time_step(kRadius, m), Vec3::Zero(), opt, threads);
}

// Two disjoint spheres at x = -a and x = +a: mass, centre of mass and inertia by hand, not by the union code.
constexpr double kHalfSpan = 1.5 * kRadius;  // a; the spheres are kRadius apart, so no sphere touches two
body::Shape dumbbell() {
  return testing::clump_shape({Vec3(-kHalfSpan, 0, 0), Vec3(kHalfSpan, 0, 0)}, {kRadius, kRadius});
}
double dumbbell_mass() { return 2.0 * sphere_mass(); }
// About any axis through the centre perpendicular to the dumbbell: 2 (2/5 m r^2 + m a^2).
double dumbbell_cross_inertia() {
  return 2.0 * sphere_mass() * (0.4 * kRadius * kRadius + kHalfSpan * kHalfSpan);
}

struct Impact {
  std::vector<integrate::Contact> first_contacts;  // the contacts of the first step in contact
  scene::PairDamping pairs;
  Vec3 v0_before, v1_before, v0_after, v1_after;
  double k_first = std::numeric_limits<double>::quiet_NaN();
};

// Steps bodies 0 and 1 through one impact, metering it as the collision test does.
Impact run_impact(integrate::World& world) {
  world.initialize();
  Impact out;
  out.v0_before = world.bodies().velocity[0];
  out.v1_before = world.bodies().velocity[1];
  scene::PairDampingMeter meter(body::damping_ratio_from_restitution(kRestitution));
  const double dt = world.config().time_step;
  bool touched = false;
  for (long s = 0; s < 1'000'000; ++s) {
    world.step();
    meter.add_step(world, dt);
    if (!world.contacts().empty()) {
      if (!touched) {
        out.first_contacts = world.contacts();
        out.k_first = scene::damping_scale_k(world, body::damping_ratio_from_restitution(kRestitution));
      }
      touched = true;
    } else if (touched) {
      break;
    }
  }
  EXPECT_TRUE(touched);
  out.pairs = meter.result();
  out.v0_after = world.bodies().velocity[0];
  out.v1_after = world.bodies().velocity[1];
  return out;
}

double centroid_cor(const Impact& i, const Vec3& n) {
  return -(i.v0_after - i.v1_after).dot(n) / (i.v0_before - i.v1_before).dot(n);
}

// ---- Single spheres: every rule is the single Hertz contact ------------------------------------------------------

TEST(DampingMass, CentralSphereCollisionGivesTheInputCorForEveryRule) {
  for (DampingMass rule : kRules) {
    auto world = make_world({testing::sphere_shape(kRadius)}, rule);
    world.add_body(0, 0, Vec3(-1.01 * kRadius, 0, 0), Vec3(0.5, 0, 0), Quat::Identity(), Vec3::Zero(), 0);
    world.add_body(0, 0, Vec3(1.01 * kRadius, 0, 0), Vec3(-0.5, 0, 0), Quat::Identity(), Vec3::Zero(), 1);
    const Impact i = run_impact(world);
    ASSERT_EQ(i.first_contacts.size(), 1u);
    // m1 m2 / (m1 + m2) = m/2 for every rule: a sphere is its own element and its own body, with r x n = 0.
    EXPECT_NEAR(i.first_contacts[0].damping_mass, 0.5 * sphere_mass(), 1e-12 * sphere_mass()) << to_string(rule);
    EXPECT_EQ(i.pairs.max_pairs, 1);
    EXPECT_NEAR(i.pairs.damping_scale_k, 1.0, 1e-12) << to_string(rule);
    // Verification case V3: the EDEM law returns the input e within 0.002 at 1 % of the Rayleigh step.
    EXPECT_NEAR(centroid_cor(i, Vec3::UnitX()), kRestitution, 0.002) << to_string(rule);
  }
}

// ---- Two dumbbells broadside: two element pairs at once, no rotation --------------------------------------------
// Both lie along x and approach along y, so the pairs (+a, +a) and (-a, -a) touch together, symmetrically: the
// bodies only translate, the grain-level contact is at the midpoint with m_eff = M/2 (lever along the normal), and
// two identical Hertz springs in parallel act as one Hertz contact whose damping ratio is k beta.

struct BroadsideCase {
  DampingMass rule;
  double pair_mass;  // each pair's dashpot mass
  double k;          // closed form
};

std::vector<BroadsideCase> broadside_cases() {
  const double m = sphere_mass(), big_m = dumbbell_mass(), i_cross = dumbbell_cross_inertia();
  // One pair at lever (+-a, r, 0) with n along y: (r x n) = (0, 0, +-a), so each body adds 1/M + a^2 / I.
  const double contact_point = 1.0 / (2.0 * (1.0 / big_m + kHalfSpan * kHalfSpan / i_cross));
  const double grain = 0.5 * big_m;  // m_eff at the midpoint
  // k = sum c_k / (2 sqrt(5/6) |beta| sqrt(S m_eff)) = N sqrt(S_1 m_k) / sqrt(N S_1 m_eff) = sqrt(N m_k / m_eff).
  const auto k = [&](double pair_mass) { return std::sqrt(2.0 * pair_mass / grain); };
  return {{DampingMass::edem, 0.5 * big_m, k(0.5 * big_m)},            // sqrt 2
          {DampingMass::contact_point, contact_point, k(contact_point)},
          {DampingMass::contact_point_shared, 0.5 * contact_point, k(0.5 * contact_point)},
          {DampingMass::element, 0.5 * m, k(0.5 * m)},                 // 1: each sphere as if alone
          {DampingMass::sphere_share, 0.5 * (0.5 * big_m), k(0.25 * big_m)}};
}

TEST(DampingMass, TwoPairsBroadsideHaveTheClosedFormMassAndK) {
  const double gap = 0.01 * kRadius;
  for (const BroadsideCase& c : broadside_cases()) {
    auto world = make_world({dumbbell()}, c.rule);
    world.add_body(0, 0, Vec3(0, -kRadius - gap, 0), Vec3(0, 0.5, 0), Quat::Identity(), Vec3::Zero(), 0);
    world.add_body(0, 0, Vec3(0, kRadius + gap, 0), Vec3(0, -0.5, 0), Quat::Identity(), Vec3::Zero(), 1);
    const Impact i = run_impact(world);
    const char* name = to_string(c.rule);
    ASSERT_EQ(i.first_contacts.size(), 2u) << name;
    for (const auto& contact : i.first_contacts) EXPECT_NEAR(contact.damping_mass, c.pair_mass, 1e-9 * c.pair_mass) << name;
    EXPECT_EQ(i.pairs.max_pairs, 2) << name;
    EXPECT_NEAR(i.pairs.mean_pairs, 2.0, 1e-12) << name;
    // The geometry does not change (pure translation), so k is the same at every step.
    EXPECT_NEAR(i.k_first, c.k, 1e-9 * c.k) << name;
    EXPECT_NEAR(i.pairs.damping_scale_k, c.k, 1e-9 * c.k) << name;
    EXPECT_NEAR(centroid_cor(i, Vec3::UnitY()), cor_for_scaled_damping(c.k, kRestitution), 0.002) << name;
  }
}

// ---- One pair at an eccentric point ----------------------------------------------------------------------------
// A sphere hits a resting dumbbell's +a sphere along y: one element pair whose lever on the dumbbell is (a, -r, 0),
// so m_eff = 1 / (1/M + a^2/I + 1/m). Here the grain-level contact is the pair itself: contact_point (shared or
// not) gives k = 1, the body-mass rules sqrt(m* / m_eff).

TEST(DampingMass, OneEccentricPairHasTheClosedFormMassAndK) {
  const double m = sphere_mass(), big_m = dumbbell_mass(), i_cross = dumbbell_cross_inertia();
  const double m_eff = 1.0 / (1.0 / big_m + kHalfSpan * kHalfSpan / i_cross + 1.0 / m);
  const struct {
    DampingMass rule;
    double pair_mass;
  } cases[] = {{DampingMass::edem, big_m * m / (big_m + m)},
               {DampingMass::contact_point, m_eff},
               {DampingMass::contact_point_shared, m_eff},
               {DampingMass::element, 0.5 * m},
               {DampingMass::sphere_share, 0.5 * m}};  // the dumbbell's half is one sphere's mass here
  for (const auto& c : cases) {
    auto world = make_world({dumbbell(), testing::sphere_shape(kRadius)}, c.rule);
    world.add_body(0, 0, Vec3::Zero(), Vec3::Zero(), Quat::Identity(), Vec3::Zero(), 0);
    world.add_body(1, 0, Vec3(kHalfSpan, 2.01 * kRadius, 0), Vec3(0, -0.5, 0), Quat::Identity(), Vec3::Zero(), 1);
    const Impact i = run_impact(world);
    const char* name = to_string(c.rule);
    ASSERT_EQ(i.first_contacts.size(), 1u) << name;
    EXPECT_NEAR(i.first_contacts[0].damping_mass, c.pair_mass, 1e-9 * c.pair_mass) << name;
    EXPECT_EQ(i.pairs.max_pairs, 1) << name;
    const double k = std::sqrt(c.pair_mass / m_eff);
    EXPECT_NEAR(i.k_first, k, 1e-9 * k) << name;
    // Over the contact the dumbbell turns by a few milliradians; m_eff depends on the lever's component across the
    // normal, which changes only to second order in that angle (1e-5), so the impulse-weighted k stays within
    // 1e-5 of the initial one (2e-7 measured). For the contact-point rules both masses follow the same geometry
    // and k stays 1 to round-off.
    const bool exact = c.rule == DampingMass::contact_point || c.rule == DampingMass::contact_point_shared;
    EXPECT_NEAR(i.pairs.damping_scale_k, k, exact ? 1e-9 : 1e-5 * k) << name;
  }
}

// ---- Walls --------------------------------------------------------------------------------------------------------

TEST(DampingMass, WallContactsTreatTheWallAsInfinitelyHeavy) {
  // The dumbbell falls flat on a rigid plane: both spheres touch it at once, at levers (+-a, 0, -r).
  const double m = sphere_mass(), big_m = dumbbell_mass(), i_cross = dumbbell_cross_inertia();
  const double contact_point = 1.0 / (1.0 / big_m + kHalfSpan * kHalfSpan / i_cross);
  const struct {
    DampingMass rule;
    double pair_mass;
  } cases[] = {{DampingMass::edem, big_m},
               {DampingMass::contact_point, contact_point},
               {DampingMass::contact_point_shared, 0.5 * contact_point},  // two pairs of one body with one wall
               {DampingMass::element, m},
               {DampingMass::sphere_share, 0.5 * big_m}};
  for (const auto& c : cases) {
    auto world = make_world({dumbbell()}, c.rule);
    testing::add_ground(world, 1);
    world.add_body(0, 0, Vec3(0, 0, 1.01 * kRadius), Vec3(0, 0, -0.5), Quat::Identity(), Vec3::Zero(), 0);
    world.initialize();
    while (world.contacts().empty()) world.step();
    ASSERT_EQ(world.contacts().size(), 2u);
    for (const auto& contact : world.contacts())
      EXPECT_NEAR(contact.damping_mass, c.pair_mass, 1e-9 * c.pair_mass) << to_string(c.rule);
  }
}

// ---- Sharing groups the pairs of each body pair, wherever they sit in the contact list -------------------------

TEST(DampingMass, SharedMassIsSplitWithinEachBodyPairByStiffness) {
  // A three-sphere clump touched by two dumbbells at rest, overlapping by different depths: the contact list,
  // sorted by sphere index, interleaves the two body pairs. Each pair k must get m_k S_k / sum over its own body
  // pair of S_j, with m_k the contact-point mass computed here from the impulse-velocity matrix.
  const std::vector<Vec3> tri = {Vec3(0, 0, 0), Vec3(3 * kRadius, 0, 0), Vec3(6 * kRadius, 0, 0)};
  auto world = make_world({testing::clump_shape(tri, {kRadius, kRadius, kRadius}), dumbbell()},
                          DampingMass::contact_point_shared);
  world.add_body(0, 0, Vec3::Zero(), Vec3::Zero(), Quat::Identity(), Vec3::Zero(), 0);
  // The clump's spheres sit at x = -3r, 0, 3r. Dumbbell 1 (spheres 3, 4) lies on spheres 1 and 2, dumbbell 2
  // (spheres 5, 6) under spheres 0 and 1, so the sorted list reads (0,5) (1,3) (1,6) (2,4): body pairs 0-2, 0-1,
  // 0-2, 0-1. Each dumbbell is turned a little so that its two overlaps differ.
  const double lift = 2 * kRadius - 0.02 * kRadius;
  world.add_body(1, 0, Vec3(1.5 * kRadius, lift, 0), Vec3::Zero(), Quat(Eigen::AngleAxisd(0.004, Vec3::UnitZ())),
                 Vec3::Zero(), 1);
  world.add_body(1, 0, Vec3(-1.5 * kRadius, -lift, 0), Vec3::Zero(), Quat(Eigen::AngleAxisd(-0.003, Vec3::UnitZ())),
                 Vec3::Zero(), 2);
  world.initialize();
  ASSERT_EQ(world.contacts().size(), 4u);
  const auto& b = world.bodies();
  const auto at_contact = [&](std::uint32_t body, const Vec3& point) {
    analysis::RigidBodyAtContact r;
    r.mass = b.mass[body];
    r.inertia = b.space_inertia(body);
    r.lever = point - b.position[body];
    return r;
  };
  ASSERT_NE(world.sphere_body(world.contacts()[0].sphere_b), world.sphere_body(world.contacts()[1].sphere_b))
      << "the two body pairs should interleave in the contact list";
  for (std::uint32_t other : {1u, 2u}) {
    std::vector<const integrate::Contact*> group;
    double total = 0;
    for (const auto& c : world.contacts())
      if (world.sphere_body(c.sphere_b) == other) group.push_back(&c), total += c.normal_stiffness;
    ASSERT_EQ(group.size(), 2u);
    // The overlaps differ, so the shares are not simply halves.
    EXPECT_GT(std::abs(group[0]->normal_stiffness - group[1]->normal_stiffness), 0.05 * total);
    for (const integrate::Contact* c : group) {
      const Mat3 mm = analysis::impulse_velocity_matrix(at_contact(0, c->point), at_contact(other, c->point));
      const double m_k = 1.0 / c->normal.dot(mm * c->normal);
      EXPECT_NEAR(c->damping_mass, m_k * c->normal_stiffness / total, 1e-12 * m_k) << "body pair 0-" << other;
    }
  }
}

// ---- The mirrored wedge collision ---------------------------------------------------------------------------------

scene::CollisionTestConfig mirrored_wedge(DampingMass rule) {
  scene::CollisionTestConfig c;
  const auto params = calibrate::read_parameters_file("");
  c.materials = scene::read_collision_materials(params.content, params.path);
  c.grain = scene::default_grain();
  c.mode = scene::CollisionMode::direct;
  c.impact_angle_deg = 60;
  c.impact_velocity = 0.9;
  c.input_cor = 0.474;
  c.perturb = false;  // grain 2 is the exact mirror image of grain 1 in X = 0
  c.damping = rule;
  return c;
}

TEST(DampingMass, MirroredWedgeCollisionDoesNoTangentialWork) {
  for (DampingMass rule : kRules) {
    const scene::CollisionTestResult r = scene::run_collision_test(mirrored_wedge(rule));
    const char* name = to_string(rule);
    const auto& rec = r.record;
    // Pair level: sum over samples of F_t . v_rel dt (the pair's own tangential force and relative velocity),
    // and the normal work the same way, with each sample standing for the interval up to the next one.
    double tangential = 0, normal = 0;
    int samples_in_contact = 0;
    for (std::size_t s = 0; s + 1 < rec.samples.size(); ++s) {
      const double dt = rec.samples[s + 1].time - rec.samples[s].time;
      for (std::size_t p = 0; p < rec.samples[s].contacts.size(); ++p) {
        const auto& pc = rec.samples[s].contacts[p];
        const Vec3& v = r.contact_extras[s][p].relative_velocity;
        tangential += pc.tangential_force.dot(v) * dt;
        normal += std::abs(pc.normal_force * pc.normal.dot(v)) * dt;
      }
      if (!rec.samples[s].contacts.empty()) ++samples_in_contact;
    }
    double stage_tangential = 0;
    for (const auto& st : r.collision.stages) stage_tangential += st.work_tangential;
    ASSERT_GT(normal, 0.0) << name;
    ASSERT_GT(samples_in_contact, 50) << name;
    // Round-off bound. The mirror image is exact up to the rounding of grain 2's pose (a few ulp of each
    // coordinate), so the pair normals leave the X axis by O(eps) and the relative velocity at each pair has an
    // O(eps) tangential part v_t; the tangential history integrates it, so |F_t| <= c eps n |F_n| after n steps,
    // and the pair's tangential power |F_t . v_t| is O(eps^2) |F_n v|. Giving no credit for the second eps,
    // |W_t| <= c eps N W_n over the N samples in contact; c = 16 covers the constants of the pose rounding (a
    // rotation matrix and a quaternion conversion). Measured: 1e-36 J against W_n = 3e-5 J, the eps^2 level;
    // turning one grain by 0.001 deg off the mirror pose gives 1e-9 W_n (quadratic in the angle), far above it.
    const double bound = 16.0 * std::numeric_limits<double>::epsilon() * samples_in_contact * normal;
    EXPECT_LE(std::abs(tangential), bound) << name << ": pair-level tangential work " << tangential << " J";
    EXPECT_LE(std::abs(stage_tangential), bound) << name << ": analyser's tangential work " << stage_tangential << " J";
    EXPECT_GE(r.max_pairs, 1) << name;
    EXPECT_TRUE(std::isfinite(r.damping_scale_k)) << name;
  }
}

}  // namespace
}  // namespace cordem
