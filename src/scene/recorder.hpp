// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Writes a run's time series (bodies.csv, contacts.csv), VTK frames, checkpoints and summary.json
// (docs/formats.md), sampling at a low rate and at a high rate inside a trigger window (METHOD.md §4).
#pragma once

#include "scene/frames.hpp"
#include "scene/scene.hpp"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cordem::scene {

// The export's three tables (docs/formats.md), written here for every folder cordem writes: Recorder's runs and
// the collision test's export (write_collision_export) give their rows to the same functions, so the two cannot
// drift apart.

/// One body's row of body_properties.csv.
struct BodyPropertiesRow {
  std::int64_t id = 0;
  std::string template_name, material;
  double mass = 0;
  Vec3 principal_moments = Vec3::Zero();
  double radius_bound = 0;  ///< bounding-sphere radius about the centre of mass
};
/// body_properties.csv, its header and one line per body.
std::string body_properties_csv(const std::vector<BodyPropertiesRow>& bodies);

/// One body at one instant: a row of bodies.csv.
struct BodyRow {
  std::int64_t id = 0;
  Vec3 position = Vec3::Zero();
  Quat orientation = Quat::Identity();
  Vec3 velocity = Vec3::Zero(), angular_velocity = Vec3::Zero();
  double translational_energy = 0, rotational_energy = 0;
};
inline constexpr std::string_view kBodiesHeader = "t,id,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,ke_trans,ke_rot";
/// One line of bodies.csv; time as io::format_double wrote it (once per sample, not per row).
std::string bodies_csv_line(const std::string& time, const BodyRow& row);

/// One element contact at one instant: a row of contacts.csv. body_b < 0 is a wall (-1 - wall index), and then
/// sphere_b is the wall element.
struct ContactRow {
  std::int64_t body_a = 0, body_b = 0;
  std::uint32_t sphere_a = 0, sphere_b = 0;
  Vec3 point = Vec3::Zero(), normal = Vec3::UnitZ();
  double overlap = 0, normal_elastic = 0, normal_damping = 0;
  Vec3 tangential = Vec3::Zero(), relative_velocity = Vec3::Zero();
};
inline constexpr std::string_view kContactsHeader =
    "t,body_a,body_b,sphere_a,sphere_b,cx,cy,cz,nx,ny,nz,overlap,fn_elastic,fn_damping,ftx,fty,ftz,vrx,vry,vrz";
/// One line of contacts.csv; time as for bodies_csv_line.
std::string contacts_csv_line(const std::string& time, const ContactRow& row);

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
  /// The budget when the recorder started (simulation.energy_budget): summary.json states the closure against it.
  std::optional<integrate::EnergyBudget> initial_energy_;
};

}  // namespace cordem::scene
