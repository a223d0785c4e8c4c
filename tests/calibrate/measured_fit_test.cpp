// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "calibrate/measured_fit.hpp"

#include "core/error.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace cordem::calibrate {
namespace {

GrainMeasurement grain(int g, double vx, double vz, double wy) {
  GrainMeasurement m;
  m.impact_angle_deg = 60;
  m.impact_velocity_m_s = 0.9;
  m.grain = g;
  m.vx = {vx, 0.01};
  m.vy = {0.02, 0.01};
  m.vz = {vz, 0.01};
  m.wy = {wy, 2.0};
  return m;
}

// A repeat whose grains fly apart mirrored: grain 1 back along -X, grain 2 along +X, both falling.
Evaluation repeat(double vx, double vy, double vz, double wy) {
  Evaluation e;
  e.v1 = {-vx, vy, -vz};
  e.v2 = {vx, -vy, -vz};
  e.w1 = {0, wy, 0};
  e.w2 = {0, -wy, 0};
  return e;
}

TEST(MeasuredFit, ObjectiveComparesMagnitudesWhateverTheSign) {
  const std::array m{grain(1, 0.15, 0.8, 65), grain(2, 0.15, 0.8, 65)};
  EXPECT_EQ(measured_objective({repeat(0.15, 0, 0.8, 65)}, m), 0.0);
  // One sd off in V_X on both grains: 2; two sd off in w_Y (4 rad/s) on both grains: 8.
  EXPECT_NEAR(measured_objective({repeat(0.16, 0, 0.8, 65)}, m), 2.0, 1e-12);
  EXPECT_NEAR(measured_objective({repeat(0.15, 0, 0.8, 69)}, m), 8.0, 1e-12);
}

TEST(MeasuredFit, InvalidRepeatsAreLeftOutAndNoValidRepeatIsInfinite) {
  const std::array m{grain(1, 0.15, 0.8, 65), grain(2, 0.15, 0.8, 65)};
  Evaluation broken = repeat(0.5, 0, 0.8, 10);
  broken.v1[0] = std::nan("");
  EXPECT_EQ(measured_objective({repeat(0.15, 0, 0.8, 65), broken}, m), 0.0);
  EXPECT_TRUE(std::isinf(measured_objective({broken}, m)));
}

TEST(MeasuredFit, CameraCentreMovesByTheFreeFallTimeTheVerticalSpeedNeeds) {
  // Measured |V_Z| 0.04905 m/s above the simulated one is 5 ms more of free fall at g = 9.81 m/s^2.
  const std::array m{grain(1, 0.15, 0.8 + 0.04905, 65), grain(2, 0.15, 0.8 + 0.04905, 65)};
  EXPECT_NEAR(fitted_camera_centre({repeat(0.15, 0, 0.8, 65)}, m, 1.5e-3), 6.5e-3, 1e-12);
  // Never before 0.5 ms after separation, whatever the data say.
  const std::array early{grain(1, 0.15, 0.0, 65), grain(2, 0.15, 0.0, 65)};
  EXPECT_EQ(fitted_camera_centre({repeat(0.15, 0, 0.8, 65)}, early, 1.5e-3), 0.5e-3);
}

TEST(MeasuredFit, ComparisonFlagsValuesOutsideTwoStandardDeviations) {
  const std::array m{grain(1, 0.15, 0.8, 65), grain(2, 0.15, 0.8, 65)};
  // V_X 0.17 is exactly 2 sd above 0.15 (inside); w_Y 70 is 2.5 sd above 65 (outside).
  const auto rows = compare_with_measurements({repeat(0.17, 0.01, 0.8, 70)}, m);
  ASSERT_EQ(rows.size(), 8u);
  for (const auto& r : rows) {
    if (r.quantity == "vx") {
      EXPECT_NEAR(r.simulated, 0.17, 1e-15);
      EXPECT_NEAR(r.relative_error, 0.02 / 0.15, 1e-12);
    }
    if (r.quantity == "wy") {
      EXPECT_FALSE(r.inside);
    }
    if (r.quantity == "vy") {
      EXPECT_NEAR(r.simulated, 0.01, 1e-15);  // |V_Y| of both grains
    }
  }
}

TEST(MeasuredFit, AMissingGrainIsAnInputError) {
  Condition c;
  c.impact_angle_deg = 60;
  c.impact_velocity_m_s = 0.9;
  EXPECT_THROW(measurements_for({grain(1, 0.15, 0.8, 65)}, c, "m.csv"), InputError);
}

TEST(MeasurementsFile, TheBuiltInTablesHoldBothGrainsOfNineConditions) {
  const auto rows = parse_measurements(read_measurements_file(""));
  EXPECT_EQ(rows.size(), 18u);
  for (const auto& r : rows) EXPECT_GT(r.wy.sd, 0.0);
}

TEST(MeasurementsFile, AZeroStandardDeviationNamesItsColumnAndLine) {
  InputFile f;
  f.path = "m.csv";
  f.content =
      "impact_angle_deg,impact_velocity_m_s,grain,vx_m_s_mean,vx_m_s_sd,vy_m_s_mean,vy_m_s_sd,vz_m_s_mean,vz_m_s_sd,"
      "wy_rad_s_mean,wy_rad_s_sd\n60,0.9,1,0.15,0,0.02,0.01,0.8,0.01,65,2\n";
  try {
    parse_measurements(f);
    FAIL() << "accepted a zero sd";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.key(), "vx_m_s_sd");
  }
}

}  // namespace
}  // namespace cordem::calibrate
