// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The DEM world of the collision test: its two materials and their pairs, the rig's walls and the two grains at
// their start poses. What the collision run (collision_run.hpp) and the rig search (rig_solver.hpp) step.
#pragma once

#include "integrate/world.hpp"
#include "scene/collision_config.hpp"

#include <memory>

namespace cordem::scene {

inline constexpr body::MaterialId kGrainMaterial = 0;
inline constexpr body::MaterialId kPlateMaterial = 1;

/// A world with the test's materials and time step and no bodies or walls. The grain-grain pair uses
/// config.input_cor.
std::unique_ptr<integrate::World> make_world(const CollisionTestConfig& config);

/// Adds the rig's walls (platform_walls) for config.rig.
void add_platform(integrate::World& world, const CollisionTestConfig& config);

/// The world of the whole test with both grains at their start poses (rig: at rest on the plates; direct: just
/// apart, flying at the impact velocity), initialised. Each grain's scatter, when config.perturb, is drawn from
/// its own stream (seeds 2 seed + 1 and 2 seed + 2). logic_error for an unsolved rig; InputError for grain 2's
/// own attitude on a mirrored pose.
std::unique_ptr<integrate::World> start_world(const CollisionTestConfig& config);

}  // namespace cordem::scene
