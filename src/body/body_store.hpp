// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Rigid bodies (single spheres and clumps) as field-level structure-of-arrays (STYLE.md 3.2).
#pragma once

#include "body/material.hpp"
#include "geometry/clump_template.hpp"
#include "core/types.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace cordem::body {

using TemplateId = std::uint32_t;

/// Sphere layout of a body shape, stored once and shared by every body of that shape (principal frame at the COM).
using Shape = geometry::ClumpTemplate;

struct BodyStore {
  // State (space frame).
  std::vector<Vec3> position;          // centre of mass
  std::vector<Vec3> velocity;
  std::vector<Quat> orientation;       // principal (body) frame -> space
  std::vector<Vec3> angular_velocity;  // space frame
  /// NO_SQUISH conjugate quaternion momentum p = 2 q (x) (0, L_b) (spec §4.2); unused for single spheres.
  std::vector<Eigen::Vector4d> rotor_momentum;
  // Accumulated each step.
  std::vector<Vec3> force;
  std::vector<Vec3> torque;
  // Constant per body.
  std::vector<double> mass;
  std::vector<Vec3> principal_inertia;
  std::vector<TemplateId> shape;
  std::vector<MaterialId> material;
  std::vector<std::int64_t> user_id;
  std::vector<char> fixed;  // 1: body does not move (velocity stays as given)

  std::size_t size() const { return position.size(); }
  /// Appends a body; returns its index.
  std::size_t add(const Shape& s, TemplateId shape_id, MaterialId mat, double density, const Vec3& x, const Vec3& v,
                  const Quat& q, const Vec3& w, std::int64_t id);
  /// Recomputes rotor_momentum from angular_velocity and orientation (after state is set from outside).
  void sync_rotor_momentum(std::size_t i);
  double translational_energy(std::size_t i) const { return 0.5 * mass[i] * velocity[i].squaredNorm(); }
  double rotational_energy(std::size_t i) const;
  Vec3 angular_momentum(std::size_t i) const;
  /// Space-frame inertia tensor R diag(I) R^T.
  Mat3 space_inertia(std::size_t i) const;
  /// Inverse of the body's effective mass at a point for an impulse along a unit direction n:
  /// 1/m + (r x n)^T I^-1 (r x n), r = point - centre of mass; 0 for a fixed body (infinitely heavy).
  double inverse_mass_at(std::size_t i, const Vec3& point, const Vec3& direction) const;
};

}  // namespace cordem::body
