// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// cordem's entry point: builds the CLI11 app from the registered subcommands and maps errors to exit codes.
#include "cli/command_registry.hpp"
#include "core/error.hpp"
#include "core/suggest.hpp"
#include "core/version.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cstdio>
#include <exception>
#include <optional>
#include <string_view>

namespace cordem::cli {
namespace {

std::vector<std::string> long_flags(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::Option* opt : app.get_options())
    for (const auto& name : opt->get_lnames()) names.push_back("--" + name);
  return names;
}

// CLI11 checks required options before it rejects unknown ones, so `--velcity 0.9` would be reported
// as "--velocity is required"; a misspelt command or flag is the real mistake and is named first.
std::optional<std::string> misspelling(CLI::App& app, int argc, char** argv) {
  if (argc < 2) return std::nullopt;
  const std::string_view first = argv[1];
  if (first.empty() || first.front() == '-') return std::nullopt;
  CLI::App* command = nullptr;
  std::vector<std::string> names;
  for (CLI::App* sub : app.get_subcommands({})) {
    names.push_back(sub->get_name());
    if (sub->check_name(std::string(first))) command = sub;
  }
  if (!command) {
    return fmt::format("cordem: unknown command '{}'{}; commands: {}", first, cordem::did_you_mean(first, names),
                       fmt::join(names, ", "));
  }
  for (int i = 2; i < argc; ++i) {
    const std::string_view token = argv[i];
    if (token == "--") break;
    if (token.size() < 3 || token.substr(0, 2) != "--") continue;
    const std::string flag(token.substr(0, token.find('=')));
    if (command->get_option_no_throw(flag) || app.get_option_no_throw(flag)) continue;
    return fmt::format("cordem {}: unknown flag {}{}; see cordem {} --help", first, flag,
                       cordem::did_you_mean(flag, long_flags(*command)), first);
  }
  return std::nullopt;
}

}  // namespace
}  // namespace cordem::cli

int main(int argc, char** argv) {
  CLI::App app{"cordem: DEM calibration of the energetic coefficient of restitution of irregular grains"};
  app.set_version_flag("--version", fmt::format("cordem {} ({})", cordem::kVersion,
                                                 *cordem::kGitCommit ? cordem::kGitCommit : "no git commit"));
  app.require_subcommand(1);
  for (auto& setup : cordem::cli::command_registry()) setup(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() != 0) {
      if (const auto message = cordem::cli::misspelling(app, argc, argv)) {
        std::fprintf(stderr, "%s\n", message->c_str());
        return cordem::kExitBadInput;
      }
    }
    const int code = app.exit(e);
    // CLI11 uses 0 for --help/--version; any other parse problem is bad input.
    return code == 0 ? 0 : cordem::kExitBadInput;
  } catch (const cordem::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return cordem::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cordem: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
