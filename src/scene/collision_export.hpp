// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The collision test's sampled collision as files: the cordem export (`collide --out`) and ParaView frames
// (`collide --vtk`).
#pragma once

#include "scene/collision_run.hpp"

#include <filesystem>

namespace cordem::scene {

/// Writes the sampled collision as a cordem simulation export (body_properties.csv, bodies.csv, contacts.csv),
/// readable by `cordem analyze` and `cordem report`, with its geometry (shapes.csv, walls.csv) for `cordem view`.
/// The tables are the recorder's (recorder.hpp), so they are those `cordem simulate` writes.
void write_collision_export(const CollisionTestResult& result, const std::filesystem::path& dir);

/// Writes the sampled collision as ParaView frames into dir (scene::VtkSeries: spheres, bodies, contacts, the rig's
/// walls as surfaces, frames.pvd and the state frames.pvsm): what `collide --vtk` adds to the export.
void write_collision_vtk(const CollisionTestResult& result, const std::filesystem::path& dir);

}  // namespace cordem::scene
