// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "contact/hertz_mindlin.hpp"

#include <cmath>

namespace cordem::contact {

namespace {
// 2 sqrt(5/6): EDEM's damping prefactor (spec §2.3).
const double kDampingPrefactor = 2.0 * std::sqrt(5.0 / 6.0);

Vec3 remove_normal(const Vec3& a, const Vec3& n) { return a - a.dot(n) * n; }
}  // namespace

template <class History>
HertzMindlinResult hertz_mindlin_step(const body::PairParams& pair, const HertzMindlinInput& in, Vec3& tangential_overlap,
                                      double dt, const HertzMindlinRules& rules) {
  HertzMindlinResult out;
  const Vec3& n = in.normal;
  const double v_n = in.relative_velocity.dot(n);  // negative while approaching
  const Vec3 v_t = in.relative_velocity - v_n * n;

  History::update(tangential_overlap, n, v_t, dt);

  const double sqrt_rd = std::sqrt(in.effective_radius * in.overlap);
  const double normal_stiffness = 2.0 * pair.effective_youngs * sqrt_rd;      // S_n
  const double tangential_stiffness = 8.0 * pair.effective_shear * sqrt_rd;   // S_t
  const double damping = -pair.damping_ratio * kDampingPrefactor;             // 2 sqrt(5/6) |beta|
  const double c_n = damping * std::sqrt(normal_stiffness * in.effective_mass);
  const double c_t = rules.tangential_damping ? damping * std::sqrt(tangential_stiffness * in.effective_mass) : 0.0;

  out.normal_stiffness = normal_stiffness;
  out.normal_damping_coefficient = c_n;
  out.tangential_stiffness = tangential_stiffness;
  out.normal_elastic = (2.0 / 3.0) * normal_stiffness * in.overlap;  // (4/3) E* sqrt(R*) delta^1.5
  out.normal_damping = -c_n * v_n;
  if (rules.clip_attractive && out.normal_total() < 0.0) out.normal_damping = -out.normal_elastic;

  const Vec3 spring = -tangential_stiffness * tangential_overlap;
  const double cap_force =
      rules.coulomb_limit == CoulombLimit::elastic ? out.normal_elastic : std::abs(out.normal_total());
  const double cap = pair.static_friction * cap_force;
  const double spring_norm = spring.norm();
  if (spring_norm > cap) {
    // Sliding: force on the Coulomb cone, history truncated to match, no damping (spec §2.4 step 2).
    out.sliding = true;
    out.tangential = spring_norm > 0.0 ? Vec3(spring * (cap / spring_norm)) : Vec3::Zero();
    tangential_overlap = -out.tangential / tangential_stiffness;
    out.sliding_dissipation = (spring_norm * spring_norm - cap * cap) / (2.0 * tangential_stiffness);
  } else {
    out.tangential = spring - c_t * v_t;
  }
  return out;
}

template HertzMindlinResult hertz_mindlin_step<ProjectThenAdd>(const body::PairParams&, const HertzMindlinInput&, Vec3&,
                                                               double, const HertzMindlinRules&);
template HertzMindlinResult hertz_mindlin_step<AddThenProject>(const body::PairParams&, const HertzMindlinInput&, Vec3&,
                                                               double, const HertzMindlinRules&);
template HertzMindlinResult hertz_mindlin_step<RotateThenAdd>(const body::PairParams&, const HertzMindlinInput&, Vec3&,
                                                              double, const HertzMindlinRules&);

double hertz_normal_stiffness(const body::PairParams& pair, double effective_radius, double overlap) {
  return 2.0 * pair.effective_youngs * std::sqrt(effective_radius * overlap);
}

HertzMindlinResult hertz_mindlin(const body::PairParams& pair, const HertzMindlinInput& in, Vec3& tangential_overlap,
                                 double dt, const ContactOptions& options) {
  const HertzMindlinRules rules{options.coulomb_limit, options.clip_attractive, options.tangential_damping};
  switch (options.history_update) {
    case HistoryUpdate::project_then_add:
      return hertz_mindlin_step<ProjectThenAdd>(pair, in, tangential_overlap, dt, rules);
    case HistoryUpdate::add_then_project:
      return hertz_mindlin_step<AddThenProject>(pair, in, tangential_overlap, dt, rules);
    case HistoryUpdate::rotate_then_add:
      return hertz_mindlin_step<RotateThenAdd>(pair, in, tangential_overlap, dt, rules);
  }
  return hertz_mindlin_step<ProjectThenAdd>(pair, in, tangential_overlap, dt, rules);
}

Vec3 edem_rolling_torque(double rolling_friction, double normal_force, double lever, const Vec3& angular_velocity,
                         const Vec3& normal, bool tangent_projection) {
  Vec3 w = angular_velocity;
  if (tangent_projection) w = remove_normal(w, normal);
  const double wn = w.norm();
  if (wn == 0.0 || rolling_friction == 0.0) return Vec3::Zero();
  return (-rolling_friction * std::abs(normal_force) * lever / wn) * w;
}

}  // namespace cordem::contact
