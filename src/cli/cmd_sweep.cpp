// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// `cordem sweep SPEC.toml`: the collision test or a scene over a grid or list of parameter points,
// with repeats, in one process or under mpirun; one results table (docs/sweep.md).
#include "calibrate/forward_model.hpp"
#include "calibrate/campaign.hpp"
#include "calibrate/inputs.hpp"
#include "calibrate/journal.hpp"
#include "calibrate/mpi_farm.hpp"
#include "core/progress.hpp"
#include "calibrate/scheduler.hpp"
#include "calibrate/sha256.hpp"
#include "cli/command_registry.hpp"
#include "contact/options.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/version.hpp"
#include "io/csv.hpp"
#include "io/parameters.hpp"
#include "scene/collision_options.hpp"
#include "scene/scene.hpp"
#include "scene/toml_reader.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <spawn.h>
#include <sstream>
#include <sys/wait.h>
#include <thread>

extern char** environ;

namespace cordem::cli {
namespace {

namespace fs = std::filesystem;
using calibrate::Evaluation;

enum class Target { collide, scene };

// The collision test's parameters a sweep may set (cordem collide's options that the
// calibration's DEM model takes); `numeric` ones are numbers, the others strings.
struct CollideParameter {
  const char* name;
  bool numeric;
};
constexpr CollideParameter kCollideParameters[] = {
    {"angle", true}, {"velocity", true}, {"cor", true}, {"mode", false}, {"b_mm", true}};

// Collision-test columns: the forward model's Evaluation, in journal order.
const std::vector<std::string>& collide_columns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> out;
    std::istringstream lines(calibrate::format_evaluation(Evaluation{}));
    for (std::string line; std::getline(lines, line);) out.push_back(line.substr(0, line.find('=')));
    return out;
  }();
  return columns;
}

struct SweepSpec {
  fs::path file;
  std::string text;
  Target target = Target::collide;
  int repeats = 1;
  std::uint64_t seed = 1;
  std::string out = "results/sweep";
  std::map<std::string, std::string> fixed;  // collide: values not swept (as written)
  calibrate::InputFile parameters;           // collide: materials (the paper's by default)
  calibrate::InputFile grain_template;       // collide: the grain (empty path: the default wedge grain)
  fs::path scene;                            // scene: the scene file
  std::vector<std::string> collect;          // scene: dotted paths into summary.json
  std::string seed_key;                      // scene: the key each repeat's seed is set to
  std::vector<std::string> names;            // swept parameters, in file order
  std::vector<std::vector<std::string>> points;  // per point, one value (TOML text) per name
  std::vector<std::string> columns() const { return target == Target::collide ? collide_columns() : collect; }
};

std::string value_text(const toml::node& n) {
  if (auto s = n.value<std::string>()) return *s;
  if (auto i = n.value_exact<std::int64_t>()) return std::to_string(*i);
  if (auto d = n.value<double>()) return io::format_double(*d);
  if (auto b = n.value<bool>()) return *b ? "true" : "false";
  std::ostringstream ss;
  ss << toml::toml_formatter(n);
  return ss.str();
}

// A value as a --set override wants it: TOML syntax (strings quoted).
std::string toml_text(const toml::node& n) {
  if (n.is_string()) return fmt::format("\"{}\"", *n.value<std::string>());
  return value_text(n);
}

long line_of(const toml::node& n) { return static_cast<long>(n.source().begin.line); }

// The values of one grid axis: a list, or {from, to, steps} with both ends included.
std::vector<const toml::node*> axis_nodes(const toml::node& n, const std::string& key, const fs::path& file,
                                          std::vector<std::unique_ptr<toml::node>>& owned) {
  std::vector<const toml::node*> out;
  if (const auto* list = n.as_array()) {
    for (const auto& v : *list) out.push_back(&v);
  } else if (const auto* range = n.as_table()) {
    const scene::TomlReader r(*range, "grid." + key, file.string());
    const double from = r.number("from"), to = r.number("to");
    const std::int64_t steps = r.integer("steps", 0);
    r.reject_unknown_keys();
    if (steps < 2) r.fail("steps", "a range needs at least 2 steps (both ends are included)");
    for (std::int64_t i = 0; i < steps; ++i) {
      // The last value is `to` exactly, not from + (steps - 1) * width rounded.
      const double v = i == steps - 1 ? to : from + (to - from) * static_cast<double>(i) / static_cast<double>(steps - 1);
      owned.push_back(std::make_unique<toml::value<double>>(v));
      out.push_back(owned.back().get());
    }
  } else {
    throw InputError(file.string(), line_of(n), "grid." + key, "expected a list of values or {from, to, steps}");
  }
  if (out.empty()) throw InputError(file.string(), line_of(n), "grid." + key, "no values");
  return out;
}

