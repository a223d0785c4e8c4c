// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// CSV, JSON and Markdown writers of the campaign results.
#include "calibrate/outputs.hpp"

#include "core/atomic_file.hpp"
#include "core/version.hpp"
#include "io/csv.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace cordem::calibrate {

namespace {

using Json = nlohmann::ordered_json;

// Round-trip numbers; NaN (not available) is an empty field.
std::string num(double v) { return std::isfinite(v) ? io::format_double(v) : std::string(); }
// Fixed decimals for the Markdown tables; "-" for not available.
std::string fixed(double v, int decimals = 4) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, decimals) : "-"; }
Json jnum(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

std::string join(const std::vector<double>& v, const char* sep) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? sep : "") + num(v[i]);
  return out;
}

std::vector<double> field(const RepeatSet& set, double (*get)(const Evaluation&)) {
  std::vector<double> out;
  for (const auto& ev : set.evaluations) out.push_back(get(ev));
  return out;
}

struct Column {
  const char* name;
  double (*get)(const Evaluation&);
};
// Columns of input_vs_calculated.csv beyond the target COR; w_Y is what the camera measures.
const Column kCompared[] = {
    {"energetic", [](const Evaluation& e) { return e.energetic; }},
    {"energetic_direct_work", [](const Evaluation& e) { return e.energetic_direct_work; }},
    {"kinematic", [](const Evaluation& e) { return e.kinematic; }},
    {"kinematic_centroid", [](const Evaluation& e) { return e.kinematic_centroid; }},
    {"kinetic", [](const Evaluation& e) { return e.kinetic; }},
    {"v1x", [](const Evaluation& e) { return e.v1[0]; }},
    {"v1y", [](const Evaluation& e) { return e.v1[1]; }},
    {"v1z", [](const Evaluation& e) { return e.v1[2]; }},
    {"w1y", [](const Evaluation& e) { return e.w1[1]; }},
    {"v2x", [](const Evaluation& e) { return e.v2[0]; }},
    {"v2y", [](const Evaluation& e) { return e.v2[1]; }},
    {"v2z", [](const Evaluation& e) { return e.v2[2]; }},
    {"w2y", [](const Evaluation& e) { return e.w2[1]; }},
};

std::vector<double> target_values(const StageResult& s, CorDefinition cor) {
  std::vector<double> out;
  for (const auto& ev : s.repeats.evaluations) out.push_back(target_value(ev, cor));
  return out;
}

Json stage_summary(const StageResult* s, CorDefinition cor) {
  if (!s) return nullptr;
  const MeanSd ms = mean_sd(target_values(*s, cor));
  const InvalidRepeats inv = invalid_repeats({*s}, cor);
  Json j;
  j["input_cor"] = s->input_cor;
  j["calculated_mean"] = jnum(ms.mean);
  j["calculated_sd"] = jnum(ms.sd);
  j["difference"] = jnum(ms.mean - s->input_cor);
  j["calculated_valid"] = ms.valid;
  j["invalid_repeats"] = inv.invalid;
  j["invalid_reason"] = inv.most_common().empty() ? Json(nullptr) : Json(inv.most_common());
  return j;
}

// Per condition: how many simulations lack the target COR, and why, most frequent reason first.
Json invalid_summary(const ConditionResult& r, CorDefinition cor) {
  const InvalidRepeats inv = invalid_repeats(r.stages, cor);
  Json reasons = Json::object();
  for (const auto& [code, n] : inv.reasons) reasons[code] = n;
  return {{"count", inv.invalid}, {"simulations", inv.total},
          {"most_common_reason", inv.most_common().empty() ? Json(nullptr) : Json(inv.most_common())},
          {"reasons", reasons}};
}

std::string reasons_text(const InvalidRepeats& inv) {
  std::string out;
  for (const auto& [code, n] : inv.reasons) out += fmt::format("{}{} x {}", out.empty() ? "" : ", ", code, n);
  return out;
}

}  // namespace

