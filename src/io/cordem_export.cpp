// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Reader of cordem's simulation export folder (docs/formats.md) into ExportData.
#include "io/cordem_export.hpp"

#include "core/error.hpp"
#include "io/csv.hpp"

#include <fmt/format.h>

#include <cmath>

namespace cordem::io {

namespace {

long integer(const CsvTable& t, std::size_t row, std::size_t col) {
  const auto v = exact_integer(t.number(row, col));
  if (!v) throw InputError(t.source(), t.line_of(row), t.header()[col], fmt::format("'{}' is not an integer within ±2^53", t.cell(row, col)));
  return *v;
}

Vec3 vec(const CsvTable& t, std::size_t row, const std::size_t (&c)[3]) {
  return {t.number(row, c[0]), t.number(row, c[1]), t.number(row, c[2])};
}

CsvTable read_table(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw InputError(path.string(), 0, "", "file not found");
  return CsvTable::read(path);
}

}  // namespace

ExportData read_cordem_export(const std::filesystem::path& folder) {
  if (!std::filesystem::is_directory(folder))
    throw InputError(folder.string(), 0, "", "not a folder (expected a cordem export with bodies.csv, contacts.csv, body_properties.csv)");
  ExportData data;
  const auto props_path = folder / "body_properties.csv";
  const auto bodies_path = folder / "bodies.csv";
  const auto contacts_path = folder / "contacts.csv";
  data.files = {props_path.string(), bodies_path.string(), contacts_path.string()};
  data.body_file = 1;
  data.contact_file = 2;

  const CsvTable props = read_table(props_path);
  {
    const std::size_t id = props.column("id"), mass = props.column("mass");
    const std::size_t moments[3] = {props.column("i1"), props.column("i2"), props.column("i3")};
    for (std::size_t r = 0; r < props.rows(); ++r) {
      ExportBody b;
      b.id = integer(props, r, id);
      b.mass = props.number(r, mass);
      b.principal_moments = vec(props, r, moments);
      b.source = {0, props.line_of(r)};
      for (const ExportBody& other : data.bodies)
        if (other.id == b.id)
          throw InputError(props.source(), props.line_of(r), "id", fmt::format("body {} listed twice", b.id));
      data.bodies.push_back(b);
    }
  }

  const CsvTable bodies = read_table(bodies_path);
  {
    const std::size_t t = bodies.column("t"), id = bodies.column("id");
    const std::size_t x[3] = {bodies.column("x"), bodies.column("y"), bodies.column("z")};
    const std::size_t q[4] = {bodies.column("qw"), bodies.column("qx"), bodies.column("qy"), bodies.column("qz")};
    const std::size_t v[3] = {bodies.column("vx"), bodies.column("vy"), bodies.column("vz")};
    const std::size_t w[3] = {bodies.column("wx"), bodies.column("wy"), bodies.column("wz")};
    const auto ke = bodies.find_column("ke_trans");
    data.samples.reserve(bodies.rows());
    for (std::size_t r = 0; r < bodies.rows(); ++r) {
      ExportBodySample s;
      s.time = bodies.number(r, t);
      s.id = integer(bodies, r, id);
      s.position = vec(bodies, r, x);
      s.orientation = Quat(bodies.number(r, q[0]), bodies.number(r, q[1]), bodies.number(r, q[2]), bodies.number(r, q[3]));
      s.velocity = vec(bodies, r, v);
      s.angular_velocity = vec(bodies, r, w);
      if (ke) s.translational_energy = bodies.number(r, *ke);
      s.source = {1, bodies.line_of(r)};
      data.samples.push_back(s);
    }
  }

  const CsvTable contacts = read_table(contacts_path);
  {
    const std::size_t t = contacts.column("t"), a = contacts.column("body_a"), b = contacts.column("body_b");
    const std::size_t sa = contacts.column("sphere_a"), sb = contacts.column("sphere_b");
    const std::size_t c[3] = {contacts.column("cx"), contacts.column("cy"), contacts.column("cz")};
    const std::size_t nn[3] = {contacts.column("nx"), contacts.column("ny"), contacts.column("nz")};
    const std::size_t ov = contacts.column("overlap"), fe = contacts.column("fn_elastic"), fd = contacts.column("fn_damping");
    const std::size_t ft[3] = {contacts.column("ftx"), contacts.column("fty"), contacts.column("ftz")};
    data.contacts.reserve(contacts.rows());
    for (std::size_t r = 0; r < contacts.rows(); ++r) {
      ExportContact e;
      e.time = contacts.number(r, t);
      e.body_a = integer(contacts, r, a);
      e.body_b = integer(contacts, r, b);
      e.sphere_a = integer(contacts, r, sa);
      e.sphere_b = integer(contacts, r, sb);
      e.point = vec(contacts, r, c);
      e.normal = vec(contacts, r, nn);
      e.overlap = contacts.number(r, ov);
      e.normal_force = contacts.number(r, fe) + contacts.number(r, fd);
      e.tangential_force = vec(contacts, r, ft);
      e.source = {2, contacts.line_of(r)};
      if (std::abs(e.normal.norm() - 1.0) > 1e-4)
        throw InputError(contacts.source(), contacts.line_of(r), "nx", fmt::format("normal of length {} is not a unit vector", e.normal.norm()));
      if (e.body_b >= 0 && !(e.body_a < e.body_b))
        throw InputError(contacts.source(), contacts.line_of(r), "body_a",
                         fmt::format("body_a = {} must be smaller than body_b = {}", e.body_a, e.body_b));
      data.contacts.push_back(e);
    }
  }
  return data;
}

}  // namespace cordem::io
