// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// `cordem export`: a calibration campaign's COR, materials and grain as input for LIGGGHTS, Yade or EDEM
// (docs/export.md).
#include "calibrate/inputs.hpp"
#include "cli/command_registry.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/csv.hpp"
#include "io/dem_inputs.hpp"
#include "io/template_csv.hpp"
#include "scene/collision_config.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

namespace cordem::cli {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

struct ExportArgs {
  std::string to;
  std::string dir;
  std::string out;
  std::string params;
  std::string grain_template;
  std::string condition;
  std::optional<double> cor;
};

// A number of summary.json, or nullopt for null (a value the campaign could not find).
std::optional<double> number_at(const Json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_number()) return std::nullopt;
  return j[key].get<double>();
}

std::string condition_name(const Json& c) {
  return fmt::format("{} deg, {} m/s", io::format_double(c.value("impact_angle_deg", 0.0)),
                     io::format_double(c.value("impact_velocity_m_s", 0.0)));
}

// "A:V" (degrees, m/s), as the campaign's conditions file gives them.
std::pair<double, double> parse_condition(const std::string& text) {
  const auto colon = text.find(':');
  try {
    if (colon == std::string::npos) throw std::invalid_argument(text);
    std::size_t used = 0;
    const double angle = std::stod(text.substr(0, colon), &used);
    if (used != colon) throw std::invalid_argument(text);
    const std::string v = text.substr(colon + 1);
    const double velocity = std::stod(v, &used);
    if (used != v.size()) throw std::invalid_argument(text);
    return {angle, velocity};
  } catch (const std::exception&) {
    throw InputError("--condition", 0, "", fmt::format("'{}' is not ANGLE:VELOCITY (e.g. 60:0.9)", text));
  }
}

// An input file the campaign recorded (path and SHA-256), read again and checked unchanged.
calibrate::InputFile recorded_file(const Json& entry, const fs::path& summary, const char* what, bool parameters) {
  const std::string path = entry.value("path", "");
  calibrate::InputFile file;
  if (parameters && path.rfind("builtin:", 0) == 0) file = calibrate::read_parameters_file("");
  else if (path.empty() || !fs::exists(path))
    throw InputError(summary.string(), 0, fmt::format("inputs.{}.path", what),
                     fmt::format("'{}' cannot be read from here (run export where the campaign ran)", path));
  else file = parameters ? calibrate::read_parameters_file(path) : calibrate::read_grain_template_file(path);
  if (file.sha256 != entry.value("sha256", ""))
    throw InputError(summary.string(), 0, fmt::format("inputs.{}.sha256", what),
                     fmt::format("{} has changed since the campaign ran (SHA-256 {}, now {})", file.path,
                                 entry.value("sha256", ""), file.sha256));
  return file;
}

struct Choice {
  double cor = 0;
  bool mean = false;
  std::vector<std::string> provenance;
  std::string model_identity;
};