// The energetic COR of the calibrated collision over its valid repeats: the measured method's verification, or the
// other methods' calibrated input (the value that reproduces itself).
std::pair<MeanSd, int> calibrated_energetic(const ConditionResult& r) {
  std::vector<double> e;
  if (const StageResult* v = r.stage("calibrated_input"))
    for (const auto& ev : v->repeats.evaluations)
      if (std::isfinite(ev.energetic)) e.push_back(ev.energetic);
  return {mean_sd(e), static_cast<int>(e.size())};
}

std::string calibration_csv(const std::vector<ConditionResult>& results, const MethodOptions& options) {
  std::string out = io::csv_line(
      {"impact_angle_deg", "impact_velocity_m_s", "kinematic_cor_mean", "kinematic_cor_stdev", "method", "cor",
       "status", "calibrated_cor", "range_low", "range_high", "ci_level", "ci_low", "ci_high", "ci_resamples",
       "ci_failed", "fit_k2", "fit_k1", "fit_k0", "fit_k2_se", "fit_k1_se", "fit_k0_se", "fit_r_squared",
       "fixed_points", "fixed_points_in_range", "simulations", "energetic_cor", "energetic_cor_sd",
       "energetic_cor_valid", "pitch_deg", "camera_centre_ms", "fit_objective", "values_inside", "values_compared",
       "mean_relative_error", "kinematic_cor_simulated", "kinematic_cor_simulated_sd"});
  for (const auto& r : results) {
    const auto& c = r.condition;
    const bool fit = r.fit.has_value();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const auto [energetic, valid] = calibrated_energetic(r);
    const MeasuredFit* mf = r.measured ? &*r.measured : nullptr;
    out += io::csv_line({num(c.impact_angle_deg), num(c.impact_velocity_m_s), num(c.kinematic_cor_mean),
                         num(c.kinematic_cor_stdev), std::string(to_string(options.method)),
                         std::string(to_string(options.cor)), std::string(to_string(r.status)), num(r.value),
                         num(r.range.low), num(r.range.high), num(options.confidence), num(r.ci.low), num(r.ci.high),
                         std::to_string(r.ci.resamples), std::to_string(r.ci.failed), num(fit ? r.fit->k[2] : nan),
                         num(fit ? r.fit->k[1] : nan), num(fit ? r.fit->k[0] : nan),
                         num(fit ? r.fit->standard_error[2] : nan), num(fit ? r.fit->standard_error[1] : nan),
                         num(fit ? r.fit->standard_error[0] : nan), num(fit ? r.fit->r_squared : nan),
                         join(r.roots, ";"), join(r.roots_in_range, ";"), std::to_string(r.simulations()),
                         num(energetic.mean), num(energetic.sd), std::to_string(valid), num(mf ? mf->pitch_deg : nan),
                         num(mf ? mf->camera_centre_ms : nan), num(mf ? mf->objective : nan),
                         mf ? std::to_string(mf->inside()) : "", mf ? std::to_string(mf->comparisons.size()) : "",
                         num(mf ? mf->mean_relative_error() : nan), num(mf ? mf->kinematic.mean : nan),
                         num(mf ? mf->kinematic.sd : nan)});
  }
  return out;
}

std::string trace_csv(const std::vector<ConditionResult>& results) {
  std::string out = io::csv_line({"impact_angle_deg", "impact_velocity_m_s", "stage", "input_cor", "repeat", "seed",
                                  "energetic", "energetic_direct_work", "kinematic", "kinematic_centroid", "kinetic",
                                  "v1x", "v1y", "v1z", "w1x", "w1y", "w1z", "v2x", "v2y", "v2z", "w2x", "w2y", "w2z",
                                  "steps", "key", "model_variant", "pairs_max", "damping_scale_k",
                                  "lever_arm_1", "lever_arm_2", "cor_note"});
  for (const auto& r : results)
    for (const auto& s : r.stages)
      for (std::size_t i = 0; i < s.repeats.evaluations.size(); ++i) {
        const Evaluation& e = s.repeats.evaluations[i];
        std::vector<std::string> row{num(r.condition.impact_angle_deg), num(r.condition.impact_velocity_m_s), s.stage,
                                     num(s.input_cor), std::to_string(i),
                                     i < s.repeats.seeds.size() ? std::to_string(s.repeats.seeds[i]) : "",
                                     num(e.energetic), num(e.energetic_direct_work), num(e.kinematic),
                                     num(e.kinematic_centroid), num(e.kinetic)};
        for (const auto* v : {&e.v1, &e.w1, &e.v2, &e.w2})
          for (double x : *v) row.push_back(num(x));
        row.push_back(std::to_string(e.steps));
        row.push_back(i < s.repeats.keys.size() ? s.repeats.keys[i] : "");
        row.push_back(s.variant);
        // Added after the first campaigns: at the end, so existing columns keep their positions.
        row.push_back(num(e.pairs_max));
        row.push_back(num(e.damping_scale_k));
        row.push_back(num(e.lever_arm_1));
        row.push_back(num(e.lever_arm_2));
        row.push_back(e.cor_note);
        out += io::csv_line(row);
      }
  return out;
}

