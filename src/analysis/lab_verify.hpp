// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Simulated against measured post-collision velocities per impact condition (Wang et al. 2020,
// Section 4.2.2, Tables 5-8): mean +- sd on both sides, errors, a 2-sd band and Welch's t-test.
#pragma once

#include "analysis/lab_data.hpp"
#include "analysis/lab_statistics.hpp"
#include "analysis/tracking.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cordem::analysis {

/// Name of the per-repeat file the calibration campaign writes into its verification folder.
inline constexpr std::string_view kVerificationFile = "verification.csv";

/// One repeat of one grain under one condition: vx, vy, vz (m/s), wy (rad/s), indexed by LabQuantity.
struct VelocitySample {
  ImpactCondition condition;
  std::string repeat;  // empty when the file has no repeat column
  int grain = 1;
  std::array<double, kLabQuantityCount> values{};
  /// Time after separation at which the values hold (column t_ref_after_separation; 0 when absent).
  double t_ref = 0.0;
  long line = 0;
};

struct VelocitySamples {
  std::string source;
  std::vector<VelocitySample> rows;
};

/// Rows with impact_angle_deg, impact_velocity_m_s, grain and the columns prefix + vx|vy|vz|wy
/// (repeat optional); prefix "" reads Eq. 37-40 values, "fit_" the least-squares ones of velocities.csv.
/// With allow_not_measured an empty cell is a quantity not measured (NaN, left out of the statistics):
/// a one-camera experiment has no VY. A simulation measures everything, so there it is an error.
VelocitySamples parse_velocity_samples(const LabCsv& csv, std::string_view prefix, bool allow_not_measured = false);

/// DIR/verification.csv; throws InputError naming that file when it does not exist.
VelocitySamples read_simulation_samples(const std::filesystem::path& dir);

/// Two conditions are the same when both numbers agree to 1e-9 (relative), so "60" matches "60.0".
bool same_condition(const ImpactCondition& a, const ImpactCondition& b);

struct VerifyRow {
  ImpactCondition condition;
  LabQuantity quantity = LabQuantity::vx;
  int grain = 1;
  MeanSd simulation;
  MeanSd experiment;
  double difference = 0.0;      // simulated mean - measured mean
  double relative_error = 0.0;  // |difference| / |measured mean|; NaN when the measured mean is 0
  /// |difference| <= 2 measured sd; unset when the experiment has fewer than two repeats.
  std::optional<bool> inside_2sd;
  std::optional<WelchResult> welch;
  /// Mean g t_ref added to VZ on each side (0 for the other quantities).
  double simulation_shift = 0.0;
  double experiment_shift = 0.0;
};

struct VerifySummary {
  std::size_t rows = 0;
  std::size_t judged = 0;  // rows with a measured sd
  std::size_t inside = 0;
  /// Mean of the finite relative errors (a measured mean of exactly 0 has none).
  double mean_relative_error = 0.0;
  std::size_t relative_error_rows = 0;
  /// The same per quantity: VY is near zero in the paper's set-up, so its relative error is large
  /// and would dominate the overall mean; read the overall figure with this one.
  std::array<double, kLabQuantityCount> mean_relative_error_by_quantity{};
};

struct VerifyTable {
  double gravity_m_s2 = 0.0;
  std::string simulation_source;
  std::string experiment_source;
  std::vector<VerifyRow> rows;  // per experiment condition (file order), grain, quantity
  VerifySummary summary;
  /// Simulated conditions without experiment data: listed, not compared.
  std::vector<ImpactCondition> simulation_only;
};

struct VerifyOptions {
  /// VZ of every repeat is referred to the separation instant, vz + g t_ref, before comparing: in free
  /// flight VZ falls by g per second, so Eq. 37 values at different times after separation differ by
  /// g dt even for identical collisions. 0 compares the values as given.
  double gravity_m_s2 = 9.81;
};

/// Throws InputError (at the experiment's line) when the simulation lacks a condition or grain of the experiment.
VerifyTable compare_with_experiment(const VelocitySamples& simulation, const VelocitySamples& experiment,
                                    const VerifyOptions& options = {});

nlohmann::json verify_json(const VerifyTable& table);
/// Human-readable table and summary.
std::string verify_text(const VerifyTable& table);
/// verification_table.csv: one row per VerifyRow, undefined values empty.
std::string verify_csv(const VerifyTable& table);

}  // namespace cordem::analysis
