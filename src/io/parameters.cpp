// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "io/parameters.hpp"

#include "core/error.hpp"
#include "core/suggest.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <vector>

namespace cordem::io {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Range {
  double low, high;
  bool low_open, high_open;
  const char* text;
  bool contains(double v) const {
    return (low_open ? v > low : v >= low) && (high_open ? v < high : v <= high);
  }
};
constexpr Range kPositive{0.0, kInf, true, true, "must be > 0"};
constexpr Range kNonNegative{0.0, kInf, false, true, "must be >= 0"};
constexpr Range kCor{0.0, 1.0, true, false, "must be in (0, 1]"};
constexpr Range kPoisson{-1.0, 0.5, true, true, "must be in (-1, 0.5)"};

long line_of(const toml::node& n) { return static_cast<long>(n.source().begin.line); }

// Every problem of the file, in the order found; thrown together at the end so one edit fixes them all.
class Problems {
 public:
  explicit Problems(std::string source) : source_(std::move(source)) {}
  void add(long line, std::string key, std::string message, bool unknown = false) {
    items_.push_back({line, std::move(key), std::move(message), unknown});
  }
  void throw_if_any() {
    if (items_.empty()) return;
    // A misspelt key also makes the right one missing: the misspelling leads.
    std::stable_partition(items_.begin(), items_.end(), [](const Item& i) { return i.unknown; });
    std::string message = items_.front().message;
    for (std::size_t i = 1; i < items_.size(); ++i)
      message += "\n" + std::string(InputError(source_, items_[i].line, items_[i].key, items_[i].message).what());
    throw InputError(source_, items_.front().line, items_.front().key, message);
  }

 private:
  struct Item {
    long line;
    std::string key, message;
    bool unknown;
  };
  std::string source_;
  std::vector<Item> items_;
};

// One table of the file: typed reads that record the keys they looked at, so the rest are unknown.
class Table {
 public:
  Table(const toml::table* table, std::string path, Problems& problems, long fallback_line)
      : table_(table), path_(std::move(path)), problems_(problems), fallback_line_(fallback_line) {}

  std::string key(const std::string& name) const { return path_.empty() ? name : path_ + "." + name; }
  long line() const { return table_ ? line_of(*table_) : fallback_line_; }

  std::optional<double> number(const std::string& name, const Range& range, bool required) {
    known_.insert(name);
    const toml::node* n = table_ ? table_->get(name) : nullptr;
    if (!n) {
      if (required) problems_.add(line(), key(name), "required value is missing");
      return std::nullopt;
    }
    const std::optional<double> v = n->is_boolean() ? std::nullopt : n->value<double>();
    if (!v) problems_.add(line_of(*n), key(name), "must be a number");
    else if (!std::isfinite(*v)) problems_.add(line_of(*n), key(name), fmt::format("value {} is not finite", *v));
    else if (!range.contains(*v)) problems_.add(line_of(*n), key(name), fmt::format("{}, got {}", range.text, *v));
    else return v;
    return std::nullopt;
  }

  const toml::node* node(const std::string& name) {
    known_.insert(name);
    return table_ ? table_->get(name) : nullptr;
  }

  /// Reports every key that was not read, naming the valid ones.
  void unknown_keys() const {
    if (!table_) return;
    for (auto&& [k, v] : *table_) {
      const std::string name(k.str());
      if (known_.contains(name)) continue;
      std::string valid;
      for (const auto& s : known_) valid += (valid.empty() ? "" : ", ") + s;
      const auto near = nearest_name(name, std::vector<std::string>(known_.begin(), known_.end()));
      const std::string suggestion = near ? fmt::format("did you mean '{}'? ", *near) : std::string();
      problems_.add(line_of(v), key(name), fmt::format("unknown key ({}valid here: {})", suggestion, valid), true);
    }
  }

