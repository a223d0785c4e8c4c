// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// EDEM CSV exports through a TOML column map: query names matched without their Qnn: prefix.
#include "io/edem_csv.hpp"

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/csv.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <cctype>
#include <set>
#include <sstream>

namespace cordem::io {

namespace {

constexpr std::size_t kNone = static_cast<std::size_t>(-1);

struct MapReader {
  const toml::table& root;
  std::string path;

  long line_of(const toml::node* n) const { return n ? static_cast<long>(n->source().begin.line) : 0; }

  const toml::table& table(const char* name) const {
    const toml::node* n = root.get(name);
    if (!n || !n->is_table()) throw InputError(path, 0, name, "missing table");
    return *n->as_table();
  }
  std::optional<std::string> opt_string(const toml::table& t, const std::string& sec, const char* key) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    if (!n->is_string()) throw InputError(path, line_of(n), sec + "." + key, "must be a string (a column name)");
    return n->as_string()->get();
  }
  std::string string(const toml::table& t, const std::string& sec, const char* key) const {
    auto s = opt_string(t, sec, key);
    if (!s) throw InputError(path, line_of(&t), sec + "." + key, "missing key");
    return *s;
  }
  template <std::size_t N>
  std::optional<std::array<std::string, N>> opt_names(const toml::table& t, const std::string& sec, const char* key) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    const toml::array* a = n->as_array();
    if (!a || a->size() != N) throw InputError(path, line_of(n), sec + "." + key, fmt::format("must be a list of {} column names", N));
    std::array<std::string, N> out;
    for (std::size_t k = 0; k < N; ++k) {
      const auto* s = a->get(k)->as_string();
      if (!s) throw InputError(path, line_of(n), sec + "." + key, "entries must be strings (column names)");
      out[k] = s->get();
    }
    return out;
  }
  template <std::size_t N>
  std::array<std::string, N> names(const toml::table& t, const std::string& sec, const char* key) const {
    auto a = opt_names<N>(t, sec, key);
    if (!a) throw InputError(path, line_of(&t), sec + "." + key, "missing key");
    return *a;
  }
  std::optional<long> opt_int(const toml::table& t, const std::string& sec, const char* key) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    if (!n->is_integer()) throw InputError(path, line_of(n), sec + "." + key, "must be an integer");
    return static_cast<long>(n->as_integer()->get());
  }
  bool choice(const toml::table& t, const std::string& sec, const char* key, bool fallback) const {
    auto s = opt_string(t, sec, key);
    if (!s) return fallback;
    if (*s == "first") return true;
    if (*s == "second") return false;
    throw InputError(path, line_of(t.get(key)), sec + "." + key, fmt::format("'{}' is neither \"first\" nor \"second\"", *s));
  }
  void only_known(const toml::table& t, const std::string& sec, const std::set<std::string>& known) const {
    for (const auto& [k, v] : t)
      if (!known.count(std::string(k.str())))
        throw InputError(path, line_of(&v), sec + "." + std::string(k.str()), "unknown key");
  }
};

/// "Q05:Particle Position X:" -> "Particle Position X".
std::string query_name(const std::string& header) {
  std::string s = header;
  if (s.size() > 2 && s[0] == 'Q' && std::isdigit(static_cast<unsigned char>(s[1]))) {
    std::size_t k = 1;
    while (k < s.size() && std::isdigit(static_cast<unsigned char>(s[k]))) ++k;
    if (k < s.size() && s[k] == ':') s.erase(0, k + 1);
  }
  while (!s.empty() && (s.back() == ':' || s.back() == ' ')) s.pop_back();
  while (!s.empty() && s.front() == ' ') s.erase(s.begin());
  return s;
}

/// A CSV file whose header is on header_line (earlier lines become comments, so line numbers stay right).
struct EdemTable {
  CsvTable table;
  std::map<std::string, std::size_t> by_query;
  std::size_t column(const std::string& name) const {
    auto it = by_query.find(name);
    if (it == by_query.end()) throw InputError(table.source(), first_line, name, "missing column");
    return it->second;
  }
  long first_line = 1;
};

EdemTable read_table(const std::filesystem::path& path, long header_line) {
  if (!std::filesystem::exists(path)) throw InputError(path.string(), 0, "", "file not found");
  std::string text = read_file(path);
  if (header_line > 1) {
    std::istringstream in(text);
    std::string out, line;
    for (long k = 1; std::getline(in, line); ++k) out += (k < header_line ? std::string("#") : line) + "\n";
    text = out;
  }
  EdemTable t{CsvTable::parse(text, path.string()), {}, header_line > 0 ? header_line : 1};
  for (std::size_t c = 0; c < t.table.header().size(); ++c) {
    const std::string q = query_name(t.table.header()[c]);
    if (!t.by_query.emplace(q, c).second)
      throw InputError(path.string(), t.first_line, q, "two columns have this query name");
  }
  return t;
}