// Keys of a table in the order they appear in the file (toml++ keeps them sorted).
std::vector<std::pair<std::string, const toml::node*>> in_file_order(const toml::table& t) {
  std::vector<std::pair<std::string, const toml::node*>> out;
  for (const auto& [k, v] : t) out.emplace_back(std::string(k.str()), &v);
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    const auto& sa = a.second->source().begin;
    const auto& sb = b.second->source().begin;
    return std::pair(sa.line, sa.column) < std::pair(sb.line, sb.column);
  });
  return out;
}

void check_collide_value(const SweepSpec& s, const std::string& name, const toml::node& n, const std::string& key) {
  const auto it = std::find_if(std::begin(kCollideParameters), std::end(kCollideParameters),
                               [&](const CollideParameter& p) { return name == p.name; });
  const std::string file = s.file.string();
  if (it == std::end(kCollideParameters)) {
    // The pose, scatter, camera and damping options of cordem collide, checked by the same table.
    if (scene::is_collision_option(name)) {
      scene::CollisionTestConfig probe;
      try {
        scene::set_collision_option(probe, name, value_text(n), file, line_of(n));
      } catch (const InputError& e) {
        throw InputError(file, line_of(n), key, e.message());  // the sweep file's key (grid.NAME), not collide's
      }
      return;
    }
    throw InputError(file, line_of(n), key,
                     "not a collision-test parameter (known: angle, velocity, cor, mode, b_mm and cordem collide's "
                     "pose options: yaw, pitch, pose, damping, camera-centre, ...)");
  }
  if (it->numeric) {
    const auto v = n.value<double>();
    if (!v || !std::isfinite(*v)) throw InputError(file, line_of(n), key, "expected a finite number");
    const bool ok = name == "angle" ? (*v > 0 && *v < 90) : name == "cor" ? (*v > 0 && *v <= 1) : *v > 0;
    if (!ok)
      throw InputError(file, line_of(n), key,
                       name == "angle" ? fmt::format("{} is outside (0, 90) degrees", *v)
                       : name == "cor" ? fmt::format("{} is outside (0, 1]", *v)
                                       : fmt::format("{} must be positive", *v));
  } else {
    const auto v = n.value<std::string>();
    if (!v || (*v != "rig" && *v != "direct")) throw InputError(file, line_of(n), key, "must be \"rig\" or \"direct\"");
  }
}

