// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Rigid-body rotation updates: NO_SQUISH (Miller et al. 2002, spec §4.2) and Richardson iteration (spec §4.3).
#pragma once

#include "core/types.hpp"

#include <Eigen/Core>

#include <cmath>

namespace cordem::integrate {

using Quat4 = Eigen::Vector4d;  // (w, x, y, z)

inline Quat4 to_quat4(const Quat& q) { return {q.w(), q.x(), q.y(), q.z()}; }
inline Quat to_quat(const Quat4& v) { return Quat(v[0], v[1], v[2], v[3]); }

/// Quaternion product a (x) b on (w, x, y, z) 4-vectors.
Quat4 quat_mul(const Quat4& a, const Quat4& b);

/// p <- p + h * 2 q (x) (0, torque_body): a kick of the conjugate momentum by a body-frame torque over time h/... .
/// Spec §4.2 step 2: a half step dt/2 of torque changes p by dt * q (x) (0, tau_b).
void no_squish_kick(const Quat4& q, Quat4& p, const Vec3& torque_body, double half_dt);

/// Free-rotor sequence R3(dt/2) R2(dt/2) R1(dt) R2(dt/2) R3(dt/2); moments may be zero (that axis is skipped).
void no_squish_free_rotation(Quat4& q, Quat4& p, const Vec3& principal_inertia, double dt);

/// Torque-free rotation over a time t, to round-off: the free-rotor sequence composed to eighth order (Yoshida's
/// triple jumps) over sub-steps that turn the body by at most 0.01 rad, from spin_bound (rad/s, at least |omega|).
/// q is normalised after every sub-step.
void torque_free_rotation(Quat4& q, Quat4& p, const Vec3& principal_inertia, double t, double spin_bound);

/// Body-frame angular momentum L_b = 1/2 vec(q* (x) p).
Vec3 no_squish_body_momentum(const Quat4& q, const Quat4& p);

/// Conjugate momentum p = 2 q (x) (0, L_b).
Quat4 no_squish_momentum(const Quat4& q, const Vec3& body_momentum);

/// Richardson quaternion update over dt from the space-frame angular momentum L (spec §4.3 step 3).
Quat richardson_rotate(const Quat& q, const Vec3& angular_momentum, const Vec3& principal_inertia, double dt);

/// Space-frame angular velocity from space-frame angular momentum: Omega = R I^-1 R^T L (zero moments -> 0).
Vec3 angular_velocity_from_momentum(const Quat& q, const Vec3& angular_momentum, const Vec3& principal_inertia);

/// Exact rotation of q by a constant space-frame angular velocity over dt (used for single spheres).
Quat rotate_by(const Quat& q, const Vec3& angular_velocity, double dt);

/// Below this half angle the sine and cosine are known without the library (half_angle_sin_cos).
inline constexpr double kKnownSinCosBelow = 0x1p-26;

/// The cosine of a half angle below kKnownSinCosBelow (its sine is the angle itself).
inline double known_half_angle_cos(double half) { return 1.0 - (half * half) * 0.5; }

/// sin and cos of a rotation's half angle, as std::sin and std::cos give them, without the library call where its
/// values are known: most spheres in a packing turn slowly. Below 2^-26 they are x and 1 - fl(x^2) / 2. Below 2^-27
/// these are the correctly rounded values, x (x^3/6 is under half an ulp of x) and 1 (fl(x^2) / 2 is under half an
/// ulp below 1), which glibc returns too. In [2^-27, 2^-26) glibc's sin still returns x (its first branch; sincos's
/// polynomial rounds to x as well), and its cos is the Taylor polynomial at the table's zero entry, where every term
/// beyond x^2/2 rounds away: 1 - fl(x^2) / 2, rounded once, with fused multiply-adds or without. Tested against the
/// library, at random and around the point where that cosine changes from 1 - 2^-53 to 1.
inline void half_angle_sin_cos(double half, double& sin_half, double& cos_half) {
  if (std::abs(half) < kKnownSinCosBelow) {
    sin_half = half, cos_half = known_half_angle_cos(half);
  } else {
    sin_half = std::sin(half), cos_half = std::cos(half);
  }
}

}  // namespace cordem::integrate
