// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The contacts of a world as a structure of arrays: identities, tangential histories, geometry and the results of
// the latest force evaluation each in arrays of their own, so that a sweep of the law reads and writes only the
// columns it uses, contiguously (contact/law_sweep.hpp). Contact is one row of it, copied out for observers.
#pragma once

#include "core/types.hpp"

#include <compare>
#include <cstdint>
#include <vector>

namespace cordem::contact {

/// Identity of an element contact, in the order the contacts are kept: sphere-sphere contacts (wall -1) by
/// (a, b), then wall contacts by (wall, sphere, wall element).
struct ContactId {
  std::int32_t wall = -1;
  std::uint32_t sphere_a = 0;  // global sphere index
  std::uint32_t sphere_b = 0;  // the other sphere, or for a wall contact the wall element
  auto operator<=>(const ContactId&) const = default;
};

/// One element contact (sphere-sphere or sphere-wall) with its history and the results of its latest force
/// evaluation: a row of ContactSet.
struct Contact {
  std::uint32_t sphere_a = 0;
  std::uint32_t sphere_b = 0;
  std::int32_t wall = -1;
  Vec3 tangential_overlap = Vec3::Zero();  // history (spec §2.5)
  Vec3 normal = Vec3::Zero();  // from b into a
  double overlap = 0;
  Vec3 point = Vec3::Zero();
  double normal_elastic = 0;
  double normal_damping = 0;
  double normal_stiffness = 0;            // S_n
  double normal_damping_coefficient = 0;  // c_n = 2 sqrt(5/6) |beta| sqrt(S_n m)
  double damping_mass = 0;                // m of the dashpots (contact::DampingMass), share included
  Vec3 tangential = Vec3::Zero();
  Vec3 relative_velocity = Vec3::Zero();
  Vec3 torque_a = Vec3::Zero();  // total torque on body a about its centre of mass
  Vec3 torque_b = Vec3::Zero();
  bool sliding = false;
  bool is_wall() const { return wall >= 0; }
  Vec3 force_on_a() const { return (normal_elastic + normal_damping) * normal + tangential; }
};

/// A vector per contact as three arrays, one per component.
struct Vec3Column {
  std::vector<double> x, y, z;
  void resize(std::size_t n) {
    x.resize(n);
    y.resize(n);
    z.resize(n);
  }
  Vec3 get(std::size_t k) const { return {x[k], y[k], z[k]}; }
  void set(std::size_t k, const Vec3& v) {
    x[k] = v.x();
    y[k] = v.y();
    z[k] = v.z();
  }
};

/// The contacts, one column per quantity. The identities and histories are the state that carries over between
/// steps; the other columns hold the latest force evaluation's geometry and results when the World keeps them
/// (integrate::WorldConfig::contact_results_on_request: otherwise World::contacts() evaluates them again).
struct ContactSet {
  std::vector<ContactId> id;
  Vec3Column tangential_overlap;
  /// The histories the latest evaluation started from (what recomputing its results needs).
  Vec3Column previous_tangential_overlap;
  // Geometry of the latest evaluation: normal (from b into a), overlap, contact point.
  Vec3Column normal;
  std::vector<double> overlap;
  Vec3Column point;
  // Results of the latest evaluation.
  std::vector<double> normal_elastic, normal_damping, normal_stiffness, normal_damping_coefficient, damping_mass;
  Vec3Column tangential, relative_velocity, torque_a, torque_b;
  std::vector<std::uint8_t> sliding;

  std::size_t size() const { return id.size(); }
  bool empty() const { return id.empty(); }
  bool is_wall(std::size_t k) const { return id[k].wall >= 0; }
  void clear() { resize(0); }
  /// Resizes every column; new rows are zero.
  void resize(std::size_t n);
  /// The results columns only (the identities and histories keep their size).
  void resize_results(std::size_t n);
  Contact get(std::size_t k) const;
  void push_back(const Contact& c);
};

}  // namespace cordem::contact
