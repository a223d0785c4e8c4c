// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "scene/pair_damping.hpp"

#include "analysis/collision_analysis.hpp"
#include "analysis/impulse_velocity.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace cordem::scene {

namespace {

struct PairState {
  int pairs = 0;
  double k = std::numeric_limits<double>::quiet_NaN();
  double normal_force = 0;
  std::array<double, 2> lever{0, 0};
};

PairState pair_state(const integrate::World& world, double damping_ratio) {
  thread_local std::vector<analysis::PairContact> pairs;
  pairs.clear();
  double damping = 0, stiffness = 0;
  for (const auto& c : world.contacts()) {
    if (c.is_wall() || world.sphere_body(c.sphere_a) != 0 || world.sphere_body(c.sphere_b) != 1) continue;
    analysis::PairContact pc;
    pc.point = c.point;
    pc.normal = c.normal;
    pc.normal_force = c.normal_elastic + c.normal_damping;
    pc.tangential_force = c.tangential;
    pc.overlap = c.overlap;
    pairs.push_back(pc);
    damping += c.normal_damping_coefficient;
    stiffness += c.normal_stiffness;
  }
  PairState out;
  out.pairs = static_cast<int>(pairs.size());
  if (pairs.empty()) return out;
  // The grain-level contact is the analyser's reduced one (METHOD.md §2): force-weighted mean point and normal.
  const analysis::ReducedContact reduced = analysis::reduce_contacts(pairs);
  out.normal_force = reduced.normal_force;
  const auto& b = world.bodies();
  std::array<analysis::RigidBodyAtContact, 2> body;
  for (std::size_t i = 0; i < 2; ++i) {
    body[i].mass = b.mass[i];
    body[i].inertia = b.space_inertia(i);
    body[i].lever = reduced.point - b.position[i];
    out.lever[i] = body[i].lever.cross(reduced.normal).norm();
  }
  // n^T m n = 1/m_eff along the normal: the impulse-velocity matrix of Eq. 16-20, not the engine's own formula.
  const double mass = 1.0 / reduced.normal.dot(analysis::impulse_velocity_matrix(body[0], body[1]) * reduced.normal);
  const double single = 2.0 * std::sqrt(5.0 / 6.0) * std::abs(damping_ratio) * std::sqrt(stiffness * mass);
  if (single > 0.0) out.k = damping / single;
  return out;
}

}  // namespace

double damping_scale_k(const integrate::World& world, double damping_ratio, double* normal_force) {
  const PairState p = pair_state(world, damping_ratio);
  if (normal_force) *normal_force = p.normal_force;
  return p.k;
}

void PairDampingMeter::add_step(const integrate::World& world, double dt) {
  const PairState p = pair_state(world, damping_ratio_);
  if (p.pairs == 0) return;
  max_pairs_ = std::max(max_pairs_, p.pairs);
  // The attractive end of a damped contact (F_z < 0) carries no weight: the means are over the impulse.
  const double w = std::max(p.normal_force, 0.0) * dt;
  weight_ += w;
  weighted_pairs_ += w * p.pairs;
  weighted_k_ += w * p.k;
  for (int i = 0; i < 2; ++i) weighted_lever_[i] += w * p.lever[i];
}

PairDamping PairDampingMeter::result() const {
  PairDamping out;
  out.max_pairs = max_pairs_;
  if (weight_ > 0.0) {
    out.mean_pairs = weighted_pairs_ / weight_;
    out.damping_scale_k = weighted_k_ / weight_;  // NaN when beta = 0: no damping to scale
    for (int i = 0; i < 2; ++i) out.lever_arm[i] = weighted_lever_[i] / weight_;
  }
  return out;
}

}  // namespace cordem::scene
