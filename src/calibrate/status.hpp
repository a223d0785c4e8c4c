// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Outcome of calibrating one condition, shared by both methods and every output file.
#pragma once

#include <string_view>

namespace cordem::calibrate {

enum class CalibrationStatus {
  ok,                     ///< exactly one fixed point found
  no_fixed_point,         ///< F(e) = e has no solution in the searched range
  multiple_fixed_points,  ///< more than one solution in the range; all are listed, none chosen
  not_identifiable,       ///< F(e) - e is within noise of zero across the range
  not_converged,          ///< robust method: evaluation budget spent before the stopping rule held
  too_few_valid_inputs,   ///< too few evaluated inputs have a valid repeat to fit (paper) or bracket (robust)
};

constexpr std::string_view to_string(CalibrationStatus s) {
  switch (s) {
    case CalibrationStatus::ok: return "ok";
    case CalibrationStatus::no_fixed_point: return "no_fixed_point";
    case CalibrationStatus::multiple_fixed_points: return "multiple_fixed_points";
    case CalibrationStatus::not_identifiable: return "not_identifiable";
    case CalibrationStatus::not_converged: return "not_converged";
    case CalibrationStatus::too_few_valid_inputs: return "too_few_valid_inputs";
  }
  return "unknown";
}

}  // namespace cordem::calibrate
