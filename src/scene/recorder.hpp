// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Writes a run's time series (bodies.csv, contacts.csv), VTK frames, checkpoints and summary.json
// (docs/formats.md), sampling at a low rate and at a high rate inside a trigger window (METHOD.md §4).
#pragma once

#include "scene/frames.hpp"
#include "scene/scene.hpp"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace cordem::scene {

/// Decides when samples are due: on the grid k * interval, with the high-rate grid while the window is open.
class SampleClock {
 public:
  SampleClock(const OutputConfig& config, const integrate::World& world);
  /// True when the state after the latest step should be recorded.
  bool due(const integrate::World& world);
  bool window_open() const { return window_open_; }
  /// Earliest time a sample can next be due (the proximity window opens only inside the fast-forward margin).
  double next_due_time() const;
  nlohmann::json state() const;
  void restore(const nlohmann::json& j);

 private:
  bool proximity(const integrate::World& world) const;
  OutputConfig config_;
  std::vector<std::size_t> watched_;
  double next_low_ = 0;
  double next_high_ = 0;
  bool window_open_ = false;
  double last_close_time_ = -1e300;
};

class Recorder {
 public:
  /// Creates DIR; writes body_properties.csv, shapes.csv and walls.csv at once; the time series go to temporary files until finish().
  Recorder(const Scene& scene, std::filesystem::path dir);
  ~Recorder();
  /// Call after every step (and once before the first step for the initial state).
  void after_step(const integrate::World& world);
  void record(const integrate::World& world);
  /// Earliest time at which after_step() would write anything: a fast-forward may run up to it, not past it.
  double next_event_time() const;
  /// Renames the time series into place and writes summary.json and the final checkpoint; wall_seconds and
  /// cpu_seconds time the stepping loop (summary.json wall_s, cpu_s). Returns the summary.
  nlohmann::json finish(const integrate::World& world, double wall_seconds, double cpu_seconds);
  std::size_t samples() const { return samples_; }

 private:
  void write_checkpoint(const integrate::World& world, const std::filesystem::path& path) const;
  const Scene& scene_;
  std::filesystem::path dir_;
  SampleClock clock_;
  struct OpenFile;
  std::unique_ptr<OpenFile> bodies_;
  std::unique_ptr<OpenFile> contacts_;
  std::size_t samples_ = 0;
  std::size_t contact_rows_ = 0;
  std::unique_ptr<VtkSeries> vtk_;
  double next_vtk_ = 0;
  std::size_t next_checkpoint_ = 0;
};

}  // namespace cordem::scene
