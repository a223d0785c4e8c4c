// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// `cordem track`: high-speed-camera tracks, or the image sequences themselves, to post-collision
// velocities (docs/laboratory.md).
#include "analysis/tracking.hpp"
#include "cli/command_registry.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "vision/grain_tracker.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>

namespace cordem::cli {
namespace {

struct TrackArgs {
  std::string tracks;
  std::string out;
  bool json = false;
  std::string length_unit;
  std::string angle_unit;
  std::string time_unit;
  double frame_rate = 0.0;
  double separation_time = 0.0;
  std::optional<double> impact_angle_deg;
  std::optional<double> impact_velocity;
  analysis::TrackOptions options;
  // Image sequences (--frames): one camera view each.
  std::vector<std::string> frames;
  std::vector<std::string> side_frames;
  double mm_per_px = 0.0;
  std::string origin_px;
  std::string roi;
  bool flip_x = false;
  double side_mm_per_px = 0.0;
  std::string side_origin_px;
  std::string side_roi;
  bool side_flip_x = false;
  double threshold = 0.0;
  vision::TrackerOptions tracker;
};

// "X,Y" or "X,Y,W,H": comma-separated numbers of a flag.
std::vector<double> parse_numbers(const std::string& text, std::size_t count, const std::string& flag,
                                  const char* form) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(v))
      throw InputError("", 0, flag, fmt::format("'{}' is not {} (comma-separated numbers)", text, form));
    out.push_back(v);
  }
  if (out.size() != count) throw InputError("", 0, flag, fmt::format("'{}' is not {}", text, form));
  return out;
}

vision::CameraView camera_view(double mm_per_px, const std::string& origin, const std::string& roi, bool flip,
                               const std::string& prefix) {
  vision::CameraView v;
  v.mm_per_px = mm_per_px;
  v.flip_x = flip;
  if (!origin.empty()) {
    const auto o = parse_numbers(origin, 2, prefix + "origin-px", "X,Y in pixels");
    v.origin_px = std::array<double, 2>{o[0], o[1]};
  }
  if (!roi.empty()) {
    const auto r = parse_numbers(roi, 4, prefix + "roi", "X,Y,WIDTH,HEIGHT in whole pixels");
    for (double x : r)
      if (x != std::round(x) || std::fabs(x) > 1e7)
        throw InputError("", 0, prefix + "roi", fmt::format("'{}' is not X,Y,WIDTH,HEIGHT in whole pixels", roi));
    v.roi = vision::PixelRoi{static_cast<int>(r[0]), static_cast<int>(r[1]), static_cast<int>(r[2]),
                             static_cast<int>(r[3])};
  }
  return v;
}

std::string text_summary(const analysis::TrackSet& tracks, const std::vector<analysis::RepeatVelocity>& velocities,
                         const std::vector<analysis::GrainVelocitySummary>& summaries) {
  std::string out = fmt::format("{}: {} tracks (input units: length {}, angle {}, time {})\n", tracks.source,
                                tracks.tracks.size(), tracks.units.length, tracks.units.angle, tracks.units.time);
  auto num = [](double v) { return std::isfinite(v) ? fmt::format("{:.5g}", v) : std::string("-"); };
  for (const auto& g : summaries) {
    std::size_t n = 0;
    for (const auto& v : velocities) n += v.grain == g.grain ? 1 : 0;
    out += fmt::format("grain {} ({} repeats)\n", g.grain, n);
    for (std::size_t k = 0; k < analysis::kLabQuantityCount; ++k) {
      if (k == static_cast<std::size_t>(analysis::LabQuantity::vy) && !tracks.y_measured) {
        out += fmt::format("  {:<3} [{}]  not measured (no y: one camera)\n", analysis::kLabQuantityNames[k],
                           analysis::kLabQuantityUnits[k]);
        continue;
      }
      out += fmt::format("  {:<3} [{}]  Eq. 37-40: {} +- {}   fit: {} +- {}\n", analysis::kLabQuantityNames[k],
                         analysis::kLabQuantityUnits[k], num(g.two_frame[k].mean), num(g.two_frame[k].sd),
                         num(g.fit[k].mean), num(g.fit[k].sd));
    }
  }
  return out;
}

// Flags of one mode given to the other would be silently ignored: refuse them instead.
void check_mode_flags(const TrackArgs& a, const CLI::App& cmd) {
  const bool images = !a.frames.empty();
  if (images == !a.tracks.empty())
    throw InputError("", 0, images ? "--frames" : "tracks",
                     images ? "give either a tracks file or --frames, not both"
                            : "give a tracks file (TRACKS.csv) or image sequences (--frames DIR ...)");
  const char* tracks_only[] = {"--length-unit", "--angle-unit", "--time-unit", "--angle-period", "--angle-sign"};
  const char* images_only[] = {"--side-frames", "--mm-per-px", "--origin-px", "--roi", "--flip-x", "--side-mm-per-px",
                               "--side-origin-px", "--side-roi", "--side-flip-x", "--background", "--threshold",
                               "--min-area-mm2", "--grain-length-mm", "--edge-px", "--min-frames", "--overlay-every"};
  if (images) {
    for (const char* f : tracks_only)
      if (cmd.count(f)) throw InputError("", 0, f, "applies to a tracks file, not to --frames (whose units cordem sets)");
    if (!cmd.count("--mm-per-px")) throw InputError("", 0, "--mm-per-px", "--frames needs the scale of the front view");
    if (!cmd.count("--frame-rate")) throw InputError("", 0, "--frame-rate", "--frames needs the camera's frame rate");
    if (!a.side_frames.empty() && !cmd.count("--side-mm-per-px"))
      throw InputError("", 0, "--side-mm-per-px", "--side-frames needs the side view's own scale");
  } else {
    for (const char* f : images_only)
      if (cmd.count(f)) throw InputError("", 0, f, "applies to image sequences (--frames), not to a tracks file");
  }
}

