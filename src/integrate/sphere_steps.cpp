// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "integrate/sphere_steps.hpp"

#include "core/vector_clones.hpp"
#include "integrate/rotation.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace cordem::integrate {

namespace {

constexpr std::size_t kLanes = 32;

struct SphereLanes {
  alignas(64) double wx[kLanes], wy[kLanes], wz[kLanes];
  alignas(64) double qx[kLanes], qy[kLanes], qz[kLanes], qw[kLanes];
  alignas(64) double angle[kLanes], sin_half[kLanes], cos_half[kLanes];
};

// The arithmetic of rotate_by in lanes [0, n), with Eigen's expressions as SSE2 evaluates them: a 3-vector's
// squared norm as (x^2 + y^2) + z^2, a quaternion's as (x^2 + z^2) + (y^2 + w^2), the quaternion product of
// Eigen's SSE kernel, normalisation by division by the square root.
[[gnu::always_inline]] inline double length_of(const SphereLanes& l, std::size_t j) {
  return std::sqrt((l.wx[j] * l.wx[j] + l.wy[j] * l.wy[j]) + l.wz[j] * l.wz[j]);
}

[[gnu::always_inline]] inline void angles(SphereLanes& l, std::size_t n, double dt) {
  for (std::size_t j = 0; j < n; ++j) l.angle[j] = length_of(l, j) * dt;
}

// half_angle_sin_cos in lanes: the known values in vector code, then the library call only in the lanes that turn
// fast enough to need it (a few per cent in a packing), so no lane branches on its angle.
[[gnu::always_inline]] inline void sines(SphereLanes& l, std::size_t n) {
  bool any_fast = false;
  for (std::size_t j = 0; j < n; ++j) {
    const double half = 0.5 * l.angle[j];
    l.sin_half[j] = half;
    l.cos_half[j] = known_half_angle_cos(half);
    any_fast |= !(std::abs(half) < kKnownSinCosBelow);
  }
  if (!any_fast) return;
  for (std::size_t j = 0; j < n; ++j)
    if (!(std::abs(0.5 * l.angle[j]) < kKnownSinCosBelow)) half_angle_sin_cos(0.5 * l.angle[j], l.sin_half[j], l.cos_half[j]);
}

[[gnu::always_inline]] inline void rotate_lanes(SphereLanes& l, std::size_t n) {
  for (std::size_t j = 0; j < n; ++j) {
    const double length = length_of(l, j);
    const bool turns = l.angle[j] != 0.0;  // rotate_by leaves q as it is where the angle is 0
    // r = (cos, sin * axis), axis = omega / |omega| (|omega| > 0 where the lane is used).
    const double s = l.sin_half[j];
    const double rw = l.cos_half[j], rx = s * (l.wx[j] / length), ry = s * (l.wy[j] / length),
                 rz = s * (l.wz[j] / length);
    const double bx = l.qx[j], by = l.qy[j], bz = l.qz[j], bw = l.qw[j];
    const double px = (rw * bx + ry * bz) - (rz * by - rx * bw);
    const double py = (rw * by + ry * bw) + (rz * bx - rx * bz);
    const double pz = (rw * bz - ry * bx) + (rz * bw + rx * by);
    const double pw = (rw * bw - ry * by) - (rz * bz + rx * bx);
    const double norm2 = (px * px + pz * pz) + (py * py + pw * pw);
    const double scale = std::sqrt(norm2);
    const bool positive = norm2 > 0.0;
    l.qx[j] = turns ? (positive ? px / scale : px) : bx;
    l.qy[j] = turns ? (positive ? py / scale : py) : by;
    l.qz[j] = turns ? (positive ? pz / scale : pz) : bz;
    l.qw[j] = turns ? (positive ? pw / scale : pw) : bw;
  }
}

}  // namespace

// The kicks and the drift are World::first_half's and second_half's expressions (the lanes would cost a
// transposition of 17 values per sphere for four divisions saved). The columns are read from a local copy: Eigen's
// stores go through SSE types that may alias anything, which made every iteration reload them from `columns`.
void sphere_first_half(const SphereColumns& columns, const std::uint32_t* bodies, std::size_t count, double dt) {
  const SphereColumns s = columns;
  const Vec3 gravity = s.gravity != nullptr ? *s.gravity : Vec3::Zero();
  const auto steps = [&](auto keep, auto place) {
    for (std::size_t i = 0; i < count; ++i) {
      const std::uint32_t b = bodies[i];
      kick_and_drift(s.position[b], s.velocity[b], s.force[b], s.mass[b], dt);
      sphere_turn(s.angular_velocity[b], s.torque[b], s.principal_inertia[b].x(), dt);
      if constexpr (decltype(keep)::value) s.kept_velocity[b] = s.velocity[b], s.kept_angular_velocity[b] = s.angular_velocity[b];
      if constexpr (decltype(place)::value) {
        s.sphere_centre[s.first_sphere[b]] = s.position[b];
        s.force[b] = s.mass[b] * gravity;
        s.torque[b].setZero();
      }
    }
  };
  const bool keep = s.kept_velocity != nullptr, place = s.sphere_centre != nullptr;
  if (keep && place)
    steps(std::true_type{}, std::true_type{});
  else if (keep)
    steps(std::true_type{}, std::false_type{});
  else if (place)
    steps(std::false_type{}, std::true_type{});
  else
    steps(std::false_type{}, std::false_type{});
  rotate_spheres(s.orientation, s.angular_velocity, bodies, count, dt);
}

void sphere_second_half(const SphereColumns& columns, const std::uint32_t* bodies, std::size_t count, double dt) {
  const SphereColumns s = columns;
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint32_t b = bodies[i];
    kick(s.velocity[b], s.force[b], s.mass[b], dt);
    sphere_turn(s.angular_velocity[b], s.torque[b], s.principal_inertia[b].x(), dt);
  }
}

CORDEM_VECTOR_CLONES
void rotate_spheres(Quat* orientation, const Vec3* angular_velocity, const std::uint32_t* bodies, std::size_t count,
                    double dt) {
  SphereLanes l;
  for (std::size_t begin = 0; begin < count; begin += kLanes) {
    const std::size_t n = std::min(kLanes, count - begin);
    const std::uint32_t* block = bodies + begin;
    for (std::size_t j = 0; j < n; ++j) {
      const Vec3& w = angular_velocity[block[j]];
      const Quat& q = orientation[block[j]];
      l.wx[j] = w.x(), l.wy[j] = w.y(), l.wz[j] = w.z();
      l.qx[j] = q.x(), l.qy[j] = q.y(), l.qz[j] = q.z(), l.qw[j] = q.w();
    }
    angles(l, n, dt);
    sines(l, n);
    rotate_lanes(l, n);
    for (std::size_t j = 0; j < n; ++j) orientation[block[j]] = Quat(l.qw[j], l.qx[j], l.qy[j], l.qz[j]);
  }
}

}  // namespace cordem::integrate
