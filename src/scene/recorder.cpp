// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "scene/recorder.hpp"

#include "core/atomic_file.hpp"
#include "core/version.hpp"
#include "io/checkpoint.hpp"
#include "io/csv.hpp"
#include "io/vtk.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace cordem::scene {

namespace {

using io::format_double;

// Next multiple of interval strictly after t (with a tolerance of a tiny fraction of the interval).
double next_grid_time(double t, double interval) {
  return (std::floor(t / interval + 1e-9) + 1.0) * interval;
}

}  // namespace

std::string body_properties_csv(const std::vector<BodyPropertiesRow>& bodies) {
  std::string out = "id,template,material,mass,i1,i2,i3,radius_bound\n";
  for (const BodyPropertiesRow& b : bodies)
    out += io::csv_line({std::to_string(b.id), b.template_name, b.material, format_double(b.mass),
                         format_double(b.principal_moments.x()), format_double(b.principal_moments.y()),
                         format_double(b.principal_moments.z()), format_double(b.radius_bound)});
  return out;
}

std::string bodies_csv_line(const std::string& t, const BodyRow& r) {
  const Vec3& x = r.position;
  const Quat& q = r.orientation;
  const Vec3& v = r.velocity;
  const Vec3& w = r.angular_velocity;
  return io::csv_line({t, std::to_string(r.id), format_double(x.x()), format_double(x.y()), format_double(x.z()),
                       format_double(q.w()), format_double(q.x()), format_double(q.y()), format_double(q.z()),
                       format_double(v.x()), format_double(v.y()), format_double(v.z()), format_double(w.x()),
                       format_double(w.y()), format_double(w.z()), format_double(r.translational_energy),
                       format_double(r.rotational_energy)});
}

std::string contacts_csv_line(const std::string& t, const ContactRow& r) {
  return io::csv_line({t, std::to_string(r.body_a), std::to_string(r.body_b), std::to_string(r.sphere_a),
                       std::to_string(r.sphere_b), format_double(r.point.x()), format_double(r.point.y()),
                       format_double(r.point.z()), format_double(r.normal.x()), format_double(r.normal.y()),
                       format_double(r.normal.z()), format_double(r.overlap), format_double(r.normal_elastic),
                       format_double(r.normal_damping), format_double(r.tangential.x()), format_double(r.tangential.y()),
                       format_double(r.tangential.z()), format_double(r.relative_velocity.x()),
                       format_double(r.relative_velocity.y()), format_double(r.relative_velocity.z())});
}

SampleClock::SampleClock(const OutputConfig& config, const integrate::World& world) : config_(config) {
  const auto& b = world.bodies();
  for (std::size_t i = 0; i < b.size(); ++i) {
    const bool listed = config_.trigger_bodies.empty() ||
                        std::find(config_.trigger_bodies.begin(), config_.trigger_bodies.end(), b.user_id[i]) !=
                            config_.trigger_bodies.end();
    if (listed && !b.fixed[i]) watched_.push_back(i);
  }
  // A proximity trigger over thousands of bodies would cost O(N^2) per step: it needs an explicit list there.
  if (config_.trigger == SampleTrigger::proximity && config_.trigger_bodies.empty() && watched_.size() > 64)
    watched_.clear();
  next_low_ = world.time();
  next_high_ = world.time();
}

bool SampleClock::proximity(const integrate::World& world) const {
  const auto& b = world.bodies();
  for (std::size_t x = 0; x < watched_.size(); ++x)
    for (std::size_t y = x + 1; y < watched_.size(); ++y) {
      const std::size_t i = watched_[x], j = watched_[y];
      const double reach = world.shapes()[b.shape[i]].bounding_radius + world.shapes()[b.shape[j]].bounding_radius +
                           config_.trigger_margin;
      if ((b.position[i] - b.position[j]).squaredNorm() < reach * reach) return true;
    }
  return false;
}

bool SampleClock::due(const integrate::World& world) {
  const double t = world.time();
  const double eps = 1e-9 * config_.high_rate_interval;
  switch (config_.trigger) {
    case SampleTrigger::always: window_open_ = true; break;
    case SampleTrigger::never: window_open_ = false; break;
    case SampleTrigger::proximity:
      if (proximity(world)) {
        window_open_ = true;
        last_close_time_ = t;
      } else {
        window_open_ = t - last_close_time_ <= config_.trigger_after;
      }
      break;
  }
  const bool low_due = t + eps >= next_low_;
  const bool high_due = window_open_ && t + eps >= next_high_;
  if (low_due) next_low_ = next_grid_time(t, config_.interval);
  // While the window is closed the high-rate grid waits at "now", so the first step inside it is sampled.
  if (high_due || !window_open_) next_high_ = window_open_ ? next_grid_time(t, config_.high_rate_interval) : t;
  return low_due || high_due;
}

