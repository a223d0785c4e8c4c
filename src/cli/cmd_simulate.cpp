// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// `cordem simulate SCENE.toml --out DIR [--set key=value ...]`: runs a scene and writes its outputs.
#include "core/progress.hpp"
#include "cli/command_registry.hpp"
#include "cli/commands.hpp"
#include "core/error.hpp"
#include "scene/recorder.hpp"
#include "scene/scene.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>

namespace cordem::cli {
namespace {

double thread_cpu_seconds() {
  timespec t{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct SimulateOptions {
  std::string scene;
  std::string out;
  std::vector<std::string> overrides;
  bool quiet = false;
};

// The run's summary.json.
nlohmann::json simulate(const SimulateOptions& o) {
  // Everything is validated before the output folder is touched: bad input leaves no partial output.
  scene::Scene s = scene::load_scene(o.scene, o.overrides);
  scene::Recorder recorder(s, o.out);
  // The loop is timed without the output folder's set-up (its file system latency is not the engine's), in wall
  // time and in this thread's CPU time (what a loaded machine does not inflate).
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = thread_cpu_seconds();
  integrate::World& world = *s.world;
  if (!s.initial_checkpoint) recorder.after_step(world);
  const double dt = world.config().time_step;
  Progress progress(o.quiet ? ProgressMode::none : ProgressMode::automatic, stderr,
                               "simulate", "steps");
  const auto first_step = static_cast<long>(world.steps());
  progress.plan(static_cast<long>(std::llround((s.duration - world.time()) / dt)), false);
  for (std::uint64_t iteration = 1; world.time() < s.duration - 0.5 * dt; ++iteration) {
    // Up to the next output event: a fast-forward never skips a sample, frame or checkpoint.
    const double until = std::min(recorder.next_event_time(), s.duration);
    world.advance(static_cast<std::uint64_t>(std::max(1.0, std::ceil((until - world.time()) / dt - 1e-9))));
    recorder.after_step(world);
    // A step of a small scene costs less than the clock read of the display: look at it now and then.
    if (iteration % 256 == 0) progress.reached(static_cast<long>(world.steps()) - first_step);
  }
  progress.done();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  nlohmann::json summary = recorder.finish(world, wall, thread_cpu_seconds() - cpu_start);
  if (!o.quiet)
    std::printf("%s\n", fmt::format("simulated {:.6g} s in {} steps of {:.6g} s ({} taken, {} samples, {:.3g} s wall) -> {}",
                                    world.time(), world.steps(), world.config().time_step, world.steps_taken(), recorder.samples(), wall,
                                    o.out).c_str());
  return summary;
}

CLI::App* add_simulate(CLI::App& app, const std::shared_ptr<SimulateOptions>& opts) {
  CLI::App* cmd = app.add_subcommand("simulate", "Run a scene file and write time series, VTK, checkpoints and a summary");
  cmd->add_option("scene", opts->scene, "Scene file (TOML, see docs/scene-format.md)")->required();
  cmd->add_option("--out", opts->out, "Output folder")->required();
  cmd->add_option("--set", opts->overrides, "Override a scene value: dotted.key=value (TOML syntax), repeatable");
  cmd->add_flag("--quiet", opts->quiet, "Print nothing on success (no progress either)");
  return cmd;
}

const RegisterCommand reg{[](CLI::App& app) {
  auto opts = std::make_shared<SimulateOptions>();
  add_simulate(app, opts)->callback([opts] { simulate(*opts); });
}};

}  // namespace

JsonWork declare_simulate(CLI::App& app) {
  auto opts = std::make_shared<SimulateOptions>();
  add_simulate(app, opts);
  return [opts] { return simulate(*opts); };
}
}  // namespace cordem::cli
