// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// `cordem verify`: simulated post-collision velocities against the camera experiment (docs/laboratory.md).
#include "analysis/lab_verify.hpp"
#include "cli/command_registry.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"

#include <cstdio>
#include <filesystem>
#include <memory>

namespace cordem::cli {
namespace {

struct VerifyArgs {
  std::string simulation;
  std::string experiment;
  std::string estimate = "two-frame";
  std::string out;
  bool json = false;
  analysis::VerifyOptions options;
};

void run_verify(const VerifyArgs& a) {
  const analysis::VelocitySamples sim = analysis::read_simulation_samples(a.simulation);
  // "fit" reads the least-squares columns that `cordem track` writes next to the Eq. 37-40 ones.
  const analysis::VelocitySamples exp =
      analysis::parse_velocity_samples(analysis::read_lab_csv(a.experiment), a.estimate == "fit" ? "fit_" : "", true);
  const analysis::VerifyTable table = analysis::compare_with_experiment(sim, exp, a.options);
  if (!a.out.empty()) {
    const std::filesystem::path dir(a.out);
    std::filesystem::create_directories(dir);
    write_file_atomic(dir / "verification_table.csv", analysis::verify_csv(table));
  }
  if (a.json)
    std::fputs((analysis::verify_json(table).dump(2) + "\n").c_str(), stdout);
  else
    std::fputs(analysis::verify_text(table).c_str(), stdout);
}

const RegisterCommand kRegister([](CLI::App& app) {
  auto args = std::make_shared<VerifyArgs>();
  CLI::App* cmd = app.add_subcommand("verify", "Compare simulated post-collision velocities with the experiment");
  cmd->add_option("--simulation", args->simulation, "Folder holding verification.csv (per simulated repeat and grain)")
      ->required();
  cmd->add_option("--experiment", args->experiment,
                  "CSV: the columns of `cordem track`'s velocities.csv plus impact_angle_deg, impact_velocity_m_s")
      ->required();
  cmd->add_option("--estimate", args->estimate, "Experiment columns: two-frame (Eq. 37-40: vx..) or fit (fit_vx..)")
      ->check(CLI::IsMember({"two-frame", "fit"}))
      ->capture_default_str();
  cmd->add_option("--gravity", args->options.gravity_m_s2,
                  "g (m/s^2) to refer VZ to the separation instant via t_ref_after_separation; 0: as given")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Folder for verification_table.csv");
  cmd->add_flag("--json", args->json, "Print the table and summary as JSON");
  cmd->callback([args] { run_verify(*args); });
});

}  // namespace
}  // namespace cordem::cli