double SampleClock::next_due_time() const {
  const bool dense = config_.trigger == SampleTrigger::always || (config_.trigger == SampleTrigger::proximity && window_open_);
  return dense ? std::min(next_low_, next_high_) : next_low_;
}

nlohmann::json SampleClock::state() const {
  return {{"next_low", next_low_}, {"next_high", next_high_}, {"window_open", window_open_}, {"last_close", last_close_time_}};
}

void SampleClock::restore(const nlohmann::json& j) {
  next_low_ = j.at("next_low").get<double>();
  next_high_ = j.at("next_high").get<double>();
  window_open_ = j.at("window_open").get<bool>();
  last_close_time_ = j.at("last_close").get<double>();
}

struct Recorder::OpenFile {
  std::filesystem::path final_path;
  std::filesystem::path temp_path;
  std::ofstream out;
  OpenFile(const std::filesystem::path& path, std::string_view header)
      : final_path(path), temp_path(temporary_path_for(path)) {
    prepare_output_folder(path.has_parent_path() ? path.parent_path() : std::filesystem::path("."));
    out.open(temp_path, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(fmt::format("{}: cannot create", temp_path.string()));
    out << header << '\n';
  }
  void close_and_rename() {
    out.flush();
    out.close();
    if (!out) throw std::runtime_error(fmt::format("{}: write failed", temp_path.string()));
    std::filesystem::rename(temp_path, final_path);
  }
};

Recorder::Recorder(const Scene& scene, std::filesystem::path dir)
    : scene_(scene), dir_(std::move(dir)), clock_(scene.output, *scene.world) {
  std::filesystem::create_directories(dir_);
  const integrate::World& world = *scene.world;
  if (world.config().track_energy) initial_energy_ = world.energy_budget();
  const auto& b = world.bodies();
  std::vector<BodyPropertiesRow> props;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const auto& shape = world.shapes()[b.shape[i]];
    props.push_back({b.user_id[i], shape.name, world.materials()[b.material[i]].name, b.mass[i],
                     b.principal_inertia[i], shape.bounding_radius});
  }
  write_file_atomic(dir_ / "body_properties.csv", body_properties_csv(props));
  const ViewRegion region = view_region(world);
  std::vector<const geometry::ClumpTemplate*> shapes;
  for (const auto& shape : world.shapes()) shapes.push_back(&shape);
  write_scene_geometry(dir_, shapes, world.walls(), region);
  if (scene.output.vtk) vtk_ = std::make_unique<VtkSeries>(dir_, world.walls(), region);
  if (scene.output.bodies)
    bodies_ = std::make_unique<OpenFile>(dir_ / "bodies.csv", kBodiesHeader);
  if (scene.output.contacts)
    contacts_ = std::make_unique<OpenFile>(dir_ / "contacts.csv", kContactsHeader);
  next_vtk_ = world.time();
  if (!scene.initial_sampling.is_null()) clock_.restore(scene.initial_sampling);
  while (next_checkpoint_ < scene.output.checkpoint_times.size() &&
         scene.output.checkpoint_times[next_checkpoint_] < world.time())
    ++next_checkpoint_;
}

Recorder::~Recorder() {
  // An unfinished run leaves only temporaries, never a truncated file under a final name.
  if (bodies_ && bodies_->out.is_open()) bodies_->out.close();
  if (contacts_ && contacts_->out.is_open()) contacts_->out.close();
}

void Recorder::record(const integrate::World& world) {
  ++samples_;
  const std::string t = format_double(world.time());
  const auto& b = world.bodies();
  if (bodies_) {
    std::string rows;
    for (std::size_t i = 0; i < b.size(); ++i)
      rows += bodies_csv_line(t, {b.user_id[i], b.position[i], b.orientation[i], b.velocity[i], b.angular_velocity[i],
                                  b.translational_energy(i), b.rotational_energy(i)});
    bodies_->out << rows;
  }
  if (contacts_) {
    std::string rows;
    for (const auto& c : world.contacts()) {
      const std::uint32_t ba = world.sphere_body(c.sphere_a);
      const std::int64_t body_b = c.is_wall() ? -1 - static_cast<std::int64_t>(c.wall)
                                              : b.user_id[world.sphere_body(c.sphere_b)];
      const std::uint32_t sphere_b = c.is_wall() ? c.sphere_b : world.sphere_local(c.sphere_b);
      rows += contacts_csv_line(t, {b.user_id[ba], body_b, world.sphere_local(c.sphere_a), sphere_b, c.point, c.normal,
                                    c.overlap, c.normal_elastic, c.normal_damping, c.tangential,
                                    c.relative_velocity});
      ++contact_rows_;
    }
    contacts_->out << rows;
  }
}

