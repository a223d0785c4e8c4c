// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The parameters TOML of the collision test and the campaign (data/paper/parameters.toml): the one reader that
// `collide`, `calibrate`, `sweep` and `export` use. Materials carry free names; [roles] maps them to the grain and
// the plate (default maize and galvanized_steel, the paper's).
#pragma once

#include "body/material.hpp"

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace cordem::io {

inline constexpr const char* kDefaultGrainMaterial = "maize";
inline constexpr const char* kDefaultPlateMaterial = "galvanized_steel";

struct Parameters {
  std::string source;
  body::Material grain, plate;  ///< name: the material's name in the file
  /// The grain-grain pair (interactions.<grain>_<grain>); its restitution is what a campaign calibrates.
  std::optional<double> grain_restitution;
  long grain_restitution_line = 0;
  std::optional<std::array<double, 2>> grain_restitution_range;
  double grain_static_friction = 0;
  double grain_rolling_friction = 0;
  body::Interaction grain_plate;
  std::string grain_grain_table, grain_plate_table;  ///< "interactions.maize_maize", as found in the file
  struct Simulation {
    double time_step = 0;               ///< s, required
    double smallest_sphere_radius = 1.9e-3;  ///< m, for the Rayleigh step when no grain template says better
    std::optional<double> grid_cell_size, sample_interval_other, spheres_per_grain, grain_weight;
    double sample_interval_collision = 1e-6;  ///< s
  } simulation;
};

/// What a command allows beyond the common checks.
struct ParameterRules {
  /// false for a campaign: the grain-grain restitution is the calibrated quantity, a value in the file is refused.
  bool grain_restitution_allowed = true;
  /// The grain template's smallest sphere (m), which sets the Rayleigh step instead of
  /// simulation.smallest_sphere_radius.
  std::optional<double> smallest_sphere_radius;
};

/// Reads and checks the whole file: unknown tables and keys, missing or malformed values, values out of range, a time
/// step outside [0.1 %, 100 %] of the Rayleigh step. Every problem is collected and one InputError reports them all
/// (the first as `file:line: key: message`, the others on the lines after it), exit status 2.
Parameters read_parameters(std::string_view text, const std::string& source, const ParameterRules& rules = {});

}  // namespace cordem::io
