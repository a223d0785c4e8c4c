// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// High-speed-camera tracks to post-collision velocities (Wang et al. 2020, Eq. 37-40), with a
// least-squares fit over all frames as a better estimate; the file format is in docs/laboratory.md.
#include "analysis/tracking.hpp"

#include "core/assert.hpp"
#include "core/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

namespace cordem::analysis {

namespace {

constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();

struct ColumnMatch {
  std::size_t index = 0;
  std::string name;  // as written in the header
  std::string unit;  // suffix unit word, empty when the name carries none
};

// Finds the one column named base or base_unit (case-insensitive) for any of the bases; two such
// columns are an error because the file would say the same thing twice, possibly differently.
std::optional<ColumnMatch> match_column(const LabCsv& csv, std::initializer_list<std::string_view> bases,
                                        std::initializer_list<std::string_view> units) {
  std::optional<ColumnMatch> found;
  const auto& header = csv.table.header();
  for (std::size_t i = 0; i < header.size(); ++i) {
    const std::string h = to_lower(header[i]);
    std::optional<std::string> unit;
    for (std::string_view b : bases) {
      if (h == b) unit = "";
      for (std::string_view u : units)
        if (h == fmt::format("{}_{}", b, u)) unit = std::string(u);
    }
    if (!unit) continue;
    if (found)
      throw InputError(csv.path(), csv.header_line, header[i],
                       fmt::format("second column for the same quantity as '{}'", found->name));
    found = ColumnMatch{i, header[i], *unit};
  }
  return found;
}

ColumnMatch require_column(const LabCsv& csv, std::initializer_list<std::string_view> bases,
                           std::initializer_list<std::string_view> units) {
  if (auto m = match_column(csv, bases, units)) return *m;
  std::string names;
  for (std::string_view b : bases) {
    names += names.empty() ? "" : ", ";
    names += b;
    for (std::string_view u : units) names += fmt::format(", {}_{}", b, u);
  }
  throw InputError(csv.path(), csv.header_line, std::string(*bases.begin()),
                   fmt::format("missing column (one of: {})", names));
}

// One declaration of a unit: a column suffix, a preamble key or a command-line flag.
struct UnitSource {
  std::string unit;
  long line = 0;
  std::string key;    // column, preamble key or flag
  std::string where;  // for messages
};

// The units line of the preamble: "units: length=mm angle=deg time=s frame_rate=2000".
struct PreambleUnits {
  std::map<std::string, UnitSource> entries;  // by key: length, angle, time, frame_rate
};

PreambleUnits parse_preamble(const LabCsv& csv) {
  PreambleUnits out;
  for (const auto& [line, text] : csv.preamble) {
    const std::string lower = to_lower(text);
    if (lower.rfind("units:", 0) != 0) continue;
    std::string rest = lower.substr(6);
    std::replace(rest.begin(), rest.end(), ',', ' ');
    std::size_t pos = 0;
    while (pos < rest.size()) {
      const std::size_t start = rest.find_first_not_of(" \t", pos);
      if (start == std::string::npos) break;
      std::size_t end = rest.find_first_of(" \t", start);
      if (end == std::string::npos) end = rest.size();
      const std::string token = rest.substr(start, end - start);
      pos = end;
      const std::size_t eq = token.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == token.size())
        throw InputError(csv.path(), line, token, "units entries are key=value (e.g. length=mm angle=deg time=s)");
      const std::string key = token.substr(0, eq);
      if (key != "length" && key != "angle" && key != "time" && key != "frame_rate")
        throw InputError(csv.path(), line, key, "unknown units key (length, angle, time or frame_rate)");
      if (out.entries.count(key)) throw InputError(csv.path(), line, key, "units key given twice");
      out.entries[key] = UnitSource{token.substr(eq + 1), line, key, "the '# units:' line"};
    }
  }
  return out;
}

// All declarations of one unit must agree; none at all is an error, as guessing mm against m
// would silently scale every velocity by 1000.
std::string resolve_unit(const LabCsv& csv, std::string_view quantity, const std::vector<UnitSource>& sources,
                         std::initializer_list<std::string_view> allowed, const std::string& missing_key,
                         std::string_view how) {
  const UnitSource* first = nullptr;
  for (const UnitSource& s : sources) {
    bool ok = false;
    for (std::string_view a : allowed) ok = ok || s.unit == a;
    if (!ok) {
      std::string list;
      for (std::string_view a : allowed) list += fmt::format("{}{}", list.empty() ? "" : " or ", a);
      throw InputError(csv.path(), s.line, s.key, fmt::format("unknown {} unit '{}' ({})", quantity, s.unit, list));
    }
    if (!first) {
      first = &s;
    } else if (s.unit != first->unit) {
      throw InputError(csv.path(), s.line == 0 ? first->line : s.line, s.key,
                       fmt::format("{} unit '{}' from {} disagrees with '{}' from {}", quantity, s.unit, s.where,
                                   first->unit, first->where));
    }
  }
  if (!first)
    throw InputError(csv.path(), csv.header_line, missing_key,
                     fmt::format("no {} unit: {}", quantity, how));
  return first->unit;
}

double length_factor(const std::string& unit) { return unit == "mm" ? 1e-3 : 1.0; }
double angle_factor(const std::string& unit) { return unit == "deg" ? kPi / 180.0 : 1.0; }
double time_factor(const std::string& unit) { return unit == "ms" ? 1e-3 : 1.0; }

void add_column_unit(std::vector<UnitSource>& sources, const LabCsv& csv, const ColumnMatch& m) {
  if (!m.unit.empty())
    sources.push_back(UnitSource{m.unit, csv.header_line, m.name, fmt::format("column '{}'", m.name)});
}

void add_flag_unit(std::vector<UnitSource>& sources, const std::optional<std::string>& flag, const std::string& name) {
  if (flag) sources.push_back(UnitSource{to_lower(*flag), 0, name, name});
}

}  // namespace

