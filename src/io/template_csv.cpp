// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Reading and writing clump template CSV files.
#include "io/template_csv.hpp"

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/csv.hpp"

#include <cmath>

#include <fmt/format.h>

#include <stdexcept>

namespace cordem::io {

namespace {

SphereList spheres_of(const CsvTable& table, double length_unit) {
  if (!std::isfinite(length_unit) || !(length_unit > 0))
    throw InputError(table.source(), 0, "length_unit", fmt::format("{} is not a positive length", length_unit));
  const std::size_t cx = table.column("x");
  const std::size_t cy = table.column("y");
  const std::size_t cz = table.column("z");
  const std::size_t cr = table.column("r");
  SphereList out;
  for (std::size_t row = 0; row < table.rows(); ++row) {
    const Vec3 c(table.number(row, cx), table.number(row, cy), table.number(row, cz));
    const double r = table.number(row, cr);
    if (!(r > 0))
      throw InputError(table.source(), table.line_of(row), "r", fmt::format("radius {} is not positive", table.cell(row, cr)));
    out.centers.push_back(c * length_unit);
    out.radii.push_back(r * length_unit);
  }
  if (out.centers.empty()) throw InputError(table.source(), 0, "", "the template has no spheres (no data rows)");
  return out;
}

}  // namespace

SphereList parse_template_csv(std::string_view text, const std::string& source_name, double length_unit) {
  return spheres_of(CsvTable::parse(text, source_name), length_unit);
}

SphereList read_template_csv(const std::filesystem::path& path, double length_unit) {
  return spheres_of(CsvTable::read(path), length_unit);
}

geometry::ClumpTemplate read_clump_template_csv(const std::filesystem::path& path, const std::string& name,
                                                double length_unit) {
  const SphereList s = read_template_csv(path, length_unit);
  try {
    return geometry::make_clump_template(name, s.centers, s.radii);
  } catch (const std::invalid_argument& e) {
    throw InputError(path.string(), 0, "", e.what());
  }
}

geometry::ClumpTemplate parse_clump_template_csv(std::string_view text, const std::string& source_name,
                                                 const std::string& name, double length_unit) {
  const SphereList s = parse_template_csv(text, source_name, length_unit);
  try {
    return geometry::make_clump_template(name, s.centers, s.radii);
  } catch (const std::invalid_argument& e) {
    throw InputError(source_name, 0, "", e.what());
  }
}

void write_template_csv(const std::filesystem::path& path, const geometry::ClumpTemplate& clump) {
  std::string out;
  out += fmt::format("# cordem clump template: {}\n", clump.name);
  out += "# sphere centres in the principal frame (origin at the centre of mass), metres\n";
  out += fmt::format("# volume of the union: {} m^3\n", format_double(clump.volume));
  out += fmt::format("# principal moments per unit density (ascending): {} {} {} m^5\n",
                     format_double(clump.principal_inertia_per_density.x()),
                     format_double(clump.principal_inertia_per_density.y()),
                     format_double(clump.principal_inertia_per_density.z()));
  out += csv_line({"x", "y", "z", "r"});
  for (std::size_t i = 0; i < clump.local_center.size(); ++i) {
    const Vec3& c = clump.local_center[i];
    out += csv_line({format_double(c.x()), format_double(c.y()), format_double(c.z()), format_double(clump.radius[i])});
  }
  write_file_atomic(path, out);
}

}  // namespace cordem::io
