// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// `cordem calibrate`: the paper's calibration campaign over a conditions file (METHOD.md section 5).
#include "calibrate/campaign.hpp"
#include "calibrate/forward_model.hpp"
#include "calibrate/inputs.hpp"
#include "calibrate/mpi_farm.hpp"
#include "calibrate/outputs.hpp"
#include "cli/command_registry.hpp"
#include "cli/commands.hpp"
#include "core/error.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <thread>

namespace cordem::cli {

namespace {

struct CalibrateArgs {
  std::string conditions;
  std::string params;
  std::string grain_template;
  std::string measurements;
  double pitch = 17.0;
  std::string pitch_fit = "per-condition";
  double kinematic_weight = 0.0;
  std::string method = "paper";
  std::string cor = "energetic";
  int repeats = 5;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::string out = "results/calibration";
  int golden_iterations = 3;
  int sweep_points = 11;
  std::uint64_t seed = 1;
  int bootstrap = 1000;
  double confidence = 0.95;
  double tolerance = 1e-3;
  int max_evaluations = 16;
  std::string progress = "auto";
  bool quiet = false;
  std::string model = calibrate::kDemModelName;
  bool list_models = false;
  bool jobs_given = false;
};

// A rank above 0: builds the model rank 0 describes and evaluates what rank 0 hands out.
void serve(const calibrate::MpiSession& session, int jobs) {
  using namespace cordem::calibrate;
  const auto setup = unpack_strings(session.broadcast(""));
  if (setup.empty() || setup[0] != "ok") return;  // rank 0 reports the problem
  ModelContext context;
  context.parameters_path = setup.at(2);
  context.parameters_text = setup.at(3);
  context.grain_template_path = setup.at(5);
  context.grain_template_text = setup.at(6);
  try {
    const ForwardModelInfo model = make_forward_model(setup.at(1), context);
    if (model.identity != setup.at(4))
      throw std::runtime_error(fmt::format("model identity {} differs from rank 0's {} (a different cordem build?)",
                                           model.identity, setup.at(4)));
    serve_tasks(session, simulation_evaluator(model.evaluate), jobs);
  } catch (const std::exception& e) {
    fmt::print(stderr, "cordem calibrate: rank {} on {}: {}\n", session.rank(), session.host(), e.what());
    session.abort(1);
  }
}

struct Prepared {
  calibrate::CampaignInputs inputs;
  calibrate::CampaignOptions options;
  calibrate::ModelContext context;
  calibrate::ForwardModelInfo model;
};

// Everything checked before any simulation: bad input stops every rank with nothing written.
Prepared prepare(const CalibrateArgs& a, int jobs) {
  using namespace cordem::calibrate;
  Prepared p;
  CampaignInputs& inputs = p.inputs;
  inputs.conditions_file = read_conditions_file(a.conditions);
  inputs.parameters_file = read_parameters_file(a.params);
  inputs.grain_template_file = read_grain_template_file(a.grain_template);
  inputs.conditions = parse_conditions(inputs.conditions_file);
  validate_parameters(inputs.parameters_file);

  CampaignOptions& options = p.options;
  options.method.method = a.method == "robust" ? Method::robust : a.method == "measured" ? Method::measured : Method::paper;
  if (options.method.method == Method::measured) {
    const InputFile measurements = read_measurements_file(a.measurements);
    options.method.measurements = parse_measurements(measurements);
    options.method.measurements_source = measurements.path;
    options.method.measurements_sha256 = measurements.sha256;
    if (!(a.pitch > 0 && a.pitch < 90)) throw InputError("--pitch", 0, "", fmt::format("{} deg is outside (0, 90)", a.pitch));
    options.method.initial_pitch_deg = a.pitch;
    options.method.fit_pitch = a.pitch_fit == "per-condition";
    if (!(a.kinematic_weight >= 0 && std::isfinite(a.kinematic_weight)))
      throw InputError("--kinematic-weight", 0, "", fmt::format("{} is not a weight >= 0", a.kinematic_weight));
    options.method.kinematic_weight = a.kinematic_weight;
    for (const Condition& c : inputs.conditions) (void)measurements_for(options.method.measurements, c, measurements.path);
  }
  options.method.cor = a.cor == "energetic" ? CorDefinition::energetic : CorDefinition::energetic_direct_work;
  options.method.repeats = a.repeats;
  options.method.golden_iterations = a.golden_iterations;
  options.method.sweep_points = a.sweep_points;
  options.method.bootstrap_resamples = a.bootstrap;
  options.method.confidence = a.confidence;
  options.method.robust.tolerance = a.tolerance;
  options.method.robust.max_evaluations = a.max_evaluations;
  options.seed = a.seed;
  options.jobs = jobs;
  options.out_dir = a.out;
  static const std::map<std::string, ProgressMode> kProgress{
      {"auto", ProgressMode::automatic}, {"bar", ProgressMode::bar}, {"lines", ProgressMode::lines}, {"none", ProgressMode::none}};
  options.progress = a.quiet ? ProgressMode::none : kProgress.at(a.progress);

  p.context.parameters_path = inputs.parameters_file.path;
  p.context.parameters_text = inputs.parameters_file.content;
  p.context.grain_template_path = inputs.grain_template_file.path;
  p.context.grain_template_text = inputs.grain_template_file.content;
  p.model = make_forward_model(a.model, p.context);
  if (a.model.rfind("synthetic-", 0) == 0)
    fmt::print(stderr, "calibrate: forward model {} is synthetic (for testing): these results calibrate nothing\n",
               p.model.identity);
  return p;
}

// A finished campaign on rank 0 and what its summary is made from; on the other ranks, nothing (they served).
struct CalibrateRun {
  std::optional<Prepared> prepared;
  calibrate::CampaignRun result;
  int ranks = 1;
};

CalibrateRun calibrate_campaign(const CalibrateArgs& a) {
  using namespace cordem::calibrate;
  const MpiSession session("calibrate");
  const int jobs = a.jobs_given ? a.jobs : session.default_jobs();
  if (session.rank() > 0) {
    serve(session, jobs);
    return {};
  }
  std::optional<Prepared> prepared;
  try {
    prepared = prepare(a, jobs);
  } catch (...) {
    session.broadcast(pack_strings({"error"}));
    throw;
  }
  const Prepared& p = *prepared;
  session.broadcast(pack_strings({"ok", a.model, p.context.parameters_path, p.context.parameters_text, p.model.identity,
                                  p.context.grain_template_path, p.context.grain_template_text}));

  CampaignRun result = run_campaign(p.inputs, p.options, p.model, &session);
  return {std::move(prepared), std::move(result), session.size()};
}

void run(const CalibrateArgs& a) {
  using namespace cordem::calibrate;
  if (a.list_models) {
    for (const auto& name : forward_model_names()) fmt::print("{}\n", name);
    return;
  }
  const CalibrateRun campaign = calibrate_campaign(a);
  if (!campaign.prepared) return;
  const Prepared& p = *campaign.prepared;
  const CampaignRun& result = campaign.result;
  if (a.quiet) return;
  for (const auto& r : result.results) {
    const auto& c = r.condition;
    std::string value = std::isfinite(r.value) ? fmt::format("e = {:.4f}", r.value) : std::string("no value");
    if (std::isfinite(r.ci.low))
      value += fmt::format(" ({:.0f}% CI {:.4f} - {:.4f})", 100 * p.options.method.confidence, r.ci.low, r.ci.high);
    fmt::print("{:>5} deg {:>4} m/s  e_K {:.3f}  {:<22} {}\n", c.impact_angle_deg, c.impact_velocity_m_s,
               c.kinematic_cor_mean, to_string(r.status), value);
  }
  std::string where;
  if (campaign.ranks > 1) {
    where = " over " + std::to_string(campaign.ranks) + " ranks (";
    for (const auto& w : result.ranks) where += fmt::format("{}{}", w.rank ? ", " : "", w.simulations_run);
    where += " run by each)";
  }
  fmt::print("{} simulations ({} run now{}, {} from the journal); results in {}\n", result.simulations,
             result.simulations_run, where, result.simulations_from_journal, p.options.out_dir.string());
}

// The subcommand and its --jobs option (whether it was given decides the default).
std::pair<CLI::App*, CLI::Option*> add_calibrate(CLI::App& app, const std::shared_ptr<CalibrateArgs>& args) {
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Calibrate the energetic COR of grain-grain contacts: for each impact condition find the input COR that "
      "the simulated collision reproduces (Wang et al. 2020). Defaults are the paper's data and procedure.");
  cmd->add_option("--conditions", args->conditions,
                  "Conditions CSV (impact_angle_deg, impact_velocity_m_s, kinematic_cor_mean, kinematic_cor_stdev); "
                  "default: the paper's Table 1, built in");
  cmd->add_option("--params", args->params, "Parameters TOML (materials, interactions); default: the paper's, built in");
  cmd->add_option("--template", args->grain_template,
                  "Grain template CSV (x,y,z,r in metres, as `cordem grain` writes) instead of the wedge grain");
  cmd->add_option("--pitch", args->pitch,
                  "Measured method: the long-axis pitch at impact (deg) the pose search starts from, or every condition "
                  "keeps with --pitch-fit shared")
      ->capture_default_str();
  cmd->add_option("--pitch-fit", args->pitch_fit,
                  "Measured method: per-condition (fit the pitch with the COR) or shared (one --pitch for all)")
      ->check(CLI::IsMember({"per-condition", "shared"}))
      ->capture_default_str();
  cmd->add_option("--kinematic-weight", args->kinematic_weight,
                  "Measured method: weight of the conditions' kinematic COR (Table 1) in the fit; 0 leaves it out")
      ->capture_default_str();
  cmd->add_option("--measurements", args->measurements,
                  "Measured post-collision velocities for --method measured (default: the paper's Tables 5-8, built in)");
  cmd->add_option("--method", args->method,
                  "paper: golden section + quadratic fit; robust: bracketing root finder; measured: fit the measured "
                  "post-collision velocities")
      ->check(CLI::IsMember({"paper", "robust", "measured"}))
      ->capture_default_str();
  cmd->add_option("--cor", args->cor, "COR that must reproduce itself: energetic (the paper's impulse form) or "
                                      "energetic-direct-work (the work integral)")
      ->check(CLI::IsMember({"energetic", "energetic-direct-work"}))
      ->capture_default_str();
  cmd->add_option("--repeats", args->repeats, "Simulations per input COR (common random numbers)")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  CLI::Option* jobs = cmd->add_option("--jobs", args->jobs,
                                      "Simulations run in parallel (per MPI rank; default: the cores, shared among "
                                      "the ranks of a node); results do not depend on it")
                           ->check(CLI::Range(1, 4096))
                           ->capture_default_str();
  cmd->add_option("--out", args->out, "Output folder (also holds the journal a restart resumes from)")
      ->capture_default_str();
  cmd->add_option("--golden-iterations", args->golden_iterations, "Golden-section iterations (paper method)")
      ->check(CLI::Range(0, 50))
      ->capture_default_str();
  cmd->add_option("--sweep-points", args->sweep_points, "Inputs of the single-factor sweep, ends included (paper method)")
      ->check(CLI::Range(3, 1000))
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Campaign seed; repeat seeds derive from it and the condition")
      ->capture_default_str();
  cmd->add_option("--bootstrap", args->bootstrap, "Bootstrap resamples over the repeats for the interval (0: none)")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  cmd->add_option("--confidence", args->confidence, "Level of the bootstrap interval")
      ->check(CLI::Range(0.5, 0.999))
      ->capture_default_str();
  cmd->add_option("--tolerance", args->tolerance, "Bracket width at which the robust method stops")
      ->check(CLI::Range(1e-9, 0.5))
      ->capture_default_str();
  cmd->add_option("--max-evaluations", args->max_evaluations, "Evaluations (of R simulations) the robust method may spend")
      ->check(CLI::Range(2, 1000))
      ->capture_default_str();
  cmd->add_option("--progress", args->progress, "Progress on stderr: auto (bar on a terminal), bar, lines, none")
      ->check(CLI::IsMember({"auto", "bar", "lines", "none"}))
      ->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "No progress and no summary: only errors are printed");
  // For tests and development only (docs/calibration.md): a synthetic model calibrates nothing.
  cmd->add_option("--model", args->model, "Forward model: dem, or synthetic-* for testing")->group("");
  cmd->add_flag("--list-models", args->list_models, "Print the registered forward models and exit")->group("");
  return {cmd, jobs};
}

const RegisterCommand kRegister([](CLI::App& app) {
  auto args = std::make_shared<CalibrateArgs>();
  const auto [cmd, jobs_option] = add_calibrate(app, args);
  // An init-capture: clang 14 cannot capture a structured binding by name.
  cmd->callback([args, jobs = jobs_option] {
    args->jobs_given = jobs->count() > 0;
    run(*args);
  });
});

}  // namespace

JsonWork declare_calibrate(CLI::App& app) {
  auto args = std::make_shared<CalibrateArgs>();
  CLI::Option* jobs = add_calibrate(app, args).second;
  return [args, jobs]() -> nlohmann::json {
    args->jobs_given = jobs->count() > 0;
    if (args->list_models) return calibrate::forward_model_names();
    const CalibrateRun campaign = calibrate_campaign(*args);
    if (!campaign.prepared) return nullptr;
    const Prepared& p = *campaign.prepared;
    return nlohmann::json::parse(calibrate::summary_json(p.inputs, p.options, p.model, campaign.result.results));
  };
}

}  // namespace cordem::cli
