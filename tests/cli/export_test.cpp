// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// `cordem export`: the LIGGGHTS input of a real (small) campaign runs in LIGGGHTS 3.8 unchanged and gives back the
// calibrated COR; the Yade and EDEM outputs carry the campaign's values; bad input is named.
#include "support/run_command.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <sstream>
#include <vector>

namespace cordem::testing {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;


std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string field; std::getline(ss, field, sep);) out.push_back(field);
  return out;
}

// The first sample of a `cordem collide --out` folder's bodies.csv: per grain x y z qw qx qy qz vx vy vz wx wy wz.
std::vector<std::vector<double>> first_sample(const fs::path& bodies_csv) {
  std::istringstream lines(slurp(bodies_csv));
  std::string header, line;
  std::getline(lines, header);
  const auto names = split(header, ',');
  std::vector<std::vector<double>> out;
  std::string time;
  while (out.size() < 2 && std::getline(lines, line)) {
    const auto fields = split(line, ',');
    if (time.empty()) time = fields[0];
    if (fields[0] != time) break;
    std::vector<double> state;
    for (const char* k : {"x", "y", "z", "qw", "qx", "qy", "qz", "vx", "vy", "vz", "wx", "wy", "wz"})
      for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == k) state.push_back(std::stod(fields[i]));
    out.push_back(state);
  }
  return out;
}

// One campaign for the tests below: the measured method at the paper's example condition, 2 repeats (about 15 s).
const fs::path& campaign() {
  static const fs::path dir = [] {
    const fs::path d = scratch_dir("export_campaign");
    write(d / "conditions.csv",
          "impact_angle_deg,impact_velocity_m_s,kinematic_cor_mean,kinematic_cor_stdev\n60,0.9,0.438,0.039\n");
    const auto r = run_cordem("calibrate --method measured --conditions " + (d / "conditions.csv").string() +
                              " --repeats 2 --progress none --out " + (d / "campaign").string());
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return d / "campaign";
  }();
  return dir;
}

