// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// `cordem collide`: the paper's grain-grain collision test for one impact condition, with repeats.
#include "analysis/collision_json.hpp"
#include "calibrate/campaign.hpp"
#include "calibrate/inputs.hpp"
#include "core/progress.hpp"
#include "cli/command_registry.hpp"
#include "cli/commands.hpp"
#include "contact/options.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/template_csv.hpp"
#include "scene/collision_config.hpp"
#include "scene/collision_options.hpp"
#include "scene/collision_export.hpp"
#include "scene/collision_run.hpp"
#include "scene/rig_solver.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <exception>
#include <cmath>
#include <cstdio>
#include <map>
#include <thread>

namespace cordem::cli {
namespace {

struct CollideOptions {
  double angle_deg = 0;
  double velocity = 0;
  std::optional<double> cor;
  std::string mode = "direct";
  int repeats = 1;
  int jobs = 1;
  bool quiet = false;
  std::uint64_t seed = 1;
  std::string out;
  bool json = false;
  bool vtk = false;
  std::string params;  // empty: the built-in paper parameters
  std::string template_csv;
  double a_mm = 0, b_mm = 130, c_mm = 72, d_mm = 12, beta_deg = 0;
  bool perturb_set = false;
  double post_window = 2e-3;
  bool no_fast_forward = false;
  bool per_step_flight = false;
  std::map<std::string, std::string> collision_options;  // scene::collision_options() given on the command line
};

// Scalars over repeats as {"mean", "sd", "valid"} (sample sd) over the repeats that have a value (a COR may have
// none: cor.energetic_note says why), as the campaign averages; a single run stays a plain value (null: none).
nlohmann::json summarise(const std::vector<double>& all, bool plain) {
  if (plain) return std::isfinite(all.front()) ? nlohmann::json(all.front()) : nlohmann::json(nullptr);
  std::vector<double> v;
  for (double x : all)
    if (std::isfinite(x)) v.push_back(x);
  if (v.empty()) return {{"mean", nullptr}, {"sd", nullptr}, {"valid", 0}};
  double mean = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double ss = 0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return {{"mean", mean}, {"sd", v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0}, {"valid", v.size()}};
}

nlohmann::json summarise_vec(const std::vector<Vec3>& v, bool plain) {
  if (plain) return {v.front().x(), v.front().y(), v.front().z()};
  nlohmann::json mean = nlohmann::json::array(), sd = nlohmann::json::array();
  for (int k = 0; k < 3; ++k) {
    std::vector<double> c;
    for (const Vec3& x : v) c.push_back(x[k]);
    const auto s = summarise(c, false);
    mean.push_back(s["mean"]);
    sd.push_back(s["sd"]);
  }
  return {{"mean", mean}, {"sd", sd}};
}

double table_cor(double angle, double velocity) {
  for (const auto& c : calibrate::parse_conditions(calibrate::read_conditions_file("")))
    if (std::abs(c.impact_angle_deg - angle) < 1e-9 && std::abs(c.impact_velocity_m_s - velocity) < 1e-9)
      return c.kinematic_cor_mean;
  throw InputError("--cor", 0, "",
                   fmt::format("required: the built-in table (data/paper/table1_kinematic_cor.csv) has no kinematic COR "
                               "for {} deg, {} m/s", angle, velocity));
}

// The runs and what the JSON is made from, for the text output.
struct CollideRun {
  nlohmann::json json;
  scene::CollisionTestConfig config;
  std::vector<scene::CollisionTestResult> runs;
};

CollideRun collide(const CollideOptions& o) {
  if (!(o.angle_deg > 0 && o.angle_deg < 90)) throw InputError("--angle", 0, "", fmt::format("{} is outside (0, 90) degrees", o.angle_deg));
  if (!(o.velocity > 0)) throw InputError("--velocity", 0, "", fmt::format("{} m/s is not a positive speed", o.velocity));
  if (o.repeats < 1) throw InputError("--repeats", 0, "", "must be at least 1");
  if (o.jobs < 1) throw InputError("--jobs", 0, "", "must be at least 1");
  if (o.mode != "rig" && o.mode != "direct") throw InputError("--mode", 0, "", "must be rig or direct");
  if (o.vtk && o.out.empty()) throw InputError("--vtk", 0, "", "needs --out: the frames go into that folder");

  scene::CollisionTestConfig config;
  if (o.template_csv.empty()) {
    config.grain = scene::default_grain();
  } else {
    config.grain = std::make_shared<const geometry::ClumpTemplate>(io::read_clump_template_csv(o.template_csv, o.template_csv));
  }
  const auto params = calibrate::read_parameters_file(o.params);
  io::ParameterRules rules;
  rules.smallest_sphere_radius = config.grain->min_radius();
  config.materials = scene::read_collision_materials(params.content, params.path, rules);
  // The input COR: --cor, else the parameters file's grain-grain restitution, else the built-in table's e_K.
  const std::optional<double>& file_cor = config.materials.grain_restitution;
  if (o.cor && file_cor)
    std::fprintf(stderr, "%s", fmt::format("collide: --cor {} replaces {}.restitution = {} of {}\n", *o.cor,
                                           config.materials.grain_grain_table, *file_cor, params.path).c_str());
  const double cor = o.cor ? *o.cor : file_cor ? *file_cor : table_cor(o.angle_deg, o.velocity);
  const char* cor_source = o.cor ? "--cor" : file_cor ? "parameters" : "table";
  if (!(cor > 0 && cor <= 1)) throw InputError("--cor", 0, "", fmt::format("{} is outside (0, 1]", cor));
  config.input_cor = cor;
  config.mode = o.mode == "rig" ? scene::CollisionMode::rig : scene::CollisionMode::direct;
  config.impact_angle_deg = o.angle_deg;
  config.impact_velocity = o.velocity;
  config.rig.b = o.b_mm * 1e-3;
  config.rig.c = o.c_mm * 1e-3;
  config.rig.d = o.d_mm * 1e-3;
  config.post_window = o.post_window;
  config.fast_forward = !o.no_fast_forward;
  config.exact_free_flight = !o.per_step_flight;
  for (const auto& [name, value] : o.collision_options) scene::set_collision_option(config, name, value, "--" + name);
  for (const auto& [v, name] : {std::pair{o.b_mm, "--b"}, {o.c_mm, "--c"}, {o.d_mm, "--d"}})
    if (!(v > 0)) throw InputError(name, 0, "", "must be a positive length (mm)");
  const auto start = std::chrono::steady_clock::now();
  Progress progress(o.quiet || o.json ? ProgressMode::none : ProgressMode::automatic,
                               stderr, "collide", "simulations");
  progress.plan(o.repeats, false);
  if (o.a_mm > 0 && o.beta_deg > 0) {
    config.rig.a = o.a_mm * 1e-3;
    config.rig.beta_deg = o.beta_deg;
    config.rig_solved = true;
  } else if (config.mode == scene::CollisionMode::rig) {
    // The rig search slides the grains a few times (at most 12); it converges in about four.
    constexpr long kTypicalRigSlides = 4;
    progress.plan(kTypicalRigSlides, true);
    long slides = 0;
    config.rig = scene::solve_rig(config, [&] {
      ++slides;
      progress.finished(false);
    });
    progress.plan(slides - kTypicalRigSlides, false);
    config.rig_solved = true;
  }
  config.perturb = o.repeats > 1;

  // Each repeat has its own seed and its own slot, so the results do not depend on --jobs.
  std::vector<scene::CollisionTestResult> runs(static_cast<std::size_t>(o.repeats));
  std::vector<std::exception_ptr> errors(runs.size());
  std::atomic<int> next{0};
  const auto work = [&] {
    for (int r; (r = next++) < o.repeats;) {
      try {
        // The campaign's repeat seeds (calibrate::repeat_seed), so a calibrated input reruns the campaign's repeats.
        calibrate::Condition condition;
        condition.impact_angle_deg = o.angle_deg;
        condition.impact_velocity_m_s = o.velocity;
        scene::CollisionTestConfig repeat = config;
        repeat.seed = calibrate::repeat_seed(o.seed, condition, r);
        runs[static_cast<std::size_t>(r)] = scene::run_collision_test(repeat);
      } catch (...) {
        errors[static_cast<std::size_t>(r)] = std::current_exception();
      }
      progress.finished(false);
    }
  };
  {
    std::vector<std::jthread> workers;
    for (int t = 1; t < std::min(o.jobs, o.repeats); ++t) workers.emplace_back(work);
    work();
  }
  progress.done();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const bool plain = o.repeats == 1;
  const auto scal = [&](auto f) {
    std::vector<double> v;
    for (const auto& r : runs) v.push_back(f(r));
    return summarise(v, plain);
  };
  const auto vec = [&](auto f) {
    std::vector<Vec3> v;
    for (const auto& r : runs) v.push_back(f(r));
    return summarise_vec(v, plain);
  };
  using R = scene::CollisionTestResult;
  nlohmann::json j;
  j["input"] = {{"angle_deg", o.angle_deg}, {"velocity_m_s", o.velocity}, {"cor", cor}, {"cor_source", cor_source},
                {"mode", o.mode}, {"repeats", o.repeats}, {"seed", o.seed}};
  for (const auto& [name, value] : scene::collision_option_values(config)) j["input"]["collision_options"][name] = value;
  j["input"]["damping"] = contact::to_string(config.damping);
  j["rig"] = {{"a_mm", config.rig.a * 1e3}, {"b_mm", config.rig.b * 1e3}, {"c_mm", config.rig.c * 1e3},
              {"d_mm", config.rig.d * 1e3}, {"beta_deg", config.rig.beta_deg}};
  j["impact"] = {{"velocity_m_s", scal([](const R& r) { return r.impact.velocity; })},
                 {"angle_deg", scal([](const R& r) { return r.impact.angle_deg; })}};
  j["cor"] = {{"energetic", scal([](const R& r) { return r.collision.cor.energetic; })},
              {"energetic_direct_work", scal([](const R& r) { return r.collision.cor.energetic_direct_work; })},
              {"energetic_recorded_ratio", scal([](const R& r) { return r.collision.cor.energetic_recorded_ratio; })},
              {"kinematic", scal([](const R& r) { return r.collision.cor.kinematic; })},
              {"kinematic_centroid", scal([](const R& r) { return r.collision.cor.kinematic_centroid; })},
              {"kinetic", scal([](const R& r) { return r.collision.cor.kinetic; })}};
  // Why the paper's energetic COR has no value, per run (null where it has one): the code of docs/analysis.md.
  {
    nlohmann::json notes = nlohmann::json::array();
    for (const auto& r : runs) {
      const analysis::CorNote* n = r.collision.cor.note("energetic");
      notes.push_back(n ? nlohmann::json(n->code) : nlohmann::json(nullptr));
    }
    j["cor"]["energetic_note"] = plain ? notes.front() : notes;
  }
  j["contact"] = {{"duration_s", scal([](const R& r) { return r.collision.contact.duration; })},
                  {"compression_s", scal([](const R& r) { return r.collision.contact.compression_duration; })},
                  {"peak_normal_force_N", scal([](const R& r) { return r.collision.contact.peak_normal_force; })},
                  {"peak_tangential_force_N", scal([](const R& r) { return r.collision.contact.peak_tangential_force; })},
                  {"stages", scal([](const R& r) { return static_cast<double>(r.collision.stages.size()); })},
                  {"pairs_max", scal([](const R& r) { return static_cast<double>(r.max_pairs); })},
                  {"pairs_mean", scal([](const R& r) { return r.mean_pairs; })},
                  {"lever_arm_1_m", scal([](const R& r) { return r.lever_arm[0]; })},
                  {"lever_arm_2_m", scal([](const R& r) { return r.lever_arm[1]; })},
                  {"damping_scale_k", scal([](const R& r) { return r.damping_scale_k; })}};
  // The body axis the camera followed is a choice per run, not a quantity to average: one number, or one per repeat.
  const auto axes = [&](auto f) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& r : runs) a.push_back(f(r));
    return plain ? a.front() : a;
  };
  j["post"] = {{"grain1", {{"v", vec([](const R& r) { return r.post_v1; })}, {"w", vec([](const R& r) { return r.post_w1; })},
                           {"camera_axis", axes([](const R& r) { return r.camera_axis1; })}}},
               {"grain2", {{"v", vec([](const R& r) { return r.post_v2; })}, {"w", vec([](const R& r) { return r.post_w2; })},
                           {"camera_axis", axes([](const R& r) { return r.camera_axis2; })}}}};
  double simulated = 0;
  std::uint64_t steps = 0;
  for (const auto& r : runs) simulated += r.simulated_s, steps += r.steps;
  j["run"] = {{"simulated_s", simulated}, {"steps", steps}, {"wall_s", wall}};
  j["analysis"] = analysis::to_json(runs.front().collision);

