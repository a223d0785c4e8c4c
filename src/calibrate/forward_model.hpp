// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The forward model F the calibration drives (one simulated collision) and the registry that
// lets the DEM collision test plug in without the calibration depending on it.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace cordem::calibrate {

/// One impact condition (a row of the conditions file; the paper's Table 1).
struct Condition {
  double impact_angle_deg = 0.0;     ///< angle of each grain's velocity below the horizontal
  double impact_velocity_m_s = 0.0;  ///< speed of each grain just before contact
  double kinematic_cor_mean = 0.0;   ///< measured kinematic COR e_K (mean of the experiment's repeats)
  double kinematic_cor_stdev = 0.0;
  long line = 0;                     ///< line in the conditions file, for messages; not an input
  /// Extra model options of one simulation request ("name=value;..."; the measured calibration's pose and camera),
  /// applied on top of the model's own; "" for none. Part of the simulation's key when given.
  std::string model_variant;
};

/// What one simulated collision returns: the analyser's CORs and the post-collision velocities.
struct Evaluation {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double energetic = kNaN;              ///< e_E, the paper's impulse form (Eq. 30-31)
  double energetic_direct_work = kNaN;  ///< e_E from the direct work integral of F_z v_cz dt
  double kinematic = kNaN;              ///< normal relative velocity ratio at the contact point
  double kinematic_centroid = kNaN;     ///< the same ratio for the centroid velocities
  double kinetic = kNaN;                ///< Poisson: restitution / compression normal impulse
  std::array<double, 3> v1{kNaN, kNaN, kNaN};  ///< grain 1 centroid velocity after the collision, m/s
  std::array<double, 3> w1{kNaN, kNaN, kNaN};  ///< grain 1 angular velocity, rad/s (space frame)
  std::array<double, 3> v2{kNaN, kNaN, kNaN};
  std::array<double, 3> w2{kNaN, kNaN, kNaN};
  std::int64_t steps = 0;               ///< time steps simulated (for cost accounting)
  /// Most grain-grain element pairs in contact at one step (a count; NaN in journal entries older than it).
  double pairs_max = kNaN;
  /// Grain-level damping ratio over the input's, impulse-weighted (scene::PairDamping::damping_scale_k).
  double damping_scale_k = kNaN;
  /// Lever arm |r x n| of the contact normal about each grain's centre of mass, impulse-weighted, m.
  double lever_arm_1 = kNaN, lever_arm_2 = kNaN;
  /// Why a COR above is NaN: "<field>: <code>" per such COR, joined by "; " (e.g. "energetic:
  /// restitution_work_negative"; the codes are docs/analysis.md's). Empty when every COR has a value.
  std::string cor_note;
};

/// The COR fields of an Evaluation by name, in trace.csv order.
inline constexpr const char* kEvaluationCors[] = {"energetic", "energetic_direct_work", "kinematic",
                                                  "kinematic_centroid", "kinetic"};
/// The value of the COR field `cor` (one of kEvaluationCors).
double evaluation_cor(const Evaluation& ev, std::string_view cor);
/// The reason code cor_note gives for `cor`; empty when it gives none.
std::string cor_note_code(const Evaluation& ev, std::string_view cor);
/// Adds "<field>: no_reason_given" to cor_note for every NaN COR it does not explain (a model that gave
/// no reason, or a journal entry written before cor_note existed), so no empty COR goes unexplained.
void complete_cor_note(Evaluation& ev);

/// Simulates one collision of `condition` with grain-grain input COR `input_cor`.
/// `repeat` numbers the repeat (0-based) and `seed` is its random seed (the same for every
/// input COR of a condition: common random numbers). Contract: thread-safe (called from
/// several worker threads at once) and deterministic (same arguments, same bits). Throws on
/// failure (e.g. the grains missed each other); the campaign stops and keeps its journal.
using ForwardModel =
    std::function<Evaluation(const Condition& condition, double input_cor, int repeat, std::uint64_t seed)>;

/// A constructed model and its identity: the identity enters every simulation key, so it must
/// change whenever results would (name, options that matter, a model version).
struct ForwardModelInfo {
  ForwardModel evaluate;
  std::string identity;
};

/// What a factory receives: the text after "name:" in --model, and the parameters file.
struct ModelContext {
  std::string options;          ///< "" or "key=value,key=value"
  std::string parameters_path;  ///< as given on the command line ("builtin:..." for the built-in file)
  std::string parameters_text;  ///< the parameters TOML, already validated by calibrate
  /// The grain template CSV (`--template`, docs/grain.md); both empty: the default wedge grain.
  std::string grain_template_path, grain_template_text;
};

/// Builds a model; throws cordem::InputError for bad options, std::runtime_error otherwise.
using ForwardModelFactory = std::function<ForwardModelInfo(const ModelContext&)>;

/// The default model name of `cordem calibrate`: the DEM collision test.
inline constexpr const char* kDemModelName = "dem";

/// Adds (or replaces) a named model. Thread-safe; call before any campaign starts.
void register_forward_model(const std::string& name, ForwardModelFactory factory);

/// Registers the DEM collision test as the default model (same as register_forward_model("dem", f)).
void set_default_forward_model_factory(ForwardModelFactory factory);

/// Names of every model registered now (built-in synthetic models included), sorted.
std::vector<std::string> forward_model_names();

/// True when the named model is registered.
bool has_forward_model(const std::string& name);

/// Builds the model named by spec "name" or "name:key=value,...". An unknown name is an
/// InputError; "dem" before the DEM model is registered is a std::runtime_error that says so.
ForwardModelInfo make_forward_model(const std::string& spec, ModelContext context);

/// Static registration, for a source file linked directly into an executable
/// (objects in static libraries are dropped by the linker unless something references them).
struct RegisterForwardModel {
  RegisterForwardModel(const std::string& name, ForwardModelFactory factory) {
    register_forward_model(name, std::move(factory));
  }
};

}  // namespace cordem::calibrate