void Recorder::after_step(const integrate::World& world) {
  if (clock_.due(world)) record(world);
  const double eps = 1e-9 * world.config().time_step;
  if (vtk_ && world.time() + eps >= next_vtk_) {
    vtk_->write(world_frame(world));
    next_vtk_ = next_grid_time(world.time(), scene_.output.vtk_interval);
  }
  while (next_checkpoint_ < scene_.output.checkpoint_times.size() &&
         world.time() + 0.5 * world.config().time_step >= scene_.output.checkpoint_times[next_checkpoint_]) {
    write_checkpoint(world, dir_ / fmt::format("checkpoint_{}.json", format_double(scene_.output.checkpoint_times[next_checkpoint_])));
    ++next_checkpoint_;
  }
}

double Recorder::next_event_time() const {
  double t = clock_.next_due_time();
  if (scene_.output.vtk) t = std::min(t, next_vtk_);
  if (next_checkpoint_ < scene_.output.checkpoint_times.size())
    t = std::min(t, scene_.output.checkpoint_times[next_checkpoint_]);
  return t;
}

void Recorder::write_checkpoint(const integrate::World& world, const std::filesystem::path& path) const {
  nlohmann::json j = io::checkpoint_json(world.checkpoint());
  j["sampling"] = clock_.state();
  write_file_atomic(path, j.dump());
}

nlohmann::json Recorder::finish(const integrate::World& world, double wall_seconds, double cpu_seconds) {
  if (bodies_) bodies_->close_and_rename();
  if (contacts_) contacts_->close_and_rename();
  if (vtk_) vtk_->finish();
  if (scene_.output.final_checkpoint) write_checkpoint(world, dir_ / "checkpoint.json");
  nlohmann::json summary = {
      {"cordem_version", kVersion},
      {"scene", scene_.source.string()},
      {"settings", scene_.settings},
      {"end_time", world.time()},
      {"steps", world.steps()},
      {"steps_taken", world.steps_taken()},
      {"samples", samples_},
      {"contact_rows", contact_rows_},
      {"state_hash", fmt::format("{:016x}", world.state_hash())},
      {"wall_s", wall_seconds},
      {"cpu_s", cpu_seconds},
      {"time_series", nlohmann::json::array()},
  };
  if (initial_energy_) {
    // Every term of the budget (docs/energy.md); total() stays at its initial value to round-off, and closure says
    // by how much it moved, relative to the initial kinetic energy.
    const integrate::EnergyBudget e = world.energy_budget();
    const contact::EnergyAccount& c = e.contacts;
    const double scale = std::max(initial_energy_->kinetic, std::abs(initial_energy_->total()));
    summary["energy_budget"] = {
        {"kinetic", e.kinetic},
        {"potential", e.potential},
        {"verlet_half_kick", e.verlet},
        {"elastic_normal", c.normal_elastic},
        {"elastic_tangential", c.tangential_elastic},
        {"dissipated_normal_damping", c.normal_damping},
        {"dissipated_tangential_damping", c.tangential_damping},
        {"dissipated_sliding", c.sliding},
        {"dissipated_rolling", c.rolling},
        {"residual_normal", c.normal_residual},
        {"residual_tangential", c.tangential_residual},
        {"rotation_integrator", e.rotation_integrator},
        {"total", e.total()},
        {"initial_total", initial_energy_->total()},
        {"initial_kinetic", initial_energy_->kinetic},
        {"closure", scale > 0 ? std::abs(e.total() - initial_energy_->total()) / scale : 0.0},
    };
  }
  // Which series this run wrote: a folder may hold another run's, from a scene that recorded more.
  if (bodies_) summary["time_series"].push_back("bodies.csv");
  if (contacts_) summary["time_series"].push_back("contacts.csv");
  write_file_atomic(dir_ / "summary.json", summary.dump(2) + "\n");
  return summary;
}

}  // namespace cordem::scene
