// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Registers the DEM collision test as the calibration's default forward model ("dem"). The rig geometry is
// solved once per condition and the approach (slide and flight, independent of the grain-grain COR) once per
// condition and repeat; every input COR restarts from that state, which equals a full run bit for bit
// (reuse=0 runs every simulation in full instead).
#include "calibrate/forward_model.hpp"
#include "calibrate/sha256.hpp"
#include "contact/options.hpp"
#include "core/error.hpp"
#include "io/template_csv.hpp"
#include "scene/collision_config.hpp"
#include "scene/collision_options.hpp"
#include "scene/collision_run.hpp"
#include "scene/rig_solver.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <future>
#include <map>
#include <mutex>
#include <sstream>

namespace cordem::cli {
namespace {

class DemModel {
 public:
  DemModel(scene::CollisionTestConfig base, bool reuse_approach)
      : base_(std::move(base)), reuse_approach_(reuse_approach) {}

  /// Applies "name=value;..." collision-test options (scene::collision_options()).
  static void apply_options(scene::CollisionTestConfig& config, const std::string& options, const std::string& source) {
    std::stringstream items(options);
    for (std::string item; std::getline(items, item, ';');) {
      if (item.empty()) continue;
      const auto eq = item.find('=');
      if (eq == std::string::npos) throw InputError(source, 0, item, "expected name=value");
      scene::set_collision_option(config, item.substr(0, eq), item.substr(eq + 1), source);
    }
  }

  calibrate::Evaluation evaluate(const calibrate::Condition& c, double input_cor, int repeat, std::uint64_t seed) {
    scene::CollisionTestConfig config = base_;
    config.impact_angle_deg = c.impact_angle_deg;
    config.impact_velocity = c.impact_velocity_m_s;
    // The request's own pose first: the rig search and the approach depend on it.
    apply_options(config, c.model_variant, "model variant");
    if (config.mode == scene::CollisionMode::rig) {
      config.rig = rig_for(config);
      config.rig_solved = true;
    }
    config.perturb = true;
    config.seed = seed;
    scene::CollisionTestResult r;
    if (reuse_approach_) {
      const scene::Approach& approach = approach_for(config, repeat);
      config.input_cor = input_cor;
      r = scene::run_collision(config, approach);
    } else {
      config.input_cor = input_cor;
      r = scene::run_collision_unsplit(config);
    }
    calibrate::Evaluation e;
    e.energetic = r.collision.cor.energetic;
    e.energetic_direct_work = r.collision.cor.energetic_direct_work;
    e.kinematic = r.collision.cor.kinematic;
    e.kinematic_centroid = r.collision.cor.kinematic_centroid;
    e.kinetic = r.collision.cor.kinetic;
    e.v1 = {r.post_v1.x(), r.post_v1.y(), r.post_v1.z()};
    e.w1 = {r.post_w1.x(), r.post_w1.y(), r.post_w1.z()};
    e.v2 = {r.post_v2.x(), r.post_v2.y(), r.post_v2.z()};
    e.w2 = {r.post_w2.x(), r.post_w2.y(), r.post_w2.z()};
    e.steps = static_cast<std::int64_t>(r.steps);
    e.pairs_max = r.max_pairs;
    e.damping_scale_k = r.damping_scale_k;
    e.lever_arm_1 = r.lever_arm[0];
    e.lever_arm_2 = r.lever_arm[1];
    for (const char* cor : calibrate::kEvaluationCors)
      if (const analysis::CorNote* note = r.collision.cor.note(cor))
        e.cor_note += fmt::format("{}{}: {}", e.cor_note.empty() ? "" : "; ", cor, note->code);
    return e;
  }

 private:
  // One computation per key even when several threads ask at once: the first caller runs it, others wait.
  template <class Key, class Value, class F>
  const Value& once(std::map<Key, std::shared_future<Value>>& cache, const Key& key, F compute) {
    std::shared_future<Value> future;
    {
      std::lock_guard lock(mutex_);
      auto it = cache.find(key);
      if (it == cache.end()) it = cache.emplace(key, std::async(std::launch::deferred, compute).share()).first;
      future = it->second;
    }
    return future.get();
  }

  scene::RigGeometry rig_for(const scene::CollisionTestConfig& config) {
    // The rig search runs grain 1 at its pose, so the pose options key it as they key the approaches.
    const auto key = std::make_tuple(config.impact_angle_deg, config.impact_velocity,
                                     scene::collision_options_identity(config));
    return once(rigs_, key, [config] { return scene::solve_rig(config); });
  }