Vec3 vec(const EdemTable& t, std::size_t r, const std::array<std::size_t, 3>& c) {
  return {t.table.number(r, c[0]), t.table.number(r, c[1]), t.table.number(r, c[2])};
}

std::array<std::size_t, 3> cols(const EdemTable& t, const std::array<std::string, 3>& n) {
  return {t.column(n[0]), t.column(n[1]), t.column(n[2])};
}

long integer(const EdemTable& t, std::size_t r, std::size_t c) {
  const auto v = exact_integer(t.table.number(r, c));
  if (!v) throw InputError(t.table.source(), t.table.line_of(r), t.table.header()[c], fmt::format("'{}' is not an id (an integer within ±2^53)", t.table.cell(r, c)));
  return *v;
}

}  // namespace

EdemColumnMap parse_edem_map(const std::filesystem::path& map_file) {
  const std::string path = map_file.string();
  if (!std::filesystem::exists(map_file)) throw InputError(path, 0, "", "file not found");
  toml::table root;
  try {
    root = toml::parse(read_file(map_file), path);
  } catch (const toml::parse_error& e) {
    throw InputError(path, static_cast<long>(e.source().begin.line), "", std::string(e.description()));
  }
  const MapReader m{root, path};
  m.only_known(root, "", {"particles", "contacts"});
  EdemColumnMap map;
  map.source = path;
  const auto& p = m.table("particles");
  m.only_known(p, "particles", {"file", "header_line", "time", "id", "mass", "position", "velocity", "angular_velocity",
                                "orientation", "radius", "moments", "moments_by_id"});
  map.particles.file = m.string(p, "particles", "file");
  map.particles.header_line = m.opt_int(p, "particles", "header_line").value_or(0);
  map.particles.time = m.string(p, "particles", "time");
  map.particles.id = m.string(p, "particles", "id");
  map.particles.mass = m.string(p, "particles", "mass");
  map.particles.position = m.names<3>(p, "particles", "position");
  map.particles.velocity = m.names<3>(p, "particles", "velocity");
  map.particles.angular_velocity = m.names<3>(p, "particles", "angular_velocity");
  map.particles.orientation = m.opt_names<4>(p, "particles", "orientation");
  map.particles.radius = m.opt_string(p, "particles", "radius");
  auto moments = [&](const toml::node* n, const std::string& key) {
    const toml::array* a = n->as_array();
    if (!a || a->size() != 3) throw InputError(path, m.line_of(n), key, "must be 3 numbers (kg m^2)");
    Vec3 v;
    for (std::size_t k = 0; k < 3; ++k) {
      const auto x = a->get(k)->value<double>();
      if (!x || !(*x > 0.0) || !std::isfinite(*x)) throw InputError(path, m.line_of(n), key, "must be 3 positive numbers (kg m^2)");
      v[static_cast<Eigen::Index>(k)] = *x;
    }
    return v;
  };
  if (const toml::node* n = p.get("moments")) map.particles.moments = moments(n, "particles.moments");
  if (const toml::node* n = p.get("moments_by_id")) {
    if (!n->is_table()) throw InputError(path, m.line_of(n), "particles.moments_by_id", "must be a table id = [i1, i2, i3]");
    for (const auto& [k, v] : *n->as_table()) {
      const std::string key = "particles.moments_by_id." + std::string(k.str());
      const std::string text(k.str());
      char* end = nullptr;
      const long id = std::strtol(text.c_str(), &end, 10);
      if (text.empty() || !end || *end != '\0') throw InputError(path, m.line_of(&v), key, "key must be a particle id");
      map.particles.moments_by_id[id] = moments(&v, key);
    }
  }
  const int given = int(map.particles.radius.has_value()) + int(map.particles.moments.has_value()) +
                    int(!map.particles.moments_by_id.empty());
  if (given != 1)
    throw InputError(path, m.line_of(&p), "particles", "give exactly one of radius (spheres), moments and moments_by_id");

  const auto& c = m.table("contacts");
  m.only_known(c, "contacts", {"file", "header_line", "time", "first_id", "second_id", "first_particle",
                               "second_particle", "point", "normal_force", "tangential_force", "force_on", "normal",
                               "normal_into", "contact_vector_1", "contact_vector_2", "overlap"});
  map.contacts.file = m.string(c, "contacts", "file");
  map.contacts.header_line = m.opt_int(c, "contacts", "header_line").value_or(0);
  map.contacts.time = m.string(c, "contacts", "time");
  map.contacts.first_id = m.opt_string(c, "contacts", "first_id");
  map.contacts.second_id = m.opt_string(c, "contacts", "second_id");
  map.contacts.first_particle = m.opt_int(c, "contacts", "first_particle");
  map.contacts.second_particle = m.opt_int(c, "contacts", "second_particle");
  const bool ids = map.contacts.first_id && map.contacts.second_id;
  const bool fixed = map.contacts.first_particle && map.contacts.second_particle;
  if (ids == fixed)
    throw InputError(path, m.line_of(&c), "contacts",
                     "give either first_id and second_id (columns) or first_particle and second_particle (ids)");
  map.contacts.point = m.names<3>(c, "contacts", "point");
  map.contacts.normal_force = m.names<3>(c, "contacts", "normal_force");
  map.contacts.tangential_force = m.names<3>(c, "contacts", "tangential_force");
  map.contacts.force_on_first = m.choice(c, "contacts", "force_on", true);
  map.contacts.normal = m.opt_names<3>(c, "contacts", "normal");
  map.contacts.normal_into_first = m.choice(c, "contacts", "normal_into", true);
  map.contacts.vector1 = m.opt_names<3>(c, "contacts", "contact_vector_1");
  map.contacts.vector2 = m.opt_names<3>(c, "contacts", "contact_vector_2");
  if (map.contacts.vector1.has_value() != map.contacts.vector2.has_value())
    throw InputError(path, m.line_of(&c), "contacts", "contact_vector_1 and contact_vector_2 go together");
  map.contacts.overlap = m.opt_string(c, "contacts", "overlap");
  return map;
}