SweepSpec parse_spec(const fs::path& file, const std::string& text) {
  SweepSpec s;
  s.file = file;
  s.text = text;
  toml::table doc;
  try {
    doc = toml::parse(text, file.string());
  } catch (const toml::parse_error& e) {
    throw InputError(file.string(), static_cast<long>(e.source().begin.line), "", std::string(e.description()));
  }
  const scene::TomlReader root(doc, "", file.string());
  const toml::table* sweep = root.table("sweep");
  if (!sweep) throw InputError(file.string(), 0, "sweep", "missing [sweep] table");
  const scene::TomlReader sr(*sweep, "sweep", file.string());
  const std::string target = sr.string("target");
  if (target != "collide" && target != "scene") sr.fail("target", "must be \"collide\" or \"scene\"");
  s.target = target == "collide" ? Target::collide : Target::scene;
  const std::int64_t repeats = sr.integer("repeats", 1);
  if (repeats < 1 || repeats > 100000) sr.fail("repeats", "must be in 1 .. 100000");
  s.repeats = static_cast<int>(repeats);
  const std::int64_t seed = sr.integer("seed", 1);
  if (seed < 0) sr.fail("seed", "must be non-negative");
  s.seed = static_cast<std::uint64_t>(seed);
  s.out = sr.string("out", s.out);
  sr.reject_unknown_keys();

  const toml::table* grid = root.table("grid");
  const toml::array* points = root.array("points");
  if (!!grid == !!points) throw InputError(file.string(), 0, "grid", "give exactly one of [grid] and [[points]]");

  const fs::path base = file.parent_path();
  std::set<std::string> swept;
  if (grid) {
    std::vector<std::unique_ptr<toml::node>> owned;
    std::vector<std::vector<const toml::node*>> axes;
    for (const auto& [key, node] : in_file_order(*grid)) {
      s.names.push_back(key);
      axes.push_back(axis_nodes(*node, key, file, owned));
    }
    if (s.names.empty()) throw InputError(file.string(), line_of(*grid), "grid", "no parameters to vary");
    // Cartesian product, the first axis varying slowest.
    std::vector<std::size_t> index(axes.size(), 0);
    for (;;) {
      std::vector<std::string> point;
      for (std::size_t a = 0; a < axes.size(); ++a) {
        const toml::node& n = *axes[a][index[a]];
        if (s.target == Target::collide) check_collide_value(s, s.names[a], n, "grid." + s.names[a]);
        point.push_back(s.target == Target::collide ? value_text(n) : toml_text(n));
      }
      s.points.push_back(std::move(point));
      std::size_t a = axes.size();
      while (a > 0 && ++index[a - 1] == axes[a - 1].size()) index[--a] = 0;
      if (a == 0) break;
    }
  } else {
    for (std::size_t i = 0; i < points->size(); ++i) {
      const toml::table* t = (*points)[i].as_table();
      const std::string key = fmt::format("points[{}]", i);
      if (!t) throw InputError(file.string(), line_of((*points)[i]), key, "expected a table");
      const auto entries = in_file_order(*t);
      std::vector<std::string> names;
      for (const auto& e : entries) names.push_back(e.first);
      if (i == 0) s.names = names;
      auto sorted_names = names, sorted_first = s.names;
      std::sort(sorted_names.begin(), sorted_names.end());
      std::sort(sorted_first.begin(), sorted_first.end());
      if (sorted_names != sorted_first)
        throw InputError(file.string(), line_of(*t), key,
                         fmt::format("sets {} but the first point sets {}", fmt::join(names, ", "),
                                     fmt::join(s.names, ", ")));
      std::vector<std::string> point;
      for (const auto& name : s.names) {
        const toml::node& n = *t->get(name);
        if (s.target == Target::collide) check_collide_value(s, name, n, key + "." + name);
        point.push_back(s.target == Target::collide ? value_text(n) : toml_text(n));
      }
      s.points.push_back(std::move(point));
    }
    if (s.points.empty() || s.names.empty()) throw InputError(file.string(), 0, "points", "no points");
  }
  swept.insert(s.names.begin(), s.names.end());

  if (s.target == Target::collide) {
    if (root.table("scene")) root.fail("scene", "a collide sweep takes [collide], not [scene]");
    const toml::table* fixed = root.table("collide");
    if (fixed) {
      std::optional<std::string> params;
      for (const auto& [key, node] : in_file_order(*fixed)) {
        const std::string full = "collide." + key;
        if (key == "params") {
          if (!node->is_string()) throw InputError(file.string(), line_of(*node), full, "expected a file name");
          params = *node->value<std::string>();
          continue;
        }
        if (key == "template") {
          if (!node->is_string()) throw InputError(file.string(), line_of(*node), full, "expected a file name");
          s.grain_template = calibrate::read_grain_template_file((base / *node->value<std::string>()).string());
          continue;
        }
        if (swept.contains(key))
          throw InputError(file.string(), line_of(*node), full, "also swept; give it in one place only");
        check_collide_value(s, key, *node, full);
        s.fixed[key] = value_text(*node);
      }
      s.parameters = calibrate::read_parameters_file(params ? (base / *params).string() : std::string());
    } else {
      s.parameters = calibrate::read_parameters_file("");
    }
    // The grain-grain restitution of the parameters file is the default input COR; given twice it is ambiguous.
    const io::Parameters parameters = io::read_parameters(s.parameters.content, s.parameters.path);
    if (parameters.grain_restitution) {
      if (swept.contains("cor") || s.fixed.contains("cor"))
        throw InputError(s.parameters.path, parameters.grain_restitution_line, parameters.grain_grain_table + ".restitution",
                         "the sweep also gives cor: give the grain-grain input COR in one place only");
      s.fixed["cor"] = io::format_double(*parameters.grain_restitution);
    }
    for (const char* required : {"angle", "velocity", "cor"})
      if (!swept.contains(required) && !s.fixed.contains(required))
        throw InputError(file.string(), 0, fmt::format("collide.{}", required), "required: give it in [collide] or sweep it");
  } else {
    if (root.table("collide")) root.fail("collide", "a scene sweep takes [scene], not [collide]");
    const toml::table* st = root.table("scene");
    if (!st) throw InputError(file.string(), 0, "scene", "missing [scene] table");
    const scene::TomlReader r(*st, "scene", file.string());
    s.scene = base / r.string("file");
    s.seed_key = r.string("seed_key", "");
    if (const toml::array* collect = r.array("collect")) {
      for (const auto& c : *collect) {
        if (!c.is_string() || c.value<std::string>()->empty())
          throw InputError(file.string(), line_of(c), "scene.collect", "expected names of summary.json values");
        s.collect.push_back(*c.value<std::string>());
      }
    }
    r.reject_unknown_keys();
    if (s.collect.empty()) r.fail("collect", "name at least one summary.json value (e.g. \"end_time\")");
    if (s.repeats > 1 && s.seed_key.empty())
      sr.fail("repeats", "a scene is deterministic: repeats need scene.seed_key, the scene value each seed goes to");
  }
  root.reject_unknown_keys();
  return s;
}

