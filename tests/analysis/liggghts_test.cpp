// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// A committed LIGGGHTS 3.8 head-on collision, analysed by cordem, gives the input e; script errors are named.
#include "analysis/collision_analysis.hpp"
#include "analysis/export_record.hpp"
#include "core/error.hpp"
#include "io/liggghts_dump.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

namespace cordem::analysis {
namespace {

namespace fs = std::filesystem;
using cordem::testing::scratch_dir;
using cordem::testing::slurp;
using cordem::testing::source_dir;

fs::path data_dir() { return source_dir() / "tests/data/analysis/liggghts_head_on"; }

void expect_head_on_gives_input_e(const fs::path& script) {
  const auto records = records_from_export(io::read_liggghts_run(script));
  ASSERT_EQ(records.size(), 1u);
  AnalysisOptions o;
  o.friction_coefficient = 0.372;
  const CollisionResult r = analyze_collision(records.front(), o);
  const double e = 0.5;  // coefficientRestitution of the script
  // Stronge: for a central collision every definition coincides; LIGGGHTS' Hertz damping reproduces e.
  for (double v : {r.cor.energetic, r.cor.energetic_direct_work, r.cor.energetic_recorded_ratio, r.cor.kinetic,
                   r.cor.kinematic, r.cor.kinematic_centroid})
    EXPECT_NEAR(v, e, 0.005 * e);
  EXPECT_NEAR(r.cor.energetic, r.cor.kinematic_centroid, 1e-9);  // C constant: Eq. 30 sums to the velocity ratio
  EXPECT_EQ(r.contact.vcz_crossings, 1);
  EXPECT_DOUBLE_EQ(r.contact.approach_velocity, -0.9);
  // Hertz contact time of two spheres (R = 2 mm, E = 2.6e8, nu = 0.4, 1164 kg/m^3) at 0.9 m/s, elastic value
  // 2.87 (m*^2 / (R* E*^2 v))^(1/5) = 80.9 us; damping (e = 0.5) lengthens it.
  const double mass = 1164.0 * 4.0 / 3.0 * M_PI * 8e-9, estar = 2.6e8 / (2 * (1 - 0.16));
  const double elastic = 2.87 * std::pow((mass / 2) * (mass / 2) / (1e-3 * estar * estar * 0.9), 0.2);
  EXPECT_GT(r.contact.duration, elastic);
  EXPECT_LT(r.contact.duration, 1.2 * elastic);
}

TEST(Liggghts, CommittedHeadOnRunGivesInputRestitution) { expect_head_on_gives_input_e(data_dir() / "in.head_on"); }

TEST(Liggghts, CommittedOutputComesFromTheExampleScript) {
  EXPECT_EQ(slurp(data_dir() / "in.head_on"), slurp(source_dir() / "examples/liggghts/in.head_on"));
}

TEST(Liggghts, FreshRunOfTheExampleGivesInputRestitution) {
  if (cordem::testing::run_shell("command -v liggghts").exit_code != 0) GTEST_SKIP() << "liggghts not installed";
  const fs::path dir = scratch_dir("liggghts_fresh_run");
  fs::copy_file(source_dir() / "examples/liggghts/in.head_on", dir / "in.head_on");
  const auto run = cordem::testing::run_shell("cd " + dir.string() + " && liggghts -in in.head_on -log none > out.txt");
  ASSERT_EQ(run.exit_code, 0) << slurp(dir / "out.txt");
  expect_head_on_gives_input_e(dir / "in.head_on");
}

TEST(Liggghts, MultisphereClumpsAreReadWithTheirOrientation) {
  const fs::path dir = source_dir() / "tests/data/analysis/liggghts_multisphere";
  EXPECT_EQ(slurp(dir / "in.multisphere"), slurp(source_dir() / "examples/liggghts/in.multisphere"));
  const auto records = records_from_export(io::read_liggghts_run(dir / "in.multisphere"));
  ASSERT_EQ(records.size(), 1u);
  const CollisionRecord& rec = records.front();
  // Clump of two spheres (r = 2 mm) 3 mm apart: the long principal axis has the smallest moment.
  const Vec3 m = rec.body[0].principal_moments;
  EXPECT_LT(m.x(), 0.5 * m.y());
  // Orientation convention (quat = w, i, j, k, body -> space): each touching sphere's centre, found from the
  // contact point, normal and overlap, sits at +-1.5 mm on the body's first principal axis.
  int checked = 0;
  for (const Sample& s : rec.samples)
    for (const PairContact& c : s.contacts)
      for (int i = 0; i < 2; ++i) {
        const double side = i == 0 ? 1.0 : -1.0;  // the normal points into body 1
        const Vec3 centre = c.point + side * (0.002 - c.overlap / 2) * c.normal;
        const auto& b = s.body[static_cast<std::size_t>(i)];
        const Vec3 local = b.orientation.conjugate() * (centre - b.position);
        EXPECT_NEAR(std::abs(local.x()), 1.5e-3, 2e-5);
        EXPECT_LT(local.tail<2>().norm(), 2e-5);  // LIGGGHTS' Monte Carlo centre of mass is good to ~1e-5 m
        ++checked;
      }
  EXPECT_GT(checked, 100);
  AnalysisOptions o;
  o.friction_coefficient = 0.372;
  const CollisionResult r = analyze_collision(rec, o);
  // Each sphere pair follows LIGGGHTS' Hertz law with e = 0.5, whose normal work gives Stronge's e.
  EXPECT_NEAR(r.cor.energetic_direct_work, 0.5, 0.01);
  EXPECT_NEAR(r.cor.kinetic, 0.5, 0.01);
  // Eccentric and frictional: the paper's sliding form and the kinematic COR are not e.
  EXPECT_GT(std::abs(r.cor.energetic - r.cor.energetic_direct_work), 0.03);
  EXPECT_GT(std::abs(r.cor.kinematic - r.cor.energetic_direct_work), 0.03);
  // Translational energy of each clump changes by the work of the contact forces on it (no gravity here).
  for (std::size_t i = 0; i < 2; ++i) {
    double dke = 0.0, work = 0.0;
    for (const Stage& st : r.stages) {
      dke += st.body[i].delta_translational;
      work += st.body[i].work_normal_force + st.body[i].work_tangential_force;
    }
    EXPECT_NEAR(dke, work, 0.01 * std::abs(dke));
  }
}

TEST(Liggghts, MalformedBodyDumpColumnsAreInputErrors) {
  // Line 9 of bodies.dump names the columns; each of these replaces its second, c_bm.
  const fs::path data = source_dir() / "tests/data/analysis/liggghts_multisphere";
  for (const std::string bad : {"c", "c_", "c_[2]", "c_bx[", "c_bx[2", "c_bx[0]", "c_bx[1e300]", "mass"}) {
    const fs::path dir = scratch_dir("liggghts_bad_body_column");
    for (const char* f : {"in.multisphere", "clump_contacts.dump"}) fs::copy_file(data / f, dir / f);
    std::string text = slurp(data / "bodies.dump");
    const auto at = text.find(" c_bm ");
    ASSERT_NE(at, std::string::npos);
    text.replace(at + 1, 4, bad);
    std::ofstream(dir / "bodies.dump") << text;
    try {
      io::read_liggghts_run(dir / "in.multisphere");
      ADD_FAILURE() << "no error for column " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), (dir / "bodies.dump").string()) << bad;
      EXPECT_EQ(e.key(), bad);
    }
  }
}

