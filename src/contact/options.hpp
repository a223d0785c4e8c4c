// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Switches for every contact-law rule the spec marks UNCONFIRMED, plus the LIGGGHTS variants (spec §3.6).
// Defaults are the spec's EDEM-compatible choices.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace cordem::contact {

/// What the Coulomb cap multiplies (spec §2.4, V10): EDEM's elastic Hertz force or LIGGGHTS' total force.
enum class CoulombLimit { elastic, total };
/// Tangential-overlap update between steps (spec §2.5).
enum class HistoryUpdate { project_then_add, add_then_project, rotate_then_add };
/// Rolling friction model: EDEM Standard (own omega, per body), LIGGGHTS cdt (relative omega, equal and opposite).
enum class RollingModel { none, edem_cdt, liggghts_cdt };
/// Lever arm R_I of EDEM's rolling torque (spec §2.7).
enum class RollingLever { com_distance, sphere_radius };
/// Normal force magnitude used by the rolling torque (spec §2.7).
enum class RollingForce { total, elastic };
/// Rotation integrator of clumps (spec §4.2, §4.3).
enum class ClumpIntegrator { no_squish, richardson };
/// The mass m in an element contact's dashpots, c = 2 sqrt(5/6) |beta| sqrt(S m), normal and tangential alike
/// (docs/collision-test.md, "Damping of clump contacts"). Single spheres: every rule gives m1 m2/(m1 + m2).
enum class DampingMass {
  edem,                  ///< the clump masses, m1 m2/(m1 + m2), for every element pair (EDEM's API, spec §2.10)
  contact_point,         ///< the two rigid bodies' effective mass at the pair's contact point along its normal
  contact_point_shared,  ///< contact_point, shared over the pairs of one body pair in proportion to S_n
  element,               ///< the element spheres' own masses rho 4/3 pi r^3 (Yade's clump members)
  sphere_share,          ///< each sphere's volume share of its clump's mass (the former `effective_mass = sphere_share`)
};

struct ContactOptions {
  CoulombLimit coulomb_limit = CoulombLimit::elastic;
  /// LIGGGHTS limitForce: clip an attractive normal force to zero (spec §2.3; off in EDEM).
  bool clip_attractive = false;
  HistoryUpdate history_update = HistoryUpdate::project_then_add;
  bool tangential_damping = true;
  RollingModel rolling = RollingModel::edem_cdt;
  RollingLever rolling_lever = RollingLever::com_distance;
  RollingForce rolling_force = RollingForce::total;
  /// Remove the normal component of EDEM's rolling torque (LIGGGHTS cdt always does unless torsionTorque).
  bool rolling_tangent_projection = false;
  /// m* of an element contact's damping; edem: the body (clump) masses, as EDEM's API passes them (spec §2.10, V14).
  DampingMass damping_mass = DampingMass::edem;

  /// The LIGGGHTS-PUBLIC 3.8 behaviour of `model hertz tangential history rolling_friction cdt`.
  static ContactOptions liggghts();
};

/// Named enum values as scene files spell them; nullopt for an unknown name.
std::optional<CoulombLimit> parse_coulomb_limit(std::string_view s);
std::optional<HistoryUpdate> parse_history_update(std::string_view s);
std::optional<RollingModel> parse_rolling_model(std::string_view s);
std::optional<RollingLever> parse_rolling_lever(std::string_view s);
std::optional<RollingForce> parse_rolling_force(std::string_view s);
std::optional<ClumpIntegrator> parse_clump_integrator(std::string_view s);
/// edem, contact-point, contact-point-shared, element, sphere-share.
std::optional<DampingMass> parse_damping_mass(std::string_view s);
/// The name parse_damping_mass reads.
const char* to_string(DampingMass m);
/// The names parse_damping_mass reads, comma-separated, for messages.
inline constexpr const char* kDampingMassNames = "edem, contact-point, contact-point-shared, element, sphere-share";

}  // namespace cordem::contact
