// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The orientation step of single spheres (rotate_by) over many spheres at once: the same IEEE operations, in the
// same order, in vector lanes. A sphere's orientation is output only (its inertia is isotropic), but it is part
// of the state and its bits stay those of the one-sphere step.
#pragma once

#include "core/types.hpp"

#include <cstddef>
#include <cstdint>

namespace cordem::integrate {

/// orientation[b] = rotate_by(orientation[b], angular_velocity[b], dt) for b = bodies[0..count), bit for bit.
void rotate_spheres(Quat* orientation, const Vec3* angular_velocity, const std::uint32_t* bodies, std::size_t count,
                    double dt);

}  // namespace cordem::integrate
