// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "contact/contact_set.hpp"

namespace cordem::contact {

void ContactSet::resize_results(std::size_t n) {
  normal.resize(n);
  overlap.resize(n);
  point.resize(n);
  normal_elastic.resize(n);
  normal_damping.resize(n);
  normal_stiffness.resize(n);
  normal_damping_coefficient.resize(n);
  damping_mass.resize(n);
  tangential.resize(n);
  relative_velocity.resize(n);
  torque_a.resize(n);
  torque_b.resize(n);
  sliding.resize(n);
}

void ContactSet::resize(std::size_t n) {
  id.resize(n);
  tangential_overlap.resize(n);
  previous_tangential_overlap.resize(n);
  resize_results(n);
}

Contact ContactSet::get(std::size_t k) const {
  Contact c;
  c.sphere_a = id[k].sphere_a;
  c.sphere_b = id[k].sphere_b;
  c.wall = id[k].wall;
  c.tangential_overlap = tangential_overlap.get(k);
  c.normal = normal.get(k);
  c.overlap = overlap[k];
  c.point = point.get(k);
  c.normal_elastic = normal_elastic[k];
  c.normal_damping = normal_damping[k];
  c.normal_stiffness = normal_stiffness[k];
  c.normal_damping_coefficient = normal_damping_coefficient[k];
  c.damping_mass = damping_mass[k];
  c.tangential = tangential.get(k);
  c.relative_velocity = relative_velocity.get(k);
  c.torque_a = torque_a.get(k);
  c.torque_b = torque_b.get(k);
  c.sliding = sliding[k] != 0;
  return c;
}

void ContactSet::push_back(const Contact& c) {
  const std::size_t k = size();
  resize(k + 1);
  id[k] = {c.wall, c.sphere_a, c.sphere_b};
  tangential_overlap.set(k, c.tangential_overlap);
  normal.set(k, c.normal);
  overlap[k] = c.overlap;
  point.set(k, c.point);
  normal_elastic[k] = c.normal_elastic;
  normal_damping[k] = c.normal_damping;
  normal_stiffness[k] = c.normal_stiffness;
  normal_damping_coefficient[k] = c.normal_damping_coefficient;
  damping_mass[k] = c.damping_mass;
  tangential.set(k, c.tangential);
  relative_velocity.set(k, c.relative_velocity);
  torque_a.set(k, c.torque_a);
  torque_b.set(k, c.torque_b);
  sliding[k] = c.sliding ? 1 : 0;
}

}  // namespace cordem::contact
