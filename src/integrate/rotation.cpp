// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "integrate/rotation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace cordem::integrate {

Quat4 quat_mul(const Quat4& a, const Quat4& b) {
  const Vec3 av = a.tail<3>(), bv = b.tail<3>();
  Quat4 r;
  r[0] = a[0] * b[0] - av.dot(bv);
  r.tail<3>() = a[0] * bv + b[0] * av + av.cross(bv);
  return r;
}

void no_squish_kick(const Quat4& q, Quat4& p, const Vec3& torque_body, double half_dt) {
  const Quat4 t(0.0, torque_body.x(), torque_body.y(), torque_body.z());
  p += (2.0 * half_dt) * quat_mul(q, t);
}

namespace {

// Permutations P_k of spec §4.2.
Quat4 permute(int k, const Quat4& a) {
  switch (k) {
    case 1: return {-a[1], a[0], a[3], -a[2]};
    case 2: return {-a[2], -a[3], a[0], a[1]};
    default: return {-a[3], a[2], -a[1], a[0]};
  }
}

void free_rotor(int k, double inertia, double h, Quat4& q, Quat4& p) {
  if (inertia <= 0.0) return;
  const Quat4 pq = permute(k, q);
  const double phi = p.dot(pq) / (4.0 * inertia) * h;
  double c, s;
  if (std::abs(phi) < 1e-2) {
    // A step turns a body by far less than a centiradian: the series to phi^9 is exact in double precision
    // (next terms below 1e-25) and several times cheaper than the library's sin and cos.
    const double p2 = phi * phi;
    c = 1.0 - p2 * (1.0 / 2 - p2 * (1.0 / 24 - p2 * (1.0 / 720 - p2 * (1.0 / 40320))));
    s = phi * (1.0 - p2 * (1.0 / 6 - p2 * (1.0 / 120 - p2 * (1.0 / 5040 - p2 * (1.0 / 362880)))));
  } else {
    c = std::cos(phi), s = std::sin(phi);
  }
  const Quat4 pp = permute(k, p);
  q = c * q + s * pq;
  p = c * p + s * pp;
}

}  // namespace

void no_squish_free_rotation(Quat4& q, Quat4& p, const Vec3& principal_inertia, double dt) {
  const double h = 0.5 * dt;
  free_rotor(3, principal_inertia.z(), h, q, p);
  free_rotor(2, principal_inertia.y(), h, q, p);
  free_rotor(1, principal_inertia.x(), dt, q, p);
  free_rotor(2, principal_inertia.y(), h, q, p);
  free_rotor(3, principal_inertia.z(), h, q, p);
}

namespace {
// A symmetric step of order `order` from three of order - 2: h g, h (1 - 2 g), h g with g = 1 / (2 - 2^(1/(order-1)))
// (Yoshida 1990); order 2 is the free-rotor sequence itself.
void composed_free_rotation(int order, Quat4& q, Quat4& p, const Vec3& principal_inertia, double h) {
  if (order <= 2) return no_squish_free_rotation(q, p, principal_inertia, h);
  const double g = 1.0 / (2.0 - std::pow(2.0, 1.0 / (order - 1)));
  composed_free_rotation(order - 2, q, p, principal_inertia, g * h);
  composed_free_rotation(order - 2, q, p, principal_inertia, (1.0 - 2.0 * g) * h);
  composed_free_rotation(order - 2, q, p, principal_inertia, g * h);
}
}  // namespace

void torque_free_rotation(Quat4& q, Quat4& p, const Vec3& principal_inertia, double t, double spin_bound) {
  // Eighth order: a sub-step turning the body by 0.01 rad errs by about 0.01^9 (relative), far below round-off.
  constexpr double kSubStepAngle = 0.01;
  const double angle = spin_bound * t;
  const auto n = static_cast<std::uint64_t>(std::max(1.0, std::ceil(angle / kSubStepAngle)));
  const double h = t / static_cast<double>(n);
  for (std::uint64_t k = 0; k < n; ++k) {
    composed_free_rotation(8, q, p, principal_inertia, h);
    q.normalize();
  }
}

Vec3 no_squish_body_momentum(const Quat4& q, const Quat4& p) {
  const Quat4 qc(q[0], -q[1], -q[2], -q[3]);
  return 0.5 * quat_mul(qc, p).tail<3>();
}

Quat4 no_squish_momentum(const Quat4& q, const Vec3& body_momentum) {
  return 2.0 * quat_mul(q, Quat4(0.0, body_momentum.x(), body_momentum.y(), body_momentum.z()));
}

Vec3 angular_velocity_from_momentum(const Quat& q, const Vec3& angular_momentum, const Vec3& principal_inertia) {
  const Vec3 lb = q.conjugate() * angular_momentum;
  Vec3 wb;
  for (int k = 0; k < 3; ++k) wb[k] = principal_inertia[k] > 0.0 ? lb[k] / principal_inertia[k] : 0.0;
  return q * wb;
}

Quat richardson_rotate(const Quat& q, const Vec3& angular_momentum, const Vec3& principal_inertia, double dt) {
  // q' = 1/2 (0, Omega) (x) q; the full step uses the rate at the start, the two half steps refresh Omega.
  const auto advance = [](const Quat4& qq, const Vec3& w, double h) {
    return Quat4(qq + 0.5 * h * quat_mul(Quat4(0.0, w.x(), w.y(), w.z()), qq)).normalized();
  };
  const Quat4 q0 = to_quat4(q);
  const Vec3 w0 = angular_velocity_from_momentum(q, angular_momentum, principal_inertia);
  const Quat4 q_full = advance(q0, w0, dt);
  Quat4 q_half = advance(q0, w0, 0.5 * dt);
  const Vec3 w_half = angular_velocity_from_momentum(to_quat(q_half), angular_momentum, principal_inertia);
  q_half = advance(q_half, w_half, 0.5 * dt);
  return to_quat(Quat4(2.0 * q_half - q_full).normalized());
}

Quat rotate_by(const Quat& q, const Vec3& angular_velocity, double dt) {
  const double angle = angular_velocity.norm() * dt;
  if (angle == 0.0) return q;
  // Eigen's Quaternion(AngleAxis): w = cos(angle/2), vec = sin(angle/2) axis.
  double sin_half = 0, cos_half = 0;
  half_angle_sin_cos(0.5 * angle, sin_half, cos_half);
  const Vec3 vec = sin_half * angular_velocity.normalized();
  const Quat r(cos_half, vec.x(), vec.y(), vec.z());
  return (r * q).normalized();
}

}  // namespace cordem::integrate
