// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// VTK XML output, written by hand: the format needs a few tags, and linking the VTK library for
// that would be a heavy dependency that Debian's CI image would have to carry.
#include "io/vtk.hpp"

#include "core/atomic_file.hpp"
#include "io/csv.hpp"

#include <cmath>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

namespace cordem::io {

namespace {

std::string xml_escape(std::string_view s) {
  std::string out;
  for (char ch : s) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += ch;
    }
  }
  return out;
}

void append_values(std::string& out, std::span<const double> values, int per_line) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    out += (i % static_cast<std::size_t>(per_line) == 0) ? "\n          " : " ";
    out += format_double(values[i]);
  }
  out += "\n        ";
}

void append_indices(std::string& out, std::size_t count, std::size_t step, bool offsets) {
  // connectivity 0..count-1, or offsets step, 2 step, ...
  for (std::size_t i = 0; i < count; ++i) {
    out += (i % 12 == 0) ? "\n          " : " ";
    out += fmt::format("{}", offsets ? (i + 1) * step : i);
  }
  out += "\n        ";
}

void check_finite(std::span<const double> values, const std::string& what) {
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw std::invalid_argument(fmt::format("VTK output: {} value {} is {}", what, i, values[i]));
}

std::vector<double> flatten(std::span<const Vec3> v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const Vec3& p : v) out.insert(out.end(), {p.x(), p.y(), p.z()});
  return out;
}

void validate_arrays(std::span<const PointDataArray> arrays, std::size_t points) {
  std::set<std::string> names;
  for (const PointDataArray& a : arrays) {
    if (a.name.empty()) throw std::invalid_argument("VTK output: a point-data array has no name");
    if (!names.insert(a.name).second)
      throw std::invalid_argument(fmt::format("VTK output: point-data array '{}' appears twice", a.name));
    if (a.components != 1 && a.components != 3)
      throw std::invalid_argument(
          fmt::format("VTK output: array '{}' has {} components (1 or 3 supported)", a.name, a.components));
    if (a.values.size() != static_cast<std::size_t>(a.components) * points)
      throw std::invalid_argument(fmt::format("VTK output: array '{}' has {} values for {} points of {} components",
                                              a.name, a.values.size(), points, a.components));
    check_finite(a.values, "array '" + a.name + "'");
  }
}

const char* kHeader =
    "<?xml version=\"1.0\"?>\n"
    "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
    "  <PolyData>\n";
const char* kFooter = "    </Piece>\n  </PolyData>\n</VTKFile>\n";

void append_points(std::string& out, const std::vector<double>& xyz) {
  out += "      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">";
  append_values(out, xyz, 3);
  out += "</DataArray>\n      </Points>\n";
}

void append_data_arrays(std::string& out, const char* tag, std::span<const PointDataArray> arrays) {
  out += fmt::format("      <{}>\n", tag);
  for (const PointDataArray& a : arrays) {
    out += fmt::format("        <DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"ascii\">",
                       xml_escape(a.name), a.components);
    append_values(out, a.values, a.components == 1 ? 6 : 3);
    out += "</DataArray>\n";
  }
  out += fmt::format("      </{}>\n", tag);
}

}  // namespace

PointDataArray PointDataArray::scalars(std::string name, std::span<const double> values) {
  return PointDataArray{std::move(name), 1, std::vector<double>(values.begin(), values.end())};
}

PointDataArray PointDataArray::vectors(std::string name, std::span<const Vec3> values) {
  return PointDataArray{std::move(name), 3, flatten(values)};
}

void write_vtp_points(const std::filesystem::path& path, std::span<const Vec3> points,
                      std::span<const PointDataArray> arrays) {
  validate_arrays(arrays, points.size());
  const std::vector<double> xyz = flatten(points);
  check_finite(xyz, "point coordinate");
  const std::size_t n = points.size();
  std::string out = kHeader;
  out += fmt::format(
      "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
      "NumberOfPolys=\"0\">\n",
      n, n);
  append_data_arrays(out, "PointData", arrays);
  append_points(out, xyz);
  // One vertex cell per point, so that ParaView draws the points and glyphs them.
  out += "      <Verts>\n        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">";
  append_indices(out, n, 1, false);
  out += "</DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">";
  append_indices(out, n, 1, true);
  out += "</DataArray>\n      </Verts>\n";
  out += kFooter;
  write_file_atomic(path, out);
}

void write_vtp_spheres(const std::filesystem::path& path, std::span<const Vec3> centers,
                       std::span<const double> radii, std::span<const PointDataArray> arrays) {
  if (radii.size() != centers.size())
    throw std::invalid_argument(fmt::format("VTK output: {} centres but {} radii", centers.size(), radii.size()));
  std::vector<PointDataArray> all;
  all.push_back(PointDataArray::scalars("radius", radii));
  all.insert(all.end(), arrays.begin(), arrays.end());
  write_vtp_points(path, centers, all);
}

void write_vtp_mesh(const std::filesystem::path& path, const geometry::TriangleMesh& mesh,
                    std::span<const PointDataArray> cell_arrays) {
  validate_arrays(cell_arrays, mesh.triangles.size());
  const std::vector<double> xyz = flatten(mesh.vertices);
  check_finite(xyz, "vertex coordinate");
  std::string out = kHeader;
  out += fmt::format(
      "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
      "NumberOfPolys=\"{}\">\n",
      mesh.vertices.size(), mesh.triangles.size());
  if (!cell_arrays.empty()) append_data_arrays(out, "CellData", cell_arrays);
  append_points(out, xyz);
  out += "      <Polys>\n        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">";
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    if (tri[0] >= mesh.vertices.size() || tri[1] >= mesh.vertices.size() || tri[2] >= mesh.vertices.size())
      throw std::invalid_argument(fmt::format("VTK output: triangle {} indexes a missing vertex", t));
    out += fmt::format("\n          {} {} {}", tri[0], tri[1], tri[2]);
  }
  out += "\n        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">";
  append_indices(out, mesh.triangles.size(), 3, true);
  out += "</DataArray>\n      </Polys>\n";
  out += kFooter;
  write_file_atomic(path, out);
}

void write_pvd(const std::filesystem::path& path, std::span<const PvdEntry> entries) {
  std::string out =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  for (const PvdEntry& e : entries) {
    if (!std::isfinite(e.time)) throw std::invalid_argument(fmt::format("PVD output: time {} is not finite", e.time));
    out += fmt::format("    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n", format_double(e.time),
                       xml_escape(e.file));
  }
  out += "  </Collection>\n</VTKFile>\n";
  write_file_atomic(path, out);
}

void write_vtm(const std::filesystem::path& path, std::span<const VtmBlock> blocks) {
  std::string out =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"vtkMultiBlockDataSet\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      "  <vtkMultiBlockDataSet>\n";
  for (std::size_t i = 0; i < blocks.size(); ++i)
    out += fmt::format("    <DataSet index=\"{}\" name=\"{}\" file=\"{}\"/>\n", i, xml_escape(blocks[i].name),
                       xml_escape(blocks[i].file));
  out += "  </vtkMultiBlockDataSet>\n</VTKFile>\n";
  write_file_atomic(path, out);
}

}  // namespace cordem::io
