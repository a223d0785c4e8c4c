// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// `cordem analyze`: energetic, kinematic and kinetic COR, stages and energies of recorded collisions (docs/analysis.md).
#include "analysis/collision_analysis.hpp"
#include "analysis/collision_json.hpp"
#include "analysis/export_record.hpp"
#include "cli/command_registry.hpp"
#include "cli/commands.hpp"
#include "core/error.hpp"
#include "io/cordem_export.hpp"
#include "io/edem_csv.hpp"
#include "io/liggghts_dump.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <optional>

namespace cordem::cli {
namespace {

struct AnalyzeArgs {
  std::vector<std::string> paths;
  std::string format = "cordem";
  std::string map;
  bool json = false;
  std::optional<double> friction;
  std::vector<long> bodies;
  analysis::AnalysisOptions options;
};

// The JSON of --json and the text otherwise.
struct AnalyzeReport {
  nlohmann::json json;
  std::string text;
};

AnalyzeReport analyze(AnalyzeArgs& a) {
  const std::string cli = "cordem analyze";
  if (a.format == "edem" && a.map.empty()) throw InputError(cli, 0, "--map", "--format edem needs a column map (docs/edem.md)");
  if (a.format != "edem" && !a.map.empty()) throw InputError(cli, 0, "--map", "only --format edem reads a column map");
  if (!a.bodies.empty() && a.bodies.size() != 2) throw InputError(cli, 0, "--bodies", "give two body ids");
  if (a.friction) {
    if (!(*a.friction >= 0.0)) throw InputError(cli, 0, "--friction", "must be a non-negative number");
    a.options.friction_coefficient = a.friction;
  }
  std::optional<std::pair<long, long>> pair;
  if (a.bodies.size() == 2) pair = std::make_pair(a.bodies[0], a.bodies[1]);
  std::optional<io::EdemColumnMap> map;
  if (a.format == "edem") map = io::parse_edem_map(a.map);

  nlohmann::json out = nlohmann::json::array();
  std::string text;
  for (const std::string& path : a.paths) {
    io::ExportData data = a.format == "cordem"     ? io::read_cordem_export(path)
                          : a.format == "liggghts" ? io::read_liggghts_run(path)
                                                   : io::read_edem_export(*map, path);
    for (const auto& record : analysis::records_from_export(data, pair)) {
      for (const auto& result : analysis::analyze_collisions(record, a.options)) {
        nlohmann::json j = analysis::to_json(result);
        j["source"] = path;
        out.push_back(std::move(j));
        text += fmt::format("{}\n{}\n", path, analysis::format_table(result));
      }
    }
  }
  return {nlohmann::json{{"collisions", out}}, std::move(text)};
}

CLI::App* add_analyze(CLI::App& app, const std::shared_ptr<AnalyzeArgs>& args) {
  CLI::App* cmd = app.add_subcommand("analyze", "Energetic (Stronge), kinematic and kinetic COR of recorded collisions");
  cmd->add_option("paths", args->paths,
                  "cordem: export folder; liggghts: input script; edem: folder of the files the map names")
      ->required();
  cmd->add_option("--format", args->format, "Export format")
      ->check(CLI::IsMember({"cordem", "liggghts", "edem"}))
      ->capture_default_str();
  cmd->add_option("--map", args->map, "TOML column map of an EDEM export (docs/edem.md)");
  cmd->add_flag("--json", args->json, "Print the results as JSON (keys in docs/analysis.md)");
  cmd->add_option("--friction", args->friction,
                  "Static friction coefficient f_s of Eq. 21-27 (default: estimated from the record)");
  cmd->add_option("--bodies", args->bodies, "Analyse only this body pair (two ids)")->delimiter(',');
  cmd->add_option("--episode-gap", args->options.episode_gap,
                  "Contact windows closer than this (s) form one collision episode")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--sticking-tolerance", args->options.sticking_relative,
                  "Sticking when |v_s| is below this fraction of the approach normal speed")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  return cmd;
}

const RegisterCommand kRegister([](CLI::App& app) {
  auto args = std::make_shared<AnalyzeArgs>();
  add_analyze(app, args)->callback([args] {
    const AnalyzeReport report = analyze(*args);
    std::fputs(args->json ? (report.json.dump(2) + "\n").c_str() : report.text.c_str(), stdout);
  });
});

}  // namespace

JsonWork declare_analyze(CLI::App& app) {
  auto args = std::make_shared<AnalyzeArgs>();
  add_analyze(app, args);
  return [args] { return analyze(*args).json; };
}
}  // namespace cordem::cli