std::uint64_t seed_of(const SweepSpec& s, int repeat) { return s.seed + static_cast<std::uint64_t>(repeat); }

// A point's value of a collide parameter, swept or fixed; nullopt when neither gives it.
std::optional<std::string> collide_value(const SweepSpec& s, std::size_t point, const std::string& name) {
  for (std::size_t i = 0; i < s.names.size(); ++i)
    if (s.names[i] == name) return s.points[point][i];
  if (auto it = s.fixed.find(name); it != s.fixed.end()) return it->second;
  return std::nullopt;
}

std::vector<std::string> scene_overrides(const SweepSpec& s, std::size_t point, int repeat) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < s.names.size(); ++i) out.push_back(s.names[i] + "=" + s.points[point][i]);
  if (!s.seed_key.empty()) out.push_back(fmt::format("{}={}", s.seed_key, seed_of(s, repeat)));
  return out;
}

std::string model_spec(const SweepSpec& s, std::size_t point) {
  std::string spec = fmt::format("dem:mode={},b_mm={}", collide_value(s, point, "mode").value_or("direct"),
                                 collide_value(s, point, "b_mm").value_or("130"));
  for (const auto& option : scene::collision_options())
    if (const auto v = collide_value(s, point, option.name)) spec += fmt::format(",{}={}", option.name, *v);
  return spec;
}

// Runs `cordem simulate` on one point in its own folder, as the command line would.
void run_simulate(const fs::path& scene, const std::vector<std::string>& overrides, const fs::path& out) {
  std::vector<std::string> args{"cordem", "simulate", scene.string(), "--out", out.string(), "--quiet"};
  for (const auto& o : overrides) args.insert(args.end(), {"--set", o});
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (const int err = posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv.data(), environ); err != 0)
    throw std::runtime_error(fmt::format("cannot start cordem simulate for {}: {}", out.string(), std::strerror(err)));
  int status = 0;
  pid_t waited = -1;
  do {
    waited = ::waitpid(pid, &status, 0);
  } while (waited < 0 && errno == EINTR);
  if (waited < 0)
    throw std::runtime_error(fmt::format("cordem simulate for {} (pid {}): waitpid failed: {}", out.string(), pid,
                                         std::strerror(errno)));
  if (WIFSIGNALED(status))
    throw std::runtime_error(fmt::format("cordem simulate for {} (pid {}) was killed by signal {} ({})", out.string(),
                                         pid, WTERMSIG(status), strsignal(WTERMSIG(status))));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(fmt::format("cordem simulate {} failed with exit status {} (see its message above)",
                                         scene.string(), WEXITSTATUS(status)));
}

