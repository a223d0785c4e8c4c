// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Inputs for other DEM codes (`cordem export`, docs/export.md): the materials, interactions, time step and the grain
// of a parameters file, with a chosen grain-grain COR, as LIGGGHTS 3.8 commands, a Yade Python snippet and an EDEM
// table with its sphere list.
#pragma once

#include "geometry/clump_template.hpp"
#include "io/parameters.hpp"

#include <string>
#include <vector>

namespace cordem::io {

struct DemInputs {
  Parameters parameters;
  geometry::ClumpTemplate grain;  ///< principal frame, origin at the centre of mass
  double grain_cor = 0.5;         ///< the grain-grain restitution written
  /// Where the values came from (campaign folder, condition, which COR), one line each; written as comments.
  std::vector<std::string> provenance;
};

/// Fix ID of the LIGGGHTS particle distribution of the grain, for the insertion fixes of the including script.
inline constexpr const char* kLiggghtsGrainDistribution = "cordem_grains";

/// LIGGGHTS 3.8 commands to `include` after `create_box` with 2 atom types (1 grain, 2 plate), units si: the
/// material properties, the contact model (Hertz-Mindlin with CDT rolling friction, EDEM's), the time step, `fix
/// multisphere` and the grain's `particletemplate/multisphere` (exact mass and principal moments) with its
/// distribution kLiggghtsGrainDistribution.
std::string liggghts_input(const DemInputs& in);

/// A Python snippet for Yade: the two materials, the Hertz-Mindlin engines with the pair restitutions and frictions,
/// the grain's spheres and add_grain(position, orientation, velocity, angular_velocity), a clump with the exact mass
/// and principal moments.
std::string yade_input(const DemInputs& in);

/// EDEM: the values under EDEM's names and units (materials, interactions, physics, time step, the particle's mass
/// properties), as a plain table.
std::string edem_table(const DemInputs& in);
/// The grain's spheres for EDEM's particle surfaces: X, Y, Z, Radius in mm, principal frame (docs/export.md).
std::string edem_spheres_csv(const DemInputs& in);

}  // namespace cordem::io
