// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// EDEM's Hertz-Mindlin (no slip) element contact (spec §2.2-2.5, §2.12) and the rolling torques (§2.7, §3.5).
// The rules the spec leaves open are types (the history update, the rolling model) or per-sweep constants of a
// law (contact/laws.hpp); this file holds the arithmetic they share.
#pragma once

#include "body/material.hpp"
#include "contact/options.hpp"
#include "core/types.hpp"

namespace cordem::contact {

struct HertzMindlinInput {
  Vec3 normal;          // unit, from element j into element i
  double overlap;       // delta_n > 0
  Vec3 relative_velocity;  // v_i - v_j at the contact point
  double effective_radius; // R*
  double effective_mass;   // m* of the dashpots (contact::DampingMass)
};

struct HertzMindlinResult {
  double normal_elastic = 0;  // F_n^el (>= 0), along normal
  double normal_damping = 0;  // -c_n v_n, along normal (sign as is)
  Vec3 tangential = Vec3::Zero();  // F_t on element i
  double normal_stiffness = 0;    // S_n = 2 E* sqrt(R* delta_n)
  double normal_damping_coefficient = 0;  // c_n = 2 sqrt(5/6) |beta| sqrt(S_n m*)
  double tangential_stiffness = 0;        // S_t = 8 G* sqrt(R* delta_n)
  /// Energy the Coulomb cap took from the spring in this evaluation: (|F_t,trial|^2 - |F_t|^2) / (2 S_t) >= 0.
  double sliding_dissipation = 0;
  bool sliding = false;
  double normal_total() const { return normal_elastic + normal_damping; }
  /// Elastic energy of the Hertz spring, integral of F_n^el d delta = (2/5) F_n^el delta = (8/15) E* sqrt(R*) delta^2.5.
  double normal_elastic_energy(double overlap) const { return 0.4 * normal_elastic * overlap; }
};

/// The normal and tangential rules of a law that are plain per-sweep constants (contact::ContactOptions).
struct HertzMindlinRules {
  CoulombLimit coulomb_limit = CoulombLimit::elastic;
  bool clip_attractive = false;
  bool tangential_damping = true;
};

/// Tangential-overlap updates between steps (spec §2.5), one type per rule.
struct ProjectThenAdd {
  static constexpr HistoryUpdate rule = HistoryUpdate::project_then_add;
  static void update(Vec3& xi, const Vec3& n, const Vec3& v_t, double dt) { xi = xi - xi.dot(n) * n + v_t * dt; }
};
struct AddThenProject {
  static constexpr HistoryUpdate rule = HistoryUpdate::add_then_project;
  static void update(Vec3& xi, const Vec3& n, const Vec3& v_t, double dt) {
    const Vec3 a = xi + v_t * dt;
    xi = a - a.dot(n) * n;
  }
};
struct RotateThenAdd {
  static constexpr HistoryUpdate rule = HistoryUpdate::rotate_then_add;
  static void update(Vec3& xi, const Vec3& n, const Vec3& v_t, double dt) {
    const double len = xi.norm();
    Vec3 projected = xi - xi.dot(n) * n;
    const double plen = projected.norm();
    if (plen > 0.0) projected *= len / plen;
    xi = projected + v_t * dt;
  }
};

/// S_n = 2 E* sqrt(R* delta_n), the tangent stiffness of the Hertz law (spec §2.3).
double hertz_normal_stiffness(const body::PairParams& pair, double effective_radius, double overlap);

/// One evaluation of the normal and tangential law for one step with history rule History; updates the
/// tangential overlap history in place. Compiled once per rule in hertz_mindlin.cpp: the sweeps of every law
/// call the same code, optimised in a translation unit of its own.
template <class History>
HertzMindlinResult hertz_mindlin_step(const body::PairParams& pair, const HertzMindlinInput& in, Vec3& tangential_overlap,
                                      double dt, const HertzMindlinRules& rules);
extern template HertzMindlinResult hertz_mindlin_step<ProjectThenAdd>(const body::PairParams&, const HertzMindlinInput&,
                                                                      Vec3&, double, const HertzMindlinRules&);
extern template HertzMindlinResult hertz_mindlin_step<AddThenProject>(const body::PairParams&, const HertzMindlinInput&,
                                                                      Vec3&, double, const HertzMindlinRules&);
extern template HertzMindlinResult hertz_mindlin_step<RotateThenAdd>(const body::PairParams&, const HertzMindlinInput&,
                                                                     Vec3&, double, const HertzMindlinRules&);

/// One evaluation with the rules of `options` (dispatches the history rule on every call: for single
/// evaluations; a sweep over many contacts uses a law of contact/laws.hpp, dispatched once).
HertzMindlinResult hertz_mindlin(const body::PairParams& pair, const HertzMindlinInput& in, Vec3& tangential_overlap,
                                 double dt, const ContactOptions& options);

/// EDEM Standard rolling friction on one body: -mu_r F_n R_I omega_hat_I (spec §2.7).
Vec3 edem_rolling_torque(double rolling_friction, double normal_force, double lever, const Vec3& angular_velocity,
                         const Vec3& normal, bool tangent_projection);

}  // namespace cordem::contact
