// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// `cordem grain` end to end: the paper's grain mass, the documented box, files that re-read, bad input (exit 2).
#include "core/types.hpp"
#include "geometry/sampled_mass_properties.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace cordem::testing {
namespace {

namespace fs = std::filesystem;

constexpr double kPaperGrainMass = 3.09e-4;  // kg: weight 0.00303129 N / 9.81 m/s^2 (Wang et al. 2020)

nlohmann::json grain_json(const std::string& args) {
  const CommandResult r = run_cordem("grain --json " + args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

Vec3 vec(const nlohmann::json& j) { return Vec3(j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()); }

// x,y,z,r rows of a template CSV, parsed here without the project's reader.
void read_spheres(const fs::path& file, std::vector<Vec3>& c, std::vector<double>& r) {
  std::ifstream in(file);
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      EXPECT_EQ(line, "x,y,z,r");
      header = true;
      continue;
    }
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream s(line);
    double x, y, z, rad;
    s >> x >> y >> z >> rad;
    c.emplace_back(x, y, z);
    r.push_back(rad);
  }
}

TEST(GrainCommand, DefaultGrainHasThePapersMassAndTheDocumentedBox) {
  const auto j = grain_json("");
  EXPECT_EQ(j.at("spheres").get<int>(), 42);
  EXPECT_NEAR(j.at("mass_kg").get<double>(), kPaperGrainMass, 0.01 * kPaperGrainMass);
  EXPECT_DOUBLE_EQ(j.at("mass_kg").get<double>(), j.at("volume_m3").get<double>() * 1164.0);
  const Vec3 box = vec(j.at("bounding_box_m"));
  const auto& dims = j.at("dims_mm");
  EXPECT_NEAR(box.x() * 1e3, dims.at("H").get<double>(), 0.2);
  EXPECT_NEAR(box.y() * 1e3, dims.at("W").get<double>(), 0.2);
  EXPECT_NEAR(box.z() * 1e3, dims.at("T").get<double>(), 0.2);
  const Vec3 m = vec(j.at("principal_moments_kg_m2"));
  EXPECT_LT(m.x(), m.y());
  EXPECT_LT(m.y(), m.z());
  EXPECT_GE(j.at("min_radius_m").get<double>(), 1.9e-3 * (1 - 1e-12));
}

TEST(GrainCommand, WrittenTemplateMatchesSampledMassPropertiesAndReadsBack) {
  const fs::path dir = scratch_dir("GrainCommand.Out");
  const auto j = grain_json("--out '" + dir.string() + "'");
  ASSERT_TRUE(fs::exists(dir / "template.csv"));
  ASSERT_TRUE(fs::exists(dir / "grain.vtp"));
  EXPECT_NE(slurp(dir / "grain.vtp").find("Name=\"radius\""), std::string::npos);

  std::vector<Vec3> c;
  std::vector<double> r;
  read_spheres(dir / "template.csv", c, r);
  ASSERT_EQ(c.size(), 42u);
  // Independent estimate: stratified sampling of the union, density 1164 kg/m^3.
  const auto mc = geometry::testing::sample_union_of_spheres(c, r, 150, 4242u);
  EXPECT_NEAR(mc.volume * 1164.0, j.at("mass_kg").get<double>(), 5e-3 * j.at("mass_kg").get<double>());
  const Vec3 m = vec(j.at("principal_moments_kg_m2"));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(mc.inertia_per_density(k, k) * 1164.0, m[k], 5e-3 * m[k]) << k;
  EXPECT_LT(mc.centroid.norm(), 5e-5);  // the file's origin is the centre of mass

  // The written template, read back as a template, gives the same grain.
  const auto back = grain_json("--template '" + (dir / "template.csv").string() + "'");
  EXPECT_EQ(back.at("source"), "template");
  EXPECT_NEAR(back.at("volume_m3").get<double>(), j.at("volume_m3").get<double>(), 1e-12 * j.at("volume_m3").get<double>());
  const Vec3 mb = vec(back.at("principal_moments_kg_m2"));
  EXPECT_LT((mb - m).norm(), 1e-10 * m.norm());
  EXPECT_LT(vec(back.at("input_centroid_m")).norm(), 1e-15);
}

TEST(GrainCommand, CustomDimensionsAndMillimetreTemplates) {
  const auto j = grain_json("--H 11 --W 8 --w 5 --T 5.2 --t 4 --spheres 30 --rmin 2");
  const Vec3 box = vec(j.at("bounding_box_m"));
  EXPECT_NEAR(box.x(), 11e-3, 0.2e-3);
  EXPECT_NEAR(box.y(), 8e-3, 0.2e-3);
  EXPECT_NEAR(box.z(), 5.2e-3, 0.2e-3);
  EXPECT_EQ(j.at("spheres").get<int>(), 30);

  // Two touching spheres given in millimetres: exactly twice one sphere.
  const fs::path dir = scratch_dir("GrainCommand.Mm");
  std::ofstream(dir / "two.csv") << "# two spheres, mm\nx,y,z,r\n0,0,0,2\n4,0,0,2\n";
  const auto two = grain_json("--template '" + (dir / "two.csv").string() + "' --template-unit mm --density 1000");
  EXPECT_NEAR(two.at("volume_m3").get<double>(), 2 * 4.0 / 3.0 * kPi * 8e-9, 1e-20);
  EXPECT_NEAR(two.at("mass_kg").get<double>(), 1000 * 2 * 4.0 / 3.0 * kPi * 8e-9, 1e-17);
}

TEST(GrainCommand, TextOutputReportsTheSameMass) {
  const CommandResult r = run_cordem("grain");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = grain_json("");
  const std::size_t at = r.out.find("mass ");
  ASSERT_NE(at, std::string::npos) << r.out;
  const double mass = std::stod(r.out.substr(r.out.find_first_not_of(' ', at + 4)));
  EXPECT_NEAR(mass, j.at("mass_kg").get<double>(), 1e-6 * mass);
  EXPECT_NE(r.out.find("bounding box"), std::string::npos);
  EXPECT_NE(r.out.find("principal moments"), std::string::npos);
}

TEST(GrainCommand, NearCoincidentPairsAreThoseTheTemplateFileGives) {
  // The sphere pairs closer than a quarter of the smaller radius, computed here from the checked-in default
  // template, must be the ones `cordem grain` reports; and its closest pair the one with the smallest ratio.
  std::vector<Vec3> c;
  std::vector<double> r;
  read_spheres(source_dir() / "data" / "grain" / "wedge_maize_42.csv", c, r);
  ASSERT_EQ(c.size(), 42u);
  std::vector<std::pair<std::size_t, std::size_t>> expected;
  double best = 1e300;
  std::pair<std::size_t, std::size_t> closest;
  for (std::size_t i = 0; i < c.size(); ++i)
    for (std::size_t k = i + 1; k < c.size(); ++k) {
      const double ratio = (c[i] - c[k]).norm() / std::min(r[i], r[k]);
      if (ratio < 0.25) expected.emplace_back(i, k);
      if (ratio < best) best = ratio, closest = {i, k};
    }
  const auto j = grain_json("");
  EXPECT_DOUBLE_EQ(j.at("near_coincident_fraction").get<double>(), 0.25);
  const auto& pairs = j.at("near_coincident_pairs");
  ASSERT_EQ(pairs.size(), expected.size()) << pairs.dump();
  for (std::size_t n = 0; n < expected.size(); ++n) {
    EXPECT_EQ(pairs[n].at("spheres").at(0).get<std::size_t>(), expected[n].first);
    EXPECT_EQ(pairs[n].at("spheres").at(1).get<std::size_t>(), expected[n].second);
  }
  EXPECT_EQ(j.at("closest_pair").at("spheres").at(0).get<std::size_t>(), closest.first);
  EXPECT_NEAR(j.at("closest_pair").at("distance_over_radius").get<double>(), best, 1e-9);

  // A template with one pair 0.1 r apart (and a third sphere well clear) reports that pair, in the text too.
  const auto dir = scratch_dir("GrainCommand.NearCoincident");
  std::ofstream(dir / "t.csv") << "x,y,z,r\n0,0,0,0.002\n0.0002,0,0,0.002\n0.003,0,0,0.002\n";
  const auto t = grain_json("--template " + (dir / "t.csv").string());
  ASSERT_EQ(t.at("near_coincident_pairs").size(), 1u);
  EXPECT_NEAR(t.at("near_coincident_pairs")[0].at("distance_m").get<double>(), 0.0002, 1e-12);
  const CommandResult text = run_cordem("grain --template " + (dir / "t.csv").string());
  EXPECT_NE(text.out.find("near-coincident    1 pair(s)"), std::string::npos) << text.out;
}

// Exit status 2 and the expected `path:line: key: message` start.
void expect_bad_input(const std::string& args, const std::string& message_start) {
  const CommandResult r = run_cordem("grain " + args);
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out << r.err;
  EXPECT_EQ(r.err.rfind(message_start, 0), 0u) << args << "\nstderr: " << r.err;
}

TEST(GrainCommand, BadInputExitsWithStatusTwoAndSaysWhy) {
  expect_bad_input("--H -12", "<input>: --H: -12 mm is not a positive length");
  expect_bad_input("--W 0", "<input>: --W: 0 mm is not a positive length");
  expect_bad_input("--w 9", "<input>: --w: upper width w = 9 mm exceeds lower width W = 8.4 mm");
  expect_bad_input("--t 3", "<input>: --t: upper thickness t = 3 mm is less than 2 rmin = 3.8 mm");
  expect_bad_input("--H 4", "<input>: --H: height H = 4 mm leaves no room");
  expect_bad_input("--spheres 0", "<input>: --spheres: 0 spheres: a wedge grain needs at least 4");
  expect_bad_input("--density -1", "<input>: --density: -1 is not a positive density");
  // Bounded work: the exact mass properties cost ~n², so a count a user cannot mean is refused, not run.
  expect_bad_input("--spheres 100000000", "<input>: --spheres: 100000000 spheres: at most 5000");
  // Each dimension passes its own check, but the spheres they give would not (a radius underflowing to 0,
  // a grain spanning more than a million radii).
  expect_bad_input("--t 1e-300 --rmin 1e-301", "<input>: the grain these dimensions give is refused: sphere");
  expect_bad_input("--H 1e300", "<input>: the grain these dimensions give is refused: sphere centres span");
  // Several problems at once are all reported.
  const CommandResult both = run_cordem("grain --H -1 --spheres 2");
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_NE(both.err.find("--spheres"), std::string::npos) << both.err;

  const fs::path dir = scratch_dir("GrainCommand.Bad");
  expect_bad_input("--template '" + (dir / "missing.csv").string() + "'", (dir / "missing.csv").string() + ":");
  std::ofstream(dir / "neg.csv") << "x,y,z,r\n0,0,0,1e-3\n1e-3,0,0,-2e-3\n";
  expect_bad_input("--template '" + (dir / "neg.csv").string() + "'",
                   (dir / "neg.csv").string() + ":3: r: radius -2e-3 is not positive");
  std::ofstream(dir / "far.csv") << "x,y,z,r\n0,0,0,1e-3\n1e300,0,0,1e-3\n";
  expect_bad_input("--template '" + (dir / "far.csv").string() + "'", (dir / "far.csv").string() + ": sphere centres span");
  std::ofstream(dir / "nocol.csv") << "x,y,r\n0,0,1e-3\n";
  expect_bad_input("--template '" + (dir / "nocol.csv").string() + "'",
                   (dir / "nocol.csv").string() + ":1: z: missing column");
  // A template excludes the generator's flags (a parse error, also status 2).
  const CommandResult mixed = run_cordem("grain --template '" + (dir / "neg.csv").string() + "' --H 12");
  EXPECT_EQ(mixed.exit_code, 2);
  EXPECT_NE(mixed.err.find("excludes"), std::string::npos) << mixed.err;
}

}  // namespace
}  // namespace cordem::testing