ExportData read_edem_export(const EdemColumnMap& map, const std::filesystem::path& folder_in) {
  const std::filesystem::path folder =
      folder_in.empty() ? std::filesystem::path(map.source).parent_path() : folder_in;
  ExportData d;
  const auto ppath = folder / map.particles.file;
  const auto cpath = folder / map.contacts.file;
  d.files = {ppath.string(), cpath.string()};
  d.body_file = 0;
  d.contact_file = 1;
  d.has_orientation = map.particles.orientation.has_value();

  const EdemTable pt = read_table(ppath, map.particles.header_line);
  const std::size_t tc = pt.column(map.particles.time), idc = pt.column(map.particles.id), mc = pt.column(map.particles.mass);
  const auto xc = cols(pt, map.particles.position), vc = cols(pt, map.particles.velocity),
             wc = cols(pt, map.particles.angular_velocity);
  // Absent columns are kNone (not std::optional: GCC 12 misreports those as uninitialised).
  std::array<std::size_t, 4> qc{kNone, kNone, kNone, kNone};
  if (map.particles.orientation) {
    const auto& o = *map.particles.orientation;
    qc = {pt.column(o[0]), pt.column(o[1]), pt.column(o[2]), pt.column(o[3])};
  }
  const std::size_t rc = map.particles.radius ? pt.column(*map.particles.radius) : kNone;
  std::map<std::pair<double, long>, Vec3> centre;  // (time, id) -> position, to orient normals
  std::set<long> seen;
  for (std::size_t r = 0; r < pt.table.rows(); ++r) {
    ExportBodySample s;
    s.time = pt.table.number(r, tc);
    s.id = integer(pt, r, idc);
    s.mass = pt.table.number(r, mc);
    s.position = vec(pt, r, xc);
    s.velocity = vec(pt, r, vc);
    s.angular_velocity = vec(pt, r, wc);
    if (qc[0] != kNone)
      s.orientation = Quat(pt.table.number(r, qc[0]), pt.table.number(r, qc[1]), pt.table.number(r, qc[2]),
                           pt.table.number(r, qc[3]));
    s.source = {0, pt.table.line_of(r)};
    if (seen.insert(s.id).second) {
      ExportBody b;
      b.id = s.id;
      b.mass = *s.mass;
      if (rc != kNone) {
        const double radius = pt.table.number(r, rc);
        if (!(radius > 0.0)) throw InputError(ppath.string(), pt.table.line_of(r), map.particles.radius.value(), "radius must be positive");
        b.principal_moments = Vec3::Constant(0.4 * b.mass * radius * radius);
      } else if (map.particles.moments) {
        b.principal_moments = *map.particles.moments;
      } else {
        auto it = map.particles.moments_by_id.find(s.id);
        if (it == map.particles.moments_by_id.end())
          throw InputError(map.source, 0, fmt::format("particles.moments_by_id.{}", s.id),
                           fmt::format("no moments of inertia for particle {} (first row: {} line {})", s.id,
                                       ppath.string(), pt.table.line_of(r)));
        b.principal_moments = it->second;
      }
      b.source = {0, pt.table.line_of(r)};
      d.bodies.push_back(b);
    }
    centre[{s.time, s.id}] = s.position;
    d.samples.push_back(s);
  }

  const EdemTable ct = read_table(cpath, map.contacts.header_line);
  const std::size_t ctc = ct.column(map.contacts.time);
  const auto pc = cols(ct, map.contacts.point), fnc = cols(ct, map.contacts.normal_force),
             ftc = cols(ct, map.contacts.tangential_force);
  std::size_t c1 = kNone, c2 = kNone, ovc = kNone;
  if (map.contacts.first_id) {
    c1 = ct.column(*map.contacts.first_id);
    c2 = ct.column(*map.contacts.second_id);
  }
  if (map.contacts.overlap) ovc = ct.column(*map.contacts.overlap);
  const bool has_normal = map.contacts.normal.has_value(), has_vectors = map.contacts.vector1.has_value();
  std::array<std::size_t, 3> nc{}, v1c{}, v2c{};
  if (has_normal) nc = cols(ct, *map.contacts.normal);
  if (has_vectors) {
    v1c = cols(ct, *map.contacts.vector1);
    v2c = cols(ct, *map.contacts.vector2);
  }
  for (std::size_t r = 0; r < ct.table.rows(); ++r) {
    const long line = ct.table.line_of(r);
    ExportContact e;
    e.time = ct.table.number(r, ctc);
    const long first = c1 != kNone ? integer(ct, r, c1) : map.contacts.first_particle.value_or(0);
    const long second = c2 != kNone ? integer(ct, r, c2) : map.contacts.second_particle.value_or(0);
    if (first == second) throw InputError(cpath.string(), line, map.contacts.first_id.value_or("first_particle"), "a particle touches itself");
    e.point = vec(ct, r, pc);
    const Vec3 fn = vec(ct, r, fnc), ft = vec(ct, r, ftc);
    const Vec3 f_first = map.contacts.force_on_first ? Vec3(fn + ft) : Vec3(-(fn + ft));
    // Normal into the first particle: given, from the element centres, or along the normal force oriented by the
    // line of the particle centres (the force alone flips when EDEM's damping makes it attractive, METHOD.md §2).
    Vec3 n_first;
    std::string key;
    if (has_normal) {
      n_first = vec(ct, r, nc);
      if (!map.contacts.normal_into_first) n_first = -n_first;
      key = (*map.contacts.normal)[0];
      if (std::abs(n_first.norm() - 1.0) > 1e-4)
        throw InputError(cpath.string(), line, key, fmt::format("normal of length {} is not a unit vector", n_first.norm()));
    } else if (has_vectors) {
      // Element centre = contact point - contact vector (element centre -> contact point).
      const Vec3 c_first = e.point - vec(ct, r, v1c), c_second = e.point - vec(ct, r, v2c);
      key = (*map.contacts.vector1)[0];
      if ((c_first - c_second).norm() == 0.0) throw InputError(cpath.string(), line, key, "element centres coincide");
      n_first = (c_first - c_second).normalized();
    } else {
      key = map.contacts.normal_force[0];
      if (fn.norm() == 0.0) throw InputError(cpath.string(), line, key, "zero normal force and no normal columns: no normal");
      const auto g1 = centre.find({e.time, first}), g2 = centre.find({e.time, second});
      if (g1 == centre.end() || g2 == centre.end())
        throw InputError(cpath.string(), line, map.contacts.time,
                         fmt::format("no particle rows for {} and {} at t = {}", first, second, e.time));
      n_first = fn.normalized();
      if (n_first.dot(g1->second - g2->second) < 0.0) n_first = -n_first;
    }
    const bool first_is_a = first < second;
    e.body_a = first_is_a ? first : second;
    e.body_b = first_is_a ? second : first;
    e.normal = first_is_a ? n_first : Vec3(-n_first);
    const Vec3 f_a = first_is_a ? f_first : Vec3(-f_first);
    e.normal_force = f_a.dot(e.normal);
    e.tangential_force = f_a - e.normal_force * e.normal;
    if (ovc != kNone) e.overlap = ct.table.number(r, ovc);
    e.source = {1, line};
    d.contacts.push_back(e);
  }
  return d;
}

}  // namespace cordem::io
