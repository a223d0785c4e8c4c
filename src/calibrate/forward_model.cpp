// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Registry of forward models: the synthetic ones are built in, the DEM one is registered by the engine.
#include "calibrate/forward_model.hpp"

#include "calibrate/synthetic_model.hpp"
#include "core/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

namespace cordem::calibrate {

namespace {

struct Registry {
  std::mutex mutex;
  std::map<std::string, ForwardModelFactory> factories;
  Registry() {
    for (const char* name : {"synthetic-identity", "synthetic-affine", "synthetic-quadratic", "synthetic-impact"}) {
      const std::string n = name;
      factories[n] = [n](const ModelContext& c) { return make_synthetic_model(n, c.options); };
    }
  }
};

// Function-local static: safe to use from other files' static initialisers (RegisterForwardModel).
Registry& registry() {
  static Registry r;
  return r;
}

}  // namespace

double evaluation_cor(const Evaluation& ev, std::string_view cor) {
  if (cor == "energetic") return ev.energetic;
  if (cor == "energetic_direct_work") return ev.energetic_direct_work;
  if (cor == "kinematic") return ev.kinematic;
  if (cor == "kinematic_centroid") return ev.kinematic_centroid;
  if (cor == "kinetic") return ev.kinetic;
  throw std::logic_error(fmt::format("evaluation_cor: no COR field '{}'", cor));
}

std::string cor_note_code(const Evaluation& ev, std::string_view cor) {
  const std::string_view note = ev.cor_note;
  for (std::size_t pos = 0; pos < note.size();) {
    const std::size_t end = std::min(note.find("; ", pos), note.size());
    const std::string_view item = note.substr(pos, end - pos);
    const std::size_t colon = item.find(": ");
    if (colon != std::string_view::npos && item.substr(0, colon) == cor) return std::string(item.substr(colon + 2));
    pos = end + 2;
  }
  return {};
}

void complete_cor_note(Evaluation& ev) {
  for (const char* cor : kEvaluationCors)
    if (std::isnan(evaluation_cor(ev, cor)) && cor_note_code(ev, cor).empty())
      ev.cor_note += fmt::format("{}{}: no_reason_given", ev.cor_note.empty() ? "" : "; ", cor);
}

void register_forward_model(const std::string& name, ForwardModelFactory factory) {
  auto& r = registry();
  const std::lock_guard lock(r.mutex);
  r.factories[name] = std::move(factory);
}

void set_default_forward_model_factory(ForwardModelFactory factory) {
  register_forward_model(kDemModelName, std::move(factory));
}

std::vector<std::string> forward_model_names() {
  auto& r = registry();
  const std::lock_guard lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& [name, factory] : r.factories) names.push_back(name);
  return names;
}

bool has_forward_model(const std::string& name) {
  auto& r = registry();
  const std::lock_guard lock(r.mutex);
  return r.factories.count(name) != 0;
}

ForwardModelInfo make_forward_model(const std::string& spec, ModelContext context) {
  const auto colon = spec.find(':');
  const std::string name = spec.substr(0, colon);
  context.options = colon == std::string::npos ? std::string() : spec.substr(colon + 1);
  ForwardModelFactory factory;
  {
    auto& r = registry();
    const std::lock_guard lock(r.mutex);
    if (auto it = r.factories.find(name); it != r.factories.end()) factory = it->second;
  }
  if (!factory) {
    if (name == kDemModelName)
      throw std::runtime_error(
          "the DEM forward model (the collision test) is not available in this build of cordem, so "
          "`cordem calibrate` cannot simulate; the synthetic models (--model synthetic-...) exist only "
          "to test the calibration machinery and calibrate nothing");
    std::string known;
    for (const auto& n : forward_model_names()) known += (known.empty() ? "" : ", ") + n;
    throw InputError("--model", 0, "", fmt::format("unknown forward model '{}' (known: {})", name, known));
  }
  ForwardModelInfo info = factory(context);
  if (!info.evaluate) throw std::runtime_error(fmt::format("forward model '{}' returned no function", name));
  return info;
}

}  // namespace cordem::calibrate
