// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Simulation against experiment on constructed repeats: every table entry recomputed here independently.
#include "analysis/lab_verify.hpp"
#include "core/error.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <unistd.h>

#include <fmt/format.h>

namespace cordem::analysis {
namespace {

using Repeat = std::array<double, 4>;  // vx, vy, vz, wy

struct Group {
  double angle;
  double speed;
  int grain;
  std::vector<Repeat> repeats;
};

std::string samples_csv(const std::vector<Group>& groups, const std::string& extra_header = "",
                        const std::string& extra_cells = "") {
  std::string s = "impact_angle_deg,impact_velocity_m_s,repeat,grain," + extra_header + "vx,vy,vz,wy\n";
  for (const Group& g : groups)
    for (std::size_t r = 0; r < g.repeats.size(); ++r)
      s += fmt::format("{},{},{},{},{}{},{},{},{}\n", g.angle, g.speed, r + 1, g.grain, extra_cells, g.repeats[r][0],
                       g.repeats[r][1], g.repeats[r][2], g.repeats[r][3]);
  return s;
}

// Naive one-pass formulas, deliberately not the library's two-pass code.
double naive_mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}
double naive_sd(const std::vector<double>& v) {
  double s = 0.0;
  double s2 = 0.0;
  for (double x : v) {
    s += x;
    s2 += x * x;
  }
  const double n = static_cast<double>(v.size());
  return std::sqrt((s2 - s * s / n) / (n - 1.0));
}
double p_by_integration(double t, double df) {
  const double c = std::exp(std::lgamma(0.5 * (df + 1.0)) - std::lgamma(0.5 * df)) / std::sqrt(df * std::numbers::pi);
  const int n = 20000;
  const double h = std::fabs(t) / n;
  auto f = [&](double x) { return c * std::pow(1.0 + x * x / df, -0.5 * (df + 1.0)); };
  double sum = f(0.0) + f(std::fabs(t));
  for (int i = 1; i < n; ++i) sum += f(i * h) * (i % 2 ? 4.0 : 2.0);
  return 1.0 - 2.0 * sum * h / 3.0;
}

// Two measured conditions (grain 2 measured only at 60 deg), one simulated-only condition.
const std::vector<Group> kSimulation = {
    {60, 0.9, 1, {{0.30, 0.010, -0.52, 20.0}, {0.32, -0.004, -0.50, 24.0}, {0.31, 0.002, -0.55, 22.0},
                  {0.29, 0.000, -0.51, 25.0}, {0.33, 0.006, -0.53, 19.0}}},
    {60, 0.9, 2, {{-0.28, 0.003, -0.49, -21.0}, {-0.30, 0.001, -0.47, -23.0}, {-0.27, -0.002, -0.50, -18.0},
                  {-0.31, 0.004, -0.48, -26.0}, {-0.29, 0.000, -0.46, -22.0}}},
    {50, 0.9, 1, {{0.25, 0.0, -0.60, 15.0}, {0.27, 0.001, -0.62, 17.0}, {0.26, -0.001, -0.58, 16.0}}},
    {40, 0.9, 1, {{0.20, 0.0, -0.70, 10.0}, {0.21, 0.0, -0.71, 11.0}}}};
const std::vector<Group> kExperiment = {
    {60, 0.9, 1, {{0.36, 0.020, -0.50, 21.0}, {0.34, -0.010, -0.56, 26.0}, {0.35, 0.000, -0.49, 18.0},
                  {0.37, 0.015, -0.54, 23.0}, {0.33, -0.005, -0.52, 20.0}}},
    {60, 0.9, 2, {{-0.26, 0.004, -0.45, -19.0}, {-0.33, -0.006, -0.52, -25.0}, {-0.29, 0.010, -0.48, -20.0},
                  {-0.31, 0.000, -0.44, -28.0}, {-0.30, 0.002, -0.50, -22.0}}},
    {50, 0.9, 1, {{0.24, 0.002, -0.61, 14.0}, {0.28, -0.003, -0.57, 19.0}, {0.25, 0.001, -0.63, 13.0},
                  {0.27, 0.004, -0.59, 18.0}}}};

std::vector<double> column(const std::vector<Group>& groups, double angle, int grain, std::size_t k) {
  std::vector<double> v;
  for (const Group& g : groups)
    if (g.angle == angle && g.grain == grain)
      for (const Repeat& r : g.repeats) v.push_back(r[k]);
  return v;
}

VerifyTable constructed_table() {
  const auto sim = parse_velocity_samples(parse_lab_csv(samples_csv(kSimulation), "sim/verification.csv"), "");
  const auto exp = parse_velocity_samples(parse_lab_csv(samples_csv(kExperiment), "exp.csv"), "");
  return compare_with_experiment(sim, exp);
}

TEST(Verify, OneHandComputedRow) {
  const VerifyTable table = constructed_table();
  const VerifyRow& r = table.rows.at(0);  // 60 deg, 0.9 m/s, grain 1, VX
  EXPECT_EQ(r.quantity, LabQuantity::vx);
  EXPECT_EQ(r.grain, 1);
  // sim 0.30 0.32 0.31 0.29 0.33: mean 0.31, sum of squared deviations 0.001, sd sqrt(0.001 / 4).
  // exp 0.36 0.34 0.35 0.37 0.33: mean 0.35, same sd.
  EXPECT_NEAR(r.simulation.mean, 0.31, 1e-15);
  EXPECT_NEAR(r.simulation.sd, std::sqrt(0.00025), 1e-15);
  EXPECT_NEAR(r.experiment.mean, 0.35, 1e-15);
  EXPECT_NEAR(r.experiment.sd, std::sqrt(0.00025), 1e-15);
  EXPECT_NEAR(r.difference, -0.04, 1e-15);
  EXPECT_NEAR(r.relative_error, 0.04 / 0.35, 1e-14);
  // |-0.04| > 2 * 0.0158: outside the measured band.
  ASSERT_TRUE(r.inside_2sd.has_value());
  EXPECT_FALSE(*r.inside_2sd);
  // Equal sds and n = 5: se = sqrt(2 * 0.00025 / 5) = 0.01, t = -4, df = 8.
  ASSERT_TRUE(r.welch.has_value());
  EXPECT_NEAR(r.welch->t, -4.0, 1e-12);
  EXPECT_NEAR(r.welch->df, 8.0, 1e-12);
  EXPECT_NEAR(r.welch->p, p_by_integration(4.0, 8.0), 1e-10);
  EXPECT_NEAR(r.welch->p, 0.003949, 1e-6);
}

TEST(Verify, WholeTableMatchesIndependentComputation) {
  const VerifyTable table = constructed_table();
  // 60 deg: grains 1 and 2; 50 deg: grain 1 only. Four quantities each.
  ASSERT_EQ(table.rows.size(), 12u);
  std::size_t i = 0;
  std::size_t inside = 0;
  double rel_sum = 0.0;
  for (const auto& [angle, grain] : std::vector<std::pair<double, int>>{{60, 1}, {60, 2}, {50, 1}}) {
    for (std::size_t k = 0; k < 4; ++k, ++i) {
      SCOPED_TRACE(fmt::format("row {}", i));
      const VerifyRow& r = table.rows[i];
      EXPECT_DOUBLE_EQ(r.condition.impact_angle_deg, angle);
      EXPECT_DOUBLE_EQ(r.condition.impact_velocity_m_s, 0.9);
      EXPECT_EQ(r.grain, grain);
      EXPECT_EQ(static_cast<std::size_t>(r.quantity), k);
      const auto s = column(kSimulation, angle, grain, k);
      const auto e = column(kExperiment, angle, grain, k);
      const double sm = naive_mean(s);
      const double ss = naive_sd(s);
      const double em = naive_mean(e);
      const double es = naive_sd(e);
      EXPECT_NEAR(r.simulation.mean, sm, 1e-12);
      EXPECT_NEAR(r.simulation.sd, ss, 1e-9 * std::max(1.0, ss));
      EXPECT_EQ(r.simulation.n, s.size());
      EXPECT_NEAR(r.experiment.mean, em, 1e-12);
      EXPECT_NEAR(r.experiment.sd, es, 1e-9 * std::max(1.0, es));
      EXPECT_EQ(r.experiment.n, e.size());
      EXPECT_NEAR(r.difference, sm - em, 1e-12);
      EXPECT_NEAR(r.relative_error, std::fabs(sm - em) / std::fabs(em), 1e-9);
      const bool in = std::fabs(sm - em) <= 2.0 * es;
      EXPECT_EQ(r.inside_2sd, std::optional<bool>(in));
      inside += in ? 1 : 0;
      rel_sum += std::fabs(sm - em) / std::fabs(em);
      const double va = ss * ss / static_cast<double>(s.size());
      const double vb = es * es / static_cast<double>(e.size());
      const double t = (sm - em) / std::sqrt(va + vb);
      const double df = (va + vb) * (va + vb) / (va * va / (s.size() - 1.0) + vb * vb / (e.size() - 1.0));
      ASSERT_TRUE(r.welch.has_value());
      EXPECT_NEAR(r.welch->t, t, 1e-8 * std::max(1.0, std::fabs(t)));
      EXPECT_NEAR(r.welch->df, df, 1e-8 * df);
      EXPECT_NEAR(r.welch->p, p_by_integration(t, df), 1e-8);
    }
  }
  EXPECT_EQ(table.summary.rows, 12u);
  EXPECT_EQ(table.summary.judged, 12u);
  EXPECT_EQ(table.summary.inside, inside);
  EXPECT_GT(inside, 0u);
  EXPECT_LT(inside, 12u);
  EXPECT_NEAR(table.summary.mean_relative_error, rel_sum / 12.0, 1e-9);
  ASSERT_EQ(table.simulation_only.size(), 1u);
  EXPECT_DOUBLE_EQ(table.simulation_only[0].impact_angle_deg, 40.0);
}

TEST(Verify, JsonAndCsvCarryTheTable) {
  const VerifyTable table = constructed_table();
  const nlohmann::json j = verify_json(table);
  ASSERT_EQ(j["rows"].size(), 12u);
  EXPECT_EQ(j["rows"][0]["quantity"], "VX");
  EXPECT_NEAR(j["rows"][0]["experiment"]["mean"].get<double>(), 0.35, 1e-15);
  EXPECT_EQ(j["rows"][0]["inside_2sd"], false);
  EXPECT_EQ(j["summary"]["inside_2sd"].get<std::size_t>(), table.summary.inside);
  const std::string csv = verify_csv(table);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 13);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "impact_angle_deg,impact_velocity_m_s,quantity,grain,sim_mean,sim_sd,sim_n,exp_mean,exp_sd,exp_n,"
            "difference,relative_error,inside_2sd,welch_t,welch_df,welch_p,sim_vz_shift,exp_vz_shift");
}