// Post-collision velocities of the calibrated-input repeats, the simulation side of `cordem verify`
// (docs/laboratory.md). Grain 1 is the grain that starts at negative X. Conditions without a calibrated COR
// have no rows.
std::string verification_csv(const std::vector<ConditionResult>& results) {
  std::string out = io::csv_line({"impact_angle_deg", "impact_velocity_m_s", "repeat", "grain", "vx", "vy", "vz", "wy"});
  for (const auto& r : results) {
    const StageResult* s = r.stage("calibrated_input");
    if (!s) continue;
    for (std::size_t i = 0; i < s->repeats.evaluations.size(); ++i) {
      const Evaluation& e = s->repeats.evaluations[i];
      for (int g = 0; g < 2; ++g) {
        const auto& v = g == 0 ? e.v1 : e.v2;
        const auto& w = g == 0 ? e.w1 : e.w2;
        out += io::csv_line({num(r.condition.impact_angle_deg), num(r.condition.impact_velocity_m_s), std::to_string(i),
                             std::to_string(g + 1), num(v[0]), num(v[1]), num(v[2]), num(w[1])});
      }
    }
  }
  return out;
}

// The measured method's verification against the experiment: one row per condition, grain and quantity.
std::string measured_comparison_csv(const std::vector<ConditionResult>& results) {
  std::string out = io::csv_line({"impact_angle_deg", "impact_velocity_m_s", "grain", "quantity", "simulated_mean",
                                  "simulated_sd", "measured_mean", "measured_sd", "inside_2sd", "relative_error"});
  for (const auto& r : results) {
    if (!r.measured) continue;
    for (const auto& c : r.measured->comparisons)
      out += io::csv_line({num(r.condition.impact_angle_deg), num(r.condition.impact_velocity_m_s), std::to_string(c.grain),
                           c.quantity, num(c.simulated), num(c.simulated_sd), num(c.measured_mean), num(c.measured_sd),
                           c.inside ? "1" : "0", num(c.relative_error)});
  }
  return out;
}

std::string input_vs_calculated_csv(const std::vector<ConditionResult>& results, const MethodOptions& options) {
  std::vector<std::string> header{"impact_angle_deg", "impact_velocity_m_s", "input", "input_cor", "repeats",
                                  "calculated_mean", "calculated_sd", "difference"};
  for (const auto& col : kCompared) {
    header.push_back(fmt::format("{}_mean", col.name));
    header.push_back(fmt::format("{}_sd", col.name));
  }
  // Appended (the columns above keep their places): how many repeats each mean is over, and why not all.
  for (const char* name : {"calculated_valid", "invalid_repeats", "invalid_reason"}) header.push_back(name);
  for (const auto& col : kCompared) header.push_back(fmt::format("{}_valid", col.name));
  std::string out = io::csv_line(header);
  for (const auto& r : results)
    for (const auto& [label, stage] : {std::pair{"kinematic", "kinematic_input"}, std::pair{"calibrated", "calibrated_input"}}) {
      const StageResult* s = r.stage(stage);
      if (!s) continue;
      const MeanSd calc = mean_sd(target_values(*s, options.cor));
      std::vector<std::string> row{num(r.condition.impact_angle_deg), num(r.condition.impact_velocity_m_s), label,
                                   num(s->input_cor), std::to_string(s->repeats.evaluations.size()), num(calc.mean),
                                   num(calc.sd), num(calc.mean - s->input_cor)};
      std::vector<std::string> valid;
      for (const auto& col : kCompared) {
        const MeanSd ms = mean_sd(field(s->repeats, col.get));
        row.push_back(num(ms.mean));
        row.push_back(num(ms.sd));
        valid.push_back(std::to_string(ms.valid));
      }
      const InvalidRepeats inv = invalid_repeats({*s}, options.cor);
      row.push_back(std::to_string(calc.valid));
      row.push_back(std::to_string(inv.invalid));
      row.push_back(inv.most_common());
      row.insert(row.end(), valid.begin(), valid.end());
      out += io::csv_line(row);
    }
  return out;
}

