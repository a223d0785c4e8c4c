// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "view/page.hpp"

#include "core/error.hpp"
#include "io/csv.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>

namespace cordem::view {

namespace embedded {
std::string_view page_template();
std::string_view three_core();
std::string_view three_module();
}  // namespace embedded

namespace {

namespace fs = std::filesystem;

// Six significant digits: far below a pixel for positions and a line width for the energy curves, and a third of
// the page's size of full precision.
double compact(double v) { return std::stod(fmt::format("{:.6g}", v)); }

io::CsvTable required_table(const fs::path& dir, const std::string& name, const std::string& why) {
  const fs::path p = dir / name;
  if (!fs::exists(p)) throw InputError(p.string(), 0, "", "missing: " + why);
  return io::CsvTable::read(p);
}

long integer_cell(const io::CsvTable& t, std::size_t row, std::size_t col) {
  const auto v = io::exact_integer(t.number(row, col));
  if (!v) throw InputError(t.source(), t.line_of(row), t.header()[col], "not an integer");
  return *v;
}

std::optional<nlohmann::json> read_json(const fs::path& p) {
  if (!fs::exists(p)) return std::nullopt;
  std::ifstream in(p);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(p.string(), 0, "", std::string("not JSON: ") + e.what());
  }
}

std::string title_of(const fs::path& dir) {
  if (const auto c = read_json(dir / "collide.json")) {
    const auto& in = c->at("input");
    return fmt::format("collide: {} deg, {} m/s, input COR {}, mode {}", in.value("angle_deg", 0.0),
                       in.value("velocity_m_s", 0.0), in.value("cor", 0.0), in.value("mode", std::string("?")));
  }
  if (const auto s = read_json(dir / "summary.json")) return "simulate: " + s->value("scene", std::string("scene"));
  return dir.filename().string();
}

}  // namespace