LineFit fit_line(std::span<const double> x, std::span<const double> y) {
  CORDEM_ASSERT(x.size() == y.size() && x.size() >= 2);
  const auto n = static_cast<double>(x.size());
  double mx = 0.0;
  double my = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  // Centred sums: the times are close to each other and far from zero.
  double sxx = 0.0;
  double sxy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  CORDEM_ASSERT(sxx > 0.0);
  LineFit f;
  f.points = x.size();
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  double rss = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double r = y[i] - (f.intercept + f.slope * x[i]);
    rss += r * r;
  }
  f.rms_residual = std::sqrt(rss / n);
  f.standard_error = x.size() > 2 ? std::sqrt(rss / (n - 2.0) / sxx) : std::numeric_limits<double>::quiet_NaN();
  return f;
}

TrackSet parse_tracks(const LabCsv& csv, const TrackOptions& options) {
  const io::CsvTable& table = csv.table;
  const PreambleUnits preamble = parse_preamble(csv);
  auto preamble_source = [&](const std::string& key, std::vector<UnitSource>& sources) {
    if (auto it = preamble.entries.find(key); it != preamble.entries.end()) sources.push_back(it->second);
  };

  const std::size_t repeat_col = csv.require("repeat");
  const std::size_t grain_col = csv.require("grain");
  const ColumnMatch x_col = require_column(csv, {"x"}, {"mm", "m"});
  // Y needs a second camera; without one the file has no y column and VY is not measured (never 0).
  const std::optional<ColumnMatch> y_col = match_column(csv, {"y"}, {"mm", "m"});
  const ColumnMatch z_col = require_column(csv, {"z"}, {"mm", "m"});
  const ColumnMatch angle_col = require_column(csv, {"angle", "alpha"}, {"deg", "rad"});
  const std::optional<ColumnMatch> time_col = match_column(csv, {"t", "time"}, {"s", "ms"});
  const std::optional<ColumnMatch> frame_col = match_column(csv, {"frame"}, {});
  const std::optional<std::size_t> phase_col = csv.find("phase");

  TrackSet out;
  out.source = csv.path();

  // Length: every position column must agree with the file-level declarations and the flag.
  std::vector<UnitSource> length_sources;
  for (const ColumnMatch* m : {&x_col, &z_col}) add_column_unit(length_sources, csv, *m);
  if (y_col) add_column_unit(length_sources, csv, *y_col);
  out.y_measured = y_col.has_value();
  preamble_source("length", length_sources);
  add_flag_unit(length_sources, options.length_unit, "--length-unit");
  out.units.length = resolve_unit(csv, "length", length_sources, {"mm", "m"}, x_col.name,
                                  "write '# units: length=mm' before the header, name the columns x_mm, y_mm, "
                                  "z_mm, or pass --length-unit mm|m");

  std::vector<UnitSource> angle_sources;
  add_column_unit(angle_sources, csv, angle_col);
  preamble_source("angle", angle_sources);
  add_flag_unit(angle_sources, options.angle_unit, "--angle-unit");
  out.units.angle = resolve_unit(csv, "angle", angle_sources, {"deg", "rad"}, angle_col.name,
                                 "write '# units: angle=deg' before the header, name the column angle_deg, "
                                 "or pass --angle-unit deg|rad");

  // Time: a time column (s or ms) or frame numbers with a frame rate.
  std::size_t t_index = 0;
  double t_scale = 1.0;
  if (time_col) {
    std::vector<UnitSource> time_sources;
    add_column_unit(time_sources, csv, *time_col);
    preamble_source("time", time_sources);
    add_flag_unit(time_sources, options.time_unit, "--time-unit");
    out.units.time = resolve_unit(csv, "time", time_sources, {"s", "ms"}, time_col->name,
                                  "write '# units: time=s' before the header, name the column t_s, "
                                  "or pass --time-unit s|ms");
    t_index = time_col->index;
    t_scale = time_factor(out.units.time);
    out.time_column = time_col->name;
  } else if (frame_col) {
    std::optional<double> rate;
    long rate_line = 0;
    if (auto it = preamble.entries.find("frame_rate"); it != preamble.entries.end()) {
      rate_line = it->second.line;
      const std::string& s = it->second.unit;
      std::size_t used = 0;
      double v = 0.0;
      try {
        v = std::stod(s, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != s.size() || !std::isfinite(v) || v <= 0.0)
        throw InputError(csv.path(), rate_line, "frame_rate", fmt::format("'{}' is not a positive frame rate in Hz", s));
      rate = v;
    }
    if (options.frame_rate_hz) {
      if (!std::isfinite(*options.frame_rate_hz) || *options.frame_rate_hz <= 0.0)
        throw InputError(csv.path(), 0, "--frame-rate", "frame rate must be a positive number of frames per second");
      if (rate && *rate != *options.frame_rate_hz)
        throw InputError(csv.path(), rate_line, "frame_rate",
                         fmt::format("frame rate {} Hz of the file disagrees with --frame-rate {}", *rate,
                                     *options.frame_rate_hz));
      rate = options.frame_rate_hz;
    }
    if (!rate)
      throw InputError(csv.path(), csv.header_line, frame_col->name,
                       "frame numbers need a frame rate: write '# units: frame_rate=HZ' before the header "
                       "or pass --frame-rate HZ");
    out.units.time = "frame";
    out.units.frame_rate_hz = *rate;
    t_index = frame_col->index;
    t_scale = 1.0 / *rate;
    out.time_column = frame_col->name;
  } else {
    throw InputError(csv.path(), csv.header_line, "t", "missing column (one of: t, t_s, t_ms, time, time_s, time_ms, frame)");
  }

  if (!(options.angle_period_deg > 0.0))
    throw InputError(csv.path(), 0, "--angle-period", "the angle period must be positive (360 or 180 degrees)");
  if (options.angle_sign != 1.0 && options.angle_sign != -1.0)
    throw InputError(csv.path(), 0, "--angle-sign", "the angle sign must be 1 or -1");

  const double l_scale = length_factor(out.units.length);
  const double a_scale = angle_factor(out.units.angle) * options.angle_sign;
  std::map<std::pair<std::string, int>, std::size_t> index_of;
  for (std::size_t row = 0; row < table.rows(); ++row) {
    const long line = table.line_of(row);
    const std::string& repeat = table.cell(row, repeat_col);
    if (repeat.empty()) throw InputError(csv.path(), line, table.header()[repeat_col], "empty repeat id");
    const int grain = parse_grain_id(csv, row, grain_col);
    TrackFrame f;
    f.line = line;
    f.t = table.number(row, t_index) * t_scale;
    if (phase_col) {
      const std::string phase = to_lower(table.cell(row, *phase_col));
      if (phase != "before" && phase != "contact" && phase != "after")
        throw InputError(csv.path(), line, table.header()[*phase_col],
                         fmt::format("unknown phase '{}' (before, contact or after)", table.cell(row, *phase_col)));
      f.after_separation = phase == "after";
    }
    // A frame before separation may leave the pose empty (the grains merge into one silhouette): its
    // time still places the separation instant, and no velocity uses it.
    auto pose_value = [&](std::size_t col) {
      if (!f.after_separation && io::trim(table.cell(row, col)).empty()) return kNotMeasured;
      return table.number(row, col);
    };
    f.position = Vec3(pose_value(x_col.index), y_col ? pose_value(y_col->index) : kNotMeasured,
                      pose_value(z_col.index)) *
                 l_scale;
    f.angle = pose_value(angle_col.index) * a_scale;
    auto [it, inserted] = index_of.try_emplace({repeat, grain}, out.tracks.size());
    if (inserted) out.tracks.push_back(GrainTrack{repeat, grain, {}});
    GrainTrack& track = out.tracks[it->second];
    if (!track.frames.empty()) {
      const TrackFrame& prev = track.frames.back();
      if (!(f.t > prev.t))
        throw InputError(csv.path(), line, table.header()[t_index],
                         fmt::format("time {} s is not after {} s of the previous frame (line {}) of repeat {} grain {}: "
                                     "times must increase",
                                     f.t, prev.t, prev.line, repeat, grain));
      if (prev.after_separation && !f.after_separation)
        throw InputError(csv.path(), line, table.header()[*phase_col],
                         fmt::format("phase goes back from 'after' (line {}) for repeat {} grain {}: only the "
                                     "flight after the last contact is 'after'",
                                     prev.line, repeat, grain));
    }
    track.frames.push_back(f);
  }
  if (out.tracks.empty()) throw InputError(csv.path(), csv.header_line, "", "no tracked frames");

  // Unwrap: a tracker reports angles in (-180, 180] (or (-90, 90] for an undirected axis), so a grain
  // turning through the end of that range jumps by one period. Between two frames the grain turns by
  // less than half a period (|wY| dt < pi), so the jump that brings the step closest to zero is removed.
  const double period = options.angle_period_deg * kPi / 180.0;
  // Frames without an angle (before separation) are stepped over.
  for (GrainTrack& track : out.tracks) {
    std::optional<double> raw_prev;
    double unwrapped_prev = 0.0;
    for (TrackFrame& f : track.frames) {
      if (!std::isfinite(f.angle)) continue;
      const double raw = f.angle;
      if (raw_prev) {
        double step = raw - *raw_prev;
        step -= period * std::round(step / period);
        f.angle = unwrapped_prev + step;
      }
      raw_prev = raw;
      unwrapped_prev = f.angle;
    }
  }
  return out;
}

TrackSet read_tracks(const std::filesystem::path& path, const TrackOptions& options) {
  return parse_tracks(read_lab_csv(path), options);
}

RepeatVelocity track_velocity(const GrainTrack& track, const TrackOptions& options, const std::string& source,
                              const std::string& time_column) {
  std::vector<const TrackFrame*> after;
  const TrackFrame* last_before = nullptr;
  for (const TrackFrame& f : track.frames) {
    if (f.after_separation && (!options.separation_time_s || f.t >= *options.separation_time_s))
      after.push_back(&f);
    else if (after.empty())
      last_before = &f;
  }
  if (after.size() < 2)
    throw InputError(source, after.empty() ? track.frames.front().line : after.front()->line, time_column,
                     fmt::format("repeat {} grain {} has {} frame(s) after separation; Eq. 37-40 need two",
                                 track.repeat, track.grain, after.size()));
  const auto n = static_cast<long>(after.size());
  const long i0 = options.first_frame < 0 ? n + options.first_frame : options.first_frame;
  const long i1 = options.last_frame < 0 ? n + options.last_frame : options.last_frame;
  if (i0 < 0 || i0 >= n)
    throw InputError(source, 0, "--first-frame",
                     fmt::format("frame {} does not exist: repeat {} grain {} has {} frames after separation",
                                 options.first_frame, track.repeat, track.grain, n));
  if (i1 < 0 || i1 >= n)
    throw InputError(source, 0, "--last-frame",
                     fmt::format("frame {} does not exist: repeat {} grain {} has {} frames after separation",
                                 options.last_frame, track.repeat, track.grain, n));
  if (i1 <= i0)
    throw InputError(source, 0, "--last-frame",
                     fmt::format("the last frame ({}) must come after the first ({}) for repeat {} grain {}", i1, i0,
                                 track.repeat, track.grain));

  RepeatVelocity r;
  r.repeat = track.repeat;
  r.grain = track.grain;
  r.frames = after.size();
  const TrackFrame& f0 = *after[static_cast<std::size_t>(i0)];
  const TrackFrame& f1 = *after[static_cast<std::size_t>(i1)];
  r.t0 = f0.t;
  r.t1 = f1.t;
  // The camera sees separation only to within a frame: the midpoint of the frames either side is
  // the unbiased guess when nothing better is given.
  if (options.separation_time_s)
    r.t_sep = *options.separation_time_s;
  else if (last_before)
    r.t_sep = 0.5 * (last_before->t + after.front()->t);
  else
    r.t_sep = after.front()->t;
  const double dt = f1.t - f0.t;
  // Eq. 37-38 (and likewise Y, Z): mean velocity over [t0, t1]; Eq. 39-40 for the angle.
  for (int k = 0; k < 3; ++k) r.two_frame[static_cast<std::size_t>(k)] = (f1.position[k] - f0.position[k]) / dt;
  r.two_frame[static_cast<std::size_t>(LabQuantity::wy)] = (f1.angle - f0.angle) / dt;

  // Fits in s = t - t_mid, so each slope is the velocity at the Eq. 37 reference time t_mid. Z carries
  // gravity: z + g s^2 / 2 = z_mid + vz(t_mid) s is a line. For X, Y and the angle of a free flight the
  // velocity is constant and t_mid only centres the fit.
  const double t_mid = 0.5 * (f0.t + f1.t);
  std::vector<double> s(after.size());
  std::array<std::vector<double>, kLabQuantityCount> y;
  for (auto& v : y) v.resize(after.size());
  for (std::size_t i = 0; i < after.size(); ++i) {
    s[i] = after[i]->t - t_mid;
    y[0][i] = after[i]->position.x();
    y[1][i] = after[i]->position.y();
    y[2][i] = after[i]->position.z() + 0.5 * options.gravity_m_s2 * s[i] * s[i];
    y[3][i] = after[i]->angle;
  }
  for (std::size_t k = 0; k < kLabQuantityCount; ++k) r.fit[k] = fit_line(s, y[k]);
  return r;
}

std::vector<RepeatVelocity> track_velocities(const TrackSet& tracks, const TrackOptions& options) {
  std::vector<RepeatVelocity> out;
  out.reserve(tracks.tracks.size());
  for (const GrainTrack& t : tracks.tracks)
    out.push_back(track_velocity(t, options, tracks.source, tracks.time_column));
  return out;
}

std::vector<GrainVelocitySummary> summarize_velocities(const std::vector<RepeatVelocity>& velocities) {
  std::vector<GrainVelocitySummary> out;
  for (int grain = 1; grain <= 2; ++grain) {
    std::array<std::vector<double>, kLabQuantityCount> two;
    std::array<std::vector<double>, kLabQuantityCount> fit;
    for (const RepeatVelocity& v : velocities) {
      if (v.grain != grain) continue;
      for (std::size_t k = 0; k < kLabQuantityCount; ++k) {
        two[k].push_back(v.two_frame[k]);
        fit[k].push_back(v.fit[k].slope);
      }
    }
    if (two[0].empty()) continue;
    GrainVelocitySummary g;
    g.grain = grain;
    for (std::size_t k = 0; k < kLabQuantityCount; ++k) {
      g.two_frame[k] = mean_sd(two[k]);
      g.fit[k] = mean_sd(fit[k]);
    }
    out.push_back(g);
  }
  return out;
}

namespace {

// Undefined values (a standard error from two frames, an sd from one repeat) are empty cells.
std::string cell(double v) { return std::isfinite(v) ? io::format_double(v) : std::string(); }

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json vec_json(double a, double b, double c) {
  return nlohmann::json::array({number_or_null(a), number_or_null(b), number_or_null(c)});
}

nlohmann::json mean_sd_json(const std::array<MeanSd, kLabQuantityCount>& q, bool vector_part) {
  if (vector_part)
    return {{"mean", vec_json(q[0].mean, q[1].mean, q[2].mean)}, {"sd", vec_json(q[0].sd, q[1].sd, q[2].sd)}};
  return {{"mean", number_or_null(q[3].mean)}, {"sd", number_or_null(q[3].sd)}};
}

}  // namespace

std::string velocities_csv(const std::vector<RepeatVelocity>& velocities, const std::optional<ImpactCondition>& condition) {
  std::vector<std::string> header;
  if (condition) header = {"impact_angle_deg", "impact_velocity_m_s"};
  for (const char* h : {"repeat", "grain", "frames", "t0", "t1", "t_sep", "t_ref_after_separation", "vx", "vy", "vz", "wy", "fit_vx", "fit_vy", "fit_vz",
                        "fit_wy", "se_vx", "se_vy", "se_vz", "se_wy", "rms_x", "rms_y", "rms_z", "rms_angle"})
    header.emplace_back(h);
  std::string out = io::csv_line(header);
  for (const RepeatVelocity& v : velocities) {
    std::vector<std::string> f;
    if (condition) {
      f.push_back(io::format_double(condition->impact_angle_deg));
      f.push_back(io::format_double(condition->impact_velocity_m_s));
    }
    f.push_back(v.repeat);
    f.push_back(std::to_string(v.grain));
    f.push_back(std::to_string(v.frames));
    f.push_back(cell(v.t0));
    f.push_back(cell(v.t1));
    f.push_back(cell(v.t_sep));
    f.push_back(cell(0.5 * (v.t0 + v.t1) - v.t_sep));
    for (double q : v.two_frame) f.push_back(cell(q));
    for (const LineFit& l : v.fit) f.push_back(cell(l.slope));
    for (const LineFit& l : v.fit) f.push_back(cell(l.standard_error));
    for (const LineFit& l : v.fit) f.push_back(cell(l.rms_residual));
    out += io::csv_line(f);
  }
  return out;
}

std::string velocity_summary_csv(const std::vector<GrainVelocitySummary>& summaries) {
  std::string out = io::csv_line({"grain", "quantity", "estimate", "mean", "sd", "n"});
  for (const GrainVelocitySummary& g : summaries) {
    for (std::size_t k = 0; k < kLabQuantityCount; ++k) {
      for (const auto& [name, ms] : {std::pair{"two_frame", g.two_frame[k]}, std::pair{"fit", g.fit[k]}})
        out += io::csv_line({std::to_string(g.grain), std::string(kLabQuantityColumns[k]), name, cell(ms.mean),
                             cell(ms.sd), std::to_string(ms.n)});
    }
  }
  return out;
}

nlohmann::json tracking_json(const TrackSet& tracks, const std::vector<RepeatVelocity>& velocities,
                             const std::vector<GrainVelocitySummary>& summaries, const TrackOptions& options) {
  nlohmann::json j;
  j["source"] = tracks.source;
  j["input_units"] = {{"length", tracks.units.length}, {"angle", tracks.units.angle}, {"time", tracks.units.time}};
  if (tracks.units.time == "frame") j["input_units"]["frame_rate_hz"] = tracks.units.frame_rate_hz;
  j["gravity_m_s2"] = options.gravity_m_s2;
  j["units"] = {{"v", "m/s"}, {"wy", "rad/s"}, {"t", "s"}, {"rms_position", "m"}, {"rms_angle", "rad"}};
  // One camera sees no Y: VY is null, said here so a reader does not take null for a failed fit.
  if (!tracks.y_measured) j["not_measured"] = nlohmann::json::array({"vy"});
  for (const GrainVelocitySummary& g : summaries) {
    nlohmann::json gj;
    gj["repeats"] = g.two_frame[0].n;
    gj["v"] = mean_sd_json(g.two_frame, true);
    gj["wy"] = mean_sd_json(g.two_frame, false);
    gj["fit"] = {{"v", mean_sd_json(g.fit, true)}, {"wy", mean_sd_json(g.fit, false)}};
    nlohmann::json per = nlohmann::json::array();
    for (const RepeatVelocity& v : velocities) {
      if (v.grain != g.grain) continue;
      per.push_back({{"repeat", v.repeat},
                     {"frames", v.frames},
                     {"t0", v.t0},
                     {"t1", v.t1},
                     {"t_sep", v.t_sep},
                     {"v", vec_json(v.two_frame[0], v.two_frame[1], v.two_frame[2])},
                     {"wy", number_or_null(v.two_frame[3])},
                     {"fit",
                      {{"v", vec_json(v.fit[0].slope, v.fit[1].slope, v.fit[2].slope)},
                       {"wy", number_or_null(v.fit[3].slope)},
                       {"se_v", vec_json(v.fit[0].standard_error, v.fit[1].standard_error, v.fit[2].standard_error)},
                       {"se_wy", number_or_null(v.fit[3].standard_error)},
                       {"rms_position", vec_json(v.fit[0].rms_residual, v.fit[1].rms_residual, v.fit[2].rms_residual)},
                       {"rms_angle", number_or_null(v.fit[3].rms_residual)}}}});
    }
    gj["per_repeat"] = std::move(per);
    j[fmt::format("grain{}", g.grain)] = std::move(gj);
  }
  return j;
}

}  // namespace cordem::analysis