// Which COR of the campaign is written: the condition asked for, the only one, or the mean over all that have one.
Choice campaign_cor(const Json& summary, const fs::path& summary_path, const ExportArgs& a) {
  Choice out;
  const Json conditions = summary.value("conditions", Json::array());
  if (!conditions.is_array() || conditions.empty())
    throw InputError(summary_path.string(), 0, "conditions", "the campaign has no conditions");
  const Json options = summary.value("options", Json::object());
  const std::string level = options.contains("confidence") ? fmt::format("{:.0f}%", 100 * options["confidence"].get<double>()) : "";
  const auto describe = [&](const Json& c) {
    std::string s = fmt::format("{}: calibrated COR {}", condition_name(c), io::format_double(*number_at(c, "calibrated_cor")));
    const Json ci = c.value("ci", Json::object());
    if (number_at(ci, "low") && number_at(ci, "high"))
      s += fmt::format(" ({} interval {} - {})", level, io::format_double(*number_at(ci, "low")),
                       io::format_double(*number_at(ci, "high")));
    return s + fmt::format(", status {}", c.value("status", ""));
  };
  std::vector<const Json*> valued;
  for (const Json& c : conditions)
    if (number_at(c, "calibrated_cor")) valued.push_back(&c);
  if (!a.condition.empty()) {
    const auto [angle, velocity] = parse_condition(a.condition);
    const Json* found = nullptr;
    std::string known;
    for (const Json& c : conditions) {
      known += (known.empty() ? "" : "; ") + condition_name(c);
      if (c.value("impact_angle_deg", -1.0) == angle && c.value("impact_velocity_m_s", -1.0) == velocity) found = &c;
    }
    if (!found)
      throw InputError("--condition", 0, "", fmt::format("the campaign has no condition {}:{} (it has {})",
                                                         io::format_double(angle), io::format_double(velocity), known));
    if (!number_at(*found, "calibrated_cor"))
      throw InputError("--condition", 0, "", fmt::format("{} has no calibrated COR (status {}: {})", condition_name(*found),
                                                         found->value("status", ""), found->value("message", "")));
    out.cor = *number_at(*found, "calibrated_cor");
    out.provenance.push_back("condition (--condition): " + describe(*found));
  } else if (valued.empty()) {
    throw InputError(summary_path.string(), 0, "conditions", "no condition of the campaign has a calibrated COR");
  } else if (valued.size() == 1) {
    out.cor = *number_at(*valued.front(), "calibrated_cor");
    out.provenance.push_back("condition: " + describe(*valued.front()));
  } else {
    double sum = 0, low = 1, high = 0;
    for (const Json* c : valued) {
      const double e = *number_at(*c, "calibrated_cor");
      sum += e, low = std::min(low, e), high = std::max(high, e);
    }
    out.cor = sum / static_cast<double>(valued.size());
    out.mean = true;
    out.provenance.push_back(fmt::format("COR: mean of the calibrated COR over {} of {} conditions (range {} - {}); "
                                         "--condition ANGLE:VELOCITY picks one", valued.size(), conditions.size(),
                                         io::format_double(low), io::format_double(high)));
    for (const Json* c : valued) out.provenance.push_back("  " + describe(*c));
  }
  out.model_identity = summary.value("model", "");
  return out;
}

