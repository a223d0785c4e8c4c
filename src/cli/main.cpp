// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// cordem's entry point: builds the CLI11 app from the registered subcommands and maps errors to exit codes.
#include "cli/command_registry.hpp"
#include "core/error.hpp"
#include "core/version.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  CLI::App app{"cordem: DEM calibration of the energetic coefficient of restitution of irregular grains"};
  app.set_version_flag("--version", fmt::format("cordem {} ({})", cordem::kVersion,
                                                 *cordem::kGitCommit ? cordem::kGitCommit : "no git commit"));
  app.require_subcommand(1);
  for (auto& setup : cordem::cli::command_registry()) setup(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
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