void run_track(TrackArgs& a, const CLI::App& cmd) {
  check_mode_flags(a, cmd);
  analysis::TrackOptions opt = a.options;
  if (cmd.count("--length-unit")) opt.length_unit = a.length_unit;
  if (cmd.count("--angle-unit")) opt.angle_unit = a.angle_unit;
  if (cmd.count("--time-unit")) opt.time_unit = a.time_unit;
  if (cmd.count("--frame-rate")) opt.frame_rate_hz = a.frame_rate;
  if (cmd.count("--separation-time")) opt.separation_time_s = a.separation_time;
  if (a.impact_angle_deg.has_value() != a.impact_velocity.has_value())
    throw InputError("", 0, a.impact_angle_deg ? "--impact-velocity" : "--impact-angle-deg",
                     "give the impact angle and the impact velocity together");

  // Image mode: the tracker writes the tracks file this command reads, and everything after that is
  // the tracks-file path (same velocities, same JSON, plus what the tracker saw).
  std::optional<analysis::TrackSet> from_images;
  nlohmann::json images;
  std::string timing;
  if (!a.frames.empty()) {
    const auto start = std::chrono::steady_clock::now();
    vision::TrackerOptions topt = a.tracker;
    topt.frame_rate_hz = a.frame_rate;
    if (cmd.count("--threshold")) topt.segment.threshold = a.threshold;
    const vision::CameraView front = camera_view(a.mm_per_px, a.origin_px, a.roi, a.flip_x, "--");
    std::optional<vision::CameraView> side;
    if (!a.side_frames.empty())
      side = camera_view(a.side_mm_per_px, a.side_origin_px, a.side_roi, a.side_flip_x, "--side-");
    std::vector<std::filesystem::path> dirs(a.frames.begin(), a.frames.end());
    std::vector<std::filesystem::path> side_dirs(a.side_frames.begin(), a.side_frames.end());
    const auto sequences = vision::find_repeats(dirs, side_dirs);
    const std::filesystem::path out_dir(a.out);
    std::vector<vision::RepeatResult> results;
    std::size_t frame_count = 0;
    for (const auto& seq : sequences) {
      results.push_back(vision::track_repeat(seq, front, side, topt, a.out.empty() ? "" : out_dir / "overlays"));
      frame_count += seq.frames.size();
    }
    const std::string text = vision::tracks_csv(results, front, side, topt);
    std::filesystem::path source = "tracks.csv";
    if (!a.out.empty()) {
      std::filesystem::create_directories(out_dir);
      source = out_dir / "tracks.csv";
      write_file_atomic(source, text);
      write_file_atomic(out_dir / "frames.csv", vision::frames_csv(results, topt));
    }
    from_images = analysis::parse_tracks(analysis::parse_lab_csv(text, source.string()), opt);
    images = vision::images_json(results, topt);
    for (const auto& r : results)
      for (const auto& note : r.notes) std::fprintf(stderr, "note: %s\n", note.c_str());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    timing = fmt::format("tracked {} frames in {} repeat(s) in {:.3f} s\n", frame_count, results.size(), seconds);
  }

  const analysis::TrackSet tracks = from_images ? std::move(*from_images) : analysis::read_tracks(a.tracks, opt);
  const auto velocities = analysis::track_velocities(tracks, opt);
  const auto summaries = analysis::summarize_velocities(velocities);

  if (!a.out.empty()) {
    const std::filesystem::path dir(a.out);
    std::filesystem::create_directories(dir);
    std::optional<analysis::ImpactCondition> condition;
    if (a.impact_angle_deg) condition = analysis::ImpactCondition{*a.impact_angle_deg, *a.impact_velocity};
    write_file_atomic(dir / "velocities.csv", analysis::velocities_csv(velocities, condition));
    write_file_atomic(dir / "velocity_summary.csv", analysis::velocity_summary_csv(summaries));
  }
  if (a.json) {
    nlohmann::json j = analysis::tracking_json(tracks, velocities, summaries, opt);
    if (!images.is_null()) j["images"] = std::move(images);
    std::fputs((j.dump(2) + "\n").c_str(), stdout);
  } else {
    std::fputs((timing + text_summary(tracks, velocities, summaries)).c_str(), stdout);
  }
}

