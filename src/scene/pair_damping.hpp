// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// How the element pairs of one grain-grain contact damp it (docs/collision-test.md, "Damping of clump contacts"):
// the grain-level damping ratio over the input's, the number of element pairs and the contact's lever arms.
#pragma once

#include "integrate/world.hpp"

#include <array>
#include <limits>

namespace cordem::scene {

/// How the element pairs of one grain-grain contact damp it, over one collision. Means are weighted by
/// max(F_z, 0) dt of each step, F_z the reduced contact's normal force (analysis::reduce_contacts), so they are
/// impulse-weighted.
struct PairDamping {
  int max_pairs = 0;  ///< most grain-grain element pairs in contact at one step
  double mean_pairs = std::numeric_limits<double>::quiet_NaN();
  /// k = sum_k c_n,k / (2 sqrt(5/6) |beta| sqrt(S m_eff)), S = sum_k S_n,k, m_eff the two bodies' effective mass at
  /// the reduced contact point along its normal: the grain-level damping ratio over the input's. NaN for beta = 0.
  double damping_scale_k = std::numeric_limits<double>::quiet_NaN();
  /// Lever arm of the contact normal about each grain's centre of mass, |r x n| (m), impulse-weighted: what turns
  /// the normal impulse into spin (w_Y / dV_X = M h / I for a frictionless contact).
  std::array<double, 2> lever_arm{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
};

/// Accumulates PairDamping over the steps of a collision between bodies 0 and 1 of a world.
class PairDampingMeter {
 public:
  /// beta of the body-body pair (body::damping_ratio_from_restitution of the input COR).
  explicit PairDampingMeter(double damping_ratio) : damping_ratio_(damping_ratio) {}
  /// Adds the world's current contacts as one step of length dt.
  void add_step(const integrate::World& world, double dt);
  PairDamping result() const;

 private:
  double damping_ratio_;
  int max_pairs_ = 0;
  double weight_ = 0, weighted_pairs_ = 0, weighted_k_ = 0;
  std::array<double, 2> weighted_lever_{0, 0};
};

/// k of the current state of bodies 0 and 1 (PairDamping::damping_scale_k at one instant); NaN when they do not
/// touch. normal_force, if given, receives the reduced contact's F_z.
double damping_scale_k(const integrate::World& world, double damping_ratio, double* normal_force = nullptr);

}  // namespace cordem::scene