TEST(Verify, ConditionsMatchWhateverTheirSpelling) {
  const auto sim = parse_velocity_samples(
      parse_lab_csv("impact_angle_deg,impact_velocity_m_s,grain,vx,vy,vz,wy\n60.0,0.90,1,1,0,0,0\n60,0.9,1,3,0,0,0\n",
                    "s.csv"),
      "");
  const auto exp = parse_velocity_samples(
      parse_lab_csv("impact_angle_deg,impact_velocity_m_s,grain,vx,vy,vz,wy\n6e1,9e-1,1,2,0,0,0\n", "e.csv"), "");
  const VerifyTable t = compare_with_experiment(sim, exp);
  ASSERT_EQ(t.rows.size(), 4u);
  EXPECT_DOUBLE_EQ(t.rows[0].simulation.mean, 2.0);
  // One measured repeat: no sd, so neither the band nor the t-test is defined.
  EXPECT_FALSE(t.rows[0].inside_2sd.has_value());
  EXPECT_FALSE(t.rows[0].welch.has_value());
  EXPECT_EQ(t.summary.judged, 0u);
  // A measured mean of exactly 0 has no relative error; the summary skips it.
  EXPECT_TRUE(std::isnan(t.rows[1].relative_error));
  EXPECT_EQ(t.summary.relative_error_rows, 1u);
}