const RegisterCommand kRegister([](CLI::App& app) {
  auto args = std::make_shared<TrackArgs>();
  CLI::App* cmd = app.add_subcommand("track", "Tracked camera positions and angles to post-collision velocities (Eq. 37-40)");
  cmd->add_option("tracks", args->tracks, "CSV: repeat, grain, t|frame, x, [y,] z, angle (docs/laboratory.md)");
  cmd->add_option("--out", args->out, "Folder for velocities.csv and velocity_summary.csv");
  cmd->add_flag("--json", args->json, "Print per-grain mean and sd (m/s, rad/s) and the fits as JSON");
  cmd->add_option("--length-unit", args->length_unit, "Unit of x, y, z when the file does not say")
      ->check(CLI::IsMember({"mm", "m"}));
  cmd->add_option("--angle-unit", args->angle_unit, "Unit of the angle when the file does not say")
      ->check(CLI::IsMember({"deg", "rad"}));
  cmd->add_option("--time-unit", args->time_unit, "Unit of the time column when the file does not say")
      ->check(CLI::IsMember({"s", "ms"}));
  cmd->add_option("--frame-rate", args->frame_rate, "Frames per second, for a frame column")->check(CLI::PositiveNumber);
  cmd->add_option("--separation-time", args->separation_time,
                  "Frames at or after this time (s) are after separation (default: all, or the phase column)");
  cmd->add_option("--first-frame", args->options.first_frame,
                  "First frame of Eq. 37-40, index into the frames after separation (negative: from the end)")
      ->capture_default_str();
  cmd->add_option("--last-frame", args->options.last_frame, "Last frame of Eq. 37-40 (default -1: the last)")
      ->capture_default_str();
  cmd->add_option("--gravity", args->options.gravity_m_s2, "Gravity along -Z (m/s^2) removed before the Z fit")
      ->capture_default_str();
  cmd->add_option("--angle-period", args->options.angle_period_deg,
                  "360 for a directed long axis, 180 for an undirected one (unwrapping)")
      ->check(CLI::IsMember({360.0, 180.0}))
      ->capture_default_str();
  cmd->add_option("--angle-sign", args->options.angle_sign,
                  "-1 when the angle grows with a negative rotation about +Y (camera on the -Y side)")
      ->check(CLI::IsMember({1.0, -1.0}))
      ->capture_default_str();
  cmd->add_option("--frames", args->frames,
                  "Front-view image folders, one per repeat (or a parent of such folders); instead of TRACKS.csv")
      ->expected(1, -1);
  cmd->add_option("--side-frames", args->side_frames, "Side-view folders (gives Y), one per --frames repeat")
      ->expected(1, -1);
  cmd->add_option("--mm-per-px", args->mm_per_px, "Scale of the front view (mm per pixel)");
  cmd->add_option("--origin-px", args->origin_px, "X,Y: pixel of the world origin (default: bottom-left pixel)");
  cmd->add_option("--roi", args->roi, "X,Y,WIDTH,HEIGHT: search only this part of the front frames (pixels)");
  cmd->add_flag("--flip-x", args->flip_x, "World X grows to the left in the front view (camera on the +Y side)");
  cmd->add_option("--side-mm-per-px", args->side_mm_per_px, "Scale of the side view (mm per pixel)");
  cmd->add_option("--side-origin-px", args->side_origin_px, "X,Y: pixel of the origin in the side view");
  cmd->add_option("--side-roi", args->side_roi, "X,Y,WIDTH,HEIGHT: search only this part of the side frames");
  cmd->add_flag("--side-flip-x", args->side_flip_x, "World Y grows to the left in the side view");
  cmd->add_option("--background", args->tracker.segment.background,
                  "local (per frame), median (per pixel over the sequence) or an image of the empty field")
      ->capture_default_str();
  cmd->add_option("--threshold", args->threshold, "Opacity (0-1) above which a pixel is grain (default: Otsu per frame)");
  cmd->add_option("--min-area-mm2", args->tracker.segment.min_area_mm2, "Smaller blobs are dust or noise")
      ->capture_default_str();
  cmd->add_option("--grain-length-mm", args->tracker.segment.grain_length_mm,
                  "Longest grain dimension expected (sets the local background window)")
      ->capture_default_str();
  cmd->add_option("--edge-px", args->tracker.segment.edge_px, "Silhouettes closer than this touch (pixels)")
      ->capture_default_str();
  cmd->add_option("--min-frames", args->tracker.min_frames, "Frames after separation each grain needs")
      ->capture_default_str();
  cmd->add_option("--overlay-every", args->tracker.overlay_every,
                  "With --out: an overlay PNG (outline, centroid, axis) every N frames, 0 for none")
      ->capture_default_str();
  cmd->add_option("--impact-angle-deg", args->impact_angle_deg, "Condition written into velocities.csv (with --out)");
  cmd->add_option("--impact-velocity", args->impact_velocity, "Condition written into velocities.csv (m/s)");
  cmd->callback([args, cmd] { run_track(*args, *cmd); });
});

}  // namespace
}  // namespace cordem::cli
