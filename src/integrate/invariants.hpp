// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Runtime invariants checked after every step in builds with CORDEM_VALIDATE (debug and sanitizer presets):
// finite energies, unit quaternions, no NaN in forces or contact results.
#pragma once

namespace cordem::integrate {

class World;

/// Throws std::logic_error naming the step, the body or contact and the broken invariant.
void check_invariants(const World& world);

}  // namespace cordem::integrate
