// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Camera tracks of a known rigid motion give back its velocities, exactly without noise and within
// the predicted error with noise; bad track files are rejected with file, line and column.
#include "analysis/tracking.hpp"
#include "core/error.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

namespace cordem::analysis {
namespace {

constexpr double kG = 9.81;

// A free flight after separation: X = X0 + VX t, Y likewise, Z = Z0 + VZ t - g t^2 / 2, angle = a0 + wY t.
struct Flight {
  Vec3 p0;
  Vec3 v0;
  double a0;  // rad
  double wy;  // rad/s
  Vec3 position(double t) const { return p0 + v0 * t + Vec3(0.0, 0.0, -0.5 * kG * t * t); }
  double angle(double t) const { return a0 + wy * t; }
};

// The angle as a tracker reports it: in (-180, 180] degrees.
double wrapped_deg(double rad) {
  double d = std::fmod(rad * 180.0 / kPi, 360.0);
  if (d > 180.0) d -= 360.0;
  if (d <= -180.0) d += 360.0;
  return d;
}

const std::vector<Flight> kFlights = {
    {Vec3(0.010, 0.001, 0.030), Vec3(0.42, 0.015, -0.31), 170.0 * kPi / 180.0, 35.0},    // crosses +180 deg
    {Vec3(0.025, -0.002, 0.031), Vec3(-0.38, -0.011, -0.12), -175.0 * kPi / 180.0, -28.0}};  // crosses -180 deg

// Tracks in mm and degrees with times in s, two grains, `repeats` repeats; repeat r scales the speeds.
std::string flight_csv(int repeats, int frames, double dt, double t_start) {
  std::string s = "# units: length=mm angle=deg time=s\nrepeat,grain,t,x,y,z,angle\n";
  for (int r = 1; r <= repeats; ++r)
    for (int i = 0; i < frames; ++i)
      for (int g = 0; g < 2; ++g) {
        Flight f = kFlights[static_cast<std::size_t>(g)];
        f.v0 *= 1.0 + 0.05 * r;
        const double t = t_start + dt * i;
        const Vec3 p = f.position(t) * 1000.0;
        s += fmt::format("{},{},{},{},{},{},{}\n", r, g + 1, t, p.x(), p.y(), p.z(), wrapped_deg(f.angle(t)));
      }
  return s;
}

TEST(Tracking, NoiseFreeFlightGivesItsVelocitiesExactly) {
  const double dt = 1.0 / 2000.0;
  const double t_start = 0.004;  // t0 away from zero, so the Z check below is not trivial
  const int frames = 25;
  const TrackOptions opt;
  const TrackSet set = parse_tracks(parse_lab_csv(flight_csv(3, frames, dt, t_start), "flight.csv"), opt);
  ASSERT_EQ(set.tracks.size(), 6u);
  const auto v = track_velocities(set, opt);
  for (const RepeatVelocity& r : v) {
    Flight f = kFlights[static_cast<std::size_t>(r.grain - 1)];
    f.v0 *= 1.0 + 0.05 * std::stoi(r.repeat);
    const double t0 = t_start;
    const double t1 = t_start + dt * (frames - 1);
    EXPECT_NEAR(r.t0, t0, 1e-15);
    EXPECT_NEAR(r.t1, t1, 1e-15);
    EXPECT_NEAR(r.t_sep, t0, 1e-15);  // no frames before separation: the first frame
    // X, Y and the angle move uniformly: Eq. 37-40 and the fit give the velocity itself.
    EXPECT_NEAR(r.two_frame[0], f.v0.x(), 1e-12);
    EXPECT_NEAR(r.two_frame[1], f.v0.y(), 1e-12);
    EXPECT_NEAR(r.two_frame[3], f.wy, 1e-12);
    EXPECT_NEAR(r.fit[0].slope, f.v0.x(), 1e-12);
    EXPECT_NEAR(r.fit[1].slope, f.v0.y(), 1e-12);
    EXPECT_NEAR(r.fit[3].slope, f.wy, 1e-12);
    // Z falls: Eq. 37 gives the mean velocity over [t0, t1], which is the velocity at the mid time
    // (Wang et al. 2020, Eq. 38), not at t0 or t1.
    const double vz_mid = f.v0.z() - kG * 0.5 * (t0 + t1);
    EXPECT_NEAR(r.two_frame[2], vz_mid, 1e-12);
    EXPECT_GT(std::fabs(r.two_frame[2] - (f.v0.z() - kG * t0)), 1e-3);
    EXPECT_NEAR(r.fit[2].slope, vz_mid, 1e-12);
    for (const LineFit& l : r.fit) {
      EXPECT_EQ(l.points, static_cast<std::size_t>(frames));
      EXPECT_LT(l.rms_residual, 1e-12);
    }
  }
}

TEST(Tracking, ChosenFramesGiveTheVelocityAtTheirMidTime) {
  const double dt = 1.0 / 1000.0;
  TrackOptions opt;
  opt.first_frame = 2;
  opt.last_frame = -4;  // frame 16 of 20
  const TrackSet set = parse_tracks(parse_lab_csv(flight_csv(1, 20, dt, 0.0), "flight.csv"), opt);
  const RepeatVelocity r = track_velocity(set.tracks[0], opt, set.source);
  EXPECT_NEAR(r.t0, 2 * dt, 1e-15);
  EXPECT_NEAR(r.t1, 16 * dt, 1e-15);
  const Flight& f = kFlights[0];
  const double scale = 1.05;
  EXPECT_NEAR(r.two_frame[2], scale * f.v0.z() - kG * 9 * dt, 1e-12);
  // The fit uses all 20 frames but reports the velocity at the same reference time.
  EXPECT_EQ(r.fit[2].points, 20u);
  EXPECT_NEAR(r.fit[2].slope, scale * f.v0.z() - kG * 9 * dt, 1e-12);
}

TEST(Tracking, FrameNumbersWithAFrameRateGiveTimes) {
  const std::string csv =
      "# synthetic\n# units: length=m angle=rad frame_rate=500\n"
      "repeat,grain,frame,x,y,z,angle\n"
      "a,1,10,0.0,0,0,0.1\n"
      "a,1,11,0.002,0,0,0.11\n"
      "a,1,14,0.008,0,0,0.14\n";
  const TrackSet set = parse_tracks(parse_lab_csv(csv, "frames.csv"), {});
  EXPECT_EQ(set.units.time, "frame");
  EXPECT_DOUBLE_EQ(set.units.frame_rate_hz, 500.0);
  const RepeatVelocity r = track_velocity(set.tracks[0], {}, set.source);
  EXPECT_DOUBLE_EQ(r.t0, 10.0 / 500.0);
  EXPECT_NEAR(r.two_frame[0], 0.008 / (4.0 / 500.0), 1e-12);
  EXPECT_NEAR(r.two_frame[3], 0.04 / (4.0 / 500.0), 1e-12);
}

TEST(Tracking, ColumnSuffixesAndFlagsDeclareUnits) {
  const std::string csv =
      "repeat,grain,t_ms,x_m,y_m,z_m,angle_rad\n"
      "1,2,0,0,0,0,0\n"
      "1,2,5,0.01,0.002,-0.004,0.25\n";
  const RepeatVelocity r = track_velocities(parse_tracks(parse_lab_csv(csv, "s.csv"), {}), {}).at(0);
  EXPECT_EQ(r.grain, 2);
  EXPECT_NEAR(r.two_frame[0], 2.0, 1e-12);
  EXPECT_NEAR(r.two_frame[1], 0.4, 1e-12);
  EXPECT_NEAR(r.two_frame[2], -0.8, 1e-12);
  EXPECT_NEAR(r.two_frame[3], 50.0, 1e-12);

  TrackOptions flags;
  flags.length_unit = "mm";
  flags.angle_unit = "deg";
  flags.time_unit = "s";
  const std::string bare = "repeat,grain,t,x,y,z,angle\n1,1,0,0,0,0,0\n1,1,0.01,5,0,0,90\n";
  const RepeatVelocity b = track_velocities(parse_tracks(parse_lab_csv(bare, "b.csv"), flags), flags).at(0);
  EXPECT_NEAR(b.two_frame[0], 0.5, 1e-12);
  EXPECT_NEAR(b.two_frame[3], 0.5 * kPi / 0.01, 1e-12);
}

TEST(Tracking, AnglesUnwrapAcrossTheEndOfTheirRange) {
  // 170, -170, -150 deg is a steady +20 deg per frame, not a jump of -340 deg.
  const std::string csv =
      "# units: length=mm angle=deg time=s\nrepeat,grain,t,x,y,z,angle\n"
      "1,1,0.000,0,0,0,170\n1,1,0.001,0,0,0,-170\n1,1,0.002,0,0,0,-150\n";
  const TrackSet set = parse_tracks(parse_lab_csv(csv, "w.csv"), {});
  EXPECT_NEAR(set.tracks[0].frames[2].angle, 210.0 * kPi / 180.0, 1e-12);
  const RepeatVelocity r = track_velocity(set.tracks[0], {}, set.source);
  EXPECT_NEAR(r.two_frame[3], (40.0 * kPi / 180.0) / 0.002, 1e-9);
  EXPECT_LT(r.fit[3].rms_residual, 1e-12);

  // An undirected axis is reported in (-90, 90]: 80 -> -80 is +20 deg with period 180.
  const std::string axis =
      "# units: length=mm angle=deg time=s\nrepeat,grain,t,x,y,z,angle\n"
      "1,1,0.000,0,0,0,80\n1,1,0.001,0,0,0,-80\n";
  TrackOptions opt;
  opt.angle_period_deg = 180.0;
  const RepeatVelocity a = track_velocities(parse_tracks(parse_lab_csv(axis, "a.csv"), opt), opt).at(0);
  EXPECT_NEAR(a.two_frame[3], (20.0 * kPi / 180.0) / 0.001, 1e-9);

  // A camera on the -Y side sees the rotation mirrored: --angle-sign -1 restores the sense about +Y.
  opt.angle_sign = -1.0;
  const RepeatVelocity m = track_velocities(parse_tracks(parse_lab_csv(axis, "a.csv"), opt), opt).at(0);
  EXPECT_NEAR(m.two_frame[3], -(20.0 * kPi / 180.0) / 0.001, 1e-9);
}

TEST(Tracking, OnlyFramesAfterSeparationAreUsed) {
  // Frames before and during contact carry positions that would spoil both estimates.
  const std::string csv =
      "# units: length=m angle=rad time=s\nrepeat,grain,t,x,y,z,angle,phase\n"
      "1,1,0.000,9,9,9,9,before\n"
      "1,1,0.001,7,7,7,7,contact\n"
      "1,1,0.002,0.0,0,0,0,after\n"
      "1,1,0.003,0.001,0,0,0.01,after\n"
      "1,1,0.004,0.002,0,0,0.02,after\n";
  TrackOptions opt;
  opt.gravity_m_s2 = 0.0;
  const RepeatVelocity r = track_velocities(parse_tracks(parse_lab_csv(csv, "p.csv"), opt), opt).at(0);
  EXPECT_EQ(r.frames, 3u);
  EXPECT_DOUBLE_EQ(r.t0, 0.002);
  EXPECT_NEAR(r.t_sep, 0.0015, 1e-15);  // halfway between the last contact frame and the first after
  EXPECT_NEAR(r.two_frame[0], 1.0, 1e-12);
  EXPECT_NEAR(r.fit[0].slope, 1.0, 1e-12);

  // The same cut by time instead of by label.
  const std::string no_phase =
      "# units: length=m angle=rad time=s\nrepeat,grain,t,x,y,z,angle\n"
      "1,1,0.000,9,9,9,9\n1,1,0.002,0.0,0,0,0\n1,1,0.003,0.001,0,0,0.01\n1,1,0.004,0.002,0,0,0.02\n";
  opt.separation_time_s = 0.0015;
  const RepeatVelocity s = track_velocities(parse_tracks(parse_lab_csv(no_phase, "q.csv"), opt), opt).at(0);
  EXPECT_EQ(s.frames, 3u);
  EXPECT_DOUBLE_EQ(s.t_sep, 0.0015);
  EXPECT_NEAR(s.two_frame[3], 10.0, 1e-12);
}

TEST(Tracking, SummaryIsMeanAndSampleSdOverRepeats) {
  std::string csv = "# units: length=m angle=rad time=s\nrepeat,grain,t,x,y,z,angle\n";
  const double vx[] = {1.0, 2.0, 4.0, 5.0, 8.0};
  for (int r = 0; r < 5; ++r) csv += fmt::format("{0},1,0,0,0,0,0\n{0},1,0.5,{1},0,0,{2}\n", r + 1, vx[r] * 0.5, 0.1 * r);
  TrackOptions opt;
  opt.gravity_m_s2 = 0.0;
  const auto sums = summarize_velocities(track_velocities(parse_tracks(parse_lab_csv(csv, "m.csv"), opt), opt));
  ASSERT_EQ(sums.size(), 1u);
  EXPECT_EQ(sums[0].grain, 1);
  EXPECT_EQ(sums[0].two_frame[0].n, 5u);
  EXPECT_NEAR(sums[0].two_frame[0].mean, 4.0, 1e-12);
  // Deviations -3, -2, 0, 1, 4: sum of squares 30, over n - 1 = 4.
  EXPECT_NEAR(sums[0].two_frame[0].sd, std::sqrt(30.0 / 4.0), 1e-12);
  // wY = 0.2 r: 0, 0.2, 0.4, 0.6, 0.8 rad/s.
  EXPECT_NEAR(sums[0].two_frame[3].mean, 0.4, 1e-12);
  EXPECT_NEAR(sums[0].two_frame[3].sd, std::sqrt(0.4 / 4.0), 1e-12);
}

TEST(LineFit, MatchesTheClosedFormOfThreePoints) {
  const std::vector<double> x = {0.0, 1.0, 2.0};
  const std::vector<double> y = {1.0, 2.0, 4.0};
  const LineFit f = fit_line(x, y);
  EXPECT_NEAR(f.slope, 1.5, 1e-15);
  EXPECT_NEAR(f.intercept, 5.0 / 6.0, 1e-15);
  // Residuals 1/6, -1/3, 1/6: RSS = 1/6; se = sqrt(RSS / (n - 2) / Sxx) with Sxx = 2.
  EXPECT_NEAR(f.rms_residual, std::sqrt(1.0 / 18.0), 1e-15);
  EXPECT_NEAR(f.standard_error, std::sqrt(1.0 / 12.0), 1e-15);
  EXPECT_TRUE(std::isnan(fit_line(std::vector<double>{0.0, 1.0}, std::vector<double>{0.0, 1.0}).standard_error));
}

// Noise on every tracked value: the fit's standard error must predict the spread of its error, and
// the two-frame estimate must spread as sqrt(2) sigma / (t1 - t0).
TEST(Tracking, NoisyTracksErrIsPredictedByTheStandardError) {
  constexpr int kTrials = 400;
  constexpr int kFrames = 40;
  constexpr double kDt = 1.0 / 2000.0;
  constexpr double kSigmaPos = 0.05e-3;           // 0.05 mm
  constexpr double kSigmaAngle = 0.5 * kPi / 180;  // 0.5 deg
  std::mt19937_64 rng(20200101);
  std::normal_distribution<double> noise(0.0, 1.0);

  // Exact spreads for equally spaced frames: Sxx = dt^2 n (n^2 - 1) / 12.
  const double sxx = kDt * kDt * kFrames * (kFrames * kFrames - 1.0) / 12.0;
  const double window = kDt * (kFrames - 1);
  std::array<double, 4> fit_sigma{};
  std::array<double, 4> two_sigma{};
  for (std::size_t k = 0; k < 4; ++k) {
    const double s = k == 3 ? kSigmaAngle : kSigmaPos;
    fit_sigma[k] = s / std::sqrt(sxx);
    two_sigma[k] = std::sqrt(2.0) * s / window;
  }

  std::array<std::vector<double>, 4> fit_err;
  std::array<std::vector<double>, 4> two_err;
  std::array<double, 4> se_sum{};
  const TrackOptions opt;
  const Flight& f = kFlights[0];
  for (int trial = 0; trial < kTrials; ++trial) {
    GrainTrack track{std::to_string(trial), 1, {}};
    for (int i = 0; i < kFrames; ++i) {
      TrackFrame fr;
      fr.t = 0.003 + kDt * i;
      fr.position = f.position(fr.t) + kSigmaPos * Vec3(noise(rng), noise(rng), noise(rng));
      fr.angle = f.angle(fr.t) + kSigmaAngle * noise(rng);
      track.frames.push_back(fr);
    }
    const RepeatVelocity r = track_velocity(track, opt, "noise");
    const double t_mid = 0.5 * (r.t0 + r.t1);
    const std::array<double, 4> truth = {f.v0.x(), f.v0.y(), f.v0.z() - kG * t_mid, f.wy};
    for (std::size_t k = 0; k < 4; ++k) {
      fit_err[k].push_back(r.fit[k].slope - truth[k]);
      two_err[k].push_back(r.two_frame[k] - truth[k]);
      se_sum[k] += r.fit[k].standard_error;
    }
  }
  for (std::size_t k = 0; k < 4; ++k) {
    SCOPED_TRACE(fmt::format("quantity {}", k));
    const MeanSd fe = mean_sd(fit_err[k]);
    const MeanSd te = mean_sd(two_err[k]);
    // The fit's reported standard error estimates the true spread (RSS / (n - 2) is unbiased for sigma^2).
    EXPECT_NEAR(se_sum[k] / kTrials / fit_sigma[k], 1.0, 0.05);
    // No single error beyond 4.5 predicted sigma (about 1 in 150 000 per draw; 3200 draws here).
    for (double e : fit_err[k]) EXPECT_LT(std::fabs(e), 4.5 * fit_sigma[k]);
    for (double e : two_err[k]) EXPECT_LT(std::fabs(e), 4.5 * two_sigma[k]);
    // Unbiased and with the predicted spread: mean within 4 standard errors of zero, sd within 20 %.
    EXPECT_LT(std::fabs(fe.mean), 4.0 * fit_sigma[k] / std::sqrt(kTrials));
    EXPECT_LT(std::fabs(te.mean), 4.0 * two_sigma[k] / std::sqrt(kTrials));
    EXPECT_NEAR(fe.sd / fit_sigma[k], 1.0, 0.2);
    EXPECT_NEAR(te.sd / two_sigma[k], 1.0, 0.2);
    // The point of the fit: over 40 frames it is several times tighter than two frames.
    EXPECT_LT(fit_sigma[k], 0.5 * two_sigma[k]);
  }
}

// Each rejected file gives file, line, column and a message saying what to do.
std::string error_of(const std::string& csv, const TrackOptions& opt = {}) {
  try {
    const TrackSet set = parse_tracks(parse_lab_csv(csv, "bad.csv"), opt);
    track_velocities(set, opt);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

const char* kUnits = "# units: length=mm angle=deg time=s\n";

TEST(TrackingInput, OneFrameIsRejected) {
  EXPECT_EQ(error_of(std::string(kUnits) + "repeat,grain,t,x,y,z,angle\n1,1,0,0,0,0,0\n1,2,0,0,0,0,0\n1,2,1,0,0,0,0\n"),
            "bad.csv:3: t: repeat 1 grain 1 has 1 frame(s) after separation; Eq. 37-40 need two");
}

TEST(TrackingInput, NonIncreasingTimeIsRejected) {
  EXPECT_EQ(error_of(std::string(kUnits) + "repeat,grain,t,x,y,z,angle\n1,1,0.002,0,0,0,0\n1,1,0.002,0,0,0,0\n"),
            "bad.csv:4: t: time 0.002 s is not after 0.002 s of the previous frame (line 3) of repeat 1 grain 1: "
            "times must increase");
}

TEST(TrackingInput, UnknownGrainIsRejected) {
  EXPECT_EQ(error_of(std::string(kUnits) + "repeat,grain,t,x,y,z,angle\n1,3,0,0,0,0,0\n"),
            "bad.csv:3: grain: unknown grain id '3' (expected 1 or 2)");
}

TEST(TrackingInput, MissingUnitsAreRejected) {
  EXPECT_EQ(error_of("# units: angle=deg time=s\nrepeat,grain,t,x,y,z,angle\n1,1,0,0,0,0,0\n"),
            "bad.csv:2: x: no length unit: write '# units: length=mm' before the header, name the columns x_mm, "
            "y_mm, z_mm, or pass --length-unit mm|m");
  EXPECT_EQ(error_of("# units: length=mm time=s\nrepeat,grain,t,x,y,z,angle\n1,1,0,0,0,0,0\n"),
            "bad.csv:2: angle: no angle unit: write '# units: angle=deg' before the header, name the column "
            "angle_deg, or pass --angle-unit deg|rad");
  EXPECT_EQ(error_of("# units: length=mm angle=deg\nrepeat,grain,frame,x,y,z,angle\n1,1,0,0,0,0,0\n"),
            "bad.csv:2: frame: frame numbers need a frame rate: write '# units: frame_rate=HZ' before the header or "
            "pass --frame-rate HZ");
  EXPECT_EQ(error_of("# units: length=cm angle=deg time=s\nrepeat,grain,t,x,y,z,angle\n1,1,0,0,0,0,0\n"),
            "bad.csv:1: length: unknown length unit 'cm' (mm or m)");
  TrackOptions flag;
  flag.length_unit = "m";
  EXPECT_EQ(error_of("# units: length=mm angle=deg time=s\nrepeat,grain,t,x,y,z,angle\n1,1,0,0,0,0,0\n", flag),
            "bad.csv:1: --length-unit: length unit 'm' from --length-unit disagrees with 'mm' from the '# units:' line");
}

// One camera sees no Y: a file without a y column gives VY as not measured (NaN, JSON null), never 0,
// and everything else as with a y column.
TEST(Tracking, WithoutAYColumnVYIsNotMeasured) {
  const std::string rows = "1,1,0,0,0,0\n1,1,0.001,0.3,-0.5,1\n1,1,0.002,0.6,-1.0,2\n";
  const TrackSet set = parse_tracks(parse_lab_csv(std::string(kUnits) + "repeat,grain,t,x,z,angle\n" + rows, "one.csv"), {});
  EXPECT_FALSE(set.y_measured);
  const auto v = track_velocities(set, {});
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NEAR(v[0].two_frame[0], 0.3, 1e-12);  // 0.6 mm in 2 ms
  EXPECT_NEAR(v[0].fit[0].slope, 0.3, 1e-12);
  EXPECT_TRUE(std::isnan(v[0].two_frame[1]));
  EXPECT_TRUE(std::isnan(v[0].fit[1].slope));
  const nlohmann::json j = tracking_json(set, v, summarize_velocities(v), {});
  EXPECT_TRUE(j["grain1"]["v"]["mean"][1].is_null());
  EXPECT_TRUE(j["grain1"]["fit"]["v"]["mean"][1].is_null());
  EXPECT_EQ(j["not_measured"], nlohmann::json::array({"vy"}));
  const TrackSet with_y = parse_tracks(parse_lab_csv(std::string(kUnits) + "repeat,grain,t,x,y,z,angle\n1,1,0,0,0,0,0\n"
                                                     "1,1,0.001,0.3,0,-0.5,1\n", "two.csv"), {});
  EXPECT_TRUE(with_y.y_measured);
  EXPECT_FALSE(tracking_json(with_y, track_velocities(with_y, {}), {}, {}).contains("not_measured"));
}

// Before separation a row may leave the pose empty (the grains seen as one); its time still places
// the separation instant, the angle unwraps across it, and after separation a pose is required.
TEST(Tracking, RowsBeforeSeparationMayLeaveThePoseEmpty) {
  const std::string head = std::string(kUnits) + "repeat,grain,t,x,z,angle,phase\n";
  const TrackSet set = parse_tracks(parse_lab_csv(head + "1,1,0,1,1,170,before\n1,1,0.001,,,,contact\n"
                                                  "1,1,0.002,0,0,-170,after\n1,1,0.003,0.2,0,-160,after\n",
                                                  "gap.csv"),
                                    {});
  const auto v = track_velocities(set, {});
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].frames, 2u);
  EXPECT_NEAR(v[0].t_sep, 0.0015, 1e-15);
  // 170 -> -170 degrees is +20 degrees across the empty frame; then +10 degrees in 1 ms.
  EXPECT_NEAR(set.tracks[0].frames[2].angle, 190.0 * kPi / 180.0, 1e-12);
  EXPECT_NEAR(v[0].two_frame[3], 10.0 * kPi / 180.0 / 0.001, 1e-9);
  EXPECT_EQ(error_of(head + "1,1,0,0,0,0,after\n1,1,0.001,,0,0,after\n"), "bad.csv:4: x: empty value");
}

TEST(TrackingInput, MissingColumnsAreRejected) {
  EXPECT_EQ(error_of(std::string(kUnits) + "grain,t,x,y,z,angle\n1,0,0,0,0,0\n"), "bad.csv:2: repeat: missing column");
  EXPECT_EQ(error_of(std::string(kUnits) + "repeat,grain,x,y,z,angle\n1,1,0,0,0,0\n"),
            "bad.csv:2: t: missing column (one of: t, t_s, t_ms, time, time_s, time_ms, frame)");
  EXPECT_EQ(error_of(std::string(kUnits) + "repeat,grain,t,x,x_mm,y,z,angle\n1,1,0,0,0,0,0,0\n"),
            "bad.csv:2: x_mm: second column for the same quantity as 'x'");
}

TEST(TrackingInput, NonFiniteValuesAreRejected) {
  EXPECT_EQ(error_of(std::string(kUnits) + "repeat,grain,t,x,y,z,angle\n1,1,0,0,0,0,0\n1,1,0.001,nan,0,0,0\n"),
            "bad.csv:4: x: 'nan' is not finite");
}

TEST(TrackingInput, FrameChoiceOutsideTheFlightIsRejected) {
  TrackOptions opt;
  opt.last_frame = 5;
  EXPECT_EQ(error_of(std::string(kUnits) + "repeat,grain,t,x,y,z,angle\n1,1,0,0,0,0,0\n1,1,1,0,0,0,0\n", opt),
            "bad.csv: --last-frame: frame 5 does not exist: repeat 1 grain 1 has 2 frames after separation");
}

}  // namespace
}  // namespace cordem::analysis