std::string summary_json(const CampaignInputs& inputs, const CampaignOptions& options, const ForwardModelInfo& model,
                         const std::vector<ConditionResult>& results) {
  const MethodOptions& m = options.method;
  Json j;
  j["cordem"] = {{"version", kVersion}, {"git_commit", kGitCommit}};
  j["hash_algorithm"] = "SHA-256";
  j["inputs"] = {{"conditions", {{"path", inputs.conditions_file.path},
                                 {"sha256", inputs.conditions_file.sha256},
                                 {"conditions", inputs.conditions.size()}}},
                 {"parameters", {{"path", inputs.parameters_file.path}, {"sha256", inputs.parameters_file.sha256}}},
                 {"grain_template", inputs.grain_template_file.path.empty()
                                        ? Json(nullptr)
                                        : Json{{"path", inputs.grain_template_file.path},
                                               {"sha256", inputs.grain_template_file.sha256}}}};
  j["model"] = model.identity;
  Json opt;
  opt["method"] = to_string(m.method);
  opt["cor"] = to_string(m.cor);
  opt["repeats"] = m.repeats;
  opt["golden_iterations"] = m.golden_iterations;
  opt["golden_ratio"] = kPaperGoldenRatio;
  opt["sweep_points"] = m.sweep_points;
  opt["seed"] = options.seed;
  opt["bootstrap_resamples"] = m.bootstrap_resamples;
  opt["confidence"] = m.confidence;
  opt["robust"] = {{"tolerance", m.robust.tolerance},
                   {"max_evaluations", m.robust.max_evaluations},
                   {"lower_limit", m.robust.lower_limit},
                   {"upper_limit", m.robust.upper_limit},
                   {"noise_fraction", m.robust.noise_fraction},
                   {"identifiability_z", m.robust.identifiability_z}};
  if (m.method == Method::measured) {
    j["inputs"]["measurements"] = {{"path", m.measurements_source}, {"sha256", m.measurements_sha256}};
    opt["measured"] = {{"pitch_deg", m.initial_pitch_deg}, {"pitch_fit", m.fit_pitch ? "per-condition" : "shared"},
                       {"kinematic_weight", m.kinematic_weight}};
  }
  j["options"] = opt;
  long total = 0;
  for (const auto& r : results) total += r.simulations();
  j["simulations"] = total;
  Json conditions = Json::array();
  for (const auto& r : results) {
    Json c;
    c["impact_angle_deg"] = r.condition.impact_angle_deg;
    c["impact_velocity_m_s"] = r.condition.impact_velocity_m_s;
    c["kinematic_cor_mean"] = r.condition.kinematic_cor_mean;
    c["kinematic_cor_stdev"] = r.condition.kinematic_cor_stdev;
    c["status"] = to_string(r.status);
    c["message"] = r.message;
    c["method"] = to_string(m.method);
    c["calibrated_cor"] = jnum(r.value);
    const auto [energetic, energetic_valid] = calibrated_energetic(r);
    c["energetic_cor"] = jnum(energetic.mean);
    c["energetic_cor_sd"] = jnum(energetic.sd);
    c["energetic_cor_valid"] = energetic_valid;
    c["range"] = {jnum(r.range.low), jnum(r.range.high)};
    c["ci"] = {{"level", m.confidence}, {"low", jnum(r.ci.low)}, {"high", jnum(r.ci.high)},
               {"resamples", r.ci.resamples}, {"failed", r.ci.failed}};
    if (r.fit) {
      c["fit"] = {{"k2", r.fit->k[2]}, {"k1", r.fit->k[1]}, {"k0", r.fit->k[0]},
                  {"k2_se", jnum(r.fit->standard_error[2])}, {"k1_se", jnum(r.fit->standard_error[1])},
                  {"k0_se", jnum(r.fit->standard_error[0])}, {"r_squared", jnum(r.fit->r_squared)},
                  {"residual_sd", jnum(r.fit->residual_sd)}, {"points", r.fit->points}};
    } else {
      c["fit"] = nullptr;
    }
    c["fixed_points"] = r.roots;
    c["fixed_points_in_range"] = r.roots_in_range;
    Json golden = Json::array();
    for (const auto& g : r.golden) {
      const auto valid = [&](const char* end) {
        const StageResult* s = r.stage(fmt::format("golden_{}_{}", g.iteration, end));
        return s ? Json(mean_sd(target_values(*s, m.cor)).valid) : Json(nullptr);
      };
      golden.push_back({{"iteration", g.iteration}, {"range", {g.range.low, g.range.high}}, {"a", g.points.a},
                        {"b", g.points.b}, {"f_a", jnum(g.f_a)}, {"f_b", jnum(g.f_b)},
                        {"next", {g.next.low, g.next.high}}, {"f_a_valid", valid("a")}, {"f_b_valid", valid("b")}});
    }
    c["golden_section"] = golden;
    Json steps = Json::array();
    for (const auto& s : r.robust_steps)
      steps.push_back({{"stage", s.stage}, {"input_cor", s.input}, {"g_mean", jnum(s.g.mean)},
                       {"g_standard_error", jnum(s.g.standard_error)},
                       {"bracket", {jnum(s.bracket.low), jnum(s.bracket.high)}}});
    c["robust_steps"] = steps;
    c["kinematic_input"] = stage_summary(r.stage("kinematic_input"), m.cor);
    c["calibrated_input"] = stage_summary(r.stage("calibrated_input"), m.cor);
    c["simulations"] = r.simulations();
    if (r.measured) {
      const MeasuredFit& f = *r.measured;
      c["measured"] = {{"pitch_deg", jnum(f.pitch_deg)}, {"camera_centre_ms", jnum(f.camera_centre_ms)},
                       {"objective", jnum(f.objective)}, {"energetic_cor", jnum(f.energetic.mean)},
                       {"energetic_cor_sd", jnum(f.energetic.sd)}, {"energetic_cor_valid", f.energetic_valid},
                       {"values_inside", f.inside()}, {"values_compared", f.comparisons.size()},
                       {"mean_relative_error", jnum(f.mean_relative_error())}, {"model_variant", f.variant},
                       {"collide_command",
                        fmt::format("cordem collide --angle {} --velocity {} --cor {} --pitch {} --camera-centre {} "
                                    "--repeats {}", r.condition.impact_angle_deg, r.condition.impact_velocity_m_s,
                                    io::format_double(r.value), io::format_double(f.pitch_deg),
                                    io::format_double(f.camera_centre_ms), m.repeats)}};
    }
    c["invalid_repeats"] = invalid_summary(r, m.cor);
    if (r.diagnosis) {
      c["sign_change_in_unit_interval"] = r.diagnosis->sign_change;
      Json points = Json::array();
      for (const auto& p : r.diagnosis->points)
        points.push_back({{"input_cor", p.input}, {"f_mean", jnum(p.f.mean)}, {"f_sd", jnum(p.f.sd)},
                          {"valid", p.f.valid}, {"f_minus_e", jnum(p.f.mean - p.input)}, {"band", p.band}});
      const MeanSd& k = r.diagnosis->damping_scale_k;
      c["diagnosis"] = {{"points", points}, {"sentence", r.diagnosis->sentence},
                        {"damping_scale_k", {{"mean", jnum(k.mean)}, {"sd", jnum(k.sd)}, {"valid", k.valid}}}};
    } else {
      c["sign_change_in_unit_interval"] = nullptr;
      c["diagnosis"] = nullptr;
    }
    conditions.push_back(c);
  }
  j["conditions"] = conditions;
  return j.dump(2) + "\n";
}

