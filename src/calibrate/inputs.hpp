// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Campaign inputs: the conditions CSV and the parameters TOML, read, hashed and validated.
#pragma once

#include "calibrate/forward_model.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace cordem::calibrate {

/// An input file as read: the name to print, its bytes and their SHA-256.
struct InputFile {
  std::string path;  ///< as given, or "builtin:data/paper/<file>" for the compiled-in copy
  std::string content;
  std::string sha256;
};

/// The paper's data compiled into the program (data/paper/ of the source tree).
std::string_view builtin_conditions_csv();
std::string_view builtin_parameters_toml();
std::string_view builtin_measurements_csv();
inline constexpr const char* kBuiltinMeasurementsName = "builtin:data/paper/experiment_post_collision.csv";
inline constexpr const char* kBuiltinConditionsName = "builtin:data/paper/table1_kinematic_cor.csv";
inline constexpr const char* kBuiltinParametersName = "builtin:data/paper/parameters.toml";

/// Reads `path`, or the built-in file when path is empty. Throws InputError if unreadable.
InputFile read_conditions_file(const std::string& path);
InputFile read_parameters_file(const std::string& path);
InputFile read_measurements_file(const std::string& path);

/// Mean and standard deviation of a measured quantity over the experiment's repeats.
struct MeasuredValue {
  double mean = 0.0;
  double sd = 0.0;
};

/// One grain's measured post-collision velocities at one condition (the paper's Tables 5-8, experiment
/// columns): magnitudes as printed, the paper states no sign convention.
struct GrainMeasurement {
  double impact_angle_deg = 0.0, impact_velocity_m_s = 0.0;
  int grain = 1;
  MeasuredValue vx, vy, vz, wy;  ///< m/s, m/s, m/s, rad/s
  long line = 0;
};

/// Parses columns impact_angle_deg, impact_velocity_m_s, grain (1 or 2), and vx_m_s, vy_m_s, vz_m_s, wy_rad_s each
/// as _mean and _sd. Throws InputError for a missing column, a bad value (sd must be > 0: it weights the fit), an
/// unknown grain and a duplicate (condition, grain).
std::vector<GrainMeasurement> parse_measurements(const InputFile& file);

/// Parses the conditions: columns impact_angle_deg, impact_velocity_m_s, kinematic_cor_mean,
/// kinematic_cor_stdev (others ignored). Throws InputError for a missing column, a value out of
/// range (angle in (0, 90), velocity > 0, COR in (0, 1], sd >= 0), a duplicate (angle, velocity)
/// and a file with no conditions.
std::vector<Condition> parse_conditions(const InputFile& file);

/// Checks the parameters TOML with the one reader (io::read_parameters) and the campaign's rule that the
/// grain-grain restitution is not in it (it is calibrated). Throws InputError naming every problem's key and line.
void validate_parameters(const InputFile& file);

/// Reads a grain template CSV (`--template`); an empty path gives an empty InputFile (the default grain).
InputFile read_grain_template_file(const std::string& path);

}  // namespace cordem::calibrate
