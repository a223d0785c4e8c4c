// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "contact/law_sweep.hpp"

#include "core/vector_clones.hpp"

#include <algorithm>
#include <limits>
#include <type_traits>

namespace cordem::contact {

namespace {

// A lane's contact geometry and kinematics, the law's inputs besides the pair and the history.
struct LaneGeometry {
  Lane3 normal;
  double overlap;
  Lane3 point, arm_a, arm_b, velocity;
  double effective_radius, effective_mass;
};

// The contact geometry and kinematics of lane j from the raw inputs, in the order World evaluated them on Vec3
// (so the bits are those of the scalar code it replaces).
template <bool Centred>
[[gnu::always_inline]] inline LaneGeometry lane_kinematics(const LawBlock& b, std::size_t j) {
  const bool wall = b.wall[j] != 0.0;
  const Lane3 xa{b.center_ax[j], b.center_ay[j], b.center_az[j]};
  const Lane3 xb{b.center_bx[j], b.center_by[j], b.center_bz[j]};
  const double ra = b.radius_a[j], rb = b.radius_b[j];
  const Lane3 d = xa - xb;
  const double dist = norm(d);
  const Lane3 normal = select(wall, Lane3{b.nx[j], b.ny[j], b.nz[j]}, d / dist);
  const double overlap = wall ? b.overlap[j] : ra + rb - dist;
  const Lane3 point = xa - (ra - 0.5 * overlap) * normal;
  const Lane3 com_a = Centred ? xa : Lane3{b.com_ax[j], b.com_ay[j], b.com_az[j]};
  const Lane3 com_b = Centred ? xb : Lane3{b.com_bx[j], b.com_by[j], b.com_bz[j]};
  const Lane3 arm_a = point - com_a;
  const Lane3 omega_a{b.omega_ax[j], b.omega_ay[j], b.omega_az[j]};
  const Lane3 omega_b{b.omega_bx[j], b.omega_by[j], b.omega_bz[j]};
  const Lane3 va = Lane3{b.body_vax[j], b.body_vay[j], b.body_vaz[j]} + cross(omega_a, arm_a);
  const Lane3 arm_b = select(wall, Lane3{}, point - com_b);
  const Lane3 vb = select(wall, Lane3{}, Lane3{b.body_vbx[j], b.body_vby[j], b.body_vbz[j]} + cross(omega_b, arm_b));
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  const double ma = b.mass_a[j], mb = b.mass_b[j];
  const double pair_mass = ma == kInfinity ? mb : (mb == kInfinity ? ma : ma * mb / (ma + mb));
  return {normal,         overlap, point, arm_a, arm_b, va - vb, wall ? ra : ra * rb / (ra + rb),
          wall ? ma : pair_mass};
}

[[gnu::always_inline]] inline LaneGeometry given_geometry(const LawBlock& b, std::size_t j) {
  return {{b.nx[j], b.ny[j], b.nz[j]},
          b.overlap[j],
          {},  // the law does not read the point
          {b.arm_ax[j], b.arm_ay[j], b.arm_az[j]},
          {b.arm_bx[j], b.arm_by[j], b.arm_bz[j]},
          {b.vx[j], b.vy[j], b.vz[j]},
          b.effective_radius[j],
          b.effective_mass[j]};
}

[[gnu::always_inline]] inline void store_geometry(LawBlock& b, std::size_t j, const LaneGeometry& g) {
  b.nx[j] = g.normal.x, b.ny[j] = g.normal.y, b.nz[j] = g.normal.z;
  b.overlap[j] = g.overlap;
  b.point_x[j] = g.point.x, b.point_y[j] = g.point.y, b.point_z[j] = g.point.z;
  b.arm_ax[j] = g.arm_a.x, b.arm_ay[j] = g.arm_a.y, b.arm_az[j] = g.arm_a.z;
  b.arm_bx[j] = g.arm_b.x, b.arm_by[j] = g.arm_b.y, b.arm_bz[j] = g.arm_b.z;
  b.vx[j] = g.velocity.x, b.vy[j] = g.velocity.y, b.vz[j] = g.velocity.z;
  b.effective_radius[j] = g.effective_radius;
  b.effective_mass[j] = g.effective_mass;
}

// Results = false: only what the step needs (the history, the force and both torques) is written, not the
// geometry, the force's parts nor the sliding flag (contact results on request).
template <class History, class Rolling, bool Kinematics, bool Energy, bool Results, bool Centred>
[[gnu::always_inline]] inline void sweep_lanes(const HertzMindlinLaw<History, Rolling>& law, LawBlock& b,
                                               std::size_t n, double dt) {
  const HertzMindlinRules rules = law.rules;
  const Rolling rolling_model = law.rolling;
  for (std::size_t j = 0; j < n; ++j) {
    const LaneGeometry g = Kinematics ? lane_kinematics<Centred>(b, j) : given_geometry(b, j);
    if constexpr (Kinematics && Results) store_geometry(b, j, g);
    body::PairParams pair;
    pair.effective_youngs = b.youngs[j];
    pair.effective_shear = b.shear[j];
    pair.damping_ratio = b.damping_ratio[j];
    pair.static_friction = b.friction[j];
    pair.rolling_friction = b.rolling_friction[j];
    const Lane3 normal = g.normal;
    const HertzMindlinLaneInput in{normal, g.overlap, g.velocity, g.effective_radius, g.effective_mass};
    Lane3 xi{b.xi_x[j], b.xi_y[j], b.xi_z[j]};
    const HertzMindlinLaneResult r = hertz_mindlin_lane<History>(pair, in, xi, dt, rules);
    const bool wall = b.wall[j] != 0.0;
    const Lane3 f = (r.normal_elastic + r.normal_damping) * normal + r.tangential;  // Contact::force_on_a
    const Lane3 arm_a = g.arm_a;
    const Lane3 arm_b = g.arm_b;
    Lane3 torque_a = cross(arm_a, f);
    Lane3 torque_b = select(wall, Lane3{}, cross(arm_b, -f));
    if constexpr (!std::is_same_v<Rolling, NoRolling>) {
      const RollingLaneInput rolling{normal,
                                     {b.omega_ax[j], b.omega_ay[j], b.omega_az[j]},
                                     {b.omega_bx[j], b.omega_by[j], b.omega_bz[j]},
                                     arm_a,
                                     arm_b,
                                     b.radius_a[j],
                                     b.radius_b[j],
                                     g.effective_radius,
                                     wall};
      const RollingLaneTorques t =
          rolling_model.lane_torques(pair.rolling_friction, r.normal_elastic, r.normal_damping, rolling);
      torque_a = torque_a + t.a;
      torque_b = select(wall, torque_b, torque_b + t.b);
      if constexpr (Energy) {
        b.rolling_ax[j] = t.a.x, b.rolling_ay[j] = t.a.y, b.rolling_az[j] = t.a.z;
        b.rolling_bx[j] = t.b.x, b.rolling_by[j] = t.b.y, b.rolling_bz[j] = t.b.z;
      }
    } else if constexpr (Energy) {
      b.rolling_ax[j] = b.rolling_ay[j] = b.rolling_az[j] = 0.0;
      b.rolling_bx[j] = b.rolling_by[j] = b.rolling_bz[j] = 0.0;
    }
    b.xi_x[j] = xi.x, b.xi_y[j] = xi.y, b.xi_z[j] = xi.z;
    b.f_x[j] = f.x, b.f_y[j] = f.y, b.f_z[j] = f.z;
    b.torque_ax[j] = torque_a.x, b.torque_ay[j] = torque_a.y, b.torque_az[j] = torque_a.z;
    b.torque_bx[j] = torque_b.x, b.torque_by[j] = torque_b.y, b.torque_bz[j] = torque_b.z;
    if constexpr (Results) {
      b.normal_elastic[j] = r.normal_elastic;
      b.normal_damping[j] = r.normal_damping;
      b.normal_stiffness[j] = r.normal_stiffness;
      b.normal_damping_coefficient[j] = r.normal_damping_coefficient;
      b.ft_x[j] = r.tangential.x, b.ft_y[j] = r.tangential.y, b.ft_z[j] = r.tangential.z;
      b.sliding[j] = r.sliding ? 1.0 : 0.0;
    }
    if constexpr (Energy) {
      b.tangential_stiffness[j] = r.tangential_stiffness;
      b.sliding_dissipation[j] = r.sliding_dissipation;
    }
  }
}

// The law of each type that the presets name (ContactOptions{} and ContactOptions::liggghts(), with any history
// rule and rolling model): with its rules known at compile time the loop has no selection on a per-sweep constant,
// which GCC 12 does not vectorise. Any other combination of rules runs the same lanes with the rules read at run
// time (scalar code, the same results).
template <class History, class Rolling>
constexpr HertzMindlinLaw<History, Rolling> preset_law() {
  HertzMindlinLaw<History, Rolling> law{};
  if constexpr (std::is_same_v<Rolling, LiggghtsRolling>) law.rules.coulomb_limit = CoulombLimit::total;
  return law;
}

template <class History, class Rolling, bool Kinematics, bool Energy, bool Results = true, bool Centred = false>
[[gnu::always_inline]] inline void sweep_law(const HertzMindlinLaw<History, Rolling>& law, LawBlock& b, std::size_t n,
                                             double dt) {
  static constexpr HertzMindlinLaw<History, Rolling> kPreset = preset_law<History, Rolling>();
  if (law == kPreset)
    sweep_lanes<History, Rolling, Kinematics, Energy, Results, Centred>(kPreset, b, n, dt);
  else
    sweep_lanes<History, Rolling, Kinematics, Energy, Results, Centred>(law, b, n, dt);
}

}  // namespace

// One definition per law, each compiled three times (core/vector_clones.hpp).
#define CORDEM_LAW_SWEEP(History, Rolling)                                                                        \
  template <>                                                                                                    \
  CORDEM_VECTOR_CLONES __attribute__((flatten)) void sweep<History, Rolling>(                                    \
      const HertzMindlinLaw<History, Rolling>& law, LawBlock& block, std::size_t n, double dt, bool kinematics,  \
      bool energy, bool results) {                                                                               \
    if (kinematics && block.centred)                                                                             \
      energy    ? sweep_law<History, Rolling, true, true, true, true>(law, block, n, dt)                         \
      : results ? sweep_law<History, Rolling, true, false, true, true>(law, block, n, dt)                        \
                : sweep_law<History, Rolling, true, false, false, true>(law, block, n, dt);                      \
    else if (kinematics)                                                                                         \
      energy    ? sweep_law<History, Rolling, true, true>(law, block, n, dt)                                     \
      : results ? sweep_law<History, Rolling, true, false>(law, block, n, dt)                                    \
                : sweep_law<History, Rolling, true, false, false>(law, block, n, dt);                            \
    else                                                                                                         \
      energy ? sweep_law<History, Rolling, false, true>(law, block, n, dt)                                       \
             : sweep_law<History, Rolling, false, false>(law, block, n, dt);                                     \
  }

CORDEM_LAW_SWEEP(ProjectThenAdd, EdemRolling)
CORDEM_LAW_SWEEP(ProjectThenAdd, LiggghtsRolling)
CORDEM_LAW_SWEEP(ProjectThenAdd, NoRolling)
CORDEM_LAW_SWEEP(AddThenProject, EdemRolling)
CORDEM_LAW_SWEEP(AddThenProject, LiggghtsRolling)
CORDEM_LAW_SWEEP(AddThenProject, NoRolling)
CORDEM_LAW_SWEEP(RotateThenAdd, EdemRolling)
CORDEM_LAW_SWEEP(RotateThenAdd, LiggghtsRolling)
CORDEM_LAW_SWEEP(RotateThenAdd, NoRolling)

#undef CORDEM_LAW_SWEEP

void store_results(const LawBlock& b, std::size_t begin, std::size_t n, ContactSet& c) {
  // Column by column (measured faster than one loop over all columns, which interleaves 20 store streams).
  const auto copy = [&](const double* from, std::vector<double>& to) { std::copy(from, from + n, to.begin() + begin); };
  const auto copy3 = [&](const double* x, const double* y, const double* z, Vec3Column& to) {
    copy(x, to.x), copy(y, to.y), copy(z, to.z);
  };
  copy3(b.xi_x, b.xi_y, b.xi_z, c.tangential_overlap);
  copy3(b.nx, b.ny, b.nz, c.normal);
  copy(b.overlap, c.overlap);
  copy3(b.point_x, b.point_y, b.point_z, c.point);
  copy(b.effective_mass, c.damping_mass);
  copy3(b.vx, b.vy, b.vz, c.relative_velocity);
  copy(b.normal_elastic, c.normal_elastic);
  copy(b.normal_damping, c.normal_damping);
  copy(b.normal_stiffness, c.normal_stiffness);
  copy(b.normal_damping_coefficient, c.normal_damping_coefficient);
  copy3(b.ft_x, b.ft_y, b.ft_z, c.tangential);
  copy3(b.torque_ax, b.torque_ay, b.torque_az, c.torque_a);
  copy3(b.torque_bx, b.torque_by, b.torque_bz, c.torque_b);
  for (std::size_t j = 0; j < n; ++j) c.sliding[begin + j] = b.sliding[j] != 0.0;
}

}  // namespace cordem::contact
