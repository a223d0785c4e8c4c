// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// EDEM's Hertz-Mindlin (no slip) element contact (spec §2.2-2.5, §2.12) and the rolling torques (§2.7, §3.5).
// The rules the spec leaves open are types (the history update, the rolling model) or per-sweep constants of a
// law (contact/laws.hpp); this file holds the arithmetic they share.
#pragma once

#include "body/material.hpp"
#include "contact/options.hpp"
#include "core/types.hpp"

#include <cmath>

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
  friend bool operator==(const HertzMindlinRules&, const HertzMindlinRules&) = default;
};

/// Three doubles and the few vector operations the laws need, evaluated in the order Eigen evaluates them (so a
/// law gives the same bits through either). The laws are written on these rather than on Vec3: GCC vectorises a
/// loop over plain doubles, not one that builds Eigen objects (contact/law_sweep.hpp).
struct Lane3 {
  double x = 0, y = 0, z = 0;
};
inline Lane3 lane3(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
inline Vec3 vec3(const Lane3& v) { return {v.x, v.y, v.z}; }
inline Lane3 operator+(const Lane3& a, const Lane3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Lane3 operator-(const Lane3& a, const Lane3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Lane3 operator-(const Lane3& a) { return {-a.x, -a.y, -a.z}; }
inline Lane3 operator*(double s, const Lane3& a) { return {s * a.x, s * a.y, s * a.z}; }
inline Lane3 operator/(const Lane3& a, double s) { return {a.x / s, a.y / s, a.z / s}; }
inline double dot(const Lane3& a, const Lane3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline double norm(const Lane3& a) { return std::sqrt(dot(a, a)); }
inline Lane3 cross(const Lane3& a, const Lane3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
/// Component by component: a selection of whole structs would be an aggregate copy, which stops vectorisation.
inline Lane3 select(bool c, const Lane3& a, const Lane3& b) { return {c ? a.x : b.x, c ? a.y : b.y, c ? a.z : b.z}; }

/// Tangential-overlap updates between steps (spec §2.5), one type per rule.
struct ProjectThenAdd {
  static constexpr HistoryUpdate rule = HistoryUpdate::project_then_add;
  static void update(Lane3& xi, const Lane3& n, const Lane3& v_t, double dt) { xi = xi - dot(xi, n) * n + dt * v_t; }
};
struct AddThenProject {
  static constexpr HistoryUpdate rule = HistoryUpdate::add_then_project;
  static void update(Lane3& xi, const Lane3& n, const Lane3& v_t, double dt) {
    const Lane3 a = xi + dt * v_t;
    xi = a - dot(a, n) * n;
  }
};
struct RotateThenAdd {
  static constexpr HistoryUpdate rule = HistoryUpdate::rotate_then_add;
  static void update(Lane3& xi, const Lane3& n, const Lane3& v_t, double dt) {
    const double len = norm(xi);
    const Lane3 projected = xi - dot(xi, n) * n;
    const double plen = norm(projected);
    const double scale = len / plen;
    xi = select(plen > 0.0, scale * projected, projected) + dt * v_t;
  }
};

/// S_n = 2 E* sqrt(R* delta_n), the tangent stiffness of the Hertz law (spec §2.3).
double hertz_normal_stiffness(const body::PairParams& pair, double effective_radius, double overlap);

namespace detail {
// EDEM's damping prefactor 2 sqrt(5/6) (spec §2.3).
inline constexpr double kDampingPrefactor = 1.8257418583505538;  // 2.0 * std::sqrt(5.0 / 6.0), the same double
}  // namespace detail

/// HertzMindlinInput and HertzMindlinResult on Lane3.
struct HertzMindlinLaneInput {
  Lane3 normal;
  double overlap = 0;
  Lane3 relative_velocity;
  double effective_radius = 0, effective_mass = 0;
};
struct HertzMindlinLaneResult {
  double normal_elastic = 0, normal_damping = 0, normal_stiffness = 0, normal_damping_coefficient = 0;
  double tangential_stiffness = 0, sliding_dissipation = 0;
  Lane3 tangential;
  bool sliding = false;
};

/// One evaluation of the normal and tangential law for one step with history rule History; updates the
/// tangential overlap history in place. Free of branches and calls, so that a sweep over many contacts
/// (contact/law_sweep.hpp) compiles to vector code; single evaluations (hertz_mindlin_step) use the same function.
template <class History>
inline HertzMindlinLaneResult hertz_mindlin_lane(const body::PairParams& pair, const HertzMindlinLaneInput& in,
                                                 Lane3& tangential_overlap, double dt, const HertzMindlinRules& rules) {
  HertzMindlinLaneResult out;
  const Lane3& n = in.normal;
  const double v_n = dot(in.relative_velocity, n);  // negative while approaching
  const Lane3 v_t = in.relative_velocity - v_n * n;

  History::update(tangential_overlap, n, v_t, dt);

  const double sqrt_rd = std::sqrt(in.effective_radius * in.overlap);
  const double normal_stiffness = 2.0 * pair.effective_youngs * sqrt_rd;     // S_n
  const double tangential_stiffness = 8.0 * pair.effective_shear * sqrt_rd;  // S_t
  const double damping = -pair.damping_ratio * detail::kDampingPrefactor;    // 2 sqrt(5/6) |beta|
  const double c_n = damping * std::sqrt(normal_stiffness * in.effective_mass);
  const double c_t = rules.tangential_damping ? damping * std::sqrt(tangential_stiffness * in.effective_mass) : 0.0;

  out.normal_stiffness = normal_stiffness;
  out.normal_damping_coefficient = c_n;
  out.tangential_stiffness = tangential_stiffness;
  out.normal_elastic = (2.0 / 3.0) * normal_stiffness * in.overlap;  // (4/3) E* sqrt(R*) delta^1.5
  const double damping_force = -c_n * v_n;
  const bool attractive = rules.clip_attractive && out.normal_elastic + damping_force < 0.0;
  out.normal_damping = attractive ? -out.normal_elastic : damping_force;

  const Lane3 spring = -tangential_stiffness * tangential_overlap;
  const double normal_total = out.normal_elastic + out.normal_damping;
  const double cap_force = rules.coulomb_limit == CoulombLimit::elastic ? out.normal_elastic : std::abs(normal_total);
  const double cap = pair.static_friction * cap_force;
  const double spring_norm = norm(spring);
  // Both outcomes are computed and one is selected. Sliding: force on the Coulomb cone, history truncated to
  // match, no damping (spec §2.4 step 2); sliding implies spring_norm > cap >= 0, so the scale is finite there.
  const bool sliding = spring_norm > cap;
  const Lane3 on_cone = (cap / spring_norm) * spring;
  out.sliding = sliding;
  out.tangential = select(sliding, on_cone, spring - c_t * v_t);
  tangential_overlap = select(sliding, -on_cone / tangential_stiffness, tangential_overlap);
  out.sliding_dissipation = sliding ? (spring_norm * spring_norm - cap * cap) / (2.0 * tangential_stiffness) : 0.0;
  return out;
}

/// One evaluation on Vec3 (single contacts; a sweep over many uses hertz_mindlin_lane directly).
template <class History>
HertzMindlinResult hertz_mindlin_step(const body::PairParams& pair, const HertzMindlinInput& in, Vec3& tangential_overlap,
                                      double dt, const HertzMindlinRules& rules) {
  Lane3 xi = lane3(tangential_overlap);
  const HertzMindlinLaneResult r = hertz_mindlin_lane<History>(
      pair, {lane3(in.normal), in.overlap, lane3(in.relative_velocity), in.effective_radius, in.effective_mass}, xi, dt,
      rules);
  tangential_overlap = vec3(xi);
  HertzMindlinResult out;
  out.normal_elastic = r.normal_elastic;
  out.normal_damping = r.normal_damping;
  out.tangential = vec3(r.tangential);
  out.normal_stiffness = r.normal_stiffness;
  out.normal_damping_coefficient = r.normal_damping_coefficient;
  out.tangential_stiffness = r.tangential_stiffness;
  out.sliding_dissipation = r.sliding_dissipation;
  out.sliding = r.sliding;
  return out;
}

/// One evaluation with the rules of `options` (dispatches the history rule on every call: for single
/// evaluations; a sweep over many contacts uses a law of contact/laws.hpp, dispatched once).
HertzMindlinResult hertz_mindlin(const body::PairParams& pair, const HertzMindlinInput& in, Vec3& tangential_overlap,
                                 double dt, const ContactOptions& options);

/// EDEM Standard rolling friction on one body: -mu_r F_n R_I omega_hat_I (spec §2.7).
inline Lane3 edem_rolling_torque(double rolling_friction, double normal_force, double lever,
                                 const Lane3& angular_velocity, const Lane3& normal, bool tangent_projection) {
  const Lane3 w = select(tangent_projection, angular_velocity - dot(angular_velocity, normal) * normal, angular_velocity);
  const double wn = norm(w);
  const double scale = -rolling_friction * std::abs(normal_force) * lever / wn;
  return select(wn == 0.0 || rolling_friction == 0.0, Lane3{}, scale * w);
}
inline Vec3 edem_rolling_torque(double rolling_friction, double normal_force, double lever, const Vec3& angular_velocity,
                                const Vec3& normal, bool tangent_projection) {
  return vec3(edem_rolling_torque(rolling_friction, normal_force, lever, lane3(angular_velocity), lane3(normal),
                                  tangent_projection));
}

}  // namespace cordem::contact