  const scene::Approach& approach_for(const scene::CollisionTestConfig& config, int repeat) {
    const auto key = std::make_tuple(config.impact_angle_deg, config.impact_velocity, repeat, config.seed,
                                     scene::collision_options_identity(config));
    return once(approaches_, key, [config] { return scene::run_approach(config); });
  }

  scene::CollisionTestConfig base_;
  bool reuse_approach_ = true;
  std::mutex mutex_;
  std::map<std::tuple<double, double, std::string>, std::shared_future<scene::RigGeometry>> rigs_;
  std::map<std::tuple<double, double, int, std::uint64_t, std::string>, std::shared_future<scene::Approach>> approaches_;
};

calibrate::ForwardModelInfo make_dem_model(const calibrate::ModelContext& ctx) {
  scene::CollisionTestConfig base;
  if (ctx.grain_template_text.empty()) {
    base.grain = scene::default_grain();
  } else {
    base.grain = std::make_shared<const geometry::ClumpTemplate>(io::parse_clump_template_csv(
        ctx.grain_template_text, ctx.grain_template_path, "template " + calibrate::Sha256::hex(ctx.grain_template_text)));
  }
  io::ParameterRules rules;
  rules.smallest_sphere_radius = base.grain->min_radius();  // the grain's own smallest sphere sets the Rayleigh step
  base.materials = scene::read_collision_materials(ctx.parameters_text, ctx.parameters_path, rules);
  std::string mode = "direct";
  bool reuse = true;
  std::stringstream options(ctx.options);
  for (std::string item; std::getline(options, item, ',');) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    const std::string key = item.substr(0, eq), value = eq == std::string::npos ? "" : item.substr(eq + 1);
    const auto flag = [&] {
      if (value != "0" && value != "1") throw InputError("--model", 0, key, "expected 0 or 1, got '" + value + "'");
      return value == "1";
    };
    if (key == "mode" && (value == "rig" || value == "direct")) mode = value;
    else if (key == "b_mm") {
      double b_mm = 0;
      const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), b_mm);
      if (ec != std::errc() || end != value.data() + value.size() || !(b_mm > 0) || !std::isfinite(b_mm))
        throw InputError("--model", 0, key, "expected a positive number of millimetres, got '" + value + "'");
      base.rig.b = b_mm * 1e-3;
    }
    else if (key == "reuse") reuse = flag();
    else if (key == "fast_forward") base.fast_forward = flag();
    else if (key == "exact_free_flight") base.exact_free_flight = flag();
    else if (scene::is_collision_option(key)) scene::set_collision_option(base, key, value, "--model");
    else throw InputError("--model", 0, key, "unknown dem option (known: mode=rig|direct, b_mm=..., reuse=0|1, fast_forward=0|1, exact_free_flight=0|1 and the collision-test options of cordem collide: yaw, pitch, pose, scatter-position, ...)");
  }
  base.mode = mode == "rig" ? scene::CollisionMode::rig : scene::CollisionMode::direct;
  auto model = std::make_shared<DemModel>(base, reuse);
  calibrate::ForwardModelInfo info;
  info.evaluate = [model](const calibrate::Condition& c, double e, int repeat, std::uint64_t seed) {
    return model->evaluate(c, e, repeat, seed);
  };
  // Anything that changes results belongs in the identity (it keys the journal); reuse does not (tested bit-identical).
  // dem-4: w_Y from the camera axis followed frame by frame, and cor_note in every result (issue 14 items 5, 6).
  // dem-5: free flight in one exact step by default (ff=exact; ff=1 the per-step replay, ff=0 none), which changes
  // some results by round-off (docs/performance.md), so journals of dem-4 are not reused.
  const char* flight = !base.fast_forward ? "0" : base.exact_free_flight ? "exact" : "1";
  info.identity = fmt::format("dem-5;mode={};ff={};b={};grain={};dt={};sample={};post={};{}", mode, flight,
                              base.rig.b, base.grain->name, base.materials.time_step, base.materials.sample_interval,
                              base.post_window, scene::collision_options_identity(base));
  return info;
}

const calibrate::RegisterForwardModel reg{calibrate::kDemModelName, make_dem_model};

}  // namespace
}  // namespace cordem::cli
