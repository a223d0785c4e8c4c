// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "body/body_store.hpp"

#include <algorithm>

namespace cordem::body {

namespace {
// 4-vector form of the quaternion product a (x) b (spec §4.1).
Eigen::Vector4d quat_mul(const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
  const Vec3 av = a.tail<3>(), bv = b.tail<3>();
  Eigen::Vector4d r;
  r[0] = a[0] * b[0] - av.dot(bv);
  r.tail<3>() = a[0] * bv + b[0] * av + av.cross(bv);
  return r;
}
}  // namespace

std::size_t BodyStore::add(const Shape& s, TemplateId shape_id, MaterialId mat, double density, const Vec3& x,
                           const Vec3& v, const Quat& q, const Vec3& w, std::int64_t id) {
  position.push_back(x);
  velocity.push_back(v);
  orientation.push_back(q.normalized());
  angular_velocity.push_back(w);
  rotor_momentum.emplace_back(Eigen::Vector4d::Zero());
  force.emplace_back(Vec3::Zero());
  torque.emplace_back(Vec3::Zero());
  mass.push_back(density * s.volume);
  principal_inertia.push_back(density * s.principal_inertia_per_density);
  shape.push_back(shape_id);
  material.push_back(mat);
  user_id.push_back(id);
  fixed.push_back(0);
  sync_rotor_momentum(size() - 1);
  return size() - 1;
}

void BodyStore::sync_rotor_momentum(std::size_t i) {
  const Quat& q = orientation[i];
  const Vec3 wb = q.conjugate() * angular_velocity[i];
  const Vec3 lb = principal_inertia[i].cwiseProduct(wb);
  Eigen::Vector4d qv(q.w(), q.x(), q.y(), q.z());
  Eigen::Vector4d l4(0.0, lb.x(), lb.y(), lb.z());
  rotor_momentum[i] = 2.0 * quat_mul(qv, l4);
}

double BodyStore::rotational_energy(std::size_t i) const {
  const Vec3 wb = orientation[i].conjugate() * angular_velocity[i];
  return 0.5 * wb.dot(principal_inertia[i].cwiseProduct(wb));
}

Vec3 BodyStore::angular_momentum(std::size_t i) const {
  const Vec3 wb = orientation[i].conjugate() * angular_velocity[i];
  return orientation[i] * principal_inertia[i].cwiseProduct(wb);
}

Mat3 BodyStore::space_inertia(std::size_t i) const {
  const Mat3 r = orientation[i].toRotationMatrix();
  return r * principal_inertia[i].asDiagonal() * r.transpose();
}

double BodyStore::inverse_mass_at(std::size_t i, const Vec3& point, const Vec3& direction) const {
  if (fixed[i]) return 0.0;
  // In the principal frame I^-1 is diagonal: (r x n)^T I^-1 (r x n) = sum_k u_k^2 / I_k with u = R^T (r x n).
  const Vec3 u = orientation[i].conjugate() * (point - position[i]).cross(direction);
  return 1.0 / mass[i] + u.cwiseProduct(u).cwiseQuotient(principal_inertia[i]).sum();
}

}  // namespace cordem::body
