// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The velocity-Verlet steps of free single spheres (World::first_half and second_half for one sphere, the
// orientation by rotate_by) over many spheres at once: the same IEEE operations, in the same order, in vector
// lanes, so the bits are those of the one-sphere steps. A sphere's orientation is output only (its inertia is
// isotropic), but it is part of the state.
#pragma once

#include "core/types.hpp"

#include <cstddef>
#include <cstdint>

namespace cordem::integrate {

/// Velocity Verlet's expressions, shared by World's per-body half steps and the sphere list (one formula, one set
/// of bits). First half of a translation: v += dt/2 F/m, then x += dt v.
inline void kick_and_drift(Vec3& position, Vec3& velocity, const Vec3& force, double mass, double dt) {
  const double inv_m = 1.0 / mass;
  velocity += (0.5 * dt * inv_m) * force;
  position += dt * velocity;
}
/// Second half of a translation: v += dt/2 F/m.
inline void kick(Vec3& velocity, const Vec3& force, double mass, double dt) { velocity += (0.5 * dt / mass) * force; }
/// Half a step of a sphere's turn (isotropic inertia, no gyroscopic term): omega += dt/2 T/I.
inline void sphere_turn(Vec3& angular_velocity, const Vec3& torque, double moment, double dt) {
  angular_velocity += (0.5 * dt / moment) * torque;
}

/// The bodies' columns the sphere steps read and write (body::BodyStore's).
struct SphereColumns {
  Vec3* position;
  Vec3* velocity;
  Vec3* angular_velocity;
  Quat* orientation;
  Vec3* force;
  Vec3* torque;
  const double* mass;
  const Vec3* principal_inertia;  // isotropic: x is the moment
  /// Where given, the first half also writes the velocities it leaves (those the contact evaluation sees).
  Vec3* kept_velocity = nullptr;
  Vec3* kept_angular_velocity = nullptr;
  /// Where given, the first half also places each sphere (at its body's centre): sphere_centre[first_sphere[b]],
  /// and, once the kicks have used them, sets the force to the weight m g and the torque to zero.
  Vec3* sphere_centre = nullptr;
  const std::uint32_t* first_sphere = nullptr;
  const Vec3* gravity = nullptr;
};

/// First half step of spheres bodies[0..count): v += dt/2 F/m, x += dt v, omega += dt/2 T/I, then the rotation;
/// v and omega also into the kept columns where given; x into the sphere centres, with the loads reset, where given.
void sphere_first_half(const SphereColumns& s, const std::uint32_t* bodies, std::size_t count, double dt);

/// Second half step: v += dt/2 F/m, omega += dt/2 T/I.
void sphere_second_half(const SphereColumns& s, const std::uint32_t* bodies, std::size_t count, double dt);

/// orientation[b] = rotate_by(orientation[b], angular_velocity[b], dt) for b = bodies[0..count), bit for bit.
void rotate_spheres(Quat* orientation, const Vec3* angular_velocity, const std::uint32_t* bodies, std::size_t count,
                    double dt);

}  // namespace cordem::integrate