TEST(Verify, VzIsReferredToTheSeparationInstant) {
  // The same collision: VZ = -0.5 m/s at separation. The simulation reports it there (no t_ref column);
  // the camera's Eq. 37 values hold 4 and 6 ms later, so they are 9.81 * 0.004 and 9.81 * 0.006 lower.
  const auto sim = parse_velocity_samples(
      parse_lab_csv("impact_angle_deg,impact_velocity_m_s,grain,vx,vy,vz,wy\n60,0.9,1,0.1,0,-0.5,3\n"
                    "60,0.9,1,0.1,0,-0.5,3\n",
                    "s.csv"),
      "");
  const std::string exp_csv = fmt::format(
      "impact_angle_deg,impact_velocity_m_s,grain,t_ref_after_separation,vx,vy,vz,wy\n"
      "60,0.9,1,0.004,0.1,0,{},3\n60,0.9,1,0.006,0.1,0,{},3\n",
      -0.5 - 9.81 * 0.004, -0.5 - 9.81 * 0.006);
  const auto exp = parse_velocity_samples(parse_lab_csv(exp_csv, "e.csv"), "");
  const VerifyTable t = compare_with_experiment(sim, exp);
  const VerifyRow& vz = t.rows.at(2);
  EXPECT_EQ(vz.quantity, LabQuantity::vz);
  EXPECT_NEAR(vz.experiment.mean, -0.5, 1e-15);
  EXPECT_NEAR(vz.experiment.sd, 0.0, 1e-15);
  EXPECT_NEAR(vz.experiment_shift, 9.81 * 0.005, 1e-15);
  EXPECT_NEAR(vz.difference, 0.0, 1e-15);
  // The other quantities are constant in free flight and are not shifted.
  EXPECT_NEAR(t.rows.at(0).experiment.mean, 0.1, 1e-15);
  EXPECT_EQ(t.rows.at(0).experiment_shift, 0.0);
  // Without gravity the values are compared as given.
  const VerifyTable raw = compare_with_experiment(sim, exp, VerifyOptions{0.0});
  EXPECT_NEAR(raw.rows.at(2).difference, 9.81 * 0.005, 1e-15);
}

