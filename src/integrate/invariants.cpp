// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "integrate/invariants.hpp"

#include "integrate/world.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace cordem::integrate {
namespace {

// Every integrator path renormalises the quaternion each step, so drift beyond round-off means a bug,
// not accumulated error; 1e-9 leaves room for the few ulps one normalisation can leave.
constexpr double kUnitQuaternionTolerance = 1e-9;

bool finite(const Vec3& v) { return v.allFinite(); }

[[noreturn]] void fail(const World& world, const std::string& what) {
  throw std::logic_error(fmt::format("invariant broken after step {} (t = {}): {}", world.steps(), world.time(), what));
}

std::string body_name(const World& world, std::size_t b) {
  return fmt::format("body {} (id {})", b, world.bodies().user_id[b]);
}

std::string contact_name(const World& world, std::size_t k) {
  const Contact& c = world.contacts()[k];
  if (c.is_wall())
    return fmt::format("contact {} (sphere {} of body {}, wall {} element {})", k, c.sphere_a,
                       world.sphere_body(c.sphere_a), c.wall, c.sphere_b);
  return fmt::format("contact {} (sphere {} of body {}, sphere {} of body {})", k, c.sphere_a,
                     world.sphere_body(c.sphere_a), c.sphere_b, world.sphere_body(c.sphere_b));
}

void check_body(const World& world, std::size_t b) {
  const body::BodyStore& s = world.bodies();
  const auto broken = [&](const char* what) { fail(world, body_name(world, b) + ": " + what); };
  if (!finite(s.position[b])) broken("position is not finite");
  if (!finite(s.velocity[b])) broken("velocity is not finite");
  if (!finite(s.angular_velocity[b])) broken("angular velocity is not finite");
  if (!finite(s.force[b])) broken("force is not finite");
  if (!finite(s.torque[b])) broken("torque is not finite");
  const double norm = s.orientation[b].norm();
  if (!(std::abs(norm - 1.0) <= kUnitQuaternionTolerance))
    fail(world, fmt::format("{}: |q| = {} is not 1", body_name(world, b), norm));
  // Finite velocities can still overflow the energy (|v| ~ 1e154), which later sums would turn into inf.
  if (!std::isfinite(s.translational_energy(b))) broken("translational kinetic energy is not finite");
  if (!std::isfinite(s.rotational_energy(b))) broken("rotational kinetic energy is not finite");
}

void check_contact(const World& world, std::size_t k) {
  const Contact& c = world.contacts()[k];
  const auto broken = [&](const char* what) { fail(world, contact_name(world, k) + ": " + what); };
  if (!finite(c.normal)) broken("normal is not finite");
  if (!std::isfinite(c.overlap)) broken("overlap is not finite");
  if (!finite(c.point)) broken("contact point is not finite");
  if (!std::isfinite(c.normal_elastic) || !std::isfinite(c.normal_damping)) broken("normal force is not finite");
  if (!finite(c.tangential)) broken("tangential force is not finite");
  if (!finite(c.tangential_overlap)) broken("tangential overlap history is not finite");
  if (!finite(c.torque_a) || !finite(c.torque_b)) broken("contact torque is not finite");
}

}  // namespace

void check_invariants(const World& world) {
  for (std::size_t b = 0; b < world.bodies().size(); ++b) check_body(world, b);
  for (std::size_t k = 0; k < world.contacts().size(); ++k) check_contact(world, k);
}

}  // namespace cordem::integrate
