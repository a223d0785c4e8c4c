// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The vectorised sweep of each law against the law evaluated one contact at a time on Vec3 (the path the closed-
// form tests of law_test.cpp check): every result bit for bit, on random contacts that stick, slide, touch walls,
// spin or not, for the preset rules (the vector loop) and others (the run-time loop), at block fills that are not
// multiples of the vector width.
#include "contact/law_sweep.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>
#include <type_traits>
#include <variant>

namespace cordem::contact {
namespace {

const body::Material kMaize{"maize", 1164, 0.4, 1.37e8};

struct Lane {
  body::PairParams pair;
  Vec3 normal, velocity, arm_a, arm_b, omega_a, omega_b, history;
  double overlap, radius_a, radius_b, radius_eff, mass;
  bool wall;
};

Lane random_lane(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto vec = [&](double scale) -> Vec3 { return Vec3(u(rng), u(rng), u(rng)) * scale; };
  Lane l;
  l.pair = body::make_pair_params(kMaize, kMaize, {0.2 + 0.3 * (u(rng) + 1.0), 0.5 * (u(rng) + 1.0), 0.1 * (u(rng) + 1.0)});
  l.normal = vec(1.0).normalized();
  l.overlap = 1e-6 * (1.5 + u(rng));
  l.velocity = vec(0.5);
  l.radius_a = 3e-3 * (1.2 + u(rng));
  l.radius_b = 3e-3 * (1.2 + u(rng));
  l.wall = u(rng) > 0.5;
  l.radius_eff = l.wall ? l.radius_a : l.radius_a * l.radius_b / (l.radius_a + l.radius_b);
  l.mass = 1e-4 * (1.5 + u(rng));
  l.arm_a = vec(5e-3);
  l.arm_b = l.wall ? Vec3::Zero() : vec(5e-3);
  // A quarter of the lanes without spin: the rolling torque's zero branch.
  l.omega_a = u(rng) > 0.5 ? Vec3::Zero() : vec(30.0);
  l.omega_b = l.wall ? Vec3::Zero() : vec(30.0);
  // Histories from none (sticking) to far beyond the Coulomb cap (sliding).
  l.history = vec(1e-10 * std::pow(10.0, 2.5 * (u(rng) + 1.0)));
  return l;
}

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }
#define EXPECT_SAME_BITS(a, b) EXPECT_EQ(bits(a), bits(b)) << #a << " = " << (a) << ", " << #b << " = " << (b)
#define EXPECT_SAME_VEC(a, ax, ay, az) \
  EXPECT_SAME_BITS((a).x(), ax);        \
  EXPECT_SAME_BITS((a).y(), ay);        \
  EXPECT_SAME_BITS((a).z(), az)

template <class Law>
void expect_sweep_equals_single_evaluations(const Law& law, std::uint64_t seed, int& sliding, int& sticking) {
  std::mt19937_64 rng(seed);
  const double dt = 9.7e-7;
  for (std::size_t n : {std::size_t{1}, std::size_t{7}, kLawBlock}) {
    std::vector<Lane> lanes;
    LawBlock b;
    for (std::size_t j = 0; j < n; ++j) {
      const Lane l = random_lane(rng);
      lanes.push_back(l);
      b.nx[j] = l.normal.x(), b.ny[j] = l.normal.y(), b.nz[j] = l.normal.z();
      b.overlap[j] = l.overlap;
      b.vx[j] = l.velocity.x(), b.vy[j] = l.velocity.y(), b.vz[j] = l.velocity.z();
      b.effective_radius[j] = l.radius_eff, b.effective_mass[j] = l.mass;
      b.youngs[j] = l.pair.effective_youngs, b.shear[j] = l.pair.effective_shear;
      b.damping_ratio[j] = l.pair.damping_ratio, b.friction[j] = l.pair.static_friction;
      b.rolling_friction[j] = l.pair.rolling_friction;
      b.arm_ax[j] = l.arm_a.x(), b.arm_ay[j] = l.arm_a.y(), b.arm_az[j] = l.arm_a.z();
      b.arm_bx[j] = l.arm_b.x(), b.arm_by[j] = l.arm_b.y(), b.arm_bz[j] = l.arm_b.z();
      b.omega_ax[j] = l.omega_a.x(), b.omega_ay[j] = l.omega_a.y(), b.omega_az[j] = l.omega_a.z();
      b.omega_bx[j] = l.omega_b.x(), b.omega_by[j] = l.omega_b.y(), b.omega_bz[j] = l.omega_b.z();
      b.radius_a[j] = l.radius_a, b.radius_b[j] = l.radius_b;
      b.wall[j] = l.wall ? 1.0 : 0.0;
      b.xi_x[j] = l.history.x(), b.xi_y[j] = l.history.y(), b.xi_z[j] = l.history.z();
    }
    sweep(law, b, n, dt, false, true);
    for (std::size_t j = 0; j < n; ++j) {
      const Lane& l = lanes[j];
      SCOPED_TRACE(testing::Message() << "lane " << j << " of " << n << (l.wall ? ", wall" : "") << ", omega_a " << l.omega_a.norm());
      Vec3 history = l.history;
      const HertzMindlinResult r = law.evaluate(l.pair, {l.normal, l.overlap, l.velocity, l.radius_eff, l.mass}, history, dt);
      const Vec3 f = (r.normal_elastic + r.normal_damping) * l.normal + r.tangential;
      const RollingTorques t = law.rolling_torques(
          l.pair, r, {l.normal, l.omega_a, l.omega_b, l.arm_a, l.arm_b, l.radius_a, l.radius_b, l.radius_eff, l.wall});
      // Without a rolling model nothing is added (adding +0 would turn a -0 torque, as a clipped, sliding contact
      // with no force gives, into +0).
      constexpr bool rolling = !std::is_same_v<typename Law::rolling_type, NoRolling>;
      const Vec3 torque_a = rolling ? Vec3(l.arm_a.cross(f) + t.a) : Vec3(l.arm_a.cross(f));
      const Vec3 torque_b = l.wall ? Vec3::Zero() : rolling ? Vec3(l.arm_b.cross(-f) + t.b) : Vec3(l.arm_b.cross(-f));
      EXPECT_SAME_BITS(r.normal_elastic, b.normal_elastic[j]);
      EXPECT_SAME_BITS(r.normal_damping, b.normal_damping[j]);
      EXPECT_SAME_BITS(r.normal_stiffness, b.normal_stiffness[j]);
      EXPECT_SAME_BITS(r.normal_damping_coefficient, b.normal_damping_coefficient[j]);
      EXPECT_SAME_BITS(r.tangential_stiffness, b.tangential_stiffness[j]);
      EXPECT_SAME_BITS(r.sliding_dissipation, b.sliding_dissipation[j]);
      EXPECT_EQ(r.sliding, b.sliding[j] != 0.0);
      EXPECT_SAME_VEC(history, b.xi_x[j], b.xi_y[j], b.xi_z[j]);
      EXPECT_SAME_VEC(r.tangential, b.ft_x[j], b.ft_y[j], b.ft_z[j]);
      EXPECT_SAME_VEC(f, b.f_x[j], b.f_y[j], b.f_z[j]);
      EXPECT_SAME_VEC(torque_a, b.torque_ax[j], b.torque_ay[j], b.torque_az[j]);
      EXPECT_SAME_VEC(torque_b, b.torque_bx[j], b.torque_by[j], b.torque_bz[j]);
      EXPECT_SAME_VEC(t.a, b.rolling_ax[j], b.rolling_ay[j], b.rolling_az[j]);
      EXPECT_SAME_VEC(t.b, b.rolling_bx[j], b.rolling_by[j], b.rolling_bz[j]);
      (r.sliding ? sliding : sticking) += 1;
    }
  }
}

TEST(LawSweep, EveryLawGivesTheBitsOfItsSingleEvaluations) {
  std::vector<ContactOptions> options{ContactOptions{}, ContactOptions::liggghts()};
  for (HistoryUpdate h : {HistoryUpdate::project_then_add, HistoryUpdate::add_then_project, HistoryUpdate::rotate_then_add})
    for (RollingModel m : {RollingModel::none, RollingModel::edem_cdt, RollingModel::liggghts_cdt}) {
      ContactOptions o;
      o.history_update = h;
      o.rolling = m;
      options.push_back(o);
      // Rules other than the presets' run the loop with the rules read at run time.
      o.coulomb_limit = CoulombLimit::total;
      o.clip_attractive = true;
      o.tangential_damping = false;
      o.rolling_lever = RollingLever::sphere_radius;
      o.rolling_force = RollingForce::elastic;
      o.rolling_tangent_projection = true;
      options.push_back(o);
    }
  int sliding = 0, sticking = 0;
  std::uint64_t seed = 1;
  for (const ContactOptions& o : options) {
    SCOPED_TRACE(testing::Message() << "history " << static_cast<int>(o.history_update) << " rolling " << static_cast<int>(o.rolling) << " coulomb " << static_cast<int>(o.coulomb_limit));
    std::visit([&](const auto& law) { expect_sweep_equals_single_evaluations(law, seed++, sliding, sticking); },
               make_law(o));
  }
  // Both outcomes of the Coulomb cap were exercised in numbers.
  EXPECT_GT(sliding, 100);
  EXPECT_GT(sticking, 100);
}

}  // namespace
}  // namespace cordem::contact