  if (!o.out.empty()) {
    write_file_atomic(std::filesystem::path(o.out) / "collide.json", j.dump(2) + "\n");
    scene::write_collision_export(runs.front(), o.out);  // the first repeat's collision, for analyze and report
    if (o.vtk) scene::write_collision_vtk(runs.front(), o.out);
  }
  return {std::move(j), std::move(config), std::move(runs)};
}

void print_collide(const CollideOptions& o, const CollideRun& run) {
  const nlohmann::json& j = run.json;
  const scene::CollisionTestConfig& config = run.config;
  const std::vector<scene::CollisionTestResult>& runs = run.runs;
  const double cor = j["input"]["cor"].get<double>();
  const double simulated = j["run"]["simulated_s"].get<double>();
  const auto steps = j["run"]["steps"].get<std::uint64_t>();
  const double wall = j["run"]["wall_s"].get<double>();
  if (o.json) {
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  // A NaN (k with input COR 1, where nothing is damped; a COR that cannot be formed, whose note says why) is null
  // in JSON.
  const auto show_as = [](const nlohmann::json& v, const char* spec) {
    const auto number = [&](const nlohmann::json& x) {
      return x.is_null() ? std::string("nan") : fmt::format(fmt::runtime(spec), x.get<double>());
    };
    if (v.is_null() || (v.is_object() && v["mean"].is_null())) return std::string("no value");
    return v.is_object() ? fmt::format("{} +- {}", number(v["mean"]), number(v["sd"])) : number(v);
  };
  const auto show = [&](const nlohmann::json& v) { return show_as(v, "{:.4f}"); };
  std::printf("%s", fmt::format("collision test: {} deg, {} m/s, input COR {:.4f}, mode {}, {} run(s)\n", o.angle_deg,
                                o.velocity, cor, o.mode, o.repeats).c_str());
  if (config.mode == scene::CollisionMode::rig)
    std::printf("%s", fmt::format("  rig: a = {:.2f} mm, b = {:.0f} mm, beta = {:.3f} deg\n", config.rig.a * 1e3,
                                  config.rig.b * 1e3, config.rig.beta_deg).c_str());
  std::printf("%s", fmt::format("  impact velocity {} m/s, angle {} deg\n", show(j["impact"]["velocity_m_s"]),
                                show(j["impact"]["angle_deg"])).c_str());
  for (const char* k : {"energetic", "energetic_direct_work", "energetic_recorded_ratio", "kinematic", "kinematic_centroid", "kinetic"}) {
    const nlohmann::json& v = j["cor"][k];
    const std::string valid = v.is_object() && v["valid"].get<int>() < o.repeats
                                  ? fmt::format(" ({} of {} runs have a value)", v["valid"].get<int>(), o.repeats)
                                  : "";
    std::printf("  COR %-26s %s%s\n", k, show(v).c_str(), valid.c_str());
  }
  for (std::size_t r = 0; r < runs.size(); ++r)
    for (const analysis::CorNote& n : runs[r].collision.cor.notes)
      std::printf("%s", fmt::format("  run {}: {} has no value ({}): {}\n", r + 1, n.cor, n.code, n.text).c_str());
  std::printf("%s", fmt::format("  contact {} s, compression {} s, peak normal force {} N\n",
                                show(j["contact"]["duration_s"]), show(j["contact"]["compression_s"]),
                                show(j["contact"]["peak_normal_force_N"])).c_str());
  std::printf("%s", fmt::format("  element pairs: at most {}, impulse-weighted mean {}; damping scale k {} (rule {})\n",
                                show_as(j["contact"]["pairs_max"], "{:.4g}"), show_as(j["contact"]["pairs_mean"], "{:.4g}"),
                                show(j["contact"]["damping_scale_k"]), contact::to_string(config.damping)).c_str());
  std::printf("%s", fmt::format("  lever arm of the contact normal: grain 1 {} m, grain 2 {} m\n",
                                show_as(j["contact"]["lever_arm_1_m"], "{:.4g}"),
                                show_as(j["contact"]["lever_arm_2_m"], "{:.4g}")).c_str());
  std::printf("%s", fmt::format("  {} steps, {:.3g} s simulated, {:.3g} s wall\n", steps, simulated, wall).c_str());
}

CLI::App* add_collide(CLI::App& app, const std::shared_ptr<CollideOptions>& o) {
  CLI::App* cmd = app.add_subcommand("collide", "The paper's grain-grain collision test for one impact condition");
  cmd->add_option("--angle", o->angle_deg, "Impact angle below the horizontal (deg)")->required();
  cmd->add_option("--velocity", o->velocity, "Impact speed of each grain (m/s)")->required();
  cmd->add_option("--cor", o->cor, "Grain-grain input COR (default: the parameters file's grain-grain restitution, else the kinematic COR of "
                  "the built-in table)");
  cmd->add_option("--mode", o->mode, "rig (slide down the plates) or direct (start just before contact)");
  cmd->add_option("--repeats", o->repeats, "Runs with seeded perturbations of the start poses");
  cmd->add_option("--seed", o->seed, "Seed of the first repeat");
  cmd->add_option("--jobs", o->jobs, "Repeats run in parallel (results do not depend on it)");
  cmd->add_flag("--quiet", o->quiet, "No progress on stderr");
  cmd->add_option("--out", o->out, "Folder for collide.json and the first run's collision export (bodies.csv, contacts.csv)");
  cmd->add_flag("--json", o->json, "Print JSON");
  cmd->add_flag("--vtk", o->vtk, "Also write the first run's collision as ParaView frames with the rig's walls into --out");
  cmd->add_flag("--no-fast-forward", o->no_fast_forward, "Detect contacts at every step of free flight too (the same results to round-off, more steps)");
  cmd->add_flag("--per-step-flight", o->per_step_flight,
                "Free flight replayed step by step, bit-identical to --no-fast-forward, instead of one exact step");
  cmd->add_option("--params", o->params, "Parameters TOML (default: the paper's, built in)");
  cmd->add_option("--template", o->template_csv, "Grain template CSV (x,y,z,r in metres) instead of the wedge grain");
  cmd->add_option("--a", o->a_mm, "Rig: start distance up the plate (mm); with --beta skips the rig search");
  cmd->add_option("--b", o->b_mm, "Rig: trestle width between the shafts (mm)");
  cmd->add_option("--c", o->c_mm, "Rig: plate lower end to shaft (mm)");
  cmd->add_option("--d", o->d_mm, "Rig: plate thickness (mm)");
  cmd->add_option("--beta", o->beta_deg, "Rig: plate angle (deg); with --a skips the rig search");
  cmd->add_option("--post-window", o->post_window, "Camera window after separation for Eq. 37-40 (s)");
  for (const auto& option : scene::collision_options())
    cmd->add_option_function<std::string>(
        std::string("--") + option.name, [o, name = std::string(option.name)](const std::string& v) { o->collision_options[name] = v; },
        option.help);
  return cmd;
}

const RegisterCommand reg{[](CLI::App& app) {
  auto o = std::make_shared<CollideOptions>();
  add_collide(app, o)->callback([o] { print_collide(*o, collide(*o)); });
}};

}  // namespace

JsonWork declare_collide(CLI::App& app) {
  auto o = std::make_shared<CollideOptions>();
  add_collide(app, o);
  return [o] { return collide(*o).json; };
}

}  // namespace cordem::cli