// With SIGCHLD ignored (a disposition that survives exec, so a parent can hand it down) the kernel reaps
// the children itself and waitpid can only fail with ECHILD: the sweep could not tell a point that ran
// from one that crashed. Its children are its own to reap.
void reap_own_children() {
  struct sigaction current {};
  if (::sigaction(SIGCHLD, nullptr, &current) == 0 && current.sa_handler == SIG_IGN) {
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    ::sigaction(SIGCHLD, &dfl, nullptr);
  }
}

const nlohmann::json* find_path(const nlohmann::json& j, const std::string& dotted) {
  const nlohmann::json* at = &j;
  std::stringstream parts(dotted);
  for (std::string part; std::getline(parts, part, '.');) {
    if (at->is_object() && at->contains(part)) at = &(*at)[part];
    else if (at->is_array() && !part.empty() && part.find_first_not_of("0123456789") == std::string::npos &&
             std::stoul(part) < at->size())
      at = &(*at)[std::stoul(part)];
    else return nullptr;
  }
  return at;
}

// Result lines carry a "result." prefix so that no name can clash with the description's.
std::string prefixed(const std::string& result) {
  std::string out;
  std::istringstream lines(result);
  for (std::string line; std::getline(lines, line);) out += "result." + line + "\n";
  return out;
}

// Every rank builds this from the same spec: payload "point=<i>\nrepeat=<r>\n" -> result lines.
calibrate::TaskEvaluator sweep_evaluator(std::shared_ptr<const SweepSpec> spec, fs::path out_dir) {
  auto models = std::make_shared<std::map<std::string, calibrate::ForwardModelInfo>>();
  auto mutex = std::make_shared<std::mutex>();
  return [spec, out_dir, models, mutex](const std::string& payload) {
    std::size_t point = 0;
    int repeat = 0;
    if (std::sscanf(payload.c_str(), "point=%zu\nrepeat=%d\n", &point, &repeat) != 2 || point >= spec->points.size())
      throw std::runtime_error("malformed sweep task");
    const SweepSpec& s = *spec;
    if (s.target == Target::collide) {
      calibrate::ForwardModel model;
      {
        // One model per (mode, b and the collide options): it caches the rig solve and each repeat's approach.
        const std::lock_guard lock(*mutex);
        const std::string name = model_spec(s, point);
        auto it = models->find(name);
        if (it == models->end()) {
          calibrate::ModelContext context;
          context.parameters_path = s.parameters.path;
          context.parameters_text = s.parameters.content;
          context.grain_template_path = s.grain_template.path;
          context.grain_template_text = s.grain_template.content;
          it = models->emplace(name, calibrate::make_forward_model(name, context)).first;
        }
        model = it->second.evaluate;
      }
      calibrate::Condition c;
      c.impact_angle_deg = std::stod(*collide_value(s, point, "angle"));
      c.impact_velocity_m_s = std::stod(*collide_value(s, point, "velocity"));
      const double cor = std::stod(*collide_value(s, point, "cor"));
      c.kinematic_cor_mean = cor;  // not used by the model
      // The campaign's repeat seeds (as `cordem collide --seed S` uses them), so a sweep row reruns with collide.
      return prefixed(calibrate::format_evaluation(model(c, cor, repeat, calibrate::repeat_seed(s.seed, c, repeat))));
    }
    const fs::path run_dir = out_dir / "runs" / fmt::format("point{}_repeat{}", point, repeat);
    run_simulate(s.scene, scene_overrides(s, point, repeat), run_dir);
    std::ifstream in(run_dir / "summary.json");
    const auto summary = nlohmann::json::parse(in);
    std::string result;
    for (const auto& name : s.collect) {
      const nlohmann::json* v = find_path(summary, name);
      if (!v || !(v->is_number() || v->is_boolean()))
        throw std::runtime_error(fmt::format("summary.json of {} has no number {}", run_dir.string(), name));
      result += fmt::format("{}={}\n", name, io::format_double(v->is_boolean() ? (v->get<bool>() ? 1.0 : 0.0)
                                                                                  : v->get<double>()));
    }
    return prefixed(result);
  };
}

