// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The calibration campaign: per-condition drivers for both methods and the resumable runner.
#pragma once

#include "calibrate/bootstrap.hpp"
#include "calibrate/forward_model.hpp"
#include "calibrate/golden_section.hpp"
#include "calibrate/inputs.hpp"
#include "calibrate/measured_fit.hpp"
#include "core/progress.hpp"
#include "calibrate/quadratic_fit.hpp"
#include "calibrate/root_finder.hpp"
#include "calibrate/scheduler.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace cordem::calibrate {

enum class Method { paper, robust, measured };
/// Which COR of the analyser the calibration makes reproduce itself (METHOD.md section 2).
enum class CorDefinition { energetic, energetic_direct_work };

std::string_view to_string(Method m);
std::string_view to_string(CorDefinition c);
double target_value(const Evaluation& ev, CorDefinition c);

/// Everything that decides which simulations run and how their results are combined.
struct MethodOptions {
  Method method = Method::paper;
  CorDefinition cor = CorDefinition::energetic;
  int repeats = 5;             ///< R: repeats per evaluated input (the paper: 5)
  int golden_iterations = 3;   ///< N (the paper: 3)
  int sweep_points = 11;       ///< K inputs of the single-factor sweep, ends included
  int bootstrap_resamples = 1000;
  double confidence = 0.95;
  RobustOptions robust;
  /// Measured method: the experiment's post-collision velocities (the paper's Tables 5-8) and their file name.
  std::vector<GrainMeasurement> measurements;
  std::string measurements_source;
  std::string measurements_sha256;
  double initial_pitch_deg = 17.0;  ///< where the pose search starts (front-view long-axis angle)
  bool fit_pitch = true;
  /// Weight of ((simulated kinematic COR - e_K) / sd_K)^2 in the measured objective; 0 leaves Table 1 out
  /// (docs/calibration.md says why that is the default).
  double kinematic_weight = 0.0;  ///< false: every condition keeps initial_pitch_deg (one shared pose), only the COR is fitted
};

/// Mean and sample standard deviation of the valid (finite) values, and how many there were: a
/// repeat whose COR has no value is left out, not allowed to blank the mean of the others. The
/// mean is NaN without a valid value, the sd with fewer than 2.
struct MeanSd {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double sd = std::numeric_limits<double>::quiet_NaN();
  int valid = 0;
};
MeanSd mean_sd(const std::vector<double>& values);

/// One input COR to simulate for R repeats; `stage` names its role in trace.csv.
struct StageRequest {
  StageRequest(std::string stage_name, double cor, std::string model_variant = {})
      : stage(std::move(stage_name)), input_cor(cor), variant(std::move(model_variant)) {}
  std::string stage;
  double input_cor = 0.0;
  std::string variant;  ///< model options of this request (Condition::model_variant)
};

/// The R repeats of one input: evaluations, seeds and journal keys, in repeat order.
struct RepeatSet {
  std::vector<Evaluation> evaluations;
  std::vector<std::uint64_t> seeds;
  std::vector<std::string> keys;
};

/// Simulates a batch of inputs of one condition (in parallel where it can) and returns one
/// RepeatSet per request, in request order.
using ConditionEvaluator = std::function<std::vector<RepeatSet>(const std::vector<StageRequest>&)>;

struct StageResult {
  std::string stage;
  double input_cor = 0.0;
  RepeatSet repeats;
  std::string variant;
};

/// What the measured method found for one condition (docs/calibration.md, `--method measured`).
struct MeasuredFit {
  double pitch_deg = std::numeric_limits<double>::quiet_NaN();         ///< mean long-axis angle at impact
  double camera_centre_ms = std::numeric_limits<double>::quiet_NaN();  ///< window centre after separation
  double objective = std::numeric_limits<double>::quiet_NaN();         ///< weighted squared error at the optimum
  MeanSd energetic;        ///< energetic COR of the calibrated collision over the verification repeats
  MeanSd kinematic;        ///< its kinematic COR at the contact point, beside the measured e_K of the conditions
  int energetic_valid = 0;  ///< repeats with an energetic COR
  std::string variant;     ///< the model options of the calibrated collision
  std::vector<MeasuredComparison> comparisons;  ///< the verification against the experiment
  int inside() const;
  double mean_relative_error() const;  ///< over V_X, V_Z and w_Y of both grains
};

struct GoldenIteration {
  int iteration = 0;
  Interval range;
  GoldenPoints points;
  double f_a = 0.0, f_b = 0.0;  ///< mean target COR over the repeats
  Interval next;
};

/// Repeats whose target COR has no value, over distinct (input, repeat) simulations, with the
/// reasons their cor_note gives, most frequent first (ties by name).
struct InvalidRepeats {
  int invalid = 0;
  int total = 0;
  std::vector<std::pair<std::string, int>> reasons;
  std::string most_common() const { return reasons.empty() ? std::string() : reasons.front().first; }
};
InvalidRepeats invalid_repeats(const std::vector<StageResult>& stages, CorDefinition cor);

