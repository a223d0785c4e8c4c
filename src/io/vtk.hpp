// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Minimal VTK XML writers (ASCII .vtp PolyData and .pvd collections) for viewing grains and walls in ParaView.
#pragma once

#include "core/types.hpp"
#include "geometry/triangle.hpp"

#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace cordem::io {

/// A named data array, point-major (or cell-major for cell data): components (1 = scalar, 3 = vector) values per
/// point (cell).
struct PointDataArray {
  std::string name;
  int components = 1;
  std::vector<double> values;

  static PointDataArray scalars(std::string name, std::span<const double> values);
  static PointDataArray vectors(std::string name, std::span<const Vec3> values);
};

/// Points as VTK vertices with point data. Throws std::invalid_argument for an array whose size does
/// not match the points, a component count other than 1 or 3, an empty or repeated name, or a
/// value that is not finite (the ASCII VTK reader cannot read "nan"); std::runtime_error on I/O failure.
void write_vtp_points(const std::filesystem::path& path, std::span<const Vec3> points,
                      std::span<const PointDataArray> arrays = {});

/// Spheres as points with a "radius" array. In ParaView: Glyph filter, type Sphere, scale array
/// "radius", scale factor 2 (the glyph sphere has radius 0.5).
void write_vtp_spheres(const std::filesystem::path& path, std::span<const Vec3> centers,
                       std::span<const double> radii, std::span<const PointDataArray> arrays = {});

/// A triangle mesh as VTK polygons (walls, STL geometry), with optional cell data (one value per triangle).
void write_vtp_mesh(const std::filesystem::path& path, const geometry::TriangleMesh& mesh,
                    std::span<const PointDataArray> cell_arrays = {});

/// One entry of a ParaView time series: the file name is written as given (relative to the .pvd).
struct PvdEntry {
  double time;
  std::string file;
};

/// A .pvd collection listing the files of a time series.
void write_pvd(const std::filesystem::path& path, std::span<const PvdEntry> entries);

/// One named block of a multiblock file: the file name is written as given (relative to the .vtm).
struct VtmBlock {
  std::string name;
  std::string file;
};

/// A .vtm multiblock collection: one source in ParaView whose blocks keep their names (the walls of a scene).
void write_vtm(const std::filesystem::path& path, std::span<const VtmBlock> blocks);

}  // namespace cordem::io
