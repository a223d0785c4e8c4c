// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The calibration against measured post-collision velocities (`--method measured`, docs/calibration.md): the
// objective, the camera window and the comparison with the experiment, as pure functions of simulated repeats.
#pragma once

#include "calibrate/forward_model.hpp"
#include "calibrate/inputs.hpp"

#include <array>
#include <string>
#include <vector>

namespace cordem::calibrate {

/// Both grains' measurements of one condition; throws InputError when either is missing.
std::array<GrainMeasurement, 2> measurements_for(const std::vector<GrainMeasurement>& all, const Condition& c,
                                                 const std::string& source);

/// Sum over both grains of ((simulated - measured mean) / measured sd)^2 for V_X and w_Y, where simulated is the
/// mean magnitude over the valid repeats (the paper prints magnitudes). Infinite when no repeat is valid.
double measured_objective(const std::vector<Evaluation>& repeats, const std::array<GrainMeasurement, 2>& m);

/// Centre of the camera window after separation (s) that makes the simulated V_Z match the measured one: V_Z grows
/// by g per second of free fall, so centre = reference + mean(measured |V_Z| - simulated |V_Z|) / g, kept in
/// [0.5 ms, 50 ms]. `reference` is the centre the repeats were measured with.
double fitted_camera_centre(const std::vector<Evaluation>& repeats, const std::array<GrainMeasurement, 2>& m,
                            double reference);

/// One of the 8 compared values of a condition (4 quantities x 2 grains).
struct MeasuredComparison {
  int grain = 1;
  std::string quantity;   ///< vx, vy, vz, wy
  double simulated = 0;   ///< mean magnitude over the valid repeats
  double simulated_sd = 0;
  double measured_mean = 0, measured_sd = 0;
  bool inside = false;    ///< |simulated - mean| <= 2 sd
  double relative_error = 0;  ///< |simulated - mean| / mean
};

std::vector<MeasuredComparison> compare_with_measurements(const std::vector<Evaluation>& repeats,
                                                          const std::array<GrainMeasurement, 2>& m);

}  // namespace cordem::calibrate