std::string base64(std::string_view bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 3; ++k)
      v = (v << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k) out += k <= n ? kAlphabet[(v >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}

nlohmann::json read_run(const fs::path& dir, std::size_t max_frames) {
  if (!fs::is_directory(dir)) throw InputError(dir.string(), 0, "", "not a folder (give a collide --out or simulate --out folder)");
  const std::string rerun = "written by `cordem collide --out` and `cordem simulate`; rerun the command that made this folder";

  // Templates and which body uses which.
  const io::CsvTable shapes = required_table(dir, "shapes.csv", rerun + " with this version of cordem");
  nlohmann::json shape_json = nlohmann::json::object();
  {
    const std::size_t ct = shapes.column("template"), cx = shapes.column("x"), cy = shapes.column("y"),
                      cz = shapes.column("z"), cr = shapes.column("r");
    for (std::size_t r = 0; r < shapes.rows(); ++r)
      shape_json[shapes.cell(r, ct)].push_back({compact(shapes.number(r, cx)), compact(shapes.number(r, cy)),
                                                compact(shapes.number(r, cz)), compact(shapes.number(r, cr))});
  }
  const io::CsvTable props = required_table(dir, "body_properties.csv", rerun);
  std::map<long, std::size_t> slot;  // body id -> index in the page's body list
  nlohmann::json bodies = nlohmann::json::array();
  {
    const std::size_t cid = props.column("id"), ct = props.column("template");
    for (std::size_t r = 0; r < props.rows(); ++r) {
      const long id = integer_cell(props, r, cid);
      const std::string& shape = props.cell(r, ct);
      if (!shape_json.contains(shape))
        throw InputError(props.source(), props.line_of(r), "template", fmt::format("'{}' is not in shapes.csv", shape));
      if (!slot.emplace(id, bodies.size()).second)
        throw InputError(props.source(), props.line_of(r), "id", fmt::format("body {} appears twice", id));
      bodies.push_back({{"id", id}, {"template", shape}});
    }
  }

  // Poses and kinetic energies, one frame per sample time.
  const io::CsvTable rows = required_table(dir, "bodies.csv", "the run wrote no body time series (simulate: output.bodies = true)");
  const std::size_t ct = rows.column("t"), cid = rows.column("id"), cx = rows.column("x"), cy = rows.column("y"),
                    cz = rows.column("z"), cqw = rows.column("qw"), cqx = rows.column("qx"), cqy = rows.column("qy"),
                    cqz = rows.column("qz"), ckt = rows.column("ke_trans"), ckr = rows.column("ke_rot");
  struct Sample {
    double time = 0;
    std::vector<double> pose;  // x y z qx qy qz qw per body
    std::vector<bool> seen;
    double ke_trans = 0, ke_rot = 0, elastic = 0;
    std::map<std::pair<long, long>, std::array<double, 7>> pairs;  // (a, b) -> weight, weighted point, force
  };
  std::vector<Sample> samples;
  std::map<double, std::size_t> sample_at;
  for (std::size_t r = 0; r < rows.rows(); ++r) {
    const double t = rows.number(r, ct);
    if (samples.empty() || t != samples.back().time) {
      if (!samples.empty() && t < samples.back().time)
        throw InputError(rows.source(), rows.line_of(r), "t", "time goes backwards");
      Sample next;
      next.time = t;
      next.pose.assign(7 * bodies.size(), 0.0);
      next.seen.assign(bodies.size(), false);
      samples.push_back(std::move(next));
      sample_at[t] = samples.size() - 1;
    }
    Sample& s = samples.back();
    const long id = integer_cell(rows, r, cid);
    const auto it = slot.find(id);
    if (it == slot.end()) throw InputError(rows.source(), rows.line_of(r), "id", fmt::format("body {} is not in body_properties.csv", id));
    for (const auto& [k, c] : std::array<std::pair<int, std::size_t>, 7>{{{0, cx}, {1, cy}, {2, cz}, {3, cqx}, {4, cqy}, {5, cqz}, {6, cqw}}})
      s.pose[7 * it->second + static_cast<std::size_t>(k)] = rows.number(r, c);
    s.seen[it->second] = true;
    s.ke_trans += rows.number(r, ckt);
    s.ke_rot += rows.number(r, ckr);
  }
  if (samples.empty()) throw InputError(rows.source(), 0, "", "no samples");
  for (const Sample& s : samples)
    for (std::size_t b = 0; b < bodies.size(); ++b)
      if (!s.seen[b])
        throw InputError(rows.source(), 0, "", fmt::format("body {} has no row at t = {}", bodies[b]["id"].get<long>(), s.time));

  // Contacts: the elastic energy of each Hertz contact, 2/5 F_n,el delta, and one force arrow per touching pair.
  if (fs::exists(dir / "contacts.csv")) {
    const io::CsvTable c = io::CsvTable::read(dir / "contacts.csv");
    const std::size_t t_col = c.column("t"), a_col = c.column("body_a"), b_col = c.column("body_b"),
                      px = c.column("cx"), py = c.column("cy"), pz = c.column("cz"), nx = c.column("nx"),
                      ny = c.column("ny"), nz = c.column("nz"), ov = c.column("overlap"), fe = c.column("fn_elastic"),
                      fd = c.column("fn_damping"), tx = c.column("ftx"), ty = c.column("fty"), tz = c.column("ftz");
    for (std::size_t r = 0; r < c.rows(); ++r) {
      const auto it = sample_at.find(c.number(r, t_col));
      if (it == sample_at.end())
        throw InputError(c.source(), c.line_of(r), "t", "no bodies.csv sample at this time");
      Sample& s = samples[it->second];
      const double fn = c.number(r, fe) + c.number(r, fd);
      s.elastic += 0.4 * c.number(r, fe) * c.number(r, ov);
      auto& p = s.pairs[{integer_cell(c, r, a_col), integer_cell(c, r, b_col)}];
      const double w = std::max(fn, 0.0) + 1e-30;  // pushing pairs place the arrow; all of them add to the force
      p[0] += w;
      for (int k = 0; k < 3; ++k) {
        p[1 + k] += w * c.number(r, std::array{px, py, pz}[k]);
        p[4 + k] += fn * c.number(r, std::array{nx, ny, nz}[k]) + c.number(r, std::array{tx, ty, tz}[k]);
      }
    }
  }

  nlohmann::json walls = nlohmann::json::array();
  if (fs::exists(dir / "walls.csv")) {
    const io::CsvTable w = io::CsvTable::read(dir / "walls.csv");
    std::vector<std::size_t> cols{w.column("wall")};
    for (const char* v : {"1", "2", "3"})
      for (const char* axis : {"x", "y", "z"}) cols.push_back(w.column(std::string(axis) + v));
    for (std::size_t r = 0; r < w.rows(); ++r) {
      nlohmann::json tri = nlohmann::json::array();
      tri.push_back(integer_cell(w, r, cols[0]));
      for (std::size_t k = 1; k < cols.size(); ++k) tri.push_back(compact(w.number(r, cols[k])));
      walls.push_back(tri);
    }
  }

  const std::size_t stride = std::max<std::size_t>(1, (samples.size() + max_frames - 1) / std::max<std::size_t>(max_frames, 1));
  nlohmann::json times = nlohmann::json::array(), poses = nlohmann::json::array(), arrows = nlohmann::json::array();
  nlohmann::json ke_t = nlohmann::json::array(), ke_r = nlohmann::json::array(), el = nlohmann::json::array(),
                 total = nlohmann::json::array();
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (i % stride != 0 && i + 1 != samples.size()) continue;
    const Sample& s = samples[i];
    times.push_back(s.time);
    nlohmann::json pose = nlohmann::json::array();
    for (double v : s.pose) pose.push_back(compact(v));
    poses.push_back(pose);
    nlohmann::json frame_arrows = nlohmann::json::array();
    for (const auto& [pair, p] : s.pairs)
      frame_arrows.push_back({pair.first, pair.second, compact(p[1] / p[0]), compact(p[2] / p[0]), compact(p[3] / p[0]),
                              compact(p[4]), compact(p[5]), compact(p[6])});
    arrows.push_back(frame_arrows);
    ke_t.push_back(compact(s.ke_trans));
    ke_r.push_back(compact(s.ke_rot));
    el.push_back(compact(s.elastic));
    total.push_back(compact(s.ke_trans + s.ke_rot + s.elastic));
  }
  return {{"title", title_of(dir)},
          {"shapes", shape_json},
          {"bodies", bodies},
          {"walls", walls},
          {"times", times},
          {"poses", poses},
          {"arrows", arrows},
          {"samples", samples.size()},
          {"energy",
           {{"translational kinetic", ke_t}, {"rotational kinetic", ke_r}, {"elastic (contacts)", el}, {"sum", total}}}};
}

