// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// A ParaView state file (.pvsm) that opens a run's VTK frames with their glyphs set up (docs/formats.md).
#pragma once

#include "core/types.hpp"

#include <filesystem>
#include <string>

namespace cordem::scene {

struct ParaviewStateInputs {
  std::string walls;   // the walls' .vtm relative to the state file; empty: no walls
  double first_time = 0, last_time = 0;
  double arrow_length = 1e-2;   // m, of the longest arrow of each kind
  double largest_speed = 0;     // m/s over all frames (0: arrows unscaled)
  double largest_force = 0;     // N over all frames, per contact
  Vec3 centre = Vec3::Zero();   // what the camera looks at
  double half_extent = 0.1;     // m, half the width it shows
};

/// Writes the state: readers of frames.pvd, bodies.pvd, contacts.pvd (and the walls), spheres glyphed by radius,
/// arrows of the bodies' velocities and the contact forces, the sphere velocities' arrows hidden, a front view
/// (looking along +Y, Z up). File names are relative: ParaView opens it from any folder with "Search files under
/// specified directory" (pvpython: LoadState(file, data_directory=folder)).
void write_paraview_state(const std::filesystem::path& path, const ParaviewStateInputs& in);

}  // namespace cordem::scene
