// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Clump template files: one sphere per row, header x,y,z,r, lengths in metres.
#pragma once

#include "core/types.hpp"
#include "geometry/clump_template.hpp"

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace cordem::io {

/// Sphere centres and radii as read from a template file (in the file's own frame).
struct SphereList {
  std::vector<Vec3> centers;
  std::vector<double> radii;
};

/// Reads a template CSV: columns x, y, z, r (any order; other columns are ignored, '#' lines are
/// comments). Values are multiplied by length_unit (metres per file unit). Throws InputError naming
/// file, line and column for a missing column, a bad number, a radius that is not positive, or a
/// file without spheres.
SphereList read_template_csv(const std::filesystem::path& path, double length_unit = 1.0);
SphereList parse_template_csv(std::string_view text, const std::string& source_name, double length_unit = 1.0);

/// Reads a template CSV and builds its clump template (mass properties included), named name.
/// Throws InputError naming the file for spheres the mass properties refuse (see union_of_spheres).
geometry::ClumpTemplate read_clump_template_csv(const std::filesystem::path& path, const std::string& name,
                                                double length_unit = 1.0);
/// The same from a file's text (source_name names it in messages).
geometry::ClumpTemplate parse_clump_template_csv(std::string_view text, const std::string& source_name,
                                                 const std::string& name, double length_unit = 1.0);

/// Writes the template's spheres in its principal frame (x,y,z,r in metres), with comment lines
/// giving its name, volume and principal moments; atomically.
void write_template_csv(const std::filesystem::path& path, const geometry::ClumpTemplate& clump);

}  // namespace cordem::io