std::string page_html(const nlohmann::json& run) {
  // The module imports "./three.core.min.js", which a data: URL cannot resolve: the import map names it instead.
  std::string module(embedded::three_module());
  const std::string from = "\"./three.core.min.js\"", to = "\"three-core\"";
  std::size_t replaced = 0;
  for (std::size_t pos = module.find(from); pos != std::string::npos; pos = module.find(from, pos + to.size())) {
    module.replace(pos, from.size(), to);
    ++replaced;
  }
  if (replaced == 0) throw std::logic_error("view: the vendored three.module.min.js no longer imports ./three.core.min.js");
  // "</" inside the JSON would end its <script> element early; "<\/" is the same JSON string.
  std::string data = run.dump();
  for (std::size_t pos = data.find("</"); pos != std::string::npos; pos = data.find("</", pos + 3)) data.insert(pos + 1, "\\");
  std::string page(embedded::page_template());
  const auto fill = [&](const std::string& key, const std::string& value) {
    const std::size_t pos = page.find(key);
    if (pos == std::string::npos || page.find(key, pos + 1) != std::string::npos)
      throw std::logic_error("view: the page template must hold " + key + " once");
    page.replace(pos, key.size(), value);
  };
  fill("@THREE_CORE@", "data:text/javascript;base64," + base64(embedded::three_core()));
  fill("@THREE_MODULE@", "data:text/javascript;base64," + base64(module));
  fill("@CORDEM_DATA@", data);
  return page;
}

}  // namespace cordem::view