// The values of `names` from a journal entry's lines (description lines are skipped by name). collide: the names
// are the forward model's Evaluation fields, some of which older entries lack.
std::optional<std::vector<std::string>> result_fields(const std::string& text, const std::vector<std::string>& names,
                                                      bool collide) {
  std::map<std::string, std::string> kv;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);)
    if (const auto eq = line.find('='); eq != std::string::npos) kv[line.substr(0, eq)] = line.substr(eq + 1);
  std::vector<std::string> out;
  for (const auto& n : names) {
    auto it = kv.find("result." + n);
    if (it == kv.end() && collide && calibrate::optional_evaluation_field(n)) {
      out.emplace_back();  // an entry recorded before the field existed: NaN, written empty like any NaN
      continue;
    }
    if (it == kv.end()) return std::nullopt;
    out.push_back(it->second == "nan" || it->second == "-nan" ? std::string() : it->second);
  }
  return out;
}

struct SweepArgs {
  std::string spec;
  std::string out;
  int jobs = 1;
  bool jobs_given = false;
  std::string progress = "auto";
  bool quiet = false;
};

std::string manifest(const SweepSpec& s) {
  std::string out = fmt::format("cordem_version={}\nspec_sha256={}\n", kVersion, calibrate::Sha256::hex(s.text));
  if (s.target == Target::collide) {
    out += fmt::format("parameters_sha256={}\n", s.parameters.sha256);
    if (!s.grain_template.path.empty()) out += fmt::format("grain_template_sha256={}\n", s.grain_template.sha256);
  } else {
    // The scene file itself; files it names (templates, meshes) are not hashed (docs/sweep.md).
    std::ifstream in(s.scene, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    out += fmt::format("scene_sha256={}\n", calibrate::Sha256::hex(text.str()));
  }
  return out;
}

void run_sweep(const SweepArgs& a) {
  using namespace cordem::calibrate;
  reap_own_children();
  const MpiSession session("sweep");
  const int jobs = a.jobs_given ? a.jobs : session.default_jobs();
  if (session.rank() > 0) {
    const auto setup = unpack_strings(session.broadcast(""));
    if (setup.empty() || setup[0] != "ok") return;
    try {
      auto spec = std::make_shared<const SweepSpec>(parse_spec(setup.at(1), setup.at(2)));
      serve_tasks(session, sweep_evaluator(spec, setup.at(3)), jobs);
    } catch (const std::exception& e) {
      fmt::print(stderr, "cordem sweep: rank {} on {}: {}\n", session.rank(), session.host(), e.what());
      session.abort(1);
    }
    return;
  }
  std::shared_ptr<const SweepSpec> spec;
  fs::path out;
  std::vector<std::string> columns;
  std::string journal_manifest;
  try {
    std::ifstream in(a.spec, std::ios::binary);
    if (!in) throw InputError(a.spec, 0, "", "cannot open file");
    std::stringstream text;
    text << in.rdbuf();
    spec = std::make_shared<const SweepSpec>(parse_spec(a.spec, text.str()));
    out = a.out.empty() ? fs::path(spec->out) : fs::path(a.out);
    columns = spec->columns();
    journal_manifest = manifest(*spec);
    // Every scene point loads before anything runs: a bad value stops the sweep with its key.
    if (spec->target == Target::scene)
      for (std::size_t p = 0; p < spec->points.size(); ++p) scene::load_scene(spec->scene, scene_overrides(*spec, p, 0));
  } catch (...) {
    session.broadcast(pack_strings({"error"}));
    throw;
  }
  session.broadcast(pack_strings({"ok", a.spec, spec->text, out.string()}));

  const auto start = std::chrono::steady_clock::now();
  std::string message;
  Journal journal(out / "journal", journal_manifest, message,
                  [columns, collide = spec->target == Target::collide](const std::string& text) {
                    return result_fields(text, columns, collide).has_value();
                  });
  if (!message.empty()) fmt::print(stderr, "sweep: {}\n", message);
  static const std::map<std::string, ProgressMode> kProgress{
      {"auto", ProgressMode::automatic}, {"bar", ProgressMode::bar}, {"lines", ProgressMode::lines}, {"none", ProgressMode::none}};
  Progress progress(a.quiet ? ProgressMode::none : kProgress.at(a.progress), stderr, "sweep", "simulations");
  progress.plan(static_cast<long>(spec->points.size()) * spec->repeats, false);

  const SweepSpec& s = *spec;
  std::vector<Task> tasks;
  for (std::size_t p = 0; p < s.points.size(); ++p)
    for (int r = 0; r < s.repeats; ++r) {
      Task t;
      t.description = journal_manifest + fmt::format("point={}\nrepeat={}\nseed={}\n", p, r, seed_of(s, r));
      for (std::size_t i = 0; i < s.names.size(); ++i) t.description += fmt::format("param.{}={}\n", s.names[i], s.points[p][i]);
      t.key = Sha256::hex(t.description);
      t.payload = fmt::format("point={}\nrepeat={}\n", p, r);
      // The DEM model solves the rig per (mode, b, angle, velocity) and the approach per repeat.
      t.affinity.group = s.target == Target::collide
                             ? fmt::format("{},{},{}", model_spec(s, p), *collide_value(s, p, "angle"),
                                           *collide_value(s, p, "velocity"))
                             : std::to_string(p);
      t.affinity.member = r;
      t.label = fmt::format("point {} ({}), repeat {}", p, fmt::join(s.points[p], ", "), r);
      tasks.push_back(std::move(t));
    }
  std::vector<std::string> texts;
  std::vector<RankWork> ranks;
  {
    Scheduler scheduler(jobs, sweep_evaluator(spec, out), journal, progress);
    std::optional<RemoteRanks> remote;
    if (session.size() > 1) remote.emplace(session, scheduler);
    scheduler.set_local_host(session.host());
    texts = scheduler.run(tasks);
    ranks = scheduler.ranks();
  }
  progress.done();

  std::vector<std::string> header{"point", "repeat", "seed"};
  header.insert(header.end(), s.names.begin(), s.names.end());
  header.insert(header.end(), columns.begin(), columns.end());
  std::string table = io::csv_line(header);
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    const std::size_t p = i / static_cast<std::size_t>(s.repeats);
    const int r = static_cast<int>(i % static_cast<std::size_t>(s.repeats));
    std::vector<std::string> row{std::to_string(p), std::to_string(r), std::to_string(seed_of(s, r))};
    row.insert(row.end(), s.points[p].begin(), s.points[p].end());
    const auto values = result_fields(texts[i], columns, s.target == Target::collide);
    if (!values) throw std::runtime_error(fmt::format("incomplete result for {}", tasks[i].label));
    row.insert(row.end(), values->begin(), values->end());
    table += io::csv_line(row);
  }
  write_file_atomic(out / "sweep.csv", table);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::string per_rank;
  for (const auto& w : ranks) per_rank += fmt::format("{}{}", w.rank ? ", " : "", w.simulations_run);
  if (a.quiet) return;
  fmt::print("{} rows ({} points x {} repeats) in {:.3g} s; run by rank: {}; table {}\n", tasks.size(), s.points.size(),
             s.repeats, wall, per_rank, (out / "sweep.csv").string());
}

const RegisterCommand reg{[](CLI::App& app) {
  auto a = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Run the collision test or a scene over a grid or list of parameter points, with repeats; one table");
  cmd->add_option("spec", a->spec, "Sweep file (TOML, docs/sweep.md)")->required();
  cmd->add_option("--out", a->out, "Output folder (default: the spec's sweep.out); holds sweep.csv and the journal");
  CLI::Option* jobs = cmd->add_option("--jobs", a->jobs, "Simulations run in parallel (per MPI rank; default: the cores, "
                                                         "shared among the ranks of a node)")
                          ->check(CLI::Range(1, 4096));
  cmd->add_option("--progress", a->progress, "Progress on stderr: auto (bar on a terminal), bar, lines, none")
      ->check(CLI::IsMember({"auto", "bar", "lines", "none"}))
      ->capture_default_str();
  cmd->add_flag("--quiet", a->quiet, "No progress and no summary: only errors are printed");
  cmd->callback([a, jobs] {
    a->jobs_given = jobs->count() > 0;
    run_sweep(*a);
  });
}};

}  // namespace
}  // namespace cordem::cli