TEST(Verify, FitColumnsAreReadWithTheirPrefix) {
  const std::string csv =
      "impact_angle_deg,impact_velocity_m_s,repeat,grain,vx,vy,vz,wy,fit_vx,fit_vy,fit_vz,fit_wy\n"
      "60,0.9,1,1,1,2,3,4,5,6,7,8\n";
  const auto fit = parse_velocity_samples(parse_lab_csv(csv, "e.csv"), "fit_");
  EXPECT_DOUBLE_EQ(fit.rows[0].values[0], 5.0);
  EXPECT_DOUBLE_EQ(fit.rows[0].values[3], 8.0);
}

std::string error_of(const std::string& sim_csv, const std::string& exp_csv) {
  try {
    const auto sim = parse_velocity_samples(parse_lab_csv(sim_csv, "sim/verification.csv"), "");
    const auto exp = parse_velocity_samples(parse_lab_csv(exp_csv, "exp.csv"), "");
    compare_with_experiment(sim, exp);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// A one-camera experiment leaves VY empty: not measured, so its VY rows compare nothing (n = 0), while
// the other quantities are compared as usual. In a simulation an empty cell stays an error.
TEST(Verify, EmptyExperimentCellsAreNotMeasured) {
  std::string exp_csv = "impact_angle_deg,impact_velocity_m_s,repeat,grain,vx,vy,vz,wy\n";
  int repeat = 0;
  for (const Repeat& r : kExperiment[0].repeats)
    exp_csv += fmt::format("60,0.9,{},1,{},,{},{}\n", ++repeat, r[0], r[2], r[3]);
  const auto sim = parse_velocity_samples(parse_lab_csv(samples_csv(kSimulation), "sim/verification.csv"), "");
  const auto exp = parse_velocity_samples(parse_lab_csv(exp_csv, "exp.csv"), "", true);
  const VerifyTable table = compare_with_experiment(sim, exp);
  ASSERT_EQ(table.rows.size(), 4u);
  for (const VerifyRow& r : table.rows) {
    if (r.quantity == LabQuantity::vy) {
      EXPECT_EQ(r.experiment.n, 0u);
      EXPECT_TRUE(std::isnan(r.difference));
      EXPECT_FALSE(r.inside_2sd.has_value());
      EXPECT_FALSE(r.welch.has_value());
    } else {
      EXPECT_EQ(r.experiment.n, 5u);
      EXPECT_NEAR(r.experiment.mean, naive_mean(column(kExperiment, 60, 1, static_cast<std::size_t>(r.quantity))), 1e-12);
    }
  }
  try {
    parse_velocity_samples(parse_lab_csv(exp_csv, "sim/verification.csv"), "");
    FAIL() << "an empty simulated value must be rejected";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "sim/verification.csv:2: vy: empty value");
  }
}

TEST(VerifyInput, ConditionMissingFromTheSimulationIsRejected) {
  std::vector<Group> exp = kExperiment;
  exp.push_back({45, 0.9, 1, {{0.1, 0, 0, 0}, {0.2, 0, 0, 0}}});
  EXPECT_EQ(error_of(samples_csv(kSimulation), samples_csv(exp)),
            "exp.csv:16: impact_angle_deg: condition 45 deg, 0.9 m/s has no simulated repeats in sim/verification.csv");
}

TEST(VerifyInput, GrainMissingFromTheSimulationIsRejected) {
  std::vector<Group> exp = {{50, 0.9, 2, {{0.1, 0, 0, 0}}}};
  EXPECT_EQ(error_of(samples_csv(kSimulation), samples_csv(exp)),
            "exp.csv:2: grain: grain 2 at 50 deg, 0.9 m/s has no simulated repeats in sim/verification.csv");
}

TEST(VerifyInput, BadRowsAreRejected) {
  const std::string head = "impact_angle_deg,impact_velocity_m_s,repeat,grain,vx,vy,vz,wy\n";
  EXPECT_EQ(error_of(head + "60,0.9,1,1,0,0,0,0\n", "impact_angle_deg,repeat,grain,vx,vy,vz,wy\n"),
            "exp.csv:1: impact_velocity_m_s: missing column");
  EXPECT_EQ(error_of(head + "60,0.9,1,1,0,0,0,0\n", head + "60,0.9,1,1,0,inf,0,0\n"), "exp.csv:2: vy: 'inf' is not finite");
  EXPECT_EQ(error_of(head + "60,0.9,1,1,0,0,0,0\n", head + "60,0.9,1,7,0,0,0,0\n"),
            "exp.csv:2: grain: unknown grain id '7' (expected 1 or 2)");
  EXPECT_EQ(error_of(head + "60,0.9,1,1,0,0,0,0\n60,0.9,1,1,0,0,0,0\n", head),
            "sim/verification.csv:3: repeat: repeat 1 of grain 1 at 60 deg, 0.9 m/s already given at line 2");
}

TEST(VerifyInput, MissingSimulationFileIsNamed) {
  const auto dir = std::filesystem::temp_directory_path() / fmt::format("cordem-lab-empty-{}", ::getpid());
  std::filesystem::create_directories(dir);
  try {
    read_simulation_samples(dir);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), (dir / "verification.csv").string());
    EXPECT_EQ(e.message(),
              "missing file: the simulation folder has no verification.csv (one row per simulated repeat and grain; "
              "see docs/laboratory.md)");
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cordem::analysis
