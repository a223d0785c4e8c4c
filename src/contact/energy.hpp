// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Energy terms of a Hertz-Mindlin contact: the elastic energy its springs store and the energy its dashpots,
// its Coulomb slider and its rolling friction dissipate, stepped so that the budget of a world closes with the
// integrator's own update (docs/energy.md has the derivation).
#pragma once

#include "core/types.hpp"

namespace cordem::contact {

/// Power (W) of each force term of one contact on its two bodies at one force evaluation, with the bodies'
/// synchronous velocities (after the step's second half kick). Negative: the term takes energy from the bodies.
struct ContactPower {
  double normal_elastic = 0;      // F_n^el n . v
  double normal_damping = 0;      // F_n^d n . v
  double tangential_spring = 0;   // F_t,spring . v (while sliding: all of F_t, which is the truncated spring's force)
  double tangential_damping = 0;  // (F_t - F_t,spring) . v, zero while sliding
  double rolling = 0;             // tau_a . omega_a + tau_b . omega_b of the rolling torques
};

/// The force terms of one evaluation that the power split needs.
struct ContactForces {
  Vec3 normal;
  double normal_elastic = 0, normal_damping = 0;
  Vec3 tangential;         // F_t on body a
  Vec3 tangential_spring;  // -S_t xi (ignored while sliding)
  bool sliding = false;
  Vec3 rolling_a, rolling_b;  // rolling torques on the two bodies
};

/// The split of one evaluation's power; v is the relative velocity of the contact point (a minus b),
/// omega_a and omega_b the bodies' angular velocities.
inline ContactPower contact_power(const ContactForces& f, const Vec3& v, const Vec3& omega_a, const Vec3& omega_b) {
  ContactPower p;
  const double v_n = f.normal.dot(v);
  p.normal_elastic = f.normal_elastic * v_n;
  p.normal_damping = f.normal_damping * v_n;
  if (f.sliding) {
    p.tangential_spring = f.tangential.dot(v);
  } else {
    p.tangential_spring = f.tangential_spring.dot(v);
    p.tangential_damping = (f.tangential - f.tangential_spring).dot(v);
  }
  p.rolling = f.rolling_a.dot(omega_a) + f.rolling_b.dot(omega_b);
  return p;
}

/// Energy account of one contact or of a whole world (J).
struct EnergyAccount {
  // Stored now: the closed forms of the law, (2/5) F_n^el delta and S_t |xi|^2 / 2.
  double normal_elastic = 0;
  double tangential_elastic = 0;
  // Dissipated so far: minus the work of each dissipative term (>= 0 up to the sign of the half-step power).
  double normal_damping = 0;
  double tangential_damping = 0;
  double sliding = 0;  // Coulomb: the spring energy the cap removed (HertzMindlinResult::sliding_dissipation)
  double rolling = 0;
  // Work of the springs that their closed-form energy (and, for the tangential spring, the slider) does not
  // account for: for the normal spring the time discretisation (O(dt^2), docs/energy.md); for the tangential
  // spring also the non-conservative parts of the total-displacement Mindlin spring (stiffness changing with
  // delta, history projection), which are not small.
  double normal_residual = 0;
  double tangential_residual = 0;

  double elastic() const { return normal_elastic + tangential_elastic; }
  double dissipated() const { return normal_damping + tangential_damping + sliding + rolling; }
  double residual() const { return normal_residual + tangential_residual; }
  /// Minus the work of all the contact's forces on the bodies so far: what the budget adds to kinetic + potential.
  double total() const { return elastic() + dissipated() + residual(); }
  /// Minus the work of the normal force (elastic and damping) on the bodies so far.
  double normal_total() const { return normal_elastic + normal_damping + normal_residual; }
  EnergyAccount& operator+=(const EnergyAccount& o) {
    normal_elastic += o.normal_elastic;
    tangential_elastic += o.tangential_elastic;
    normal_damping += o.normal_damping;
    tangential_damping += o.tangential_damping;
    sliding += o.sliding;
    rolling += o.rolling;
    normal_residual += o.normal_residual;
    tangential_residual += o.tangential_residual;
    return *this;
  }
};

/// Advances an account over one step: from the evaluation whose power was `before` to the one whose power is
/// `now`, with the closed-form energies and the slider's dissipation of `now`. The work of each term over the
/// step is the trapezoid dt (P_before + P_now) / 2, which is exactly what the velocity-Verlet kicks do
/// (docs/energy.md).
inline void advance(EnergyAccount& a, const ContactPower& before, const ContactPower& now, double normal_elastic_energy,
                    double tangential_elastic_energy, double sliding_dissipation, double dt) {
  const double h = 0.5 * dt;
  const double w_ne = h * (before.normal_elastic + now.normal_elastic);
  const double w_nd = h * (before.normal_damping + now.normal_damping);
  const double w_ts = h * (before.tangential_spring + now.tangential_spring);
  const double w_td = h * (before.tangential_damping + now.tangential_damping);
  const double w_r = h * (before.rolling + now.rolling);
  a.normal_damping -= w_nd;
  a.tangential_damping -= w_td;
  a.rolling -= w_r;
  a.normal_residual += -w_ne - (normal_elastic_energy - a.normal_elastic);
  a.sliding += sliding_dissipation;
  a.tangential_residual += -w_ts - (tangential_elastic_energy - a.tangential_elastic) - sliding_dissipation;
  a.normal_elastic = normal_elastic_energy;
  a.tangential_elastic = tangential_elastic_energy;
}

/// A contact's energy record: what the power split needs from the force evaluation, the power of the latest
/// evaluation, and the account.
struct ContactEnergy {
  double tangential_stiffness = 0;  // S_t of the latest evaluation
  double sliding_dissipation = 0;   // of the latest evaluation
  Vec3 rolling_a = Vec3::Zero(), rolling_b = Vec3::Zero();
  ContactPower power;
  EnergyAccount account;
};

}  // namespace cordem::contact
