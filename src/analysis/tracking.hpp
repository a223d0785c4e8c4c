// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// High-speed-camera tracks to post-collision velocities (Wang et al. 2020, Eq. 37-40), with a
// least-squares fit over all frames as a better estimate; the file format is in docs/laboratory.md.
#pragma once

#include "analysis/lab_data.hpp"
#include "analysis/lab_statistics.hpp"
#include "core/types.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace cordem::analysis {

/// Settings of `cordem track`; unit words given here must agree with any the file declares.
struct TrackOptions {
  std::optional<std::string> length_unit;  // "mm" or "m"
  std::optional<std::string> angle_unit;   // "deg" or "rad"
  std::optional<std::string> time_unit;    // "s" or "ms" (a time column)
  std::optional<double> frame_rate_hz;     // a frame column
  /// Gravity along -Z in m/s^2, removed before the Z fit (0 fits Z with a straight line).
  double gravity_m_s2 = 9.81;
  /// 360 for a directed long axis (tip to crown), 180 when the tracker reports an undirected line.
  double angle_period_deg = 360.0;
  /// +1 when the angle grows with a right-handed rotation about +Y (see docs/laboratory.md), else -1.
  double angle_sign = 1.0;
  /// Frames at or after this time (s) are after separation; unset: all frames (or the phase column).
  std::optional<double> separation_time_s;
  /// The two frames of Eq. 37-40, as indices into the frames after separation; negative counts from the end.
  long first_frame = 0;
  long last_frame = -1;
};

/// Unit words in force for a file, after reconciling header, preamble and options.
struct TrackUnits {
  std::string length;  // "mm" or "m"
  std::string angle;   // "deg" or "rad"
  std::string time;    // "s", "ms" or "frame"
  double frame_rate_hz = 0.0;  // > 0 only when time is "frame"
};

/// One camera frame of one grain, in SI units, angle unwrapped.
struct TrackFrame {
  double t = 0.0;
  /// NaN where not measured: y without a side view; the whole pose in a frame before separation left empty.
  Vec3 position = Vec3::Zero();
  double angle = 0.0;  // rad, front view, unwrapped, signed per TrackOptions::angle_sign
  bool after_separation = true;
  long line = 0;
};

struct GrainTrack {
  std::string repeat;
  int grain = 1;
  std::vector<TrackFrame> frames;  // increasing t
};

struct TrackSet {
  std::string source;
  TrackUnits units;
  std::string time_column = "t";   // as written in the header, for messages
  /// False when the file has no y column (one camera): every Y is NaN and VY is reported as not measured.
  bool y_measured = true;
  std::vector<GrainTrack> tracks;  // in order of first appearance in the file
};

/// Parses tracked points (columns repeat, grain, t|time|frame, x, y, z, angle; optional phase).
/// Throws InputError for missing units or columns, non-increasing times, unknown grain ids, non-finite values.
TrackSet parse_tracks(const LabCsv& csv, const TrackOptions& options);
TrackSet read_tracks(const std::filesystem::path& path, const TrackOptions& options);

/// Straight line y = intercept + slope x by least squares.
struct LineFit {
  double slope = 0.0;
  double intercept = 0.0;
  /// Standard error of the slope from the residuals, sqrt(RSS / (n - 2) / Sxx); NaN for n < 3.
  double standard_error = 0.0;
  /// Root mean square residual, sqrt(RSS / n), in the unit of y.
  double rms_residual = 0.0;
  std::size_t points = 0;
};

/// Requires at least two points with distinct x.
LineFit fit_line(std::span<const double> x, std::span<const double> y);

/// Velocities of one grain in one repeat.
struct RepeatVelocity {
  std::string repeat;
  int grain = 1;
  std::size_t frames = 0;  // frames after separation (all used by the fit)
  double t0 = 0.0;         // the two frames of Eq. 37-40
  double t1 = 0.0;
  /// Separation instant: --separation-time if given, else halfway between the last frame before
  /// separation and the first after it, else the first frame. Every velocity here holds at
  /// (t0 + t1) / 2; only VZ changes in free flight, by -g per second, so `cordem verify` uses
  /// (t0 + t1) / 2 - t_sep to refer VZ to the separation instant.
  double t_sep = 0.0;
  /// Eq. 37-40: (q(t1) - q(t0)) / (t1 - t0), the mean velocity = the velocity at (t0 + t1) / 2;
  /// indexed by LabQuantity (vx, vy, vz in m/s, wy in rad/s).
  std::array<double, kLabQuantityCount> two_frame{};
  /// Least-squares fits over all frames after separation; slopes are velocities at (t0 + t1) / 2.
  /// X, Y and the angle are fitted with a line; Z with a line after adding g (t - t_mid)^2 / 2.
  std::array<LineFit, kLabQuantityCount> fit{};
};

/// Throws InputError (naming source and time_column) for fewer than two frames after separation
/// or frame choices outside them.
RepeatVelocity track_velocity(const GrainTrack& track, const TrackOptions& options, const std::string& source,
                              const std::string& time_column = "t");
std::vector<RepeatVelocity> track_velocities(const TrackSet& tracks, const TrackOptions& options);

/// Mean and sd over repeats, per grain and quantity.
struct GrainVelocitySummary {
  int grain = 1;
  std::array<MeanSd, kLabQuantityCount> two_frame{};
  std::array<MeanSd, kLabQuantityCount> fit{};
};

/// One entry per grain present, grain 1 first.
std::vector<GrainVelocitySummary> summarize_velocities(const std::vector<RepeatVelocity>& velocities);

/// An impact condition as the campaign names it.
struct ImpactCondition {
  double impact_angle_deg = 0.0;
  double impact_velocity_m_s = 0.0;
};

/// velocities.csv: one row per repeat and grain, SI; with a condition its two columns come first,
/// which makes the file an experiment input of `cordem verify`.
std::string velocities_csv(const std::vector<RepeatVelocity>& velocities, const std::optional<ImpactCondition>& condition);
/// velocity_summary.csv: grain,quantity,estimate,mean,sd,n.
std::string velocity_summary_csv(const std::vector<GrainVelocitySummary>& summaries);
/// The JSON of `cordem track --json` (keys grain1, grain2; NaN written as null).
nlohmann::json tracking_json(const TrackSet& tracks, const std::vector<RepeatVelocity>& velocities,
                             const std::vector<GrainVelocitySummary>& summaries, const TrackOptions& options);

}  // namespace cordem::analysis
