// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// High-speed image sequences of the two-grain collision to the tracks file of `cordem track`
// (docs/laboratory.md): silhouettes against a back light, moments, identity and contact by continuity.
// The only module that sees OpenCV; its interface holds no OpenCV type.
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace cordem::vision {

/// A rectangle of the frame in pixels (x to the right, y down, from the top-left pixel).
struct PixelRoi {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
};

/// One camera: its scale and where its world origin is. The front camera sees X to the right and Z up
/// (it stands on the -Y side); the side camera sees Y to the right and Z up (it stands on the +X side).
/// flip_x mirrors the horizontal axis for a camera on the other side.
struct CameraView {
  double mm_per_px = 0.0;
  /// World origin in pixel coordinates (pixel centres are integers); default: the bottom-left pixel.
  std::optional<std::array<double, 2>> origin_px;
  std::optional<PixelRoi> roi;  ///< only this part of the frame is searched; default: the whole frame
  bool flip_x = false;
};

/// How the silhouettes are found.
struct SegmentOptions {
  /// "local" (per frame: the frame closed with a window wider than two grains, i.e. the grains removed),
  /// "median" (per pixel over the sequence) or the path of an image of the empty field.
  std::string background = "local";
  /// Opacity 1 - I / background above which a pixel belongs to a grain; unset: Otsu's threshold per frame.
  std::optional<double> threshold;
  /// Longest grain dimension expected (mm): sets the local background's window (two grains side by side).
  double grain_length_mm = 15.0;
  /// Connected components smaller than this (mm^2) are specks of dust or noise, not grains.
  double min_area_mm2 = 2.0;
  /// Silhouettes closer than this (px) touch: blur joins their edges, so their moments mix. Also the
  /// width of the ring around each silhouette that its moments include (the blurred edge).
  int edge_px = 4;
};

struct TrackerOptions {
  double frame_rate_hz = 0.0;
  SegmentOptions segment;
  /// Each grain needs this many frames after separation, or the repeat is rejected.
  std::size_t min_frames = 5;
  /// An overlay PNG every this many frames (0: none); written only when an overlay folder is given.
  int overlay_every = 10;
};

/// One repeat: its id and its frames, front view and, optionally, side view (same count, same clock).
struct RepeatSequence {
  std::string repeat;
  std::filesystem::path dir;
  std::vector<std::filesystem::path> frames;
  std::optional<std::filesystem::path> side_dir;
  std::vector<std::filesystem::path> side_frames;
};

/// Image files in dir (png, tif, tiff, bmp, jpg, jpeg; any case), in natural order ("f2" before "f10");
/// throws InputError naming dir if it is not a folder or holds no image.
std::vector<std::filesystem::path> list_frames(const std::filesystem::path& dir);
/// "a2" < "a10": runs of digits compare as numbers.
bool natural_less(const std::string& a, const std::string& b);

/// One repeat per folder that holds images; a folder holding none but subfolders that do is a parent of
/// repeats (in natural order). Repeat ids are the folder names and must differ. side_dirs, if not empty,
/// is paired with the front repeats in the same order and must give as many.
std::vector<RepeatSequence> find_repeats(const std::vector<std::filesystem::path>& dirs,
                                         const std::vector<std::filesystem::path>& side_dirs);

/// What a frame shows.
enum class FrameStatus {
  apart,      ///< two silhouettes, farther apart than edge_px
  touching,   ///< two silhouettes closer than edge_px: left out
  merged,     ///< one silhouette larger than a grain: the grains touch or overlap in the view; left out
  one_grain,  ///< one grain's silhouette; the other is not in the field
  no_grain,   ///< nothing found
};
const char* status_name(FrameStatus s);

/// One grain in one frame, world frame of the front view (mm, deg; angle right-handed about +Y).
struct GrainSample {
  bool found = false;
  bool at_edge = false;  ///< the silhouette reaches the edge of the field: partly outside, not used
  double x_mm = 0.0;
  double z_mm = 0.0;
  double angle_deg = 0.0;  ///< long axis, 180-degree ambiguity resolved by continuity (unwrapped)
  double area_mm2 = 0.0;
  double u_px = 0.0;  ///< centroid in the frame (pixels), for overlays and messages
  double v_px = 0.0;
  bool y_found = false;  ///< side view
  double y_mm = 0.0;
};

struct FrameResult {
  std::filesystem::path image;
  FrameStatus status = FrameStatus::no_grain;
  std::size_t blobs = 0;
  double threshold = 0.0;  ///< opacity threshold used
  std::string phase;       ///< before, contact or after
  std::array<GrainSample, 2> grain;
  FrameStatus side_status = FrameStatus::no_grain;  ///< when there is a side view
};

/// A frame left out of one grain's track after separation, and why.
struct Exclusion {
  std::size_t frame = 0;
  int grain = 1;
  std::string reason;
};

struct RepeatResult {
  std::string repeat;
  std::filesystem::path dir;
  std::optional<std::filesystem::path> side_dir;
  int width = 0;
  int height = 0;
  std::vector<FrameResult> frames;
  std::array<double, 2> grain_area_mm2{};  ///< median silhouette area of each grain where apart
  std::optional<std::size_t> first_contact;  ///< frames where the grains touch or overlap
  std::optional<std::size_t> last_contact;
  std::array<std::vector<std::size_t>, 2> used;  ///< frames after separation in each grain's track
  std::vector<Exclusion> excluded;
  std::vector<std::string> notes;  ///< what a user should know (a grain leaving the field, ...)
};

/// Tracks one repeat. Throws InputError naming the frame file for an unreadable frame, a frame of another
/// size, more than two blobs, no frame with two grains, too few frames after separation (the frames
/// used are said). Overlays go to overlay_dir/REPEAT/ when overlay_dir is not empty.
RepeatResult track_repeat(const RepeatSequence& sequence, const CameraView& front, const std::optional<CameraView>& side,
                          const TrackerOptions& options, const std::filesystem::path& overlay_dir);

/// The tracks file of `cordem track TRACKS.csv` (units declared; phase column; y only with a side view;
/// frames before separation without a measurement have an empty pose).
std::string tracks_csv(const std::vector<RepeatResult>& repeats, const CameraView& front,
                       const std::optional<CameraView>& side, const TrackerOptions& options);
/// frames.csv: repeat,frame,image,t_s,status,blobs,threshold,phase, then per grain found,at_edge,x,z,angle,area.
std::string frames_csv(const std::vector<RepeatResult>& repeats, const TrackerOptions& options);
/// Per repeat: folders, frame counts, contact frames, used and left-out frames, notes.
nlohmann::json images_json(const std::vector<RepeatResult>& repeats, const TrackerOptions& options);

}  // namespace cordem::vision
