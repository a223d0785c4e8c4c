// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// `cordem grain`: builds the wedge maize grain (or reads a template) and reports its mass properties (docs/grain.md).
#include "cli/command_registry.hpp"
#include "cli/commands.hpp"
#include "core/error.hpp"
#include "geometry/clump_template.hpp"
#include "geometry/wedge_grain.hpp"
#include "io/template_csv.hpp"
#include "io/vtk.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace cordem::cli {
namespace {

struct GrainArgs {
  // Millimetres on the command line (the kernel's scale); metres everywhere inside.
  double height_mm = 0;
  double lower_width_mm = 0;
  double upper_width_mm = 0;
  double lower_thickness_mm = 0;
  double upper_thickness_mm = 0;
  int spheres = geometry::kDefaultGrainSpheres;
  double rmin_mm = geometry::kDefaultGrainMinRadius * 1e3;
  std::string template_file;
  std::string template_unit = "m";
  double density = 1164.0;  // kg/m^3, maize, Wang et al. 2020 Table 2
  std::string out;
  bool json = false;
};

nlohmann::json vec_json(const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

// Centres closer than this fraction of the smaller radius count as near-coincident (docs/grain.md).
constexpr double kNearCoincidentFraction = 0.25;

nlohmann::json pair_json(const geometry::SpherePairDistance& p) {
  return {{"spheres", {p.first, p.second}}, {"distance_m", p.distance}, {"distance_over_radius", p.ratio}};
}

geometry::ClumpTemplate build_grain(const GrainArgs& a, geometry::WedgeGrainDims& dims) {
  if (!a.template_file.empty()) {
    return io::read_clump_template_csv(a.template_file, std::filesystem::path(a.template_file).stem().string(),
                                       a.template_unit == "mm" ? 1e-3 : 1.0);
  }
  const auto mm = [](double v) { return v * 1e-3; };
  dims = geometry::WedgeGrainDims{mm(a.height_mm), mm(a.lower_width_mm), mm(a.upper_width_mm),
                                  mm(a.lower_thickness_mm), mm(a.upper_thickness_mm)};
  const double rmin = mm(a.rmin_mm);
  const auto problems = geometry::validate_wedge_grain(dims, a.spheres, rmin);
  if (!problems.empty()) {
    // All problems in one message, so a user fixes them in one go; the key names the first flag.
    std::string message;
    for (std::size_t i = 0; i < problems.size(); ++i)
      message += (i == 0 ? problems[i].message : fmt::format("; --{}: {}", problems[i].field, problems[i].message));
    throw InputError("", 0, "--" + problems.front().field, message);
  }
  try {
    return geometry::wedge_maize_grain(dims, a.spheres, rmin);
  } catch (const std::invalid_argument& e) {
    // Dimensions that pass the checks one by one can still give spheres the mass properties refuse
    // (a radius that underflows to 0, a grain a million radii long).
    throw InputError("", 0, "", fmt::format("the grain these dimensions give is refused: {}", e.what()));
  }
}

// The JSON of --json and the text otherwise.
struct GrainReport {
  nlohmann::json json;
  std::string text;
};

GrainReport grain_report(const GrainArgs& a) {
  if (!std::isfinite(a.density) || !(a.density > 0))
    throw InputError("", 0, "--density", fmt::format("{} is not a positive density (kg/m^3)", a.density));
  geometry::WedgeGrainDims dims{};
  const geometry::ClumpTemplate grain = build_grain(a, dims);
  const double mass = grain.volume * a.density;
  const Vec3 moments = grain.principal_inertia_per_density * a.density;
  const Vec3 box = geometry::principal_extent(grain);
  const auto near = geometry::near_coincident_spheres(grain, kNearCoincidentFraction);
  const auto closest = geometry::closest_sphere_pair(grain);
  const bool has_pair = grain.radius.size() > 1;

  std::vector<std::string> written;
  if (!a.out.empty()) {
    const std::filesystem::path dir(a.out);
    std::filesystem::create_directories(dir);
    io::write_template_csv(dir / "template.csv", grain);
    std::vector<double> index(grain.radius.size());
    std::iota(index.begin(), index.end(), 0.0);
    const std::vector<io::PointDataArray> arrays{io::PointDataArray::scalars("sphere", index)};
    io::write_vtp_spheres(dir / "grain.vtp", grain.local_center, grain.radius, arrays);
    written = {(dir / "template.csv").string(), (dir / "grain.vtp").string()};
  }

  nlohmann::json j;
  j["name"] = grain.name;
  j["source"] = a.template_file.empty() ? "wedge_generator" : "template";
  if (a.template_file.empty()) {
    j["dims_mm"] = {{"H", dims.height * 1e3},           {"W", dims.lower_width * 1e3},
                    {"w", dims.upper_width * 1e3},      {"T", dims.lower_thickness * 1e3},
                    {"t", dims.upper_thickness * 1e3}};
    j["rmin_m"] = a.rmin_mm * 1e-3;
  } else {
    j["template_file"] = a.template_file;
  }
  j["spheres"] = grain.radius.size();
  j["min_radius_m"] = grain.min_radius();
  j["max_radius_m"] = grain.max_radius();
  j["volume_m3"] = grain.volume;
  j["density_kg_m3"] = a.density;
  j["mass_kg"] = mass;
  j["principal_moments_kg_m2"] = vec_json(moments);
  j["bounding_box_m"] = vec_json(box);
  j["bounding_radius_m"] = grain.bounding_radius;
  j["input_centroid_m"] = vec_json(grain.input_centroid);
  const Quat& q = grain.principal_to_input;
  j["principal_to_input_wxyz"] = {q.w(), q.x(), q.y(), q.z()};
  j["near_coincident_fraction"] = kNearCoincidentFraction;
  j["near_coincident_pairs"] = nlohmann::json::array();
  for (const auto& p : near) j["near_coincident_pairs"].push_back(pair_json(p));
  j["closest_pair"] = has_pair ? pair_json(closest) : nlohmann::json(nullptr);
  j["files"] = written;
  std::string text = fmt::format("{}\n", grain.name);
  text += fmt::format("spheres            {} (radius {:.4g} to {:.4g} mm)\n", grain.radius.size(),
                      grain.min_radius() * 1e3, grain.max_radius() * 1e3);
  text += fmt::format("volume             {:.6e} m^3 ({:.4f} mm^3)\n", grain.volume, grain.volume * 1e9);
  text += fmt::format("mass               {:.6e} kg (density {} kg/m^3)\n", mass, a.density);
  text += fmt::format("principal moments  {:.6e} {:.6e} {:.6e} kg m^2\n", moments.x(), moments.y(), moments.z());
  text += fmt::format("bounding box       {:.4f} x {:.4f} x {:.4f} mm (principal axes 1, 2, 3)\n", box.x() * 1e3,
                      box.y() * 1e3, box.z() * 1e3);
  text += fmt::format("bounding radius    {:.4f} mm\n", grain.bounding_radius * 1e3);
  if (has_pair)
    text += fmt::format("closest centres    spheres {} and {}, {:.4f} mm apart ({:.3f} of the smaller radius)\n",
                        closest.first, closest.second, closest.distance * 1e3, closest.ratio);
  text += fmt::format("near-coincident    {} pair(s) closer than {} of the smaller radius{}", near.size(),
                      kNearCoincidentFraction, near.empty() ? "\n" : ":");
  for (const auto& p : near)
    text += fmt::format(" {}-{} ({:.3f})", p.first, p.second, p.ratio);
  if (!near.empty()) text += "\n";
  for (const auto& f : written) text += fmt::format("wrote              {}\n", f);
  return {std::move(j), std::move(text)};
}

CLI::App* add_grain(CLI::App& app, const std::shared_ptr<GrainArgs>& args) {
  const geometry::WedgeGrainDims d = geometry::default_wedge_grain_dims();
  args->height_mm = d.height * 1e3;
  args->lower_width_mm = d.lower_width * 1e3;
  args->upper_width_mm = d.upper_width * 1e3;
  args->lower_thickness_mm = d.lower_thickness * 1e3;
  args->upper_thickness_mm = d.upper_thickness * 1e3;

  CLI::App* cmd = app.add_subcommand("grain", "Wedge maize grain (or a template CSV): volume, mass, principal moments, box");
  std::vector<CLI::Option*> generator;
  generator.push_back(cmd->add_option("--H", args->height_mm, "Height H along the long axis (mm)")->capture_default_str());
  generator.push_back(cmd->add_option("--W", args->lower_width_mm, "Width W at the lower (broad) shoulder (mm)")
                          ->capture_default_str());
  generator.push_back(cmd->add_option("--w", args->upper_width_mm, "Width w at the upper (narrow) shoulder (mm)")
                          ->capture_default_str());
  generator.push_back(cmd->add_option("--T", args->lower_thickness_mm, "Thickness T at the lower shoulder (mm)")
                          ->capture_default_str());
  generator.push_back(cmd->add_option("--t", args->upper_thickness_mm, "Thickness t at the upper shoulder (mm)")
                          ->capture_default_str());
  generator.push_back(cmd->add_option("--spheres", args->spheres, "Number of spheres (at least 4)")->capture_default_str());
  generator.push_back(cmd->add_option("--rmin", args->rmin_mm, "Smallest sphere radius (mm)")->capture_default_str());
  CLI::Option* tmpl = cmd->add_option("--template", args->template_file,
                                      "Template CSV with columns x,y,z,r instead of the generator (any frame)");
  for (CLI::Option* o : generator) tmpl->excludes(o);
  cmd->add_option("--template-unit", args->template_unit, "Length unit of the template CSV")
      ->check(CLI::IsMember({"m", "mm"}))
      ->capture_default_str()
      ->needs(tmpl);
  cmd->add_option("--density", args->density, "Grain density (kg/m^3)")->capture_default_str();
  cmd->add_option("--out", args->out, "Folder for template.csv (principal frame, m) and grain.vtp");
  cmd->add_flag("--json", args->json, "Print the results as one JSON object (SI units)");
  return cmd;
}

const RegisterCommand kRegister([](CLI::App& app) {
  auto args = std::make_shared<GrainArgs>();
  add_grain(app, args)->callback([args] {
    const GrainReport report = grain_report(*args);
    std::fputs(args->json ? (report.json.dump(2) + "\n").c_str() : report.text.c_str(), stdout);
  });
});

}  // namespace

JsonWork declare_grain(CLI::App& app) {
  auto args = std::make_shared<GrainArgs>();
  add_grain(app, args);
  return [args] { return grain_report(*args).json; };
}

}  // namespace cordem::cli