 private:
  const toml::table* table_;
  std::string path_;
  Problems& problems_;
  long fallback_line_;
  std::set<std::string> known_;
};

// The sub-table `name` of `parent` (nullptr and a problem when it is not a table).
const toml::table* sub_table(const toml::table* parent, const std::string& parent_path, const std::string& name,
                             Problems& problems, bool required, long fallback_line) {
  const toml::node* n = parent ? parent->get(name) : nullptr;
  const std::string key = parent_path.empty() ? name : parent_path + "." + name;
  if (!n) {
    if (required) problems.add(fallback_line, key, "required table is missing");
    return nullptr;
  }
  if (!n->is_table()) {
    problems.add(line_of(*n), key, "must be a table");
    return nullptr;
  }
  return n->as_table();
}

std::string role_name(const toml::table* roles, const std::string& role, const char* fallback, Problems& problems) {
  const toml::node* n = roles ? roles->get(role) : nullptr;
  if (!n) return fallback;
  const auto s = n->value<std::string>();
  if (!s || s->empty() || s->find('.') != std::string::npos) {
    problems.add(line_of(*n), "roles." + role, "must be the name of a [materials.NAME] table");
    return fallback;
  }
  return *s;
}

body::Material read_material(const toml::table* materials, const std::string& name, Problems& problems) {
  body::Material m;
  m.name = name;
  if (!materials) return m;  // its absence is already reported
  const toml::table* t = sub_table(materials, "materials", name, problems, true, materials ? line_of(*materials) : 0);
  if (!t) return m;
  Table r(t, "materials." + name, problems, 0);
  m.density = r.number("density", kPositive, true).value_or(0.0);
  m.poisson_ratio = r.number("poisson_ratio", kPoisson, true).value_or(0.0);
  m.shear_modulus = r.number("shear_modulus", kPositive, true).value_or(0.0);
  r.unknown_keys();
  return m;
}

// interactions.<a>_<b> or interactions.<b>_<a>; both given is ambiguous.
const toml::table* interaction_table(const toml::table* interactions, const std::string& a, const std::string& b,
                                     Problems& problems, std::string& name_found, long fallback_line) {
  const std::string ab = a + "_" + b, ba = b + "_" + a;
  const bool has_ab = interactions && interactions->contains(ab);
  const bool has_ba = a != b && interactions && interactions->contains(ba);
  if (has_ab && has_ba) {
    problems.add(line_of(*interactions->get(ba)), "interactions." + ba,
                 fmt::format("the same pair as interactions.{}: give it once", ab));
  }
  name_found = has_ab || !has_ba ? ab : ba;
  if (!interactions) return nullptr;  // its absence is already reported
  return sub_table(interactions, "interactions", name_found, problems, true, fallback_line);
}

}  // namespace

