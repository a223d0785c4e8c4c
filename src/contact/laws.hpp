// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The contact laws as a closed set of types: a Hertz-Mindlin law is its history rule and its rolling model
// (types) plus the per-sweep constants of HertzMindlinRules. contact::ContactOptions, the user-facing
// configuration, is mapped to one law once (make_law); a sweep over the contacts visits the variant once and runs
// a loop instantiated for that law, so no per-contact switch on the options is left in it.
#pragma once

#include "contact/hertz_mindlin.hpp"
#include "contact/options.hpp"

#include <variant>

namespace cordem::contact {

/// What a rolling model needs beyond the normal force: both bodies' angular velocities and the contact geometry.
template <class V>
struct BasicRollingInput {
  V normal;
  V omega_a, omega_b;  // angular velocities of the two bodies (omega_b unused for a wall)
  V arm_a, arm_b;      // contact point minus each body's centre of mass (arm_b unused for a wall)
  double radius_a = 0, radius_b = 0;  // the two element spheres (radius_b unused for a wall)
  double effective_radius = 0;
  bool wall = false;
};
using RollingInput = BasicRollingInput<Vec3>;
using RollingLaneInput = BasicRollingInput<Lane3>;

/// Rolling-friction torques on the two bodies (about their centres of mass).
struct RollingTorques {
  Vec3 a = Vec3::Zero();
  Vec3 b = Vec3::Zero();
};
struct RollingLaneTorques {
  Lane3 a, b;
};

/// The rolling models: lane_torques is the model (on Lane3, for the sweeps), torques the same on Vec3.
template <class Model>
struct RollingModelBase {
  RollingTorques torques(double rolling_friction, const HertzMindlinResult& r, const RollingInput& in) const {
    const RollingLaneInput lane{lane3(in.normal), lane3(in.omega_a), lane3(in.omega_b), lane3(in.arm_a),
                                lane3(in.arm_b),  in.radius_a,       in.radius_b,       in.effective_radius,
                                in.wall};
    const RollingLaneTorques t =
        static_cast<const Model&>(*this).lane_torques(rolling_friction, r.normal_elastic, r.normal_damping, lane);
    return {vec3(t.a), vec3(t.b)};
  }
  friend bool operator==(const RollingModelBase&, const RollingModelBase&) = default;
};

struct NoRolling : RollingModelBase<NoRolling> {
  static constexpr RollingModel model = RollingModel::none;
  RollingLaneTorques lane_torques(double, double, double, const RollingLaneInput&) const { return {}; }
  friend bool operator==(const NoRolling&, const NoRolling&) = default;
};

/// EDEM Standard rolling friction: each body's own omega and lever, spec §2.7.
struct EdemRolling : RollingModelBase<EdemRolling> {
  static constexpr RollingModel model = RollingModel::edem_cdt;
  RollingLever lever = RollingLever::com_distance;
  RollingForce force = RollingForce::total;
  bool tangent_projection = false;
  constexpr EdemRolling() = default;
  constexpr EdemRolling(RollingLever l, RollingForce f, bool projection)
      : lever(l), force(f), tangent_projection(projection) {}
  friend bool operator==(const EdemRolling&, const EdemRolling&) = default;
  RollingLaneTorques lane_torques(double rolling_friction, double normal_elastic, double normal_damping,
                                  const RollingLaneInput& in) const {
    const double f = force == RollingForce::total ? normal_elastic + normal_damping : normal_elastic;
    const bool by_radius = lever == RollingLever::sphere_radius;
    RollingLaneTorques t;
    t.a = edem_rolling_torque(rolling_friction, f, by_radius ? in.radius_a : norm(in.arm_a), in.omega_a, in.normal,
                              tangent_projection);
    t.b = select(in.wall, Lane3{},
                 edem_rolling_torque(rolling_friction, f, by_radius ? in.radius_b : norm(in.arm_b), in.omega_b,
                                     in.normal, tangent_projection));
    return t;
  }
};

/// LIGGGHTS cdt (spec §3.5): relative omega, effective radius, equal and opposite; walls use the particle's own omega.
struct LiggghtsRolling : RollingModelBase<LiggghtsRolling> {
  static constexpr RollingModel model = RollingModel::liggghts_cdt;
  RollingForce force = RollingForce::elastic;
  bool tangent_projection = true;
  constexpr LiggghtsRolling() = default;
  constexpr LiggghtsRolling(RollingForce f, bool projection) : force(f), tangent_projection(projection) {}
  friend bool operator==(const LiggghtsRolling&, const LiggghtsRolling&) = default;
  RollingLaneTorques lane_torques(double rolling_friction, double normal_elastic, double normal_damping,
                                  const RollingLaneInput& in) const {
    const double f = force == RollingForce::total ? normal_elastic + normal_damping : normal_elastic;
    const Lane3 w_rel = select(in.wall, in.omega_a, in.omega_a - in.omega_b);
    const Lane3 tau = -edem_rolling_torque(rolling_friction, f, in.effective_radius, w_rel, in.normal, tangent_projection);
    RollingLaneTorques t;
    t.a = -tau;
    t.b = select(in.wall, Lane3{}, tau);
    return t;
  }
};

/// A Hertz-Mindlin law: normal Hertz spring and dashpot, Mindlin no-slip tangential spring with Coulomb cap and
/// the history rule History, rolling friction Rolling.
template <class History, class Rolling>
struct HertzMindlinLaw {
  using history_type = History;
  using rolling_type = Rolling;
  HertzMindlinRules rules;
  Rolling rolling;
  friend bool operator==(const HertzMindlinLaw&, const HertzMindlinLaw&) = default;

  HertzMindlinResult evaluate(const body::PairParams& pair, const HertzMindlinInput& in, Vec3& tangential_overlap,
                              double dt) const {
    return hertz_mindlin_step<History>(pair, in, tangential_overlap, dt, rules);
  }
  RollingTorques rolling_torques(const body::PairParams& pair, const HertzMindlinResult& r,
                                 const RollingInput& in) const {
    return rolling.torques(pair.rolling_friction, r, in);
  }
};

/// EDEM's Hertz-Mindlin (no slip) with EDEM Standard rolling friction (the spec's defaults).
using EdemHertzMindlin = HertzMindlinLaw<ProjectThenAdd, EdemRolling>;
/// LIGGGHTS-PUBLIC 3.8 `model hertz tangential history rolling_friction cdt` (ContactOptions::liggghts()).
using LiggghtsHertzMindlin = HertzMindlinLaw<AddThenProject, LiggghtsRolling>;

/// Every law a ContactOptions can name: the history rules times the rolling models.
using ContactLaw = std::variant<EdemHertzMindlin, LiggghtsHertzMindlin,
                                HertzMindlinLaw<ProjectThenAdd, NoRolling>, HertzMindlinLaw<ProjectThenAdd, LiggghtsRolling>,
                                HertzMindlinLaw<AddThenProject, NoRolling>, HertzMindlinLaw<AddThenProject, EdemRolling>,
                                HertzMindlinLaw<RotateThenAdd, NoRolling>, HertzMindlinLaw<RotateThenAdd, EdemRolling>,
                                HertzMindlinLaw<RotateThenAdd, LiggghtsRolling>>;

/// The law of a configuration (the scene's [contact] keys).
ContactLaw make_law(const ContactOptions& options);

}  // namespace cordem::contact
