// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// EDEM's Hertz-Mindlin (no slip) element contact (spec §2.2-2.5, §2.12) and the rolling torques (§2.7, §3.5).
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
  bool sliding = false;
  double normal_total() const { return normal_elastic + normal_damping; }
};

/// S_n = 2 E* sqrt(R* delta_n), the tangent stiffness of the Hertz law (spec §2.3).
double hertz_normal_stiffness(const body::PairParams& pair, double effective_radius, double overlap);

/// One evaluation of the contact law for one step; updates the tangential overlap history in place.
HertzMindlinResult hertz_mindlin(const body::PairParams& pair, const HertzMindlinInput& in, Vec3& tangential_overlap,
                                 double dt, const ContactOptions& options);

/// EDEM Standard rolling friction on one body: -mu_r F_n R_I omega_hat_I (spec §2.7).
Vec3 edem_rolling_torque(double rolling_friction, double normal_force, double lever, const Vec3& angular_velocity,
                         const Vec3& normal, bool tangent_projection);

}  // namespace cordem::contact
