// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Each contact law against closed-form results: the Hertz force and its elastic energy, the dashpot coefficient,
// the Coulomb cap, the rolling torques, and the energy terms over a prescribed loading-unloading cycle.
#include "contact/energy.hpp"
#include "contact/laws.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <variant>

namespace cordem::contact {
namespace {

const body::Material kMaize{"maize", 1164, 0.4, 1.37e8};

body::PairParams maize_pair(double restitution = 0.5, double friction = 0.372, double rolling = 0.0607) {
  return body::make_pair_params(kMaize, kMaize, {restitution, friction, rolling});
}

double e_star() { return kMaize.shear_modulus / (1 - kMaize.poisson_ratio); }  // identical materials: G / (1 - nu)
double g_star() { return kMaize.shear_modulus / (2 * (2 - kMaize.poisson_ratio)); }  // G / (2 (2 - nu))

TEST(ContactLaw, OptionsMapToTheNamedLaws) {
  EXPECT_TRUE(std::holds_alternative<EdemHertzMindlin>(make_law(ContactOptions{})));
  EXPECT_TRUE(std::holds_alternative<LiggghtsHertzMindlin>(make_law(ContactOptions::liggghts())));
  ContactOptions o;
  o.rolling = RollingModel::none;
  o.history_update = HistoryUpdate::rotate_then_add;
  const ContactLaw law = make_law(o);
  EXPECT_TRUE((std::holds_alternative<HertzMindlinLaw<RotateThenAdd, NoRolling>>(law)));
  o = ContactOptions::liggghts();
  o.rolling_lever = RollingLever::sphere_radius;  // an EDEM-only key: the LIGGGHTS law ignores it
  const ContactLaw mapped = make_law(o);
  const auto& liggghts = std::get<LiggghtsHertzMindlin>(mapped);
  EXPECT_EQ(liggghts.rules.coulomb_limit, CoulombLimit::total);
  EXPECT_FALSE(liggghts.rules.clip_attractive);
  EXPECT_EQ(liggghts.rolling.force, RollingForce::elastic);
}

TEST(ContactLaw, HertzForceAndElasticEnergyFollowTheClosedForms) {
  const auto pair = maize_pair();
  EXPECT_NEAR(pair.effective_youngs, e_star(), 1e-9 * e_star());
  EXPECT_NEAR(pair.effective_shear, g_star(), 1e-9 * g_star());
  const double r_eff = 0.002;
  for (double delta : {1e-7, 3e-6, 2e-5}) {
    Vec3 history = Vec3::Zero();
    const HertzMindlinInput in{Vec3::UnitZ(), delta, Vec3::Zero(), r_eff, 1e-4};
    const auto r = EdemHertzMindlin{}.evaluate(pair, in, history, 1e-7);
    const double force = 4.0 / 3.0 * e_star() * std::sqrt(r_eff) * std::pow(delta, 1.5);
    EXPECT_NEAR(r.normal_elastic, force, 1e-12 * force);
    EXPECT_NEAR(r.normal_stiffness, 2 * e_star() * std::sqrt(r_eff * delta), 1e-12 * r.normal_stiffness);
    EXPECT_NEAR(r.tangential_stiffness, 8 * g_star() * std::sqrt(r_eff * delta), 1e-9 * r.tangential_stiffness);
    // The stored energy is the integral of the force over the overlap, (8/15) E* sqrt(R*) delta^2.5; Simpson's
    // rule on F(x) = (4/3) E* sqrt(R*) x^1.5 with 2000 intervals is independent of it and accurate to ~1e-9.
    const double energy = 8.0 / 15.0 * e_star() * std::sqrt(r_eff) * std::pow(delta, 2.5);
    EXPECT_NEAR(r.normal_elastic_energy(delta), energy, 1e-12 * energy);
    const int n = 2000;
    double simpson = 0;
    for (int i = 0; i <= n; ++i) {
      const double x = delta * i / n;
      const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
      simpson += w * 4.0 / 3.0 * e_star() * std::sqrt(r_eff) * std::pow(x, 1.5);
    }
    simpson *= delta / n / 3;
    EXPECT_NEAR(simpson, energy, 1e-8 * energy);
  }
}

TEST(ContactLaw, DashpotCoefficientGivesTheRestitutionDampingRatio) {
  for (double e : {0.2, 0.5, 0.9}) {
    const auto pair = maize_pair(e);
    const double beta = std::log(e) / std::sqrt(std::log(e) * std::log(e) + kPi * kPi);
    EXPECT_NEAR(pair.damping_ratio, beta, 1e-14);
    const double r_eff = 0.003, m_eff = 2e-4, delta = 5e-6, v_n = -0.4;
    Vec3 history = Vec3::Zero();
    const HertzMindlinInput in{Vec3::UnitX(), delta, Vec3(v_n, 0.01, 0), r_eff, m_eff};
    for (const ContactLaw& law : {make_law(ContactOptions{}), make_law(ContactOptions::liggghts())}) {
      history.setZero();
      const auto r = std::visit([&](const auto& l) { return l.evaluate(pair, in, history, 1e-7); }, law);
      const double s_n = 2 * e_star() * std::sqrt(r_eff * delta);
      const double c_n = 2 * std::sqrt(5.0 / 6.0) * std::abs(beta) * std::sqrt(s_n * m_eff);
      EXPECT_NEAR(r.normal_damping_coefficient, c_n, 1e-12 * c_n);
      EXPECT_NEAR(r.normal_damping, -c_n * v_n, 1e-12 * c_n * std::abs(v_n));
      // Tangential dashpot on the same coefficient with S_t: F_t = -S_t xi - c_t v_t, xi = v_t dt.
      const double s_t = 8 * g_star() * std::sqrt(r_eff * delta);
      const double c_t = 2 * std::sqrt(5.0 / 6.0) * std::abs(beta) * std::sqrt(s_t * m_eff);
      EXPECT_FALSE(r.sliding);
      EXPECT_NEAR(r.tangential.y(), -s_t * 0.01 * 1e-7 - c_t * 0.01, 1e-9 * c_t * 0.01);
    }
  }
}

TEST(ContactLaw, CoulombCapMultipliesTheElasticForceInEdemAndTheTotalInLiggghts) {
  const auto pair = maize_pair();
  const double r_eff = 0.002, delta = 4e-6, v_n = -0.3;
  const HertzMindlinInput in{Vec3::UnitZ(), delta, Vec3(0.5, 0, v_n), r_eff, 1e-4};
  const Vec3 start(-1e-4, 2e-5, 0);  // a history far beyond the cone
  const double s_t = 8 * g_star() * std::sqrt(r_eff * delta);
  {
    Vec3 history = start;
    const auto r = EdemHertzMindlin{}.evaluate(pair, in, history, 1e-7);
    ASSERT_TRUE(r.sliding);
    EXPECT_NEAR(r.tangential.norm(), pair.static_friction * r.normal_elastic, 1e-12 * r.normal_elastic);
    // The force keeps the spring's direction and the history is truncated to it: F_t = -S_t xi.
    const Vec3 trial = -s_t * (start + Vec3(0.5, 0, 0) * 1e-7);
    EXPECT_NEAR(r.tangential.normalized().dot(trial.normalized()), 1.0, 1e-14);
    EXPECT_NEAR((r.tangential + s_t * history).norm(), 0.0, 1e-9 * r.tangential.norm());
  }
  {
    Vec3 history = start;
    const LiggghtsHertzMindlin law{{CoulombLimit::total, false, true}, {}};
    const auto r = law.evaluate(pair, in, history, 1e-7);
    ASSERT_TRUE(r.sliding);
    EXPECT_GT(r.normal_damping, 0.0);
    EXPECT_NEAR(r.tangential.norm(), pair.static_friction * r.normal_total(), 1e-12 * r.normal_total());
  }
}

TEST(ContactLaw, RollingTorquesFollowEdemAndLiggghts) {
  const auto pair = maize_pair();
  HertzMindlinResult r;
  r.normal_elastic = 2.0;
  r.normal_damping = 0.5;
  RollingInput in;
  in.normal = Vec3::UnitZ();
  in.omega_a = Vec3(3, 0, 4);  // |omega_a| = 5
  in.omega_b = Vec3(0, -2, 0);
  in.arm_a = Vec3(0, 0, -0.004);
  in.arm_b = Vec3(0.001, 0, 0.003);
  in.radius_a = 0.0035;
  in.radius_b = 0.0025;
  in.effective_radius = 0.0035 * 0.0025 / 0.006;
  const double mu_r = pair.rolling_friction;
  {
    // EDEM: -mu_r |F_n| R_I omega_I / |omega_I| on each body, R_I the centre-of-mass distance, F_n the total force.
    const auto t = EdemRolling{}.torques(mu_r, r, in);
    EXPECT_NEAR((t.a - (-mu_r * 2.5 * 0.004 / 5.0) * in.omega_a).norm(), 0.0, 1e-15);
    EXPECT_NEAR((t.b - (-mu_r * 2.5 * in.arm_b.norm() / 2.0) * in.omega_b).norm(), 0.0, 1e-15);
    const auto by_radius = EdemRolling{RollingLever::sphere_radius, RollingForce::elastic, false}.torques(mu_r, r, in);
    EXPECT_NEAR((by_radius.a - (-mu_r * 2.0 * 0.0035 / 5.0) * in.omega_a).norm(), 0.0, 1e-15);
    in.wall = true;
    EXPECT_TRUE(EdemRolling{}.torques(mu_r, r, in).b.isZero(0.0));
    in.wall = false;
  }
  {
    // LIGGGHTS cdt: relative omega projected on the tangent plane, R*, elastic force, equal and opposite.
    const auto t = LiggghtsRolling{}.torques(mu_r, r, in);
    const Vec3 w_rel(3, 2, 0);  // (omega_a - omega_b) without its normal part
    EXPECT_NEAR((t.a - (-mu_r * 2.0 * in.effective_radius / w_rel.norm()) * w_rel).norm(), 0.0, 1e-15);
    EXPECT_NEAR((t.a + t.b).norm(), 0.0, 0.0);
  }
  EXPECT_TRUE(NoRolling{}.torques(mu_r, r, in).a.isZero(0.0));
}

// A prescribed normal approach and return, delta(t) = delta0 sin(w t) for 0 <= t <= pi/w, with the relative
// velocity -d delta/dt along n and a constant tangential velocity, fed to the law step by step; the energy terms
// are stepped as World does (advance with the trapezoid of the powers).
struct Cycle {
  EnergyAccount account;
  double peak_normal_energy = 0;
  double peak_overlap = 0;
};

Cycle run_cycle(const body::PairParams& pair, int steps, double tangential_speed) {
  const double delta0 = 1e-5, w = 2e4, r_eff = 0.002, m_eff = 1e-4;
  const double dt = kPi / w / steps;
  const EdemHertzMindlin law{};
  Cycle out;
  Vec3 history = Vec3::Zero();
  ContactPower before;
  for (int i = 1; i < steps; ++i) {
    const double t = i * dt;
    const double delta = delta0 * std::sin(w * t);
    const Vec3 v(tangential_speed, 0, -delta0 * w * std::cos(w * t));
    const HertzMindlinInput in{Vec3::UnitZ(), delta, v, r_eff, m_eff};
    const auto r = law.evaluate(pair, in, history, dt);
    const ContactForces f{Vec3::UnitZ(), r.normal_elastic, r.normal_damping, r.tangential,
                          Vec3(-r.tangential_stiffness * history), r.sliding, Vec3::Zero(), Vec3::Zero()};
    const ContactPower now = contact_power(f, v, Vec3::Zero(), Vec3::Zero());
    advance(out.account, before, now, r.normal_elastic_energy(delta), 0.5 * r.tangential_stiffness * history.squaredNorm(),
            r.sliding_dissipation, dt);
    before = now;
    if (r.normal_elastic_energy(delta) > out.peak_normal_energy) {
      out.peak_normal_energy = r.normal_elastic_energy(delta);
      out.peak_overlap = delta;
    }
  }
  advance(out.account, before, ContactPower{}, 0.0, 0.0, 0.0, dt);  // the contact ends at t = pi / w
  return out;
}

TEST(ContactLaw, EnergyOfALoadingUnloadingCycleMatchesTheAnalyticIntegrals) {
  const auto pair = maize_pair(0.5, 0.372, 0.0);
  const double delta0 = 1e-5, w = 2e4, r_eff = 0.002, m_eff = 1e-4;
  // Normal dashpot: integral of c_n v_n^2 dt with c_n = c0 delta^(1/4), c0 = 2 sqrt(5/6) |beta| sqrt(2 E* sqrt(R*) m*):
  // c0 delta0^(1/4) (delta0 w)^2 / w * integral_0^pi sin^(1/4) x cos^2 x dx = ... * B(5/8, 3/2).
  const double c0 = 2 * std::sqrt(5.0 / 6.0) * std::abs(pair.damping_ratio) * std::sqrt(2 * e_star() * std::sqrt(r_eff) * m_eff);
  const double beta_fn = std::tgamma(5.0 / 8.0) * std::tgamma(1.5) / std::tgamma(5.0 / 8.0 + 1.5);
  const double damping = c0 * std::pow(delta0, 0.25) * delta0 * delta0 * w * beta_fn;
  const double peak = 8.0 / 15.0 * e_star() * std::sqrt(r_eff) * std::pow(delta0, 2.5);

  const Cycle coarse = run_cycle(pair, 4000, 0.0), fine = run_cycle(pair, 8000, 0.0);
  // The trapezoid is second order, but c_n ~ delta^(1/4) makes c_n v_n^2 ~ t^(1/4) at the ends: the error falls
  // like dt^1.25 (measured: -7.0e-5 relative at 4000 steps, -3.0e-5 at 8000, ratio 2.38 = 2^1.25).
  EXPECT_NEAR(fine.account.normal_damping, damping, 5e-5 * damping);
  EXPECT_LT(std::abs(fine.account.normal_damping - damping), std::abs(coarse.account.normal_damping - damping));
  EXPECT_NEAR(fine.peak_normal_energy, peak, 1e-6 * peak);  // the step grid's closest point to the peak: O(dt^2)
  // Over the whole cycle the Hertz spring gives back what it took. The prescribed cycle is symmetric in time, so
  // the trapezoid's errors of loading and unloading cancel and what is left is round-off (measured: 1e-17 of the
  // peak energy); in a World the motion is not symmetric and the residual is O(dt^2) (energy_test.cpp).
  EXPECT_NEAR(fine.account.normal_residual, 0.0, 1e-12 * peak);
  EXPECT_EQ(fine.account.normal_elastic, 0.0);
  EXPECT_EQ(fine.account.tangential_damping, 0.0);
  EXPECT_EQ(fine.account.sliding, 0.0);
}

TEST(ContactLaw, ConstantOverlapSpringAndSliderFollowTheirClosedForms) {
  // At a constant overlap S_t is constant and the spring is linear: its trapezoid work is exactly the change of
  // S_t |xi|^2 / 2. Once the spring reaches the cone the slider dissipates mu F_n |v_t| per unit time.
  const auto pair = maize_pair(0.5, 0.372, 0.0);
  const double delta = 4e-6, r_eff = 0.002, v_t = 0.02, dt = 1e-8;
  const EdemHertzMindlin law{{CoulombLimit::elastic, false, false}, {}};  // no tangential dashpot
  Vec3 history = Vec3::Zero();
  EnergyAccount account;
  ContactPower before;
  int first_slide = -1;
  const int steps = 20000;
  HertzMindlinResult r;
  for (int i = 0; i < steps; ++i) {
    const Vec3 v(v_t, 0, 0);
    r = law.evaluate(pair, {Vec3::UnitZ(), delta, v, r_eff, 1e-4}, history, dt);
    const ContactForces f{Vec3::UnitZ(), r.normal_elastic, r.normal_damping, r.tangential,
                          Vec3(-r.tangential_stiffness * history), r.sliding, Vec3::Zero(), Vec3::Zero()};
    const ContactPower now = contact_power(f, v, Vec3::Zero(), Vec3::Zero());
    if (i == 0) {
      account.normal_elastic = r.normal_elastic_energy(delta);
      account.tangential_elastic = 0.5 * r.tangential_stiffness * history.squaredNorm();
    } else {
      advance(account, before, now, r.normal_elastic_energy(delta), 0.5 * r.tangential_stiffness * history.squaredNorm(),
              r.sliding_dissipation, dt);
    }
    before = now;
    if (r.sliding && first_slide < 0) first_slide = i;
  }
  ASSERT_GT(first_slide, 0);
  ASSERT_LT(first_slide, steps / 2);
  const double cap = pair.static_friction * r.normal_elastic;
  EXPECT_NEAR(account.tangential_elastic, cap * cap / (2 * r.tangential_stiffness), 1e-9 * account.tangential_elastic);
  // Sliding steps: each takes the trial spring's excess over the cap, S_t (|xi_c + v dt|^2 - |xi_c|^2) / 2 =
  // mu F_n |v_t| dt (1 + |v_t| dt / (2 |xi_c|)): the rate to 1e-4 here (|v_t| dt = 2e-10 m, |xi_c| = 1.3 um), plus
  // the transition step.
  const double sliding_time = (steps - 1 - first_slide) * dt;
  EXPECT_NEAR(account.sliding, cap * v_t * sliding_time, 2e-4 * cap * v_t * sliding_time);
  // What the slider took beyond the tangential work is the spring's (tiny) discretisation residual.
  EXPECT_NEAR(account.tangential_residual, 0.0, 2e-4 * account.sliding);
  EXPECT_NEAR(account.normal_residual, 0.0, 0.0);
}

}  // namespace
}  // namespace cordem::contact