Json collide_json(const std::string& args) {
  const auto r = run_cordem("collide --mode direct " + args + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return Json::parse(r.out);
}

// What "gives back the calibrated COR" means here. The campaign states an input COR e* with an interval [lo, hi]:
// with e* in cordem's collision the measured velocities are reproduced, and inputs outside [lo, hi] fit them
// worse. LIGGGHTS, given the exported commands unchanged and the grains of cordem's calibrated collision (same
// start state, pose at the fitted pitch, unperturbed), runs its own collision; cordem's analyser reads LIGGGHTS's
// dumps. The input COR that cordem's collision needs to reproduce what LIGGGHTS did (its energetic COR, Eq. 30-31)
// must lie inside [lo, hi]: since cordem's energetic COR rises with the input, that is F(lo) <= E_LIGGGHTS <= F(hi).
// The test also states how close the two codes are at e* itself.
TEST(Export, LiggghtsRunsTheExportUnchangedAndGivesBackTheCalibratedCor) {
  if (run_shell("command -v liggghts").exit_code != 0) GTEST_SKIP() << "liggghts not installed";
  const Json summary = Json::parse(slurp(campaign() / "summary.json"));
  const Json& c = summary["conditions"][0];
  ASSERT_TRUE(c["calibrated_cor"].is_number()) << c.dump(2);
  ASSERT_TRUE(c["ci"]["low"].is_number() && c["ci"]["high"].is_number()) << c["ci"].dump();
  const double cor = c["calibrated_cor"], lo = c["ci"]["low"], hi = c["ci"]["high"];
  const double pitch = c["measured"]["pitch_deg"];
  ASSERT_LT(lo, cor);
  ASSERT_GT(hi, cor);

  const fs::path dir = scratch_dir("export_liggghts");
  const auto exported = run_cordem("export --to liggghts " + campaign().string() + " --out " + (dir / "grain.lig").string());
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  const std::string lig = slurp(dir / "grain.lig");
  EXPECT_NE(lig.find(campaign().string()), std::string::npos) << "the export names its campaign";
  EXPECT_NE(lig.find(fmt::format("coefficientRestitution peratomtypepair 2 {} ", Json(cor).dump())), std::string::npos) << lig;

  // cordem's calibrated collision, unperturbed, and its start state for LIGGGHTS.
  const std::string pose = fmt::format("--angle 60 --velocity 0.9 --pitch {}", Json(pitch).dump());
  const auto own = run_cordem("collide --mode direct " + pose + " --cor " + Json(cor).dump() + " --out " +
                              (dir / "cordem").string() + " --json");
  ASSERT_EQ(own.exit_code, 0) << own.err;
  const double e_cordem = Json::parse(own.out)["cor"]["energetic"];
  const auto start = first_sample(dir / "cordem" / "bodies.csv");
  ASSERT_EQ(start.size(), 2u);

  // The driver: the domain, gravity, the two grains and the dumps `cordem analyze --format liggghts` reads; the
  // materials, contact law, time step and grain come from the exported file, included as written. Both grains are
  // inserted with the same seed and region size, so LIGGGHTS' random point in the region is the same offset for
  // both and their relative pose is exact (the collision does not depend on where it happens).
  std::string driver =
      "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\nunits si\n"
      "region domain block -0.05 0.05 -0.05 0.05 -0.05 0.05 units box\ncreate_box 2 domain\n"
      "neighbor 0.0005 bin\nneigh_modify delay 0\n"
      "include grain.lig\n"
      "fix gravity all gravity 9.81 vector 0.0 0.0 -1.0\n";
  // The first sample of cordem's collision is one step before contact; LIGGGHTS starts 50 us earlier, the free flight
  // under gravity (no spin) taken back exactly, so that its first dumped samples precede the contact.
  const double back = 50e-6, g_z = 9.81;
  for (int g = 0; g < 2; ++g) {
    std::vector<double> s = start[g];
    ASSERT_EQ(s.size(), 13u);
    ASSERT_EQ(s[10] * s[10] + s[11] * s[11] + s[12] * s[12], 0.0) << "direct mode starts without spin";
    s[9] += g_z * back;
    for (int k = 0; k < 3; ++k) s[k] -= s[7 + k] * back;
    s[2] += 0.5 * g_z * back * back;
    driver += fmt::format("region r{0} block {1:.17g} {2:.17g} {3:.17g} {4:.17g} {5:.17g} {6:.17g} units box\n", g + 1,
                          s[0] - 5e-4, s[0] + 5e-4, s[1] - 5e-4, s[1] + 5e-4, s[2] - 5e-4, s[2] + 5e-4);
    driver += fmt::format("fix ins{0} all insert/pack seed 32452867 distributiontemplate cordem_grains vel constant "
                          "{1:.17g} {2:.17g} {3:.17g} omega constant {4:.17g} {5:.17g} {6:.17g} orientation constant "
                          "{7:.17g} {8:.17g} {9:.17g} {10:.17g} insert_every once overlapcheck no all_in no "
                          "particles_in_region 1 region r{0}\n",
                          g + 1, s[7], s[8], s[9], s[10], s[11], s[12], s[3], s[4], s[5], s[6]);
  }
  driver +=
      "compute cpgl all pair/gran/local pos id force delta contactPoint ms_id\n"
      "compute bid all multisphere property id_multisphere\ncompute bm all multisphere property masstotal\n"
      "compute bx all multisphere property xcm\ncompute bv all multisphere property vcm\n"
      "compute bw all multisphere property omega\ncompute bq all multisphere property quat\n"
      "compute bi all multisphere property inertia\n"
      "thermo 0\nrun 1\n"
      "dump bodies all local 1 bodies.dump c_bid c_bm c_bx[1] c_bx[2] c_bx[3] c_bv[1] c_bv[2] c_bv[3] c_bw[1] c_bw[2] "
      "c_bw[3] c_bq[1] c_bq[2] c_bq[3] c_bq[4] c_bi[1] c_bi[2] c_bi[3]\n"
      "dump_modify bodies format \"%.0f" + std::string(17 * 6, ' ') + "\"\n"
      "dump contacts all local 1 clump_contacts.dump c_cpgl[1] c_cpgl[2] c_cpgl[3] c_cpgl[4] c_cpgl[5] c_cpgl[6] "
      "c_cpgl[7] c_cpgl[8] c_cpgl[9] c_cpgl[10] c_cpgl[11] c_cpgl[12] c_cpgl[13] c_cpgl[14] c_cpgl[15] c_cpgl[16] "
      "c_cpgl[17] c_cpgl[18]\n"
      "dump_modify contacts format \"%.15g %.15g %.15g %.15g %.15g %.15g %.0f %.0f %.0f %.15g %.15g %.15g %.15g %.15g "
      "%.15g %.15g %.0f %.0f\"\n"
      "run 600\n";
  {
    std::string format;
    for (int k = 0; k < 17; ++k) format += " %.15g";
    const auto at = driver.find(std::string(17 * 6, ' '));
    driver.replace(at, 17 * 6, format);
  }
  write(dir / "in.collision", driver);
  const auto run = run_shell("cd " + dir.string() + " && liggghts -in in.collision -log none > liggghts.out");
  ASSERT_EQ(run.exit_code, 0) << run.err << slurp(dir / "liggghts.out");

  const auto analysed = run_cordem("analyze --format liggghts " + (dir / "in.collision").string() + " --json");
  ASSERT_EQ(analysed.exit_code, 0) << analysed.err;
  const Json l = Json::parse(analysed.out)["collisions"][0];
  ASSERT_TRUE(l["cor"]["energetic"].is_number()) << l["cor"].dump(2);
  const double e_liggghts = l["cor"]["energetic"];

  const double f_lo = collide_json(pose + " --cor " + Json(lo).dump())["cor"]["energetic"];
  const double f_hi = collide_json(pose + " --cor " + Json(hi).dump())["cor"]["energetic"];
  std::printf("calibrated input COR %.4f (interval %.4f - %.4f); energetic COR: cordem %.5f at e*, %.5f at lo, %.5f at "
              "hi; LIGGGHTS %.5f\n", cor, lo, hi, e_cordem, f_lo, f_hi, e_liggghts);
  ASSERT_LT(f_lo, f_hi) << "cordem's energetic COR rises with the input COR";
  EXPECT_GE(e_liggghts, f_lo);
  EXPECT_LE(e_liggghts, f_hi);
}

TEST(Export, YadeAndEdemCarryTheParametersAndTheGrain) {
  const fs::path dir = scratch_dir("export_formats");
  const auto yade = run_cordem("export --to yade --cor 0.47");
  ASSERT_EQ(yade.exit_code, 0) << yade.err;
  // E = 2 G (1 + nu) of Table 2's maize: 2 x 1.37e8 x 1.4.
  EXPECT_NE(yade.out.find("FrictMat(young=383600000, poisson=0.4, density=1164"), std::string::npos) << yade.out;
  EXPECT_NE(yade.out.find("GRAIN_GRAIN_RESTITUTION = 0.47"), std::string::npos);
  EXPECT_NE(yade.out.find("not from a campaign: COR 0.47 given with --cor"), std::string::npos);
  if (run_shell("command -v python3").exit_code == 0) {
    write(dir / "snippet.py", yade.out);
    const auto compiled = run_shell("python3 -m py_compile " + (dir / "snippet.py").string());
    EXPECT_EQ(compiled.exit_code, 0) << compiled.err;
  }
  const auto edem = run_cordem("export --to edem --cor 0.47 --out " + (dir / "edem.csv").string());
  ASSERT_EQ(edem.exit_code, 0) << edem.err;
  const std::string table = slurp(dir / "edem.csv");
  EXPECT_NE(table.find("Interaction,maize / maize,Coefficient of Restitution,0.47,"), std::string::npos) << table;
  EXPECT_NE(table.find("Bulk Material,galvanized_steel,Shear Modulus,81000000000,Pa"), std::string::npos) << table;
  // The sphere list is the default grain's template (data/grain/wedge_maize_42.csv) in mm.
  std::istringstream spheres(slurp(dir / "edem.csv.spheres.csv")), reference(slurp(source_dir() / "data/grain/wedge_maize_42.csv"));
  std::string line, ref;
  std::getline(spheres, line);
  EXPECT_EQ(line, "X (mm),Y (mm),Z (mm),Radius (mm)");
  int rows = 0;
  while (std::getline(reference, ref)) {
    if (ref.empty() || ref[0] == '#' || ref[0] == 'x') continue;
    ASSERT_TRUE(std::getline(spheres, line));
    const auto a = split(line, ','), b = split(ref, ',');
    ASSERT_EQ(a.size(), 4u);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(std::stod(a[k]), 1e3 * std::stod(b[k]), 1e-9) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 42);
}

TEST(Export, TheCorWrittenIsTheConditionAskedForOrTheMeanOverTheCampaign) {
  const fs::path dir = scratch_dir("export_choice");
  write(dir / "conditions.csv", "impact_angle_deg,impact_velocity_m_s,kinematic_cor_mean,kinematic_cor_stdev\n"
                                "60,0.9,0.438,0.039\n40,0.9,0.304,0.032\n");
  // A synthetic model (F = 1.1 e_K + 0.5 (e - 1.1 e_K)) gives each condition its own value quickly.
  const auto r = run_cordem("calibrate --conditions " + (dir / "conditions.csv").string() +
                            " --model synthetic-affine:ratio=1.1,slope=0.5,noise=0.01 --repeats 3 --golden-iterations 1 "
                            "--sweep-points 3 --progress none --out " + (dir / "c").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json conditions = Json::parse(slurp(dir / "c" / "summary.json"))["conditions"];
  const double e60 = conditions[0]["calibrated_cor"], e40 = conditions[1]["calibrated_cor"];
  ASSERT_NE(e60, e40);
  const auto restitution = [&](const std::string& args) {
    const auto out = run_cordem("export --to liggghts " + (dir / "c").string() + " " + args);
    EXPECT_EQ(out.exit_code, 0) << out.err;
    EXPECT_NE(out.err.find("synthetic forward model"), std::string::npos) << out.err;
    const auto at = out.out.find("coefficientRestitution peratomtypepair 2 ");
    return at == std::string::npos ? -1.0 : std::stod(out.out.substr(at + 41));
  };
  EXPECT_EQ(restitution("--condition 40:0.9"), e40);
  EXPECT_EQ(restitution("--condition 60:0.9"), e60);
  EXPECT_NEAR(restitution(""), 0.5 * (e60 + e40), 1e-15);
  EXPECT_EQ(restitution("--cor 0.25"), 0.25);
  const auto unknown = run_cordem("export --to liggghts " + (dir / "c").string() + " --condition 45:0.9");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("--condition: the campaign has no condition 45:0.9 (it has 60 deg, 0.9 m/s; 40 deg, 0.9 m/s)"),
            std::string::npos) << unknown.err;
}

TEST(Export, BadInputIsNamed) {
  const fs::path dir = scratch_dir("export_bad");
  struct Case {
    std::string args, expected;
  };
  const std::vector<Case> cases = {
      {"--to liggghts", "--cor: required without a campaign folder DIR"},
      {"--to liggghts --cor 1.5", "--cor: 1.5 is outside (0, 1]"},
      {"--to liggghts " + dir.string(), "summary.json: missing: DIR must be a `cordem calibrate --out` folder"},
      {"--to liggghts --cor 0.5 --condition 60:0.9", "--condition: picks a condition of a campaign folder DIR"},
      {"--to fortran --cor 0.5", "--to"},
  };
  for (const auto& [args, expected] : cases) {
    const auto r = run_cordem("export " + args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << args << ": " << r.err;
  }
}

}  // namespace
}  // namespace cordem::testing