void run_export(const ExportArgs& a) {
  io::DemInputs in;
  calibrate::InputFile params_file, template_file;
  std::optional<double> cor = a.cor;
  std::string model_identity;
  if (!a.dir.empty()) {
    for (const auto& [flag, value] : {std::pair{"--params", a.params}, {"--template", a.grain_template}})
      if (!value.empty())
        throw InputError(flag, 0, "", "the campaign folder names its own (summary.json inputs); give it only without DIR");
    const fs::path summary_path = fs::path(a.dir) / "summary.json";
    if (!fs::exists(summary_path))
      throw InputError(summary_path.string(), 0, "", "missing: DIR must be a `cordem calibrate --out` folder");
    Json summary;
    try {
      summary = Json::parse(read_file(summary_path));
    } catch (const Json::exception& e) {
      throw InputError(summary_path.string(), 0, "", std::string("not valid JSON: ") + e.what());
    }
    const Json inputs = summary.value("inputs", Json::object());
    if (!inputs.contains("parameters") || !inputs["parameters"].is_object())
      throw InputError(summary_path.string(), 0, "inputs.parameters", "missing: not a calibration summary");
    params_file = recorded_file(inputs["parameters"], summary_path, "parameters", true);
    if (inputs.contains("grain_template") && inputs["grain_template"].is_object())
      template_file = recorded_file(inputs["grain_template"], summary_path, "grain_template", false);
    Choice choice = campaign_cor(summary, summary_path, a);
    const Json version = summary.value("cordem", Json::object());
    in.provenance.push_back(fmt::format("campaign: {} (cordem calibrate, method {}, cordem {} {})", a.dir,
                                        summary.value("options", Json::object()).value("method", "?"),
                                        version.value("version", "?"), version.value("git_commit", "")));
    for (auto& line : choice.provenance) in.provenance.push_back(std::move(line));
    if (cor)
      in.provenance.push_back(fmt::format("COR written: {}, chosen with --cor instead of the campaign's {}",
                                          io::format_double(*cor), io::format_double(choice.cor)));
    else
      in.provenance.push_back(fmt::format("COR written: {}, the calibrated grain-grain input COR{}", io::format_double(choice.cor),
                                          choice.mean ? " (the mean above)" : ""));
    if (!cor) cor = choice.cor;
    model_identity = choice.model_identity;
  } else {
    if (!a.condition.empty()) throw InputError("--condition", 0, "", "picks a condition of a campaign folder DIR: give DIR");
    params_file = calibrate::read_parameters_file(a.params);
    template_file = calibrate::read_grain_template_file(a.grain_template);
  }

  const auto grain = template_file.path.empty()
                         ? scene::default_grain()
                         : std::make_shared<const geometry::ClumpTemplate>(
                               io::parse_clump_template_csv(template_file.content, template_file.path, template_file.path));
  io::ParameterRules rules;
  rules.smallest_sphere_radius = grain->min_radius();
  in.parameters = io::read_parameters(params_file.content, params_file.path, rules);
  in.grain = *grain;
  if (a.dir.empty()) {
    if (cor)
      in.provenance.push_back(fmt::format("not from a campaign: COR {} given with --cor", io::format_double(*cor)));
    else if (in.parameters.grain_restitution)
      in.provenance.push_back(fmt::format("not from a campaign: COR {} from {}.restitution", 
                                          io::format_double(*in.parameters.grain_restitution), in.parameters.grain_grain_table));
    else
      throw InputError("--cor", 0, "", fmt::format("required without a campaign folder DIR ({} gives no {}.restitution)",
                                                   params_file.path, in.parameters.grain_grain_table));
    if (!cor) cor = in.parameters.grain_restitution;
  }
  if (!(*cor > 0 && *cor <= 1)) throw InputError("--cor", 0, "", fmt::format("{} is outside (0, 1]", *cor));
  in.grain_cor = *cor;
  if (model_identity.rfind("synthetic", 0) == 0) {
    const std::string warning = "warning: the campaign ran a synthetic forward model (for testing): its COR calibrates nothing";
    in.provenance.push_back(warning);
    std::fprintf(stderr, "export: %s\n", warning.c_str());
  }
  // The calibrated value holds for the dashpot mass rule it was calibrated with; EDEM and LIGGGHTS use the clump masses.
  if (const auto at = model_identity.find("damping="); at != std::string::npos) {
    const std::string rule = model_identity.substr(at + 8, model_identity.find(';', at) - at - 8);
    if (rule != "edem") {
      const std::string warning = fmt::format(
          "warning: the campaign damped clump contacts with rule '{}', not EDEM's and LIGGGHTS' clump masses (edem): "
          "its COR does not carry over to them unchanged", rule);
      in.provenance.push_back(warning);
      std::fprintf(stderr, "export: %s\n", warning.c_str());
    }
  }

  std::string text, spheres;
  if (a.to == "liggghts") text = io::liggghts_input(in);
  else if (a.to == "yade") text = io::yade_input(in);
  else {
    text = io::edem_table(in);
    spheres = io::edem_spheres_csv(in);
  }
  if (a.out.empty()) {
    std::fputs(text.c_str(), stdout);
    if (!spheres.empty()) std::printf("\n# particle spheres, as EDEM imports them (--out writes them to FILE.spheres.csv)\n%s", spheres.c_str());
    return;
  }
  write_file_atomic(a.out, text);
  std::printf("wrote %s\n", a.out.c_str());
  if (!spheres.empty()) {
    const std::string sphere_file = a.out + ".spheres.csv";
    write_file_atomic(sphere_file, spheres);
    std::printf("wrote %s\n", sphere_file.c_str());
  }
}

const RegisterCommand reg{[](CLI::App& app) {
  auto a = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export", "Write a campaign's calibrated COR, materials and grain as LIGGGHTS, Yade or EDEM input");
  cmd->add_option("--to", a->to, "liggghts (commands to include), yade (a Python snippet) or edem (a table and the sphere list)")
      ->required()
      ->check(CLI::IsMember({"liggghts", "yade", "edem"}));
  cmd->add_option("DIR", a->dir, "A `cordem calibrate --out` folder (its summary.json); without it give --cor");
  cmd->add_option("--out", a->out, "File to write (default: standard output); edem also writes FILE.spheres.csv");
  cmd->add_option("--condition", a->condition,
                  "ANGLE:VELOCITY of the campaign condition whose COR is written (default: the only one, else the mean "
                  "over the conditions)");
  cmd->add_option("--cor", a->cor, "Grain-grain COR to write (instead of the campaign's)");
  cmd->add_option("--params", a->params, "Without DIR: parameters TOML (default: the paper's, built in)");
  cmd->add_option("--template", a->grain_template, "Without DIR: grain template CSV (default: the wedge grain)");
  cmd->callback([a] { run_export(*a); });
}};

}  // namespace
}  // namespace cordem::cli