Parameters read_parameters(std::string_view text, const std::string& source, const ParameterRules& rules) {
  toml::table doc;
  try {
    doc = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(source, static_cast<long>(e.source().begin.line), "", std::string(e.description()));
  }
  Problems problems(source);
  Parameters p;
  p.source = source;
  Table root(&doc, "", problems, 0);

  const toml::table* roles = sub_table(&doc, "", "roles", problems, false, 0);
  root.node("roles");
  const std::string grain = role_name(roles, "grain", kDefaultGrainMaterial, problems);
  const std::string plate = role_name(roles, "plate", kDefaultPlateMaterial, problems);
  if (roles) {
    Table r(roles, "roles", problems, 0);
    r.node("grain");
    r.node("plate");
    r.unknown_keys();
  }
  if (grain == plate)
    problems.add(roles ? line_of(*roles) : 0, "roles",
                 fmt::format("grain and plate are both '{}': they need two materials", grain));

  root.node("materials");
  const toml::table* materials = sub_table(&doc, "", "materials", problems, true, 0);
  p.grain = read_material(materials, grain, problems);
  p.plate = read_material(materials, plate, problems);
  if (materials)
    for (auto&& [k, v] : *materials) {
      const std::string name(k.str());
      if (name == grain || name == plate) continue;
      problems.add(line_of(v), "materials." + name,
                   fmt::format("not used: the roles are grain = '{}', plate = '{}' (name it in [roles])", grain, plate),
                   true);
    }

  root.node("interactions");
  const toml::table* interactions = sub_table(&doc, "", "interactions", problems, true, 0);
  const long interactions_line = interactions ? line_of(*interactions) : 0;
  std::string gg_name, gp_name;
  const toml::table* gg = interaction_table(interactions, grain, grain, problems, gg_name, interactions_line);
  const toml::table* gp = interaction_table(interactions, grain, plate, problems, gp_name, interactions_line);
  p.grain_grain_table = "interactions." + gg_name;
  p.grain_plate_table = "interactions." + gp_name;
  if (interactions)
    for (auto&& [k, v] : *interactions) {
      const std::string name(k.str());
      if (name == gg_name || name == gp_name || name == plate + "_" + grain) continue;
      problems.add(line_of(v), "interactions." + name,
                   fmt::format("unknown pair (valid: {} and {}: the grain with itself and with the plate)", gg_name,
                               gp_name),
                   true);
    }
  if (gg) {
    Table r(gg, p.grain_grain_table, problems, 0);
    if (const toml::node* n = gg->get("restitution")) {
      if (!rules.grain_restitution_allowed) {
        r.node("restitution");
        problems.add(line_of(*n), r.key("restitution"),
                     "is the calibrated quantity: the campaign sets it, remove it from the file");
      } else if (const auto v = r.number("restitution", kCor, false)) {
        p.grain_restitution = v;
        p.grain_restitution_line = line_of(*n);
      }
    }
    if (const toml::node* n = r.node("restitution_range")) {
      const toml::array* arr = n->as_array();
      bool ok = arr && arr->size() == 2;
      std::array<double, 2> range{};
      for (std::size_t i = 0; ok && i < 2; ++i) {
        const auto v = (*arr)[i].is_boolean() ? std::nullopt : (*arr)[i].value<double>();
        ok = v && kCor.contains(*v);
        if (ok) range[i] = *v;
      }
      if (!ok) problems.add(line_of(*n), r.key("restitution_range"), "must be an array of two numbers in (0, 1]");
      else p.grain_restitution_range = range;
    }
    p.grain_static_friction = r.number("static_friction", kNonNegative, true).value_or(0.0);
    p.grain_rolling_friction = r.number("rolling_friction", kNonNegative, false).value_or(0.0);
    r.unknown_keys();
  }
  if (gp) {
    Table r(gp, p.grain_plate_table, problems, 0);
    p.grain_plate.restitution = r.number("restitution", kCor, true).value_or(0.5);
    p.grain_plate.static_friction = r.number("static_friction", kNonNegative, true).value_or(0.0);
    p.grain_plate.rolling_friction = r.number("rolling_friction", kNonNegative, false).value_or(0.0);
    r.unknown_keys();
  }

  root.node("simulation");
  const toml::table* sim = sub_table(&doc, "", "simulation", problems, false, 0);
  Table s(sim, "simulation", problems, 0);
  auto& ps = p.simulation;
  // Required: the step sets every result, and a default fitted to one grain would be silently wrong for another.
  const auto time_step = s.number("time_step", kPositive, true);
  if (const auto r = s.number("smallest_sphere_radius", kPositive, false)) ps.smallest_sphere_radius = *r;
  ps.grid_cell_size = s.number("grid_cell_size", kPositive, false);
  ps.sample_interval_collision = s.number("sample_interval_collision", kPositive, false).value_or(ps.sample_interval_collision);
  ps.sample_interval_other = s.number("sample_interval_other", kPositive, false);
  ps.spheres_per_grain = s.number("spheres_per_grain", kPositive, false);
  ps.grain_weight = s.number("grain_weight", kPositive, false);
  s.unknown_keys();
  root.unknown_keys();

  // The Rayleigh step needs a valid grain material; without one its problem is already listed.
  if (p.grain.density > 0 && p.grain.shear_modulus > 0 && p.grain.poisson_ratio > -1 && p.grain.poisson_ratio < 0.5) {
    const double radius = rules.smallest_sphere_radius.value_or(ps.smallest_sphere_radius);
    const double rayleigh = body::rayleigh_time_step(radius, p.grain);
    ps.time_step = time_step.value_or(0.0);
    const long line = sim && sim->get("time_step") ? line_of(*sim->get("time_step")) : 0;
    if (time_step && *time_step > rayleigh)
      problems.add(line, "simulation.time_step",
                   fmt::format("{} s is above the Rayleigh time step {} s of the smallest sphere (r = {} m)", *time_step,
                               rayleigh, radius));
    // The paper uses 5 %; below 0.1 % one collision test takes billions of steps, a run that never ends.
    if (time_step && *time_step < 1e-3 * rayleigh)
      problems.add(line, "simulation.time_step",
                   fmt::format("{} s is below 0.1 % of the Rayleigh time step {} s: a collision test would not finish",
                               *time_step, rayleigh));
  }
  problems.throw_if_any();
  return p;
}

}  // namespace cordem::io
