// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The rig search (docs/collision-test.md): the plate angle beta and start distance a that give an impact condition.
#pragma once

#include "scene/collision_config.hpp"

#include <functional>

namespace cordem::scene {

/// Finds a and beta so the unperturbed rig gives the requested impact velocity and angle (b, c, d fixed):
/// a ballistic first guess, then DEM runs of the approach corrected by secant steps. InputError when
/// the target cannot be reached with this b (says why).
/// on_slide, if given, is called after each DEM slide of the search (for progress displays).
RigGeometry solve_rig(const CollisionTestConfig& config, const std::function<void()>& on_slide = {});

}  // namespace cordem::scene
