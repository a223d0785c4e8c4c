// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The commands the Python module offers as functions (docs/python.md). Each is declared on a CLI11 app exactly as
// the executable declares it, so flags, defaults and checks have one definition.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <functional>

namespace cordem::cli {

/// What a command computes once its flags are parsed: the JSON that `--json` prints (collide, grain, analyze) or
/// the summary.json the run writes (calibrate, simulate; null on an MPI rank above 0). It writes the files the
/// command writes.
using JsonWork = std::function<nlohmann::json()>;

/// Each adds its subcommand, with every flag of the command line, to app and returns the subcommand's work.
JsonWork declare_analyze(CLI::App& app);
JsonWork declare_calibrate(CLI::App& app);
JsonWork declare_collide(CLI::App& app);
JsonWork declare_grain(CLI::App& app);
JsonWork declare_simulate(CLI::App& app);

}  // namespace cordem::cli