/// The paper method's check when it finds no fixed point: F(e) - e at every evaluated input
/// (the search's, the kinematic input's and two near the ends of (0, 1]), sorted by input.
struct UnitIntervalDiagnosis {
  struct Point {
    double input = 0.0;
    MeanSd f;           ///< the target COR over the valid repeats
    double band = 0.0;  ///< |F(e) - e| up to this has no sign: two standard errors of f, at least kDiagnosisTolerance
  };
  std::vector<Point> points;
  MeanSd damping_scale_k;    ///< Evaluation::damping_scale_k over the condition's simulations (none: NaN)
  bool sign_change = false;  ///< F(e) - e beyond its band with both signs
  std::string sentence;      ///< what it shows, appended to the condition's message
};
/// The least band of the diagnosis: the paper's three decimals. Two standard errors of a mean over
/// the repeats widen it, as fixed_points_in_range's band: at e = 1 the contact is undamped and F(1)
/// should be 1 (the direct work integral gives it within 5e-5), while Eq. 30's sliding-ratio form
/// scatters by up to 0.02 per repeat there; a mean within that noise of e must not read as a sign.
inline constexpr double kDiagnosisTolerance = 1e-3;
/// Inputs of the diagnosis requests `diagnose_low` and `diagnose_high`.
inline constexpr double kDiagnoseLow = 0.05, kDiagnoseHigh = 1.0;

struct ConditionResult {
  Condition condition;
  CalibrationStatus status = CalibrationStatus::no_fixed_point;
  double value = std::numeric_limits<double>::quiet_NaN();  ///< calibrated COR, NaN unless a value exists
  std::string message;
  Interval range;  ///< paper: the final golden range (the sweep range); robust: the final bracket
  BootstrapInterval ci;
  std::optional<QuadraticFit> fit;  ///< paper method only
  std::vector<double> roots;        ///< paper: every real root of fit(e) = e
  std::vector<double> roots_in_range;
  std::vector<GoldenIteration> golden;
  std::vector<RobustStep> robust_steps;
  std::vector<StageResult> stages;  ///< every simulated input, in request order
  std::optional<MeasuredFit> measured;  ///< measured method only
  std::optional<UnitIntervalDiagnosis> diagnosis;  ///< paper method without a fixed point only
  /// Simulations of this condition (distinct input and repeat pairs).
  long simulations() const;
  const StageResult* stage(std::string_view name) const;
};

/// Calibrates one condition by the chosen method. Runs the kinematic COR as input too (the
/// paper's Table 9) and, when a value is found, the calibrated COR as input (verification).
ConditionResult calibrate_condition(const Condition& condition, const MethodOptions& options,
                                    const ConditionEvaluator& evaluate, std::uint64_t bootstrap_seed);

/// Simulations one condition will need, for the progress display: for the paper method an
/// upper bound (the ends of the final range are golden points already simulated, and a
/// condition without a fixed point has no verification), for the robust one an estimate.
long planned_simulations(const MethodOptions& options);

/// The seed of a repeat: the same for every input COR of the condition (common random
/// numbers), derived from the campaign seed and the condition's values, not its row number.
std::uint64_t repeat_seed(std::uint64_t campaign_seed, const Condition& condition, int repeat);

class MpiSession;

/// The campaign's evaluator: decodes a simulation payload (condition, input COR, repeat, seed),
/// runs the model and writes the Evaluation as journal lines. Every rank of a farm uses it.
TaskEvaluator simulation_evaluator(ForwardModel model);

struct CampaignOptions {
  MethodOptions method;
  std::uint64_t seed = 1;
  int jobs = 1;
  ProgressMode progress = ProgressMode::automatic;
  std::filesystem::path out_dir = "results/calibration";
};

struct CampaignInputs {
  InputFile conditions_file;
  InputFile parameters_file;
  std::vector<Condition> conditions;
  InputFile grain_template_file;  ///< `--template`; empty path: the default wedge grain
};

/// What the runner did, for timing.json and the command's last lines.
struct CampaignRun {
  std::vector<ConditionResult> results;
  long simulations = 0;               ///< distinct simulations of the campaign
  long simulations_run = 0;           ///< computed by this invocation
  long simulations_from_journal = 0;  ///< taken from the journal
  std::vector<RankWork> ranks;        ///< who computed what (rank 0 only, without MPI)
  double wall_seconds = 0.0;
  std::string journal_message;        ///< set when an old journal was invalidated
};

/// Runs (or resumes) the campaign into options.out_dir and writes every output file. With a
/// session of several ranks (rank 0 calls this; the others serve_tasks), simulations are spread
/// over every rank; the files are the same bytes whatever the ranks, jobs or interruptions.
CampaignRun run_campaign(const CampaignInputs& inputs, const CampaignOptions& options, const ForwardModelInfo& model,
                         const MpiSession* session = nullptr);

/// The manifest text: the inputs that decide every simulation (journal validity).
std::string campaign_manifest(const CampaignInputs& inputs, const CampaignOptions& options, const ForwardModelInfo& model);

}  // namespace cordem::calibrate
