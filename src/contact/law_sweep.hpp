// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// A sweep of a contact law over a block of contacts in structure-of-arrays form: the World gathers each contact's
// geometry, velocities and pair parameters into the block's columns, the sweep runs the law (contact/laws.hpp) on
// every lane with no branch per contact, and the World scatters the results. The loop is compiled for AVX-512,
// AVX2 and baseline x86-64 and picked at load time; without FMA contraction and with IEEE division and square
// root in every lane, the three give the same bits as the single evaluation.
#pragma once

#include "contact/contact_set.hpp"
#include "contact/laws.hpp"

#include <algorithm>
#include <cstddef>
#include <iterator>

namespace cordem::contact {

/// Contacts per block: the block's columns (about 13 KB) stay in the first-level cache between gather, sweep and
/// scatter.
inline constexpr std::size_t kLawBlock = 32;

/// The columns of one block. Lane j is one contact; a wall contact has wall = 1, and a sweep selects, never
/// computes with, its b-side inputs (and a sphere pair's given normal and overlap), which a gather may leave as
/// they were.
/// A sweep either takes the contact's geometry and kinematics as given (normal, overlap, point, relative velocity,
/// arms, effective radius and mass) or computes them in its lanes from the raw inputs below (kinematics = true):
/// the sphere centres and radii, the bodies' centres of mass and velocities, and the two sides' dashpot masses,
/// combined as m_a m_b / (m_a + m_b) (an infinite side, a fixed body, leaves the other).
struct LawBlock {
  template <class T = double>
  using Column = T[kLawBlock];
  // Raw inputs of a sweep with kinematics = true (a wall contact's normal and overlap are given in nx.., overlap).
  alignas(64) Column<> center_ax, center_ay, center_az, center_bx, center_by, center_bz;  // sphere centres
  alignas(64) Column<> com_ax, com_ay, com_az, com_bx, com_by, com_bz;                    // bodies' centres of mass
  alignas(64) Column<> body_vax, body_vay, body_vaz, body_vbx, body_vby, body_vbz;        // bodies' velocities
  alignas(64) Column<> mass_a, mass_b;
  // Inputs (outputs of a sweep with kinematics = true).
  alignas(64) Column<> nx, ny, nz;  // unit normal from b into a
  alignas(64) Column<> overlap;
  alignas(64) Column<> point_x, point_y, point_z;
  alignas(64) Column<> vx, vy, vz;  // relative velocity of the contact point, a minus b
  alignas(64) Column<> effective_radius, effective_mass;
  // The pair's parameters (body::PairParams).
  alignas(64) Column<> youngs, shear, damping_ratio, friction, rolling_friction;
  Column<const body::PairParams*> pair_of_lane = {};  // whose parameters each lane holds (set_pair)
  // For the torques: contact point minus each centre of mass, both angular velocities, both element radii.
  alignas(64) Column<> arm_ax, arm_ay, arm_az, arm_bx, arm_by, arm_bz;
  alignas(64) Column<> omega_ax, omega_ay, omega_az, omega_bx, omega_by, omega_bz;
  alignas(64) Column<> radius_a, radius_b;
  alignas(64) Column<> wall;  // 1: wall contact, 0: sphere-sphere
  // Every contact of the block is between bodies whose one sphere is at their centre of mass (or such a body and a
  // wall): the sweep takes the sphere centres for the centres of mass (the same numbers), and the gather leaves
  // com_* as they were.
  bool centred = false;
  // History, read and updated.
  alignas(64) Column<> xi_x, xi_y, xi_z;
  // Results.
  alignas(64) Column<> normal_elastic, normal_damping, normal_stiffness, normal_damping_coefficient;
  alignas(64) Column<> ft_x, ft_y, ft_z;  // tangential force on a
  alignas(64) Column<> f_x, f_y, f_z;     // total force on a (Contact::force_on_a)
  alignas(64) Column<> torque_ax, torque_ay, torque_az, torque_bx, torque_by, torque_bz;
  alignas(64) Column<> sliding;  // 1 or 0
  // Energy terms (written by the sweeps with energy = true).
  alignas(64) Column<> tangential_stiffness, sliding_dissipation;
  alignas(64) Column<> rolling_ax, rolling_ay, rolling_az, rolling_bx, rolling_by, rolling_bz;
};

/// Puts a pair's parameters into lane j. A block mostly sees one pair, so a lane that holds them already (the
/// same table entry: a World's table does not change) is left as it is. A block that serves several Worlds must
/// forget_pairs() before another World uses it.
inline void set_pair(LawBlock& b, std::size_t j, const body::PairParams& pair) {
  if (b.pair_of_lane[j] == &pair) return;
  b.pair_of_lane[j] = &pair;
  b.youngs[j] = pair.effective_youngs, b.shear[j] = pair.effective_shear, b.damping_ratio[j] = pair.damping_ratio;
  b.friction[j] = pair.static_friction, b.rolling_friction[j] = pair.rolling_friction;
}

/// No lane counts as holding any pair's parameters (the next set_pair writes them).
inline void forget_pairs(LawBlock& b) { std::fill(std::begin(b.pair_of_lane), std::end(b.pair_of_lane), nullptr); }

/// Runs the law on lanes [0, n) of the block (n <= kLawBlock); kinematics: compute the geometry and kinematics
/// first (see LawBlock); energy: also write the energy terms; results = false (with kinematics, without energy):
/// write only the updated history, the force on a and both torques, not the geometry, the force's parts or the
/// sliding flag.
template <class History, class Rolling>
void sweep(const HertzMindlinLaw<History, Rolling>& law, LawBlock& block, std::size_t n, double dt, bool kinematics,
           bool energy, bool results = true);

/// Writes lanes [0, n) of a swept block (histories, geometry, kinematics, results) into rows [begin, begin + n) of
/// a contact set, whose identities are already in place.
void store_results(const LawBlock& block, std::size_t begin, std::size_t n, ContactSet& to);

}  // namespace cordem::contact