std::string report_md(const CampaignInputs& inputs, const CampaignOptions& options, const ForwardModelInfo& model,
                      const std::vector<ConditionResult>& results) {
  const MethodOptions& m = options.method;
  std::string out = "# Calibration of the energetic coefficient of restitution\n\n";
  out += fmt::format("cordem {} ({}), method `{}`, COR `{}`, model `{}`, {} repeats, seed {}.\n\n", kVersion,
                     *kGitCommit ? kGitCommit : "no git commit", to_string(m.method), to_string(m.cor), model.identity,
                     m.repeats, options.seed);
  out += fmt::format("- conditions: `{}` (SHA-256 {})\n- parameters: `{}` (SHA-256 {})\n", inputs.conditions_file.path,
                     inputs.conditions_file.sha256, inputs.parameters_file.path, inputs.parameters_file.sha256);
  out += inputs.grain_template_file.path.empty()
             ? std::string("- grain: the default wedge grain (docs/grain.md)\n\n")
             : fmt::format("- grain template: `{}` (SHA-256 {})\n\n", inputs.grain_template_file.path,
                           inputs.grain_template_file.sha256);

  out += "## Calibrated COR (the paper's Table 4)\n\n";
  out += fmt::format("| angle (deg) | velocity (m/s) | e_K | status | calibrated e | range | {:.0f}% CI | fit k2, k1, k0 | R^2 | simulations |\n",
                     100 * m.confidence);
  out += "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : results) {
    const auto& c = r.condition;
    const std::string fit = r.fit ? fmt::format("{:.3f}, {:.3f}, {:.3f}", r.fit->k[2], r.fit->k[1], r.fit->k[0]) : "-";
    out += fmt::format("| {} | {} | {} | {} | {} | [{}, {}] | [{}, {}] | {} | {} | {} |\n", c.impact_angle_deg,
                       c.impact_velocity_m_s, c.kinematic_cor_mean, to_string(r.status), fixed(r.value),
                       fixed(r.range.low), fixed(r.range.high), fixed(r.ci.low), fixed(r.ci.high), fit,
                       r.fit ? fixed(r.fit->r_squared) : "-", r.simulations());
  }

  out += "\n## Input against calculated COR (the paper's Table 9)\n\n";
  out += "| angle (deg) | velocity (m/s) | input | e_input | e_calculated (mean +/- sd) | difference | valid repeats |\n";
  out += "|---|---|---|---|---|---|---|\n";
  for (const auto& r : results)
    for (const auto& [label, stage] : {std::pair{"kinematic", "kinematic_input"}, std::pair{"calibrated", "calibrated_input"}}) {
      const StageResult* s = r.stage(stage);
      if (!s) continue;
      const MeanSd ms = mean_sd(target_values(*s, m.cor));
      const InvalidRepeats inv = invalid_repeats({*s}, m.cor);
      const std::string valid = inv.invalid == 0 ? fmt::format("{}", ms.valid)
                                                 : fmt::format("{} of {} ({})", ms.valid, s->repeats.evaluations.size(),
                                                               reasons_text(inv));
      out += fmt::format("| {} | {} | {} | {} | {} +/- {} | {} | {} |\n", r.condition.impact_angle_deg,
                         r.condition.impact_velocity_m_s, label, fixed(s->input_cor), fixed(ms.mean), fixed(ms.sd),
                         fixed(ms.mean - s->input_cor), valid);
    }

  out += "\n## Search trace\n";
  for (const auto& r : results) {
    out += fmt::format("\n### {} deg, {} m/s\n\n{}\n\n", r.condition.impact_angle_deg, r.condition.impact_velocity_m_s,
                       r.message);
    const InvalidRepeats inv = invalid_repeats(r.stages, m.cor);
    out += inv.invalid == 0 ? fmt::format("All {} simulations have a value of the `{}` COR.\n\n", inv.total, to_string(m.cor))
                            : fmt::format("{} of the {} simulations have no `{}` COR ({}); each mean is over the valid "
                                          "repeats.\n\n", inv.invalid, inv.total, to_string(m.cor), reasons_text(inv));
    if (!r.golden.empty()) {
      out += "| iteration | range | a | F(a) | b | F(b) | next range |\n|---|---|---|---|---|---|---|\n";
      for (const auto& g : r.golden)
        out += fmt::format("| {} | [{}, {}] | {} | {} | {} | {} | [{}, {}] |\n", g.iteration, fixed(g.range.low),
                           fixed(g.range.high), fixed(g.points.a), fixed(g.f_a), fixed(g.points.b), fixed(g.f_b),
                           fixed(g.next.low), fixed(g.next.high));
    }
    if (!r.robust_steps.empty()) {
      out += "| step | stage | input e | F(e) - e | standard error | bracket |\n|---|---|---|---|---|---|\n";
      int i = 0;
      for (const auto& s : r.robust_steps)
        out += fmt::format("| {} | {} | {} | {} | {} | [{}, {}] |\n", ++i, s.stage, fixed(s.input), fixed(s.g.mean, 5),
                           fixed(s.g.standard_error, 5), fixed(s.bracket.low), fixed(s.bracket.high));
    }
    if (!r.roots.empty()) out += fmt::format("\nReal roots of fit(e) = e: {}.\n", join(r.roots, ", "));
    if (r.diagnosis) {
      out += fmt::format("\nF(e) - e at every evaluated input (sign change in (0, 1]: {}):\n\n",
                         r.diagnosis->sign_change ? "yes" : "no");
      out += "| e | F(e) (mean of valid repeats) | F(e) - e | no sign within | valid repeats |\n|---|---|---|---|---|\n";
      for (const auto& p : r.diagnosis->points)
        out += fmt::format("| {} | {} | {} | {} | {} |\n", fixed(p.input), fixed(p.f.mean), fixed(p.f.mean - p.input, 5),
                           fixed(p.band, 5), p.f.valid);
    }
  }
  return out;
}

