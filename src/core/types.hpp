// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Linear-algebra aliases and constants shared by every module.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <numbers>

namespace cordem {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
/// Unit quaternion, body frame -> space frame. Eigen stores (x, y, z, w); construct as Quat(w, x, y, z).
using Quat = Eigen::Quaterniond;

inline constexpr double kPi = std::numbers::pi;
/// Standard gravity as the paper uses it (its grain weight 0.00303129 N is 3.09e-4 kg at g = 9.81), m/s^2.
inline constexpr double kGravity = 9.81;

/// Cross-product matrix: skew(r) * a == r.cross(a).
inline Mat3 skew(const Vec3& r) {
  Mat3 m;
  m << 0.0, -r.z(), r.y(), r.z(), 0.0, -r.x(), -r.y(), r.x(), 0.0;
  return m;
}

}  // namespace cordem