void expect_script_error(const std::string& text, long line, const std::string& key, const std::string& message) {
  const fs::path dir = scratch_dir("liggghts_bad_script");
  std::ofstream(dir / "in.bad") << text;
  try {
    io::parse_liggghts_script(dir / "in.bad");
    ADD_FAILURE() << "no error for: " << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), line);
    EXPECT_EQ(e.key(), key);
    EXPECT_NE(e.message().find(message), std::string::npos) << e.message();
  }
}

TEST(Liggghts, ScriptProblemsNameTheLine) {
  const std::string dumps =
      "compute c all pair/gran/local pos id force\n"
      "dump a all custom 1 atoms.dump id mass radius x y z vx vy vz omegax omegay omegaz\n"
      "dump b all local 1 contacts.dump c_c[1] c_c[2]\n";
  expect_script_error(dumps, 0, "timestep", "no timestep");
  expect_script_error("timestep 1e-7\n" + dumps + "timestep 2e-7\n", 5, "timestep", "changes");
  expect_script_error("timestep ${dt}\n", 1, "dt", "before it is defined");
  expect_script_error("timestep 1e-7\nfix ms all multisphere\n", 0, "dump", "compute multisphere");
  expect_script_error("timestep 1e-7\nfix ms all multisphere/advanced\n", 2, "multisphere/advanced", "only fix multisphere");
  expect_script_error("timestep 1e-7\ncompute c all pair/gran/local pos id force history\n", 2, "history", "not read");
  expect_script_error("timestep 1e-7\ncompute c all pair/gran/local pos id force\n"
                      "dump a all custom 1 atoms.dump id\ndump b all local 1 contacts.dump c_x[1]\n",
                      4, "c_x[1]", "c_c[k]");
}

