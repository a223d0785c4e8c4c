// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// `cordem analyze` end to end: the three formats, JSON equal to the library's, and every bad-input class (exit 2).
#include "analysis/collision_analysis.hpp"
#include "analysis/collision_json.hpp"
#include "analysis/cordem_writer.hpp"
#include "analysis/two_body_impact.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>
#include <vector>

namespace cordem {
namespace {

namespace fs = std::filesystem;
using testing::run_cordem;
using testing::scratch_dir;
using testing::slurp;
using testing::source_dir;

const analysis::testing::TwoBodyCase kCase{};

fs::path write_folder(const std::string& name) {
  const fs::path dir = scratch_dir(name);
  analysis::testing::write_cordem_export(analysis::testing::two_body_record(kCase), dir);
  return dir;
}

std::vector<std::string> lines(const fs::path& p) {
  std::istringstream in(slurp(p));
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

void write_lines(const fs::path& p, const std::vector<std::string>& ls) {
  std::ofstream out(p);
  for (const auto& l : ls) out << l << "\n";
}

/// Replaces field `col` (0-based) of line `line` (1-based).
void set_field(const fs::path& p, std::size_t line, std::size_t col, const std::string& value) {
  auto ls = lines(p);
  std::vector<std::string> f;
  std::stringstream ss(ls[line - 1]);
  for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
  f[col] = value;
  std::string joined;
  for (std::size_t k = 0; k < f.size(); ++k) joined += (k ? "," : "") + f[k];
  ls[line - 1] = joined;
  write_lines(p, ls);
}

void expect_bad_input(const std::string& args, const std::string& stderr_start) {
  const auto r = run_cordem("analyze " + args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err.rfind(stderr_start, 0), 0u) << "stderr: " << r.err << "expected start: " << stderr_start;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(AnalyzeCommand, JsonEqualsTheLibraryResult) {
  const fs::path dir = write_folder("analyze_json");
  const auto r = run_cordem("analyze " + dir.string() + " --json --friction 0.372");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["collisions"].size(), 1u);
  const auto& c = j["collisions"][0];
  EXPECT_EQ(c["source"], dir.string());
  analysis::AnalysisOptions o;
  o.friction_coefficient = 0.372;
  const auto lib = analysis::to_json(analysis::analyze_collision(analysis::testing::two_body_record(kCase), o));
  for (const char* k : {"energetic", "energetic_direct_work", "energetic_recorded_ratio", "energetic_pair_sum",
                        "kinetic", "kinematic", "kinematic_centroid"})
    EXPECT_NEAR(c["cor"][k].get<double>(), lib["cor"][k].get<double>(), 1e-12) << k;
  for (const char* k : {"duration_s", "compression_s", "peak_normal_force_N"})
    EXPECT_NEAR(c["contact"][k].get<double>(), lib["contact"][k].get<double>(), 1e-9 * std::abs(lib["contact"][k].get<double>()))
        << k;
  EXPECT_EQ(c["stages"].size(), lib["stages"].size());
  EXPECT_NEAR(c["cor"]["energetic_direct_work"].get<double>(), kCase.e, 0.01 * kCase.e);
}

TEST(AnalyzeCommand, TableNamesEveryFigure) {
  const fs::path dir = write_folder("analyze_table");
  const auto r = run_cordem("analyze " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* s : {"energetic (Eq. 31", "direct work", "kinetic", "kinematic at contact point", "duration",
                        "peak normal force", "stages", "friction coefficient (estimated)"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
}

TEST(AnalyzeCommand, ACorWithoutAValueCarriesItsReasonInJsonAndTable) {
  // f_s = 8 turns Eq. 27's C negative through most of the compression (tests/analysis/cor_note_test.cpp).
  const fs::path dir = write_folder("analyze_note");
  const auto r = run_cordem("analyze " + dir.string() + " --json --friction 8");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto parsed = nlohmann::json::parse(r.out);
  const auto& c = parsed["collisions"][0];
  EXPECT_TRUE(c["cor"]["energetic"].is_null());
  EXPECT_EQ(c["cor"]["energetic_note"], "compression_work_nonnegative");
  EXPECT_FALSE(c["cor"]["energetic_note_text"].get<std::string>().empty());
  EXPECT_NEAR(c["cor"]["energetic_direct_work"].get<double>(), kCase.e, 0.01 * kCase.e);
  const auto t = run_cordem("analyze " + dir.string() + " --friction 8");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("no value (compression_work_nonnegative)"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("note: energetic has no value (compression_work_nonnegative)"), std::string::npos) << t.out;
  // With the contact's own f_s every figure has a value and the note is null.
  const auto ok = run_cordem("analyze " + dir.string() + " --json --friction 0.372");
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const auto parsed_ok = nlohmann::json::parse(ok.out);
  const auto& d = parsed_ok["collisions"][0];
  EXPECT_TRUE(d["cor"]["energetic_note"].is_null());
  EXPECT_TRUE(d["cor"]["notes"].empty());
}

TEST(AnalyzeCommand, ReadsLiggghtsAndEdem) {
  const auto l = run_cordem("analyze --format liggghts " +
                            (source_dir() / "tests/data/analysis/liggghts_head_on/in.head_on").string() + " --json");
  ASSERT_EQ(l.exit_code, 0) << l.err;
  EXPECT_NEAR(nlohmann::json::parse(l.out)["collisions"][0]["cor"]["energetic"].get<double>(), 0.5, 0.0025);
  const auto e = run_cordem("analyze --format edem --map " + (source_dir() / "examples/edem/map.toml").string() + " " +
                            (source_dir() / "examples/edem").string() + " --json");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_NEAR(nlohmann::json::parse(e.out)["collisions"][0]["cor"]["energetic_direct_work"].get<double>(), 0.5, 0.005);
}

TEST(AnalyzeCommand, MissingColumn) {
  const fs::path dir = write_folder("analyze_missing_column");
  auto ls = lines(dir / "bodies.csv");
  for (auto& l : ls) l = l.substr(0, l.rfind(','));  // drop ke_rot ...
  for (auto& l : ls) l = l.substr(0, l.rfind(','));  // ... and ke_trans ...
  for (auto& l : ls) l = l.substr(0, l.rfind(','));  // ... and wz
  write_lines(dir / "bodies.csv", ls);
  expect_bad_input(dir.string(), (dir / "bodies.csv").string() + ":1: wz: missing column");
}

TEST(AnalyzeCommand, NonMonotonicTime) {
  const fs::path dir = write_folder("analyze_time");
  auto ls = lines(dir / "bodies.csv");
  std::swap(ls[5], ls[7]);  // the third sample's rows (lines 6-7) change places with the fourth's first row
  write_lines(dir / "bodies.csv", ls);
  expect_bad_input(dir.string(), (dir / "bodies.csv").string() + ":7: t: time ");
}

TEST(AnalyzeCommand, FewerThanThreeSamplesInContact) {
  const fs::path dir = write_folder("analyze_few");
  auto ls = lines(dir / "contacts.csv");
  ls.resize(3);  // header + 2 contact rows
  write_lines(dir / "contacts.csv", ls);
  expect_bad_input(dir.string(), (dir / "contacts.csv").string() + ":2: t: only 2 sample(s) in contact");
}

TEST(AnalyzeCommand, NoContactAtAll) {
  const fs::path dir = write_folder("analyze_none");
  write_lines(dir / "contacts.csv", {lines(dir / "contacts.csv").front()});
  expect_bad_input(dir.string(), (dir / "contacts.csv").string() + ": no contact between two bodies");
}

TEST(AnalyzeCommand, NotANumber) {
  const fs::path dir = write_folder("analyze_nan");
  set_field(dir / "bodies.csv", 4, 9, "nan");  // vx of body 7 at the second sample
  expect_bad_input(dir.string(), (dir / "bodies.csv").string() + ":4: vx: 'nan' is not finite");
}

TEST(AnalyzeCommand, InconsistentMasses) {
  const fs::path dir = write_folder("analyze_mass");
  set_field(dir / "body_properties.csv", 2, 3, "0.00035");  // body 7 is heavier than its kinetic energies say
  expect_bad_input(dir.string(), (dir / "bodies.csv").string() + ":2: ke_trans: inconsistent mass of body 7");
  set_field(dir / "body_properties.csv", 2, 3, "-1");
  expect_bad_input(dir.string(), (dir / "body_properties.csv").string() + ":2: mass: body 7 has mass -1");
}

TEST(AnalyzeCommand, MissingFileAndBadFlags) {
  const fs::path dir = write_folder("analyze_flags");
  fs::remove(dir / "contacts.csv");
  expect_bad_input(dir.string(), (dir / "contacts.csv").string() + ": file not found");
  expect_bad_input("--format edem " + dir.string(), "cordem analyze: --map: --format edem needs a column map");
  expect_bad_input("--bodies 1,2,3 " + dir.string(), "cordem analyze: --bodies: give two body ids");
  const fs::path script = scratch_dir("analyze_multisphere") / "in.ms";
  std::ofstream(script) << "timestep 1e-7\nfix ms all multisphere\n";
  expect_bad_input("--format liggghts " + script.string(),
                   script.string() + ": dump: fix multisphere, but no 'dump ... local' of compute multisphere");
}

}  // namespace
}  // namespace cordem
