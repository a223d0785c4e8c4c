// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// LIGGGHTS script, `dump custom` and `dump local` parsing into ExportData (docs/liggghts.md).
#include "io/liggghts_dump.hpp"

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/csv.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <optional>
#include <sstream>

namespace cordem::io {

namespace {

std::vector<std::string> tokenize(const std::string& line, const std::string& path, long line_no) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < line.size()) {
    if (std::isspace(static_cast<unsigned char>(line[i]))) {
      ++i;
      continue;
    }
    if (line[i] == '"' || line[i] == '\'') {
      const char quote = line[i];
      const std::size_t end = line.find(quote, i + 1);
      if (end == std::string::npos) throw InputError(path, line_no, "", "unterminated quote");
      out.push_back(line.substr(i + 1, end - i - 1));
      i = end + 1;
      continue;
    }
    std::size_t j = i;
    while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

std::optional<double> to_double(std::string_view s) {
  double v = 0.0;
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

std::optional<long> to_integer(std::string_view s) {
  const auto d = to_double(s);
  return d ? exact_integer(*d) : std::nullopt;
}

// A 1-based column index of a compute's vector ("c_name[k]"); no compute has a million columns.
std::optional<int> column_index(std::string_view s) {
  const auto k = to_integer(s);
  if (!k || *k < 1 || *k > 1000000) return std::nullopt;
  return static_cast<int>(*k);
}

long id_value(double v, const std::string& path, long line, const std::string& key) {
  const auto id = exact_integer(v);
  if (!id) throw InputError(path, line, key, fmt::format("id {} is not an integer within ±2^53", v));
  return *id;
}

/// Width of each pair/gran/local keyword's columns, in the fixed order LIGGGHTS writes them (not the order given).
const std::vector<std::pair<std::string, int>>& keyword_layout() {
  static const std::vector<std::pair<std::string, int>> layout = {
      {"pos", 6},           {"vel", 6},          {"id", 3},           {"force", 3},
      {"force_normal", 3},  {"force_tangential", 3}, {"torque", 3},   {"torque_normal", 3},
      {"torque_tangential", 3}, {"contactArea", 1}, {"delta", 1},     {"contactPoint", 3},
      {"ms_id", 2}};
  return layout;
}

/// A line-oriented reader of dump files that knows the line number.
struct LineReader {
  std::string path;
  std::istringstream in;
  long line_no = 0;
  explicit LineReader(const std::filesystem::path& p) : path(p.string()) {
    if (!std::filesystem::exists(p)) throw InputError(path, 0, "", "file not found");
    in.str(read_file(p));
  }
  bool next(std::string& line) {
    if (!std::getline(in, line)) return false;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  }
  std::string require(const std::string& what) {
    std::string line;
    if (!next(line)) throw InputError(path, line_no, "", fmt::format("file ends where {} was expected", what));
    return line;
  }
  long integer(const std::string& what) {
    const std::string s = require(what);
    const auto v = to_integer(s);
    if (!v) throw InputError(path, line_no, what, fmt::format("'{}' is not an integer within ±2^53", s));
    return *v;
  }
};

/// One block of a LAMMPS-style dump: timestep, column names, rows with their line numbers.
struct DumpBlock {
  long timestep = 0;
  long timestep_line = 0;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  std::vector<long> lines;
};

std::vector<DumpBlock> read_dump(const std::filesystem::path& path, const std::string& count_item, const std::string& rows_item) {
  LineReader r(path);
  std::vector<DumpBlock> blocks;
  std::string line;
  while (r.next(line)) {
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    if (line.rfind("ITEM: TIMESTEP", 0) != 0)
      throw InputError(r.path, r.line_no, "", fmt::format("expected 'ITEM: TIMESTEP', found '{}'", line.substr(0, 40)));
    DumpBlock b;
    b.timestep = r.integer("TIMESTEP");
    b.timestep_line = r.line_no;
    if (r.require(count_item).rfind("ITEM: " + count_item, 0) != 0)
      throw InputError(r.path, r.line_no, "", fmt::format("expected 'ITEM: {}'", count_item));
    const long n = r.integer(count_item);
    if (r.require("BOX BOUNDS").rfind("ITEM: BOX BOUNDS", 0) != 0)
      throw InputError(r.path, r.line_no, "", "expected 'ITEM: BOX BOUNDS'");
    for (int k = 0; k < 3; ++k) r.require("box bounds");
    const std::string header = r.require(rows_item);
    const std::string prefix = "ITEM: " + rows_item;
    if (header.rfind(prefix, 0) != 0) throw InputError(r.path, r.line_no, "", fmt::format("expected '{}'", prefix));
    b.columns = tokenize(header.substr(prefix.size()), r.path, r.line_no);
    for (long k = 0; k < n; ++k) {
      const std::string row = r.require("a data row");
      const auto cells = tokenize(row, r.path, r.line_no);
      if (cells.size() != b.columns.size())
        throw InputError(r.path, r.line_no, "",
                         fmt::format("{} values, but the ITEM line names {} columns", cells.size(), b.columns.size()));
      std::vector<double> values(cells.size());
      for (std::size_t c = 0; c < cells.size(); ++c) {
        const auto v = to_double(cells[c]);
        if (!v) throw InputError(r.path, r.line_no, b.columns[c], fmt::format("'{}' is not a number", cells[c]));
        if (!std::isfinite(*v)) throw InputError(r.path, r.line_no, b.columns[c], fmt::format("'{}' is not finite", cells[c]));
        values[c] = *v;
      }
      b.rows.push_back(std::move(values));
      b.lines.push_back(r.line_no);
    }
    blocks.push_back(std::move(b));
  }
  return blocks;
}

std::size_t column_of(const DumpBlock& b, const std::string& name, const std::string& path) {
  for (std::size_t c = 0; c < b.columns.size(); ++c)
    if (b.columns[c] == name) return c;
  throw InputError(path, b.timestep_line, name, "missing column in the dump (add it to the dump command)");
}

/// Clumps from the local dump of compute multisphere properties: c_ID or c_ID[k] per column.
void read_clumps(const LiggghtsScript& sc, ExportData& d) {
  const std::string bpath = sc.body_dump.string();
  const auto blocks = read_dump(sc.body_dump, "NUMBER OF ENTRIES", "ENTRIES");
  std::set<long> seen;
  for (const DumpBlock& b : blocks) {
    std::map<std::pair<std::string, int>, std::size_t> col;  // (property, component) -> column
    for (std::size_t c = 0; c < b.columns.size(); ++c) {
      const std::string& name = b.columns[c];
      const auto open = name.find('[');
      const bool is_compute = name.rfind("c_", 0) == 0 && (open == std::string::npos || open > 2);
      const std::string id = is_compute ? name.substr(2, open == std::string::npos ? std::string::npos : open - 2) : "";
      auto it = is_compute ? sc.body_properties.find(id) : sc.body_properties.end();
      if (it == sc.body_properties.end())
        throw InputError(bpath, b.timestep_line, name, "not a column of a compute multisphere");
      int k = 0;
      if (open != std::string::npos) {
        const auto v = name.back() == ']' ? column_index(name.substr(open + 1, name.size() - open - 2)) : std::nullopt;
        if (!v) throw InputError(bpath, b.timestep_line, name, "bad column index");
        k = *v - 1;
      }
      col[{it->second, k}] = c;
    }
    auto get = [&](std::size_t r, const std::string& prop, int k) {
      auto it = col.find({prop, k});
      if (it == col.end())
        throw InputError(bpath, b.timestep_line, prop,
                         fmt::format("missing column (compute multisphere property {}, component {})", prop, k + 1));
      return b.rows[r][it->second];
    };
    for (std::size_t r = 0; r < b.rows.size(); ++r) {
      ExportBodySample s;
      s.time = static_cast<double>(b.timestep) * sc.timestep;
      s.id = id_value(get(r, "id_multisphere", 0), bpath, b.lines[r], "id_multisphere");
      s.mass = get(r, "masstotal", 0);
      s.position = {get(r, "xcm", 0), get(r, "xcm", 1), get(r, "xcm", 2)};
      s.velocity = {get(r, "vcm", 0), get(r, "vcm", 1), get(r, "vcm", 2)};
      s.angular_velocity = {get(r, "omega", 0), get(r, "omega", 1), get(r, "omega", 2)};
      // LAMMPS convention: quat = (w, i, j, k), body (principal) frame -> space; inertia about ex, ey, ez.
      s.orientation = Quat(get(r, "quat", 0), get(r, "quat", 1), get(r, "quat", 2), get(r, "quat", 3));
      s.source = {0, b.lines[r]};
      if (seen.insert(s.id).second) {
        ExportBody body;
        body.id = s.id;
        body.mass = *s.mass;
        body.principal_moments = {get(r, "inertia", 0), get(r, "inertia", 1), get(r, "inertia", 2)};
        body.source = {0, b.lines[r]};
        d.bodies.push_back(body);
      }
      d.samples.push_back(s);
    }
  }
}

}  // namespace

LiggghtsScript parse_liggghts_script(const std::filesystem::path& script) {
  if (!std::filesystem::exists(script)) throw InputError(script.string(), 0, "", "file not found");
  LiggghtsScript out;
  std::map<std::string, std::string> vars;
  bool have_dt = false;
  std::string atom_dump_id, local_dump_id;
  std::vector<std::string> local_columns;
  long local_line = 0;
  // `include FILE` is read in place (as LIGGGHTS does, relative to the folder it runs in: the script's); errors name
  // the file they are in.
  std::function<void(const std::filesystem::path&, int)> read_commands = [&](const std::filesystem::path& file, int depth) {
    const std::string path = file.string();
    std::istringstream in(read_file(file));
    std::string raw, pending;
    long line_no = 0, start_line = 0;
    while (std::getline(in, raw)) {
      ++line_no;
      if (pending.empty()) start_line = line_no;
      if (const auto hash = raw.find('#'); hash != std::string::npos) raw.erase(hash);
      // '&' at the end continues a command on the next line.
      const auto last = raw.find_last_not_of(" \t\r");
      if (last != std::string::npos && raw[last] == '&') {
        pending += raw.substr(0, last) + " ";
        continue;
      }
      std::string line = pending + raw;
      pending.clear();
      // Substitute ${name} and $x.
      for (std::size_t pos = line.find('$'); pos != std::string::npos; pos = line.find('$', pos)) {
        std::string name;
        std::size_t len;
        if (pos + 1 < line.size() && line[pos + 1] == '{') {
          const auto close = line.find('}', pos);
          if (close == std::string::npos) throw InputError(path, start_line, "", "unterminated ${...}");
          name = line.substr(pos + 2, close - pos - 2);
          len = close - pos + 1;
        } else {
          name = line.substr(pos + 1, 1);
          len = 2;
        }
        auto it = vars.find(name);
        if (it == vars.end()) throw InputError(path, start_line, name, "variable used before it is defined");
        line.replace(pos, len, it->second);
        pos += it->second.size();
      }
      const auto tok = tokenize(line, path, start_line);
      if (tok.empty()) continue;
      const std::string& cmd = tok[0];
      if (cmd == "include") {
        if (tok.size() != 2) throw InputError(path, start_line, "include", "needs one file name");
        const std::filesystem::path included = script.parent_path() / tok[1];
        if (!std::filesystem::exists(included)) throw InputError(path, start_line, "include", included.string() + ": file not found");
        if (depth >= 8) throw InputError(path, start_line, "include", "nested more than 8 deep");
        read_commands(included, depth + 1);
      } else if (cmd == "variable" && tok.size() >= 4) {
        if (tok[2] == "equal" || tok[2] == "index" || tok[2] == "string") {
          if (tok[2] == "equal" && !to_double(tok[3]))
            throw InputError(path, start_line, tok[1], fmt::format("only numeric equal-style variables are read, not '{}'", tok[3]));
          vars[tok[1]] = tok[3];
        }
      } else if (cmd == "timestep") {
        if (have_dt) throw InputError(path, start_line, "timestep", "the timestep changes during the run; cordem needs one");
        const auto v = tok.size() == 2 ? to_double(tok[1]) : std::nullopt;
        if (!v || !(*v > 0.0) || !std::isfinite(*v)) throw InputError(path, start_line, "timestep", "needs one positive number");
        out.timestep = *v;
        have_dt = true;
      } else if (cmd == "fix" && tok.size() >= 4 && tok[3].rfind("multisphere", 0) == 0) {
        if (tok[3] != "multisphere")
          throw InputError(path, start_line, tok[3], "only fix multisphere is read (not its variants)");
        out.multisphere = true;
      } else if (cmd == "compute" && tok.size() >= 6 && tok[3] == "multisphere" && tok[4] == "property") {
        out.body_properties[tok[1]] = tok[5];
      } else if (cmd == "compute" && tok.size() >= 4 && tok[3] == "pair/gran/local") {
        out.contact_compute = tok[1];
        out.contact_keywords.assign(tok.begin() + 4, tok.end());
        if (out.contact_keywords.empty())
          throw InputError(path, start_line, "pair/gran/local", "name its keywords (at least: pos id force)");
        for (const auto& k : out.contact_keywords) {
          bool known = false;
          for (const auto& [name, width] : keyword_layout()) known = known || name == k;
          if (!known) throw InputError(path, start_line, k, "keyword not read by cordem (history, heatFlux are not)");
        }
      } else if (cmd == "dump" && tok.size() >= 6 && tok[3] == "custom") {
        atom_dump_id = tok[1];
        out.atom_dump = script.parent_path() / tok[5];
      } else if (cmd == "dump" && tok.size() >= 7 && tok[3] == "local") {
        // A local dump of multisphere body properties, or of the contacts.
        const std::string& first = tok[6];
        bool of_bodies = false;
        for (const auto& [id, prop] : out.body_properties)
          of_bodies = of_bodies || first == "c_" + id || first.rfind("c_" + id + "[", 0) == 0;
        if (of_bodies) {
          out.body_dump = script.parent_path() / tok[5];
        } else {
          local_dump_id = tok[1];
          out.contact_dump = script.parent_path() / tok[5];
          local_columns.assign(tok.begin() + 6, tok.end());
          local_line = start_line;
        }
      }
    }
  };
  read_commands(script, 0);
  const std::string path = script.string();
  if (!have_dt) throw InputError(path, 0, "timestep", "no timestep command");
  if (out.multisphere && out.body_dump.empty())
    throw InputError(path, 0, "dump", "fix multisphere, but no 'dump ... local' of compute multisphere properties");
  if (!out.multisphere && atom_dump_id.empty()) throw InputError(path, 0, "dump", "no 'dump ... custom' of the spheres");
  if (local_dump_id.empty()) throw InputError(path, 0, "dump", "no 'dump ... local' of the contacts");
  if (out.contact_compute.empty()) throw InputError(path, 0, "compute", "no 'compute ... pair/gran/local'");
  for (const auto& c : local_columns)
    if (c.rfind("c_" + out.contact_compute + "[", 0) != 0)
      throw InputError(path, local_line, c, fmt::format("dump local must list columns c_{}[k]", out.contact_compute));
  return out;
}

ExportData read_liggghts_run(const std::filesystem::path& script) {
  const LiggghtsScript sc = parse_liggghts_script(script);
  ExportData d;
  d.files = {sc.multisphere ? sc.body_dump.string() : sc.atom_dump.string(), sc.contact_dump.string()};
  d.body_file = 0;
  d.contact_file = 1;
  d.has_orientation = sc.multisphere;  // spheres: inertia is isotropic, orientation does not matter
  if (sc.multisphere) read_clumps(sc, d);

  // Spheres.
  std::map<long, std::pair<double, double>> sphere;  // id -> (mass, radius)
  const auto atoms = sc.multisphere || sc.atom_dump.empty() ? std::vector<DumpBlock>{}
                                                            : read_dump(sc.atom_dump, "NUMBER OF ATOMS", "ATOMS");
  const std::string& apath = d.files[0];
  for (const DumpBlock& b : atoms) {
    const std::size_t id = column_of(b, "id", apath), mass = column_of(b, "mass", apath), rad = column_of(b, "radius", apath);
    const std::size_t x[3] = {column_of(b, "x", apath), column_of(b, "y", apath), column_of(b, "z", apath)};
    const std::size_t v[3] = {column_of(b, "vx", apath), column_of(b, "vy", apath), column_of(b, "vz", apath)};
    const std::size_t w[3] = {column_of(b, "omegax", apath), column_of(b, "omegay", apath), column_of(b, "omegaz", apath)};
    for (std::size_t r = 0; r < b.rows.size(); ++r) {
      const auto& row = b.rows[r];
      ExportBodySample s;
      s.time = static_cast<double>(b.timestep) * sc.timestep;
      s.id = id_value(row[id], apath, b.lines[r], "id");
      s.position = {row[x[0]], row[x[1]], row[x[2]]};
      s.velocity = {row[v[0]], row[v[1]], row[v[2]]};
      s.angular_velocity = {row[w[0]], row[w[1]], row[w[2]]};
      s.mass = row[mass];
      s.source = {0, b.lines[r]};
      auto it = sphere.find(s.id);
      if (it == sphere.end()) {
        if (!(row[rad] > 0.0)) throw InputError(apath, b.lines[r], "radius", fmt::format("radius {} must be positive", row[rad]));
        sphere[s.id] = {row[mass], row[rad]};
        ExportBody body;
        body.id = s.id;
        body.mass = row[mass];
        body.principal_moments = Vec3::Constant(0.4 * row[mass] * row[rad] * row[rad]);
        body.source = {0, b.lines[r]};
        d.bodies.push_back(body);
      } else if (std::abs(row[rad] - it->second.second) > 1e-12 * it->second.second) {
        throw InputError(apath, b.lines[r], "radius", fmt::format("radius of sphere {} changes to {}", s.id, row[rad]));
      }
      d.samples.push_back(s);
    }
  }

  // Contacts: columns c_ID[k] -> (keyword, component) by LIGGGHTS' fixed layout.
  std::map<std::string, int> offset;
  {
    int n = 0;
    for (const auto& [name, width] : keyword_layout()) {
      bool used = false;
      for (const auto& k : sc.contact_keywords) used = used || k == name;
      if (used) {
        offset[name] = n;
        n += width;
      }
    }
  }
  for (const char* required : {"pos", "id", "force"})
    if (!offset.count(required))
      throw InputError(script.string(), 0, required, "compute pair/gran/local needs this keyword");
  if (sc.multisphere)
    for (const char* required : {"ms_id", "contactPoint"})
      if (!offset.count(required))
        throw InputError(script.string(), 0, required, "with fix multisphere, compute pair/gran/local needs this keyword");
  const auto locals = read_dump(sc.contact_dump, "NUMBER OF ENTRIES", "ENTRIES");
  const std::string& cpath = d.files[1];
  for (const DumpBlock& b : locals) {
    // Column k (1-based) of the compute sits at index col_index[k-1] of the dump row.
    std::map<int, std::size_t> col_of;
    for (std::size_t c = 0; c < b.columns.size(); ++c) {
      const std::string& name = b.columns[c];
      const std::string prefix = "c_" + sc.contact_compute + "[";
      if (name.rfind(prefix, 0) != 0 || name.back() != ']')
        throw InputError(cpath, b.timestep_line, name, fmt::format("expected a column c_{}[k]", sc.contact_compute));
      const auto k = column_index(name.substr(prefix.size(), name.size() - prefix.size() - 1));
      if (!k) throw InputError(cpath, b.timestep_line, name, "bad column index");
      col_of[*k] = c;
    }
    auto value = [&](std::size_t r, const std::string& kw, int comp) {
      const int k = offset.at(kw) + comp + 1;
      auto it = col_of.find(k);
      if (it == col_of.end())
        throw InputError(cpath, b.lines[r], fmt::format("c_{}[{}]", sc.contact_compute, k),
                         fmt::format("missing column ({} component {})", kw, comp + 1));
      return b.rows[r][it->second];
    };
    for (std::size_t r = 0; r < b.rows.size(); ++r) {
      // Bodies: the spheres themselves, or with fix multisphere the clumps they belong to (ms_id).
      const char* body_key = sc.multisphere ? "ms_id" : "id";
      const long i = id_value(value(r, body_key, 0), cpath, b.lines[r], body_key);
      const long j = id_value(value(r, body_key, 1), cpath, b.lines[r], body_key);
      const Vec3 xi(value(r, "pos", 0), value(r, "pos", 1), value(r, "pos", 2));
      const Vec3 xj(value(r, "pos", 3), value(r, "pos", 4), value(r, "pos", 5));
      const Vec3 fi(value(r, "force", 0), value(r, "force", 1), value(r, "force", 2));  // force on atom i
      double delta = offset.count("delta") ? value(r, "delta", 0) : std::numeric_limits<double>::quiet_NaN();
      double ri = 0.0, rj = 0.0;
      if (!sc.multisphere) {
        const auto si = sphere.find(i), sj = sphere.find(j);
        if (si == sphere.end() || sj == sphere.end())
          throw InputError(cpath, b.lines[r], "id", fmt::format("contact of spheres {} and {}: not in the atom dump", i, j));
        ri = si->second.second;
        rj = sj->second.second;
        if (!offset.count("delta")) delta = ri + rj - (xi - xj).norm();
      }
      if (i == j) throw InputError(cpath, b.lines[r], "ms_id", fmt::format("contact inside body {}", i));
      if (!(delta > 0.0) && fi.squaredNorm() == 0.0) continue;  // a neighbour pair, not a contact (or NaN delta, no force)
      ExportContact c;
      c.time = static_cast<double>(b.timestep) * sc.timestep;
      const bool i_is_a = i < j;
      c.body_a = i_is_a ? i : j;
      c.body_b = i_is_a ? j : i;
      c.sphere_a = id_value(value(r, "id", i_is_a ? 0 : 1), cpath, b.lines[r], "id");  // atom ids of the spheres
      c.sphere_b = id_value(value(r, "id", i_is_a ? 1 : 0), cpath, b.lines[r], "id");
      const Vec3 xa = i_is_a ? xi : xj, xb = i_is_a ? xj : xi;
      if ((xa - xb).norm() == 0.0) throw InputError(cpath, b.lines[r], "pos", "sphere centres coincide");
      // Normal from the sphere centres (LIGGGHTS does not export it), from b into a.
      c.normal = (xa - xb).normalized();
      const Vec3 fa = i_is_a ? fi : Vec3(-fi);
      c.normal_force = fa.dot(c.normal);
      c.tangential_force = fa - c.normal_force * c.normal;
      c.overlap = delta;
      if (offset.count("contactPoint"))
        c.point = Vec3(value(r, "contactPoint", 0), value(r, "contactPoint", 1), value(r, "contactPoint", 2));
      else
        c.point = (xi * rj + xj * ri) / (ri + rj);  // LIGGGHTS' own contact point of two spheres
      c.source = {1, b.lines[r]};
      d.contacts.push_back(c);
    }
  }
  return d;
}

}  // namespace cordem::io
