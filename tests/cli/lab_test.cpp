// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// `cordem track` and `cordem verify` end to end: outputs, the track -> verify hand-over, bad input (exit 2).
#include "support/run_command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

namespace cordem::testing {
namespace {

namespace fs = std::filesystem;

fs::path write(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path p = dir / name;
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
  return p;
}

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

// Noise-free flights in mm, deg, s; repeat r (1..3) has vx = base + 0.01 r and wy = 30 + r rad/s.
std::string tracks_csv() {
  std::string s = "# synthetic test tracks\n# units: length=mm angle=deg time=s\nrepeat,grain,t,x,y,z,angle\n";
  for (int r = 1; r <= 3; ++r)
    for (int g = 1; g <= 2; ++g)
      for (int i = 0; i < 8; ++i) {
        const double t = 0.001 * i;
        const double vx = (g == 1 ? 0.30 : -0.28) + 0.01 * r;
        const double wy = (g == 1 ? 1.0 : -1.0) * (30.0 + r);
        const double z = 0.02 - 0.4 * t - 0.5 * 9.81 * t * t;
        s += fmt::format("{},{},{},{},{},{},{}\n", r, g, t, 1000 * (0.01 + vx * t), 1000 * 0.002 * t, 1000 * z,
                         wy * t * 180.0 / std::numbers::pi);
      }
  return s;
}

TEST(CliTrack, JsonGivesPerGrainMeanAndSd) {
  const auto dir = scratch_dir("CliTrack.Json");
  const auto tracks = write(dir, "tracks.csv", tracks_csv());
  const CommandResult r = run_cordem("track " + quoted(tracks) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  // vx over repeats: base + 0.01, 0.02, 0.03 -> mean base + 0.02, sd 0.01.
  EXPECT_NEAR(j["grain1"]["v"]["mean"][0].get<double>(), 0.32, 1e-12);
  EXPECT_NEAR(j["grain1"]["v"]["sd"][0].get<double>(), 0.01, 1e-12);
  EXPECT_NEAR(j["grain2"]["v"]["mean"][0].get<double>(), -0.26, 1e-12);
  EXPECT_NEAR(j["grain1"]["v"]["mean"][1].get<double>(), 0.002, 1e-12);
  // Frames 0..7 ms: Eq. 37 for Z is the velocity at 3.5 ms.
  EXPECT_NEAR(j["grain1"]["v"]["mean"][2].get<double>(), -0.4 - 9.81 * 0.0035, 1e-12);
  EXPECT_NEAR(j["grain1"]["wy"]["mean"].get<double>(), 32.0, 1e-9);
  EXPECT_NEAR(j["grain1"]["wy"]["sd"].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(j["grain2"]["wy"]["mean"].get<double>(), -32.0, 1e-9);
  EXPECT_NEAR(j["grain1"]["fit"]["v"]["mean"][0].get<double>(), 0.32, 1e-12);
  EXPECT_EQ(j["grain1"]["per_repeat"].size(), 3u);
  EXPECT_EQ(j["grain1"]["per_repeat"][0]["frames"].get<int>(), 8);
}

TEST(CliTrack, OutputFeedsVerify) {
  const auto dir = scratch_dir("CliTrack.Feeds");
  const auto tracks = write(dir, "tracks.csv", tracks_csv());
  const CommandResult t =
      run_cordem("track " + quoted(tracks) + " --out " + quoted(dir / "lab") + " --impact-angle-deg 60 --impact-velocity 0.9");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  const std::string velocities = slurp(dir / "lab" / "velocities.csv");
  EXPECT_EQ(velocities.substr(0, velocities.find('\n')),
            "impact_angle_deg,impact_velocity_m_s,repeat,grain,frames,t0,t1,t_sep,t_ref_after_separation,vx,vy,vz,wy,fit_vx,fit_vy,fit_vz,fit_wy,"
            "se_vx,se_vy,se_vz,se_wy,rms_x,rms_y,rms_z,rms_angle");
  EXPECT_TRUE(fs::exists(dir / "lab" / "velocity_summary.csv"));

  // A simulation 0.01 m/s faster in X for every repeat of both grains, velocities at separation (t = 0):
  // VZ -0.4 m/s there, while the camera's Eq. 37 VZ holds 3.5 ms later (t_ref_after_separation).
  std::string sim = "impact_angle_deg,impact_velocity_m_s,repeat,grain,vx,vy,vz,wy\n";
  for (int r = 1; r <= 3; ++r)
    for (int g = 1; g <= 2; ++g)
      sim += fmt::format("60,0.9,{},{},{},0.002,{},{}\n", r, g, (g == 1 ? 0.30 : -0.28) + 0.01 * r + 0.01,
                         -0.4, (g == 1 ? 1.0 : -1.0) * (30.0 + r));
  write(dir, "sim/verification.csv", sim);
  const CommandResult v = run_cordem("verify --simulation " + quoted(dir / "sim") + " --experiment " +
                                     quoted(dir / "lab" / "velocities.csv") + " --json");
  ASSERT_EQ(v.exit_code, 0) << v.err;
  const nlohmann::json j = nlohmann::json::parse(v.out);
  ASSERT_EQ(j["rows"].size(), 8u);
  EXPECT_EQ(j["rows"][0]["quantity"], "VX");
  EXPECT_NEAR(j["rows"][0]["difference"].get<double>(), 0.01, 1e-12);
  EXPECT_NEAR(j["rows"][0]["relative_error"].get<double>(), 0.01 / 0.32, 1e-10);
  EXPECT_EQ(j["rows"][0]["inside_2sd"], true);  // 0.01 <= 2 * 0.01
  // Equal sds (0.01), n = 3 each: t = 0.01 / sqrt(2 * 0.0001 / 3), df = 4.
  EXPECT_NEAR(j["rows"][0]["welch"]["t"].get<double>(), 0.01 / std::sqrt(2e-4 / 3.0), 1e-8);
  EXPECT_NEAR(j["rows"][0]["welch"]["df"].get<double>(), 4.0, 1e-8);
  // VZ identical once referred to separation: difference 0.
  EXPECT_NEAR(j["rows"][2]["difference"].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(j["rows"][2]["vz_shift_to_separation"]["experiment"].get<double>(), 9.81 * 0.0035, 1e-12);

  const CommandResult text = run_cordem("verify --simulation " + quoted(dir / "sim") + " --experiment " +
                                        quoted(dir / "lab" / "velocities.csv") + " --out " + quoted(dir / "table"));
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("inside measured mean +- 2 sd: "), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "table" / "verification_table.csv"));
}

TEST(CliVerify, PrintsTheHandComputedTable) {
  const auto dir = scratch_dir("CliVerify.Table");
  const std::string head = "impact_angle_deg,impact_velocity_m_s,repeat,grain,vx,vy,vz,wy\n";
  // VX: simulated 1, 3 (mean 2, sd sqrt 2); measured 2, 4, 6 (mean 4, sd 2). Other quantities constant.
  write(dir, "sim/verification.csv", head + "40,0.9,1,1,1,0,-1,10\n40,0.9,2,1,3,0,-1,10\n");
  const auto exp = write(dir, "exp.csv", head + "40,0.9,1,1,2,0,-2,10\n40,0.9,2,1,4,0,-2,10\n40,0.9,3,1,6,0,-2,10\n");
  const CommandResult r =
      run_cordem("verify --simulation " + quoted(dir / "sim") + " --experiment " + quoted(exp) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rows"].size(), 4u);
  const auto& vx = j["rows"][0];
  EXPECT_NEAR(vx["simulation"]["mean"].get<double>(), 2.0, 1e-15);
  EXPECT_NEAR(vx["simulation"]["sd"].get<double>(), std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(vx["experiment"]["mean"].get<double>(), 4.0, 1e-15);
  EXPECT_NEAR(vx["experiment"]["sd"].get<double>(), 2.0, 1e-15);
  EXPECT_NEAR(vx["difference"].get<double>(), -2.0, 1e-15);
  EXPECT_NEAR(vx["relative_error"].get<double>(), 0.5, 1e-15);
  EXPECT_EQ(vx["inside_2sd"], true);
  // se^2 = 2/2 + 4/3 = 7/3; t = -2 / sqrt(7/3); df = (7/3)^2 / (1/1 + (4/3)^2/2) = (49/9) / (17/9) = 49/17.
  EXPECT_NEAR(vx["welch"]["t"].get<double>(), -2.0 / std::sqrt(7.0 / 3.0), 1e-14);
  EXPECT_NEAR(vx["welch"]["df"].get<double>(), 49.0 / 17.0, 1e-12);
  EXPECT_GT(vx["welch"]["p"].get<double>(), 0.2);
  EXPECT_LT(vx["welch"]["p"].get<double>(), 0.5);
  // VY: both means 0, no spread: no relative error, no test; still inside (|0| <= 0).
  EXPECT_TRUE(j["rows"][1]["relative_error"].is_null());
  EXPECT_TRUE(j["rows"][1]["welch"].is_null());
  // VZ: -1 against -2 +- 0: outside, relative error 0.5.
  EXPECT_EQ(j["rows"][2]["inside_2sd"], false);
  EXPECT_NEAR(j["rows"][2]["relative_error"].get<double>(), 0.5, 1e-15);
  EXPECT_EQ(j["summary"]["rows"].get<int>(), 4);
  EXPECT_EQ(j["summary"]["inside_2sd"].get<int>(), 3);
  // Relative errors 0.5 (VX), 0.5 (VZ), 0 (wY); VY has none.
  EXPECT_NEAR(j["summary"]["mean_relative_error"].get<double>(), 1.0 / 3.0, 1e-15);
}

// Bad input: exit status 2 and exactly `path:line: key: message` on stderr.
void expect_rejected(const std::string& args, const std::string& message) {
  const CommandResult r = run_cordem(args);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_EQ(r.err, message + "\n");
}

const std::string kHead = "# units: length=mm angle=deg time=s\nrepeat,grain,t,x,y,z,angle\n";

TEST(CliBadInput, TrackWithOneFrame) {
  const auto dir = scratch_dir("CliBadInput.OneFrame");
  const auto f = write(dir, "t.csv", kHead + "1,1,0,0,0,0,0\n");
  expect_rejected("track " + quoted(f), f.string() + ":3: t: repeat 1 grain 1 has 1 frame(s) after separation; Eq. 37-40 need two");
}

TEST(CliBadInput, TrackWithNonIncreasingTime) {
  const auto dir = scratch_dir("CliBadInput.Time");
  const auto f = write(dir, "t.csv", kHead + "1,1,0.001,0,0,0,0\n1,1,0.0005,0,0,0,0\n");
  expect_rejected("track " + quoted(f), f.string() +
                                            ":4: t: time 0.0005 s is not after 0.001 s of the previous frame (line 3) of "
                                            "repeat 1 grain 1: times must increase");
}

TEST(CliBadInput, TrackWithUnknownGrain) {
  const auto dir = scratch_dir("CliBadInput.Grain");
  const auto f = write(dir, "t.csv", kHead + "1,0,0,0,0,0,0\n");
  expect_rejected("track " + quoted(f), f.string() + ":3: grain: unknown grain id '0' (expected 1 or 2)");
}

TEST(CliBadInput, TrackWithoutUnits) {
  const auto dir = scratch_dir("CliBadInput.Units");
  const auto f = write(dir, "t.csv", "repeat,grain,t_s,x_mm,y_mm,z_mm,angle\n1,1,0,0,0,0,0\n1,1,1,0,0,0,0\n");
  expect_rejected("track " + quoted(f), f.string() +
                                            ":1: angle: no angle unit: write '# units: angle=deg' before the header, "
                                            "name the column angle_deg, or pass --angle-unit deg|rad");
  // The flag supplies it.
  EXPECT_EQ(run_cordem("track " + quoted(f) + " --angle-unit deg").exit_code, 0);
}

TEST(CliBadInput, TrackWithMissingColumn) {
  const auto dir = scratch_dir("CliBadInput.Column");
  const auto f = write(dir, "t.csv", "# units: length=mm angle=deg time=s\nrepeat,grain,t,x,y,z\n1,1,0,0,0,0\n");
  expect_rejected("track " + quoted(f), f.string() + ":2: angle: missing column (one of: angle, angle_deg, angle_rad, "
                                                     "alpha, alpha_deg, alpha_rad)");
}

TEST(CliBadInput, TrackWithNaN) {
  const auto dir = scratch_dir("CliBadInput.NaN");
  const auto f = write(dir, "t.csv", kHead + "1,1,0,0,0,0,0\n1,1,0.001,0,0,NaN,0\n");
  expect_rejected("track " + quoted(f), f.string() + ":4: z: 'NaN' is not finite");
}

TEST(CliBadInput, TrackFileMissing) {
  const auto dir = scratch_dir("CliBadInput.NoFile");
  const CommandResult r = run_cordem("track " + quoted(dir / "none.csv"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find((dir / "none.csv").string()), std::string::npos) << r.err;
}

TEST(CliBadInput, VerifyConditionTheSimulationLacks) {
  const auto dir = scratch_dir("CliBadInput.Condition");
  const std::string head = "impact_angle_deg,impact_velocity_m_s,repeat,grain,vx,vy,vz,wy\n";
  const auto sim = write(dir, "sim/verification.csv", head + "60,0.9,1,1,0,0,0,0\n");
  const auto exp = write(dir, "exp.csv", head + "60,0.9,1,1,0,0,0,0\n60,1.3,1,1,0,0,0,0\n");
  expect_rejected("verify --simulation " + quoted(dir / "sim") + " --experiment " + quoted(exp),
                  exp.string() + ":3: impact_angle_deg: condition 60 deg, 1.3 m/s has no simulated repeats in " +
                      sim.string());
}

TEST(CliBadInput, VerifyWithoutVerificationCsv) {
  const auto dir = scratch_dir("CliBadInput.NoSim");
  fs::create_directories(dir / "sim");
  const auto exp = write(dir, "exp.csv", "impact_angle_deg,impact_velocity_m_s,grain,vx,vy,vz,wy\n60,0.9,1,0,0,0,0\n");
  expect_rejected("verify --simulation " + quoted(dir / "sim") + " --experiment " + quoted(exp),
                  (dir / "sim" / "verification.csv").string() +
                      ": missing file: the simulation folder has no verification.csv (one row per simulated repeat and "
                      "grain; see docs/laboratory.md)");
}

TEST(CliBadInput, VerifyWithMissingColumn) {
  const auto dir = scratch_dir("CliBadInput.VerifyColumn");
  write(dir, "sim/verification.csv", "impact_angle_deg,impact_velocity_m_s,repeat,grain,vx,vy,vz,wy\n60,0.9,1,1,0,0,0,0\n");
  const auto exp = write(dir, "exp.csv", "impact_angle_deg,impact_velocity_m_s,grain,vx,vy,vz\n60,0.9,1,0,0,0\n");
  expect_rejected("verify --simulation " + quoted(dir / "sim") + " --experiment " + quoted(exp),
                  exp.string() + ":1: wy: missing column");
}

// The synthetic examples under examples/lab run as documented.
TEST(CliExamples, LabExamplesRun) {
  const auto ex = source_dir() / "examples" / "lab";
  const auto dir = scratch_dir("CliExamples.Lab");
  const CommandResult t = run_cordem("track " + quoted(ex / "tracks_60deg_0.9ms.csv") + " --out " + quoted(dir) +
                                     " --impact-angle-deg 60 --impact-velocity 0.9 --json");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  const nlohmann::json j = nlohmann::json::parse(t.out);
  EXPECT_EQ(j["grain1"]["per_repeat"].size(), 5u);
  EXPECT_EQ(j["grain2"]["per_repeat"].size(), 5u);
  const CommandResult v = run_cordem("verify --simulation " + quoted(ex / "simulation") + " --experiment " +
                                     quoted(dir / "velocities.csv"));
  ASSERT_EQ(v.exit_code, 0) << v.err;
  EXPECT_NE(v.out.find("60 deg, 0.9 m/s"), std::string::npos);
  const CommandResult f = run_cordem("track " + quoted(ex / "tracks_frames_unwrap.csv") + " --json");
  ASSERT_EQ(f.exit_code, 0) << f.err;
}


// ---------------------------------------------------------------- cordem report

// A Python with matplotlib: the first of python3 on PATH and Debian's interpreter that has it
// (scripts/install-deps.sh installs python3-matplotlib; a developer's PATH may put another first).
std::string report_python() {
  for (const char* py : {"python3", "/usr/bin/python3"})
    if (run_shell(std::string(py) + " -c 'import matplotlib, numpy' >/dev/null 2>&1").exit_code == 0) return py;
  return "";
}

// A synthetic oblique two-sphere collision written as a cordem export (docs/formats.md): linear spring,
// Coulomb friction, semi-implicit Euler at 1e-8 s, samples every 1e-6 s.
void write_collision_export(const fs::path& dir, double speed, double normal_angle) {
  const double r = 4e-3, m = 3.09e-4, inertia = 0.4 * m * r * r, k = 1.5e5, mu = 0.2, h = 1e-8;
  struct V {
    double x, y, z;
  };
  auto add = [](V a, V b, double f) { return V{a.x + f * b.x, a.y + f * b.y, a.z + f * b.z}; };
  auto cross = [](V a, V b) { return V{a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; };
  auto dot = [](V a, V b) { return a.x * b.x + a.y * b.y + a.z * b.z; };
  // Centres 20 um apart along a line normal_angle above the horizontal, moving horizontally.
  const double half = r + 1e-5;
  V p[2] = {{-half * std::cos(normal_angle), 0, half * std::sin(normal_angle)},
            {half * std::cos(normal_angle), 0, -half * std::sin(normal_angle)}};
  V v[2] = {{speed, 0, 0}, {-speed, 0, 0}};
  V w[2] = {{0, 0, 0}, {0, 0, 0}};
  std::string bodies = "t,id,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,ke_trans,ke_rot\n";
  std::string contacts = "t,body_a,body_b,sphere_a,sphere_b,cx,cy,cz,nx,ny,nz,overlap,fn_elastic,fn_damping,ftx,fty,ftz,vrx,vry,vrz\n";
  for (int step = 0; step <= 30000; ++step) {
    const V d = add(p[0], p[1], -1.0);
    const double dist = std::sqrt(dot(d, d));
    const V n{d.x / dist, d.y / dist, d.z / dist};
    const V c{0.5 * (p[0].x + p[1].x), 0.5 * (p[0].y + p[1].y), 0.5 * (p[0].z + p[1].z)};
    const double overlap = 2 * r - dist;
    const V vc = add(add(v[0], cross(w[0], add(c, p[0], -1.0)), 1.0), add(v[1], cross(w[1], add(c, p[1], -1.0)), 1.0), -1.0);
    const double fn = overlap > 0 ? k * overlap : 0.0;
    V vs = add(vc, n, -dot(vc, n));
    const double vsn = std::sqrt(dot(vs, vs));
    const V ft = fn > 0 && vsn > 1e-12 ? V{-mu * fn * vs.x / vsn, -mu * fn * vs.y / vsn, -mu * fn * vs.z / vsn} : V{0, 0, 0};
    if (step % 100 == 0) {
      const std::string t = fmt::format("{}", step * h);
      for (int i = 0; i < 2; ++i)
        bodies += fmt::format("{},{},{},{},{},1,0,0,0,{},{},{},{},{},{},{},{}\n", t, i, p[i].x, p[i].y, p[i].z, v[i].x,
                              v[i].y, v[i].z, w[i].x, w[i].y, w[i].z, 0.5 * m * dot(v[i], v[i]),
                              0.5 * inertia * dot(w[i], w[i]));
      if (fn > 0)
        contacts += fmt::format("{},0,1,0,0,{},{},{},{},{},{},{},{},0,{},{},{},{},{},{}\n", t, c.x, c.y, c.z, n.x, n.y,
                                n.z, overlap, fn, ft.x, ft.y, ft.z, vc.x, vc.y, vc.z);
    }
    const V f = add(V{fn * n.x, fn * n.y, fn * n.z}, ft, 1.0);
    v[0] = add(v[0], f, h / m);
    v[1] = add(v[1], f, -h / m);
    w[0] = add(w[0], cross(add(c, p[0], -1.0), f), h / inertia);
    w[1] = add(w[1], cross(add(c, p[1], -1.0), f), -h / inertia);
    p[0] = add(p[0], v[0], h);
    p[1] = add(p[1], v[1], h);
  }
  write(dir, "bodies.csv", bodies);
  write(dir, "contacts.csv", contacts);
  write(dir, "body_properties.csv",
        fmt::format("id,template,material,mass,i1,i2,i3,radius_bound\n0,0,0,{0},{1},{1},{1},{2}\n1,0,0,{0},{1},{1},{1},{2}\n",
                    m, inertia, r));
}

// A small campaign in the layout `cordem calibrate` writes; numbers made up, columns as written there.
void write_campaign(const fs::path& dir) {
  std::string cal =
      "impact_angle_deg,impact_velocity_m_s,kinematic_cor_mean,kinematic_cor_stdev,method,cor,status,calibrated_cor,"
      "range_low,range_high,ci_level,ci_low,ci_high,ci_resamples,ci_failed,fit_k2,fit_k1,fit_k0,fit_k2_se,fit_k1_se,"
      "fit_k0_se,fit_r_squared,fixed_points,fixed_points_in_range,simulations\n";
  std::string trace =
      "impact_angle_deg,impact_velocity_m_s,stage,input_cor,repeat,seed,energetic,energetic_direct_work,kinematic,"
      "kinematic_centroid,kinetic,v1x,v1y,v1z,w1x,w1y,w1z,v2x,v2y,v2z,w2x,w2y,w2z,steps,key\n";
  std::string ivc = "impact_angle_deg,impact_velocity_m_s,input,input_cor,repeats,calculated_mean,calculated_sd,difference\n";
  const struct {
    double angle, speed, ek;
  } conditions[] = {{60, 0.9, 0.438}, {50, 0.9, 0.401}, {60, 1.3, 0.365}};
  for (const auto& c : conditions) {
    // F(e) = 0.9 e + 0.05 (made up): the fixed point e = 0.5.
    const double e_cal = 0.5;
    cal += fmt::format("{},{},{},0.03,paper,energetic,ok,{},0.4,0.6,0.95,0.49,0.51,200,0,0,0.9,0.05,0,0.01,0.005,0.98,"
                       "0.5,0.5,20\n",
                       c.angle, c.speed, c.ek, e_cal);
    for (int j = 0; j < 5; ++j) {
      const double e = 0.4 + 0.05 * j;
      trace += fmt::format("{},{},sweep_{},{},0,1,{},{},0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,100,k\n", c.angle, c.speed, j + 1,
                           e, 0.9 * e + 0.05 + 0.003 * (j % 2 ? 1 : -1), 0.9 * e + 0.04);
    }
    trace += fmt::format("{},{},golden_1_a,0.45,0,1,0.46,0.45,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,100,k\n", c.angle, c.speed);
    ivc += fmt::format("{},{},kinematic,{},5,{},0.004,{}\n", c.angle, c.speed, c.ek, 0.9 * c.ek + 0.05,
                       -0.1 * c.ek + 0.05);
    ivc += fmt::format("{},{},calibrated,0.5,5,0.5008,0.003,0.0008\n", c.angle, c.speed);
  }
  write(dir, "calibration.csv", cal);
  write(dir, "trace.csv", trace);
  write(dir, "input_vs_calculated.csv", ivc);
  write(dir, "summary.json", "{\"conditions\": []}\n");
  write(dir, "verification.csv",
        "impact_angle_deg,impact_velocity_m_s,repeat,grain,vx,vy,vz,wy\n"
        "60,0.9,1,1,-0.11,0.01,-0.60,23\n60,0.9,2,1,-0.12,0.012,-0.61,24\n60,0.9,3,1,-0.10,0.008,-0.59,22\n"
        "60,0.9,1,2,0.12,-0.01,-0.58,-21\n60,0.9,2,2,0.13,-0.009,-0.57,-22\n60,0.9,3,2,0.11,-0.011,-0.59,-20\n");
}

// PNG checks without imaging libraries: signature, IHDR size, and the decoded pixels (zlib + the five
// PNG row filters) hold many colours, i.e. something was drawn, and none but white on the outermost
// pixels (ink there is text or lines cut off at the edge). With --size-only, the IHDR size alone.
const char* kPngCheck = R"(import struct, sys, zlib
def paeth(a, b, c):
    p = a + b - c
    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
    return a if pa <= pb and pa <= pc else (b if pb <= pc else c)
size_only = sys.argv[1] == '--size-only'
for path in sys.argv[1 + size_only:]:
    data = open(path, 'rb').read()
    if data[:8] != b'\x89PNG\r\n\x1a\n':
        print(path, 'nosig'); continue
    if size_only:
        print(path, *struct.unpack('>II', data[16:24])); continue
    pos, idat = 8, b''
    while pos < len(data):
        n, kind = struct.unpack('>I4s', data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b'IHDR':
            w, h, depth, ctype = struct.unpack('>IIBB', body[:10])
        elif kind == b'IDAT':
            idat += body
        elif kind == b'IEND':
            break
    raw = zlib.decompress(idat)
    bpp = {2: 3, 6: 4}[ctype] * depth // 8
    stride = w * bpp
    prev = bytearray(stride)
    colours = set()
    edge_ink = 0
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            line[i] = (line[i] + (0, a, b, (a + b) // 2, paeth(a, b, c))[f]) & 255
        for x in range(0, stride, bpp * 3):
            colours.add(bytes(line[x:x + bpp]))
        edge = range(0, stride, bpp) if y in (0, h - 1) else (0, stride - bpp)
        edge_ink += sum(1 for x in edge if any(v != 255 for v in line[x:x + 3]))
        prev = line
    print(path, w, h, len(colours), edge_ink)
)";

// matplotlib draws SVG text as glyph paths scaled by font size / 100 (`scale(s -s)`): every text of a
// figure is at least 8 pt, readable when printed.
void expect_readable_svg_text(const std::string& svg) {
  static const std::regex glyphs(R"(scale\(([0-9.]+) -\1\))");
  std::size_t texts = 0;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), glyphs); it != std::sregex_iterator(); ++it, ++texts)
    EXPECT_GE(std::stod((*it)[1].str()) * 100.0, 8.0 - 1e-9) << (*it)[0].str();
  EXPECT_GT(texts, 5u);  // title, axis labels, ticks
}

// What a referee reads in both report files: µs and µJ (never "us"/"uJ"), no negative zero, and in the
// HTML inline code as <code>, no Markdown backticks left.
void expect_referee_text(const std::string& md, const std::string& page) {
  static const std::regex ascii_micro(R"(\bu[sJ]\b)");
  static const std::regex negative_zero(R"((^|[^\w.])-0(\.0*)?(?![\w.]))");
  for (const std::string* text : {&md, &page}) {
    std::smatch m;
    EXPECT_FALSE(std::regex_search(*text, m, ascii_micro)) << m.str() << " in ..." << m.prefix().str().substr(
        std::max<std::ptrdiff_t>(0, m.prefix().length() - 80));
    EXPECT_FALSE(std::regex_search(*text, m, negative_zero)) << m.str() << " after ..." << m.prefix().str().substr(
        std::max<std::ptrdiff_t>(0, m.prefix().length() - 80));
  }
  EXPECT_NE(md.find("µs"), std::string::npos);
  EXPECT_NE(md.find("`"), std::string::npos);  // the Markdown has inline code ...
  EXPECT_EQ(page.find('`'), std::string::npos);  // ... which the HTML renders
  EXPECT_NE(page.find("<code>"), std::string::npos);
}

// Each figure of a report folder as SVG (text of 8 pt or more) and PNG: 800 x 500 px with something drawn
// and nothing cut off at the edge, and its 300 dpi print copy 2400 x 1500 px.
void expect_print_ready_figures(const std::string& py, const fs::path& out, const std::vector<std::string>& figures) {
  std::string pngs, prints;
  for (const std::string& f : figures) {
    SCOPED_TRACE(f);
    const fs::path png = out / "figures" / (f + ".png");
    const fs::path svg = out / "figures" / (f + ".svg");
    ASSERT_TRUE(fs::is_regular_file(png));
    ASSERT_TRUE(fs::is_regular_file(svg));
    const std::string s = slurp(svg);
    EXPECT_EQ(s.rfind("<?xml", 0), 0u);
    EXPECT_NE(s.find("<svg"), std::string::npos);
    expect_readable_svg_text(s);
    pngs += " " + quoted(png);
    prints += " " + quoted(out / "figures" / "print" / (f + ".png"));
  }
  const auto check = write(out, "check_png.py", kPngCheck);
  const CommandResult c = run_shell(py + " " + quoted(check) + pngs);
  ASSERT_EQ(c.exit_code, 0) << c.err;
  std::istringstream lines(c.out);
  std::size_t checked = 0;
  for (std::string path; lines >> path;) {
    SCOPED_TRACE(path);
    int w = 0, h = 0;
    std::size_t colours = 0, edge_ink = 0;
    lines >> w >> h >> colours >> edge_ink;
    EXPECT_EQ(w, 800);
    EXPECT_EQ(h, 500);
    EXPECT_GT(colours, 20u);  // axes, text, several lines: far from a blank or single-colour image
    EXPECT_EQ(edge_ink, 0u);  // nothing cut off at the canvas edge
    ++checked;
  }
  EXPECT_EQ(checked, figures.size());
  const CommandResult p = run_shell(py + " " + quoted(check) + " --size-only" + prints);
  ASSERT_EQ(p.exit_code, 0) << p.err;
  std::istringstream sizes(p.out);
  checked = 0;
  for (std::string path; sizes >> path;) {
    int w = 0, h = 0;
    sizes >> w >> h;
    EXPECT_EQ(w, 2400) << path;
    EXPECT_EQ(h, 1500) << path;
    ++checked;
  }
  EXPECT_EQ(checked, figures.size());
}

// The caption line of a figure in report.md ("*Fig. 7: ...* caption"), empty if there is none.
std::string caption(const std::string& md, const std::string& fig) {
  const std::size_t at = md.find("*" + fig);
  return at == std::string::npos ? std::string() : md.substr(at, md.find('\n', at) - at);
}

TEST(CliReport, WritesEveryFigureOfASmallCampaign) {
  const std::string py = report_python();
  ASSERT_FALSE(py.empty()) << "no python3 with matplotlib (scripts/install-deps.sh installs python3-matplotlib)";
  const auto dir = scratch_dir("CliReport.Full");
  write_campaign(dir);
  write_collision_export(dir / "collisions" / "60deg_0.9ms", 0.5, 0.35);
  write_collision_export(dir / "collisions" / "50deg_0.9ms", 0.4, 0.5);
  const auto exp = write(dir, "exp.csv",
                         "impact_angle_deg,impact_velocity_m_s,repeat,grain,vx,vy,vz,wy\n"
                         "60,0.9,1,1,-0.12,0.02,-0.62,25\n60,0.9,2,1,-0.10,0.00,-0.60,22\n60,0.9,3,1,-0.11,0.01,-0.64,24\n"
                         "60,0.9,1,2,0.12,-0.02,-0.57,-20\n60,0.9,2,2,0.14,0.00,-0.59,-23\n60,0.9,3,2,0.13,-0.01,-0.58,-21\n");
  const CommandResult r = run_cordem("report " + quoted(dir) + " --experiment " + quoted(exp) + " --python " + py);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const fs::path out = dir / "report";
  const std::string md = slurp(out / "report.md");
  const std::string page = slurp(out / "report.html");
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  const std::vector<std::string> figures = {
      "fig05_forces", "fig06_normal_velocity", "fig07_sliding", "fig08_translational_energy",
      "fig09_rotational_energy", "fig10_velocities", "fig11_fit_60deg_0p9ms", "fig11_fit_50deg_0p9ms",
      "fig11_fit_60deg_1p3ms", "fig13_verification_60deg_0p9ms", "fig15_input_vs_calculated",
      "fig16_cor_vs_condition", "fig17_force_curves"};
  for (const std::string& f : figures) {
    EXPECT_NE(md.find("figures/" + f + ".png"), std::string::npos) << f;
    EXPECT_NE(page.find("figures/" + f + ".svg"), std::string::npos) << f;
  }
  EXPECT_NE(md.find("None: every figure was drawn."), std::string::npos);
  expect_print_ready_figures(py, out, figures);
  expect_referee_text(md, page);
  // The synthetic collisions are point-symmetric (equal grains, opposite velocities): the grains' energy
  // curves coincide and the captions say so; they slide, so no quantity is called round-off.
  for (const char* fig : {"Fig. 8:", "Fig. 9:"})
    EXPECT_NE(caption(md, fig).find("curves coincide"), std::string::npos) << caption(md, fig);
  for (const char* note : {"transmits no friction", "does not slide"}) EXPECT_EQ(md.find(note), std::string::npos) << note;
  // The figure data was prepared by cordem: the example's series and the verification table.
  EXPECT_TRUE(fs::is_regular_file(out / "data" / "collision_60deg_0.9ms.csv"));
  EXPECT_TRUE(fs::is_regular_file(out / "data" / "verification_table.csv"));
}

// A head-on collision of equal spheres has no tangential force and no sliding: whatever the export holds
// there is zero or round-off, which the captions say instead of plotting it at its own scale.
TEST(CliReport, SaysSoWhenAQuantityIsRoundOff) {
  const std::string py = report_python();
  ASSERT_FALSE(py.empty()) << "no python3 with matplotlib";
  const auto dir = scratch_dir("CliReport.RoundOff");
  write_collision_export(dir / "collisions" / "90deg_0.5ms", 0.5, 0.0);
  const CommandResult r = run_cordem("report " + quoted(dir) + " --python " + py);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const std::string md = slurp(dir / "report" / "report.md");
  EXPECT_NE(caption(md, "Fig. 5:").find("so it is not drawn; the contact transmits no friction."), std::string::npos)
      << caption(md, "Fig. 5:");
  EXPECT_NE(caption(md, "Fig. 7:").find("the contact does not slide and the slip angle is undefined"),
            std::string::npos)
      << caption(md, "Fig. 7:");
  EXPECT_NE(caption(md, "Fig. 9:").find("the grains do not spin"), std::string::npos) << caption(md, "Fig. 9:");
  EXPECT_NE(caption(md, "Fig. 17:").find("Tangential force of every collision:"), std::string::npos)
      << caption(md, "Fig. 17:");
  // The notes in the panels fit inside the figures.
  expect_print_ready_figures(py, dir / "report",
                             {"fig05_forces", "fig07_sliding", "fig09_rotational_energy", "fig17_force_curves"});
}

TEST(CliReport, ListsFiguresWithoutDataAsAbsent) {
  const std::string py = report_python();
  ASSERT_FALSE(py.empty()) << "no python3 with matplotlib";
  const auto dir = scratch_dir("CliReport.Absent");
  write_campaign(dir);
  fs::remove(dir / "trace.csv");
  fs::remove(dir / "input_vs_calculated.csv");
  const CommandResult r = run_cordem("report " + quoted(dir) + " --out " + quoted(dir / "r") + " --python " + py);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const std::string md = slurp(dir / "r" / "report.md");
  for (const char* absent : {"Absent: Fig. 5: contact forces on grain 1.", "Absent: Fig. 11:", "Absent: Fig. 15:",
                             "Absent: Figs. 13-14:", "Absent: Fig. 17:"})
    EXPECT_NE(md.find(absent), std::string::npos) << absent;
  EXPECT_TRUE(fs::is_regular_file(dir / "r" / "figures" / "fig16_cor_vs_condition.png"));
  EXPECT_FALSE(fs::exists(dir / "r" / "figures" / "fig05_forces.png"));
  EXPECT_NE(md.find("- trace.csv: absent"), std::string::npos);
}

TEST(CliBadInput, ReportWithAMalformedCampaignFile) {
  const auto dir = scratch_dir("CliBadInput.Report");
  const auto cal = write(dir, "calibration.csv", "impact_angle_deg,impact_velocity_m_s,kinematic_cor_mean\n60,0.9,0.4\n");
  expect_rejected("report " + quoted(dir), cal.string() + ":1: calibrated_cor: missing column");
  const auto empty = scratch_dir("CliBadInput.ReportEmpty");
  expect_rejected("report " + quoted(empty),
                  empty.string() + ": nothing to report: no calibration.csv, trace.csv, input_vs_calculated.csv, "
                                   "summary.json, collision export or experiment");
}

}  // namespace
}  // namespace cordem::testing