// Reads the committed run with one cell of atoms.dump replaced (1-based line and column) and returns
// the error it must give.
InputError error_with_atoms_cell(const std::string& scratch, int line_no, int column, const std::string& value) {
  const fs::path dir = scratch_dir(scratch);
  for (const char* f : {"in.head_on", "contacts.dump"}) fs::copy_file(data_dir() / f, dir / f);
  std::istringstream in(slurp(data_dir() / "atoms.dump"));
  std::string out, line;
  for (int k = 1; std::getline(in, line); ++k) {
    if (k == line_no) {
      std::istringstream cells(line);
      std::string c, joined;
      for (int col = 1; cells >> c; ++col) joined += (col == column ? value : c) + " ";
      line = joined;
    }
    out += line + "\n";
  }
  std::ofstream(dir / "atoms.dump") << out;
  try {
    io::read_liggghts_run(dir / "in.head_on");
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), (dir / "atoms.dump").string());
    return e;
  }
  ADD_FAILURE() << "no error for '" << value << "' at line " << line_no;
  return InputError("", 0, "", "");
}

TEST(Liggghts, NonFiniteDumpValueNamesFileLineAndColumn) {
  // Line 11 is sphere 2 at step 0: its vx (column 8) becomes nan.
  const InputError e = error_with_atoms_cell("liggghts_nan", 11, 8, "nan");
  EXPECT_EQ(e.line(), 11);
  EXPECT_EQ(e.key(), "vx");
  EXPECT_NE(e.message().find("not finite"), std::string::npos);
}

TEST(Liggghts, IntegersBeyondWhatADoubleHoldsAreInputErrors) {
  // A double skips integers beyond 2^53, and converting one beyond long's range is undefined.
  const InputError step = error_with_atoms_cell("liggghts_big_step", 2, 1, "3.1e85");
  EXPECT_EQ(step.line(), 2);
  EXPECT_EQ(step.key(), "TIMESTEP");
  const InputError id = error_with_atoms_cell("liggghts_big_id", 11, 1, "1e300");
  EXPECT_EQ(id.line(), 11);
  EXPECT_EQ(id.key(), "id");
  EXPECT_NE(id.message().find("2^53"), std::string::npos) << id.message();
  const InputError fraction = error_with_atoms_cell("liggghts_fractional_id", 11, 1, "2.5");
  EXPECT_EQ(fraction.key(), "id");
}

}  // namespace
}  // namespace cordem::analysis