void write_outputs(const std::filesystem::path& dir, const CampaignInputs& inputs, const CampaignOptions& options,
                   const ForwardModelInfo& model, const std::vector<ConditionResult>& results) {
  write_file_atomic(dir / "calibration.csv", calibration_csv(results, options.method));
  if (options.method.method == Method::measured)
    write_file_atomic(dir / "measured_comparison.csv", measured_comparison_csv(results));
  write_file_atomic(dir / "trace.csv", trace_csv(results));
  write_file_atomic(dir / "input_vs_calculated.csv", input_vs_calculated_csv(results, options.method));
  write_file_atomic(dir / "verification.csv", verification_csv(results));
  write_file_atomic(dir / "summary.json", summary_json(inputs, options, model, results));
  write_file_atomic(dir / "report.md", report_md(inputs, options, model, results));
}

void write_timing(const std::filesystem::path& dir, const CampaignOptions& options, const CampaignRun& run) {
  Json j;
  j["wall_seconds"] = run.wall_seconds;
  j["jobs"] = options.jobs;
  j["simulations"] = run.simulations;
  j["simulations_run"] = run.simulations_run;
  j["simulations_from_journal"] = run.simulations_from_journal;
  int threads = 0;
  for (const auto& r : run.ranks) threads += r.jobs;
  threads = std::max(threads, options.jobs);
  j["core_seconds_per_simulation"] =
      run.simulations_run > 0 ? Json(run.wall_seconds * threads / static_cast<double>(run.simulations_run)) : Json(nullptr);
  j["journal_invalidated"] = !run.journal_message.empty();
  // One entry per MPI rank (one without MPI): its host, threads and the simulations it computed.
  j["processes"] = std::max<std::size_t>(run.ranks.size(), 1);
  j["ranks"] = Json::array();
  for (const auto& r : run.ranks)
    j["ranks"].push_back({{"rank", r.rank}, {"host", r.host}, {"jobs", r.jobs}, {"simulations_run", r.simulations_run}});
  write_file_atomic(dir / "timing.json", j.dump(2) + "\n");
}

}  // namespace cordem::calibrate
