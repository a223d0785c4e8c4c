// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The collision test's materials, interactions and time steps, taken from the one parameters reader.
#pragma once

#include "body/material.hpp"
#include "io/parameters.hpp"

#include <optional>
#include <string>

namespace cordem::scene {

/// Materials and interactions of the test (paper Table 2, data/paper/parameters.toml).
struct CollisionMaterials {
  body::Material grain;
  body::Material plate;
  body::Interaction grain_plate;
  double grain_static_friction = 0.372;
  double grain_rolling_friction = 0.0607;
  double time_step = 9.19e-7;          // s; the paper's 5 % of the Rayleigh step
  double sample_interval = 1e-6;       // s; export interval inside the collision window
  /// The file's grain-grain restitution (interactions.<grain>_<grain>.restitution), when it gives one.
  std::optional<double> grain_restitution;
  std::string grain_grain_table = "interactions.maize_maize";
};

/// Reads the parameters TOML with the one reader (io::read_parameters, docs/collision-test.md "Parameters file"):
/// the materials in the roles grain and plate, their interactions and [simulation]; InputError on problems.
CollisionMaterials read_collision_materials(const std::string& toml_text, const std::string& source_name,
                                            const io::ParameterRules& rules = {});
/// The same from a file already read.
CollisionMaterials collision_materials(const io::Parameters& parameters);

}  // namespace cordem::scene
