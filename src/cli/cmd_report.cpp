// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// `cordem report`: checks a campaign folder, prepares the figure data (collision series, verification
// table) and runs scripts/report/make_report.py, which draws the figures and writes report.md/.html.
#include "analysis/collision_json.hpp"
#include "analysis/export_record.hpp"
#include "analysis/lab_report.hpp"
#include "analysis/lab_verify.hpp"
#include "cli/command_registry.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <sys/wait.h>

namespace cordem::cli {
namespace {

namespace fs = std::filesystem;

struct ReportArgs {
  std::string dir;
  std::string out;
  std::string collisions;
  std::string example;
  std::string experiment;
  std::string simulation;
  std::string estimate = "two-frame";
  std::string python = "python3";
  std::string script;
};

// Campaign files (docs/report.md) and the columns each figure needs, checked here so that a malformed
// file fails with path:line: column instead of a Python traceback.
struct CampaignFile {
  const char* key;
  const char* name;
  std::vector<const char*> columns;
};
const std::vector<CampaignFile> kCampaignFiles = {
    {"calibration", "calibration.csv",
     {"impact_angle_deg", "impact_velocity_m_s", "kinematic_cor_mean", "calibrated_cor"}},
    {"trace", "trace.csv", {"impact_angle_deg", "impact_velocity_m_s", "stage", "input_cor"}},
    {"input_vs_calculated", "input_vs_calculated.csv",
     {"impact_angle_deg", "impact_velocity_m_s", "input", "input_cor", "calculated_mean", "calculated_sd",
      "difference"}},
    {"summary", "summary.json", {}},
    {"measured_comparison", "measured_comparison.csv",
     {"impact_angle_deg", "impact_velocity_m_s", "grain", "quantity", "simulated_mean", "measured_mean", "measured_sd"}},
};

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// "60deg_0.9ms" -> "60°, 0.9 m/s"; other folder names are their own label.
std::string collision_label(const std::string& name) {
  static const std::regex pattern(R"(^([0-9.]+)deg_([0-9.]+)ms$)");
  std::smatch m;
  if (std::regex_match(name, m, pattern)) return fmt::format("{}°, {} m/s", m[1].str(), m[2].str());
  return name;
}

// The script ships in the source tree; a build tree normally sits inside it or names it in CMakeCache.txt.
fs::path find_script(const std::string& given) {
  if (!given.empty()) {
    if (!fs::is_regular_file(given)) throw InputError(given, 0, "--script", "no such file");
    return given;
  }
  const fs::path rel = fs::path("scripts") / "report" / "make_report.py";
  if (const char* env = std::getenv("CORDEM_REPORT_SCRIPT"); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (fs::path p = exe.parent_path(); !p.empty(); p = p.parent_path()) {
      if (fs::is_regular_file(p / rel)) return p / rel;
      std::ifstream cache(p / "CMakeCache.txt");
      for (std::string line; std::getline(cache, line);) {
        const std::string key = "CMAKE_HOME_DIRECTORY:INTERNAL=";
        if (line.rfind(key, 0) == 0 && fs::is_regular_file(fs::path(line.substr(key.size())) / rel))
          return fs::path(line.substr(key.size())) / rel;
      }
      if (p == p.root_path()) break;
    }
  }
  throw std::runtime_error("cannot find scripts/report/make_report.py next to this cordem build; pass --script PATH");
}

void run_report(const ReportArgs& a) {
  const fs::path dir(a.dir);
  if (!fs::is_directory(dir)) throw InputError(a.dir, 0, "", "not a folder (expected a campaign output folder)");
  const fs::path out = a.out.empty() ? dir / "report" : fs::path(a.out);
  const fs::path data = out / "data";
  fs::create_directories(data);

  nlohmann::json manifest;
  manifest["source"] = dir.string();
  manifest["out"] = out.string();
  nlohmann::json inputs = nlohmann::json::array();
  nlohmann::json campaign = nlohmann::json::object();
  for (const CampaignFile& f : kCampaignFiles) {
    const fs::path p = dir / f.name;
    if (!fs::is_regular_file(p)) {
      campaign[f.key] = nullptr;
      inputs.push_back({f.name, nullptr});
      continue;
    }
    if (std::string(f.name).ends_with(".csv")) {
      const analysis::LabCsv csv = analysis::read_lab_csv(p);
      for (const char* c : f.columns) csv.require(c);
    } else {
      try {
        const nlohmann::json parsed = nlohmann::json::parse(read_file(p));
        if (!parsed.is_object()) throw InputError(p.string(), 0, "", "expected a JSON object");
      } catch (const nlohmann::json::parse_error& e) {
        throw InputError(p.string(), 0, "", fmt::format("not JSON: {}", e.what()));
      }
    }
    campaign[f.key] = p.string();
    inputs.push_back({f.name, p.string()});
  }
  manifest["campaign"] = campaign;

  // Collision exports: DIR/collisions/<name>/ (or --collisions), or DIR itself when it is one export.
  std::vector<std::pair<std::string, fs::path>> exports;
  const fs::path cdir = a.collisions.empty() ? dir / "collisions" : fs::path(a.collisions);
  if (!a.collisions.empty() && !fs::is_directory(cdir))
    throw InputError(a.collisions, 0, "--collisions", "not a folder");
  if (fs::is_directory(cdir))
    for (const auto& e : fs::directory_iterator(cdir))
      if (e.is_directory() && fs::is_regular_file(e.path() / "bodies.csv"))
        exports.emplace_back(e.path().filename().string(), e.path());
  if (fs::is_regular_file(dir / "bodies.csv")) exports.emplace_back(fs::absolute(dir).filename().string(), dir);
  std::sort(exports.begin(), exports.end());
  nlohmann::json collisions = nlohmann::json::array();
  for (const auto& [name, folder] : exports) {
    const analysis::CollisionRecord record = analysis::read_cordem_record(folder);
    const analysis::CollisionResult result = analysis::analyze_collision(record);
    const fs::path series = data / fmt::format("collision_{}.csv", name);
    const fs::path summary = data / fmt::format("collision_{}.json", name);
    write_file_atomic(series, analysis::collision_series_csv(analysis::collision_series(record, result), result));
    write_file_atomic(summary, analysis::to_json(result).dump(2) + "\n");
    collisions.push_back({{"name", name}, {"label", collision_label(name)}, {"source", folder.string()},
                          {"series", series.string()}, {"summary", summary.string()}});
  }
  inputs.push_back({"collision exports", exports.empty() ? nlohmann::json(nullptr) : nlohmann::json(cdir.string())});
  manifest["collisions"] = collisions;
  std::string example = a.example;
  if (example.empty() && !exports.empty()) {
    example = exports.front().first;
    for (const auto& e : exports)
      if (e.first == "60deg_0.9ms") example = e.first;  // the paper's example condition
  }
  if (!a.example.empty() && std::none_of(exports.begin(), exports.end(), [&](const auto& e) { return e.first == example; }))
    throw InputError(a.example, 0, "--example", fmt::format("no collision export of that name in {}", cdir.string()));
  manifest["example"] = example.empty() ? nlohmann::json(nullptr) : nlohmann::json(example);

  // Simulation against experiment needs both sides; without experiment data the figures are absent.
  if (!a.experiment.empty()) {
    const fs::path sim_dir = a.simulation.empty() ? dir : fs::path(a.simulation);
    const analysis::VelocitySamples sim = analysis::read_simulation_samples(sim_dir);
    const analysis::VelocitySamples exp =
        analysis::parse_velocity_samples(analysis::read_lab_csv(a.experiment), a.estimate == "fit" ? "fit_" : "", true);
    const analysis::VerifyTable table = analysis::compare_with_experiment(sim, exp);
    const fs::path t = data / "verification_table.csv";
    write_file_atomic(t, analysis::verify_csv(table));
    manifest["verification_table"] = t.string();
    inputs.push_back({"experiment", a.experiment});
    inputs.push_back({"simulated repeats", (sim_dir / analysis::kVerificationFile).string()});
  } else {
    manifest["verification_table"] = nullptr;
    manifest["verification_note"] =
        "no experiment data was given (cordem report DIR --experiment EXP.csv, with DIR/verification.csv or "
        "--simulation)";
    inputs.push_back({"experiment", nullptr});
  }
  manifest["inputs"] = inputs;
  if (std::all_of(campaign.begin(), campaign.end(), [](const nlohmann::json& v) { return v.is_null(); }) &&
      exports.empty() && a.experiment.empty())
    throw InputError(a.dir, 0, "",
                     "nothing to report: no calibration.csv, trace.csv, input_vs_calculated.csv, summary.json, "
                     "collision export or experiment");

  const fs::path manifest_path = data / "manifest.json";
  write_file_atomic(manifest_path, manifest.dump(2) + "\n");
  const fs::path script = find_script(a.script);
  std::fflush(stdout);
  const int status = std::system(
      fmt::format("{} {} {}", shell_quote(a.python), shell_quote(script.string()), shell_quote(manifest_path.string()))
          .c_str());
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(fmt::format("the report script {} failed (status {}); its messages are above",
                                         script.string(), WIFEXITED(status) ? WEXITSTATUS(status) : status));
}

const RegisterCommand kRegister([](CLI::App& app) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* cmd = app.add_subcommand("report", "Figures, report.md and report.html of a calibration campaign");
  cmd->add_option("dir", args->dir, "Campaign output folder (calibration.csv, trace.csv, ...)")->required();
  cmd->add_option("--out", args->out, "Report folder (default DIR/report)");
  cmd->add_option("--collisions", args->collisions,
                  "Folder of simulation export folders, one per collision (default DIR/collisions)");
  cmd->add_option("--example", args->example, "Export folder name of the example collision (default 60deg_0.9ms)");
  cmd->add_option("--experiment", args->experiment, "Experiment velocities (cordem track's velocities.csv + condition)");
  cmd->add_option("--simulation", args->simulation, "Folder with verification.csv (default DIR)");
  cmd->add_option("--estimate", args->estimate, "Experiment columns: two-frame or fit")
      ->check(CLI::IsMember({"two-frame", "fit"}))
      ->capture_default_str();
  cmd->add_option("--python", args->python, "Python 3 interpreter with matplotlib")->capture_default_str();
  cmd->add_option("--script", args->script, "Path of scripts/report/make_report.py (found automatically)");
  cmd->callback([args] { run_report(*args); });
});

}  // namespace
}  // namespace cordem::cli
