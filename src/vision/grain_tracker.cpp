// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// High-speed image sequences to tracks (docs/laboratory.md, "From images"). A back-lit grain is a
// silhouette: the frame divided by the background is the transmittance, and 1 - transmittance (the
// opacity) weights each pixel's moments. Optical blur then moves no centroid and turns no axis (a
// symmetric kernel adds its variance to both second moments), and edge pixels count by how much of
// them the grain covers, which is what makes the centroid sub-pixel.
#include "vision/grain_tracker.hpp"

#include "core/error.hpp"
#include "io/csv.hpp"

#include <fmt/format.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>

namespace cordem::vision {

namespace fs = std::filesystem;

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

bool is_image_file(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".png" || ext == ".tif" || ext == ".tiff" || ext == ".bmp" || ext == ".jpg" || ext == ".jpeg";
}

bool holds_images(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file() && is_image_file(e.path())) return true;
  return false;
}

// The frame in [0, 1] floats whatever its depth, so 8-bit and 16-bit (also 12-bit in 16) sequences
// go through one path; only ratios of intensities are used later.
void read_frame(const fs::path& file, cv::Mat& out) {
  cv::Mat raw;
  try {
    raw = cv::imread(file.string(), cv::IMREAD_GRAYSCALE | cv::IMREAD_ANYDEPTH);
  } catch (const cv::Exception& e) {
    throw InputError(file.string(), 0, "", fmt::format("cannot read the image: {}", e.what()));
  }
  if (raw.empty())
    throw InputError(file.string(), 0, "", "cannot read the image (not a readable PNG, TIFF, BMP or JPEG file)");
  double scale = 0.0;
  if (raw.depth() == CV_8U)
    scale = 1.0 / 255.0;
  else if (raw.depth() == CV_16U)
    scale = 1.0 / 65535.0;
  else
    throw InputError(file.string(), 0, "", "pixels must be 8 or 16 bit integers");
  raw.convertTo(out, CV_32F, scale);
}

cv::Mat read_frame(const fs::path& file) {
  cv::Mat out;
  read_frame(file, out);
  return out;
}

// Full-frame buffers reused from frame to frame: allocating them anew costs more in page faults than
// the image operations themselves.
struct Workspace {
  cv::Mat frame;
  cv::Mat small;
  cv::Mat closed;
  cv::Mat background;
  cv::Mat light;
  cv::Mat transmittance;
  cv::Mat opacity;
  cv::Mat o8;
  cv::Mat otsu;
  cv::Mat mask;
  cv::Mat labels;
  cv::Mat stats;
  cv::Mat centroids;
  cv::Mat covered;
};

cv::Rect roi_rect(const CameraView& view, int width, int height, const fs::path& first) {
  if (!view.roi) return {0, 0, width, height};
  const PixelRoi& r = *view.roi;
  if (r.width < 1 || r.height < 1 || r.x < 0 || r.y < 0 || r.x + r.width > width || r.y + r.height > height)
    throw InputError(first.string(), 0, "--roi",
                     fmt::format("region {},{},{},{} (x,y,width,height) does not lie inside the {}x{} frame", r.x,
                                 r.y, r.width, r.height, width, height));
  return {r.x, r.y, r.width, r.height};
}

// Per pixel median of at most 51 frames spread over the sequence: the background wherever each pixel
// is clear of the grains in more than half of them.
cv::Mat median_background(const std::vector<fs::path>& frames, const cv::Size& size) {
  const std::size_t n = std::min<std::size_t>(frames.size(), 51);
  std::vector<cv::Mat> sample;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = n == 1 ? 0 : k * (frames.size() - 1) / (n - 1);
    cv::Mat f = read_frame(frames[i]);
    if (f.size() != size)
      throw InputError(frames[i].string(), 0, "",
                       fmt::format("frame is {}x{} px but the first frame is {}x{}", f.cols, f.rows, size.width,
                                   size.height));
    sample.push_back(std::move(f));
  }
  cv::Mat out(size, CV_32F);
  std::vector<float> v(n);
  for (int y = 0; y < size.height; ++y) {
    auto* o = out.ptr<float>(y);
    for (int x = 0; x < size.width; ++x) {
      for (std::size_t k = 0; k < n; ++k) v[k] = sample[k].ptr<float>(y)[x];
      std::nth_element(v.begin(), v.begin() + static_cast<long>(n / 2), v.end());
      o[x] = v[n / 2];
    }
  }
  return out;
}

// The frame with the dark grains closed away: a closing (max then min filter) with a window wider
// than two grains side by side leaves a smooth back light as it is (linear and concave profiles
// exactly) and removes anything narrower than the window. Done at a reduced scale, where the window
// is small and the noise averaged, then interpolated back.
void local_background(const cv::Mat& frame, int window_px, Workspace& ws) {
  const int factor = std::max(1, window_px / 24);
  cv::resize(frame, ws.small, cv::Size(std::max(1, frame.cols / factor), std::max(1, frame.rows / factor)), 0, 0,
             cv::INTER_AREA);
  const int k = std::max(3, (window_px / factor) | 1);
  cv::morphologyEx(ws.small, ws.closed, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k)));
  cv::resize(ws.closed, ws.background, frame.size(), 0, 0, cv::INTER_LINEAR);
}

// Moments of one silhouette, in pixel coordinates of the whole frame.
struct Blob {
  int label = 0;
  int area_px = 0;      // pixels above the threshold
  cv::Rect box;         // in ROI coordinates
  double m00 = 0.0;     // opacity sum
  double cx = 0.0;      // centroid
  double cy = 0.0;
  double mu20 = 0.0;    // central second moments / m00
  double mu11 = 0.0;
  double mu02 = 0.0;
  bool at_edge = false;
};

struct Segmentation {
  cv::Mat labels;  // ROI, CV_32S
  std::vector<Blob> blobs;
  double threshold = 0.0;
  bool touching = false;
};

// The light around one silhouette, as a quadratic in x and y fitted by least squares to the pixels
// of `base` in a margin around the window that no grain covers; returns the window's opacity
// 1 - base / fit. A smooth light is then divided out without the bias of the first background (a
// closing lifts it by the noise it maximises and sags it under the grains) and with the noise
// averaged over thousands of pixels. Without enough clear pixels, the opacity as it was.
cv::Mat local_opacity(const cv::Mat& base, const cv::Mat& opacity, const cv::Mat& covered, const cv::Rect& window,
                      int margin) {
  const cv::Rect fit_area =
      cv::Rect(window.x - margin, window.y - margin, window.width + 2 * margin, window.height + 2 * margin) &
      cv::Rect(0, 0, base.cols, base.rows);
  const double xc = fit_area.x + 0.5 * fit_area.width;
  const double yc = fit_area.y + 0.5 * fit_area.height;
  const double scale = 0.5 * std::max(fit_area.width, fit_area.height);
  auto basis = [&](int x, int y, std::array<double, 6>& f) {
    const double u = (x - xc) / scale;
    const double v = (y - yc) / scale;
    f = {1.0, u, v, u * u, u * v, v * v};
  };
  cv::Matx<double, 6, 6> normal = cv::Matx<double, 6, 6>::zeros();
  cv::Matx<double, 6, 1> rhs = cv::Matx<double, 6, 1>::zeros();
  std::array<double, 6> f{};
  int count = 0;
  for (int y = fit_area.y; y < fit_area.y + fit_area.height; ++y) {
    const auto* c = covered.ptr<unsigned char>(y);
    const auto* b = base.ptr<float>(y);
    for (int x = fit_area.x; x < fit_area.x + fit_area.width; ++x) {
      if (c[x]) continue;
      basis(x, y, f);
      for (int i = 0; i < 6; ++i) {
        rhs(i) += f[static_cast<std::size_t>(i)] * b[x];
        for (int j = 0; j <= i; ++j) normal(i, j) += f[static_cast<std::size_t>(i)] * f[static_cast<std::size_t>(j)];
      }
      ++count;
    }
  }
  cv::Mat out = opacity(window).clone();
  if (count < 200) return out;
  for (int i = 0; i < 6; ++i)
    for (int j = i + 1; j < 6; ++j) normal(i, j) = normal(j, i);
  cv::Matx<double, 6, 1> coef;
  if (!cv::solve(normal, rhs, coef, cv::DECOMP_CHOLESKY)) return out;
  for (int y = 0; y < window.height; ++y) {
    const auto* b = base.ptr<float>(window.y + y) + window.x;
    auto* o = out.ptr<float>(y);
    for (int x = 0; x < window.width; ++x) {
      basis(window.x + x, window.y + y, f);
      double light = 0.0;
      for (int i = 0; i < 6; ++i) light += coef(i) * f[static_cast<std::size_t>(i)];
      if (light > 1e-6) o[x] = static_cast<float>(1.0 - b[x] / light);
    }
  }
  return out;
}

// Silhouettes of one frame; the frame is ws.frame, the background ws.background or `fixed`.
Segmentation segment(Workspace& ws, const cv::Mat& fixed, const cv::Rect& roi, const SegmentOptions& opt,
                     double min_area_px, const fs::path& file) {
  const bool fit_raw_light = fixed.empty();
  const cv::Mat& frame = ws.frame;
  cv::max(fixed.empty() ? ws.background(roi) : fixed(roi), 1e-6, ws.light);
  cv::divide(frame(roi), ws.light, ws.transmittance);
  cv::subtract(1.0, ws.transmittance, ws.opacity);
  const cv::Mat& transmittance = ws.transmittance;
  const cv::Mat& opacity = ws.opacity;
  cv::Mat& mask = ws.mask;
  cv::Mat& stats = ws.stats;

  Segmentation s;
  if (opt.threshold) {
    s.threshold = *opt.threshold;
  } else {
    opacity.convertTo(ws.o8, CV_8U, 255.0);
    const double otsu = cv::threshold(ws.o8, ws.otsu, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU) / 255.0;
    // On a frame without grains Otsu splits the noise; a grain is far more opaque than that.
    s.threshold = std::clamp(otsu, 0.2, 0.8);
  }
  cv::compare(opacity, s.threshold, mask, cv::CMP_GT);

  const int n = cv::connectedComponentsWithStats(mask, ws.labels, stats, ws.centroids, 8, CV_32S);
  s.labels = ws.labels;
  std::vector<int> kept;
  for (int i = 1; i < n; ++i)
    if (stats.at<int>(i, cv::CC_STAT_AREA) >= min_area_px) kept.push_back(i);
  if (kept.size() > 2) {
    std::string areas;
    for (int i : kept) areas += fmt::format("{}{}", areas.empty() ? "" : ", ", stats.at<int>(i, cv::CC_STAT_AREA));
    throw InputError(file.string(), 0, "",
                     fmt::format("{} dark blobs of at least {:.0f} px (areas {} px): the tracker expects the two "
                                 "grains and nothing else in the field; narrow it with --roi or raise --min-area-mm2",
                                 kept.size(), min_area_px, areas));
  }

  const int e = opt.edge_px;
  const cv::Mat ring = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * e + 1, 2 * e + 1));
  // Pixels the light fit must not use: every silhouette (specks too) and a ring past its blurred edge.
  cv::Mat& covered = ws.covered;
  if (!kept.empty())
    cv::dilate(mask, covered, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * (e + 3) + 1, 2 * (e + 3) + 1)));
  // The local background is only a mask maker: the light itself is fitted to the raw frame. A per-pixel
  // background (median, file) keeps its fixed pattern; the fit then corrects its smooth drift.
  const cv::Mat fit_base = fit_raw_light ? frame(roi) : transmittance;
  for (int label : kept) {
    Blob b;
    b.label = label;
    b.area_px = stats.at<int>(label, cv::CC_STAT_AREA);
    b.box = cv::Rect(stats.at<int>(label, cv::CC_STAT_LEFT), stats.at<int>(label, cv::CC_STAT_TOP),
                     stats.at<int>(label, cv::CC_STAT_WIDTH), stats.at<int>(label, cv::CC_STAT_HEIGHT));
    const cv::Rect grown(b.box.x - e, b.box.y - e, b.box.width + 2 * e, b.box.height + 2 * e);
    const cv::Rect window = grown & cv::Rect(0, 0, roi.width, roi.height);
    // A silhouette whose blurred edge the field cuts is partly outside: its moments are biased.
    b.at_edge = window != grown;
    cv::Mat own = s.labels(window) == label;
    cv::Mat region;
    cv::dilate(own, region, ring);
    for (int other : kept) {
      if (other == label) continue;
      cv::Mat theirs = s.labels(window) == other;
      if (cv::countNonZero(region & theirs) > 0) s.touching = true;
      region.setTo(0, theirs);
    }
    const cv::Mat weight = local_opacity(fit_base, opacity, covered, window, 2 * e + 12);
    // The opacity-weighted moments of the grain's own region (OpenCV accumulates float images in double).
    cv::Mat weighted = cv::Mat::zeros(weight.size(), CV_32F);
    weight.copyTo(weighted, region);
    const cv::Moments m = cv::moments(weighted, false);
    if (!(m.m00 > 0.0)) continue;
    b.m00 = m.m00;
    b.cx = roi.x + window.x + m.m10 / m.m00;
    b.cy = roi.y + window.y + m.m01 / m.m00;
    b.mu20 = m.mu20 / m.m00;
    b.mu11 = m.mu11 / m.m00;
    b.mu02 = m.mu02 / m.m00;
    s.blobs.push_back(b);
  }
  return s;
}

// Long axis of the second moments, in (-90, 90] degrees from +u towards +v (image down).
double axis_angle_deg(const Blob& b) { return 0.5 * std::atan2(2.0 * b.mu11, b.mu20 - b.mu02) * kRadToDeg; }

struct ViewGeometry {
  double mm_per_px = 0.0;
  double u0 = 0.0;
  double v0 = 0.0;
  double sign_x = 1.0;
  double horizontal_mm(double u) const { return sign_x * (u - u0) * mm_per_px; }
  double vertical_mm(double v) const { return (v0 - v) * mm_per_px; }
};

ViewGeometry view_geometry(const CameraView& view, int height) {
  ViewGeometry g;
  g.mm_per_px = view.mm_per_px;
  g.u0 = view.origin_px ? (*view.origin_px)[0] : 0.0;
  g.v0 = view.origin_px ? (*view.origin_px)[1] : height - 1.0;
  g.sign_x = view.flip_x ? -1.0 : 1.0;
  return g;
}

// The measurements of one camera over a sequence, before any grain has a number.
struct ViewFrames {
  std::vector<Segmentation> frames;  // labels dropped after measuring, to bound memory
  int width = 0;
  int height = 0;
};

ViewFrames measure_view(const std::vector<fs::path>& files, const CameraView& view, const SegmentOptions& opt) {
  ViewFrames out;
  const cv::Mat first = read_frame(files.front());
  out.width = first.cols;
  out.height = first.rows;
  const cv::Rect roi = roi_rect(view, first.cols, first.rows, files.front());
  const double min_area_px = opt.min_area_mm2 / (view.mm_per_px * view.mm_per_px);
  const int window_px = static_cast<int>(std::ceil(2.0 * opt.grain_length_mm / view.mm_per_px));
  cv::Mat fixed_background;
  if (opt.background == "median") {
    fixed_background = median_background(files, first.size());
  } else if (opt.background != "local") {
    fixed_background = read_frame(opt.background);
    if (fixed_background.size() != first.size())
      throw InputError(opt.background, 0, "--background",
                       fmt::format("background is {}x{} px but the frames are {}x{}", fixed_background.cols,
                                   fixed_background.rows, first.cols, first.rows));
  }
  Workspace ws;
  for (const fs::path& file : files) {
    if (&file == &files.front())
      first.copyTo(ws.frame);
    else
      read_frame(file, ws.frame);
    if (ws.frame.size() != first.size())
      throw InputError(file.string(), 0, "",
                       fmt::format("frame is {}x{} px but the first frame ({}) is {}x{}", ws.frame.cols, ws.frame.rows,
                                   files.front().filename().string(), first.cols, first.rows));
    if (fixed_background.empty()) local_background(ws.frame, window_px, ws);
    Segmentation s = segment(ws, fixed_background, roi, opt, min_area_px, file);
    s.labels.release();
    out.frames.push_back(std::move(s));
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

double dist2(double ax, double ay, double bx, double by) { return (ax - bx) * (ax - bx) + (ay - by) * (ay - by); }

// Which blob is which grain, by continuity from the frame where they are first apart (grain 1 the
// lower world coordinate there). assignment[i][g] is the blob index of grain g in frame i, or -1.
// A blob counts only where usable[i] says so.
std::vector<std::array<int, 2>> assign_by_continuity(const std::vector<Segmentation>& frames,
                                                     const std::vector<bool>& usable, std::size_t start,
                                                     const std::array<int, 2>& start_assignment) {
  std::vector<std::array<int, 2>> out(frames.size(), {-1, -1});
  out[start] = start_assignment;
  auto sweep = [&](long from, long to, long step) {
    std::array<std::array<double, 2>, 2> last{};
    for (int g = 0; g < 2; ++g) {
      const Blob& b = frames[start].blobs[static_cast<std::size_t>(start_assignment[static_cast<std::size_t>(g)])];
      last[static_cast<std::size_t>(g)] = {b.cx, b.cy};
    }
    for (long i = from; i != to; i += step) {
      const auto ui = static_cast<std::size_t>(i);
      if (!usable[ui]) continue;
      const auto& blobs = frames[ui].blobs;
      std::array<int, 2> a{-1, -1};
      if (blobs.size() == 2) {
        const double keep = dist2(blobs[0].cx, blobs[0].cy, last[0][0], last[0][1]) +
                            dist2(blobs[1].cx, blobs[1].cy, last[1][0], last[1][1]);
        const double swap = dist2(blobs[1].cx, blobs[1].cy, last[0][0], last[0][1]) +
                            dist2(blobs[0].cx, blobs[0].cy, last[1][0], last[1][1]);
        a = keep <= swap ? std::array<int, 2>{0, 1} : std::array<int, 2>{1, 0};
      } else if (blobs.size() == 1) {
        const bool first = dist2(blobs[0].cx, blobs[0].cy, last[0][0], last[0][1]) <=
                           dist2(blobs[0].cx, blobs[0].cy, last[1][0], last[1][1]);
        a[first ? 0 : 1] = 0;
      }
      for (std::size_t g = 0; g < 2; ++g)
        if (a[g] >= 0) {
          const Blob& b = blobs[static_cast<std::size_t>(a[g])];
          last[g] = {b.cx, b.cy};
        }
      out[ui] = a;
    }
  };
  sweep(static_cast<long>(start) + 1, static_cast<long>(frames.size()), 1);
  sweep(static_cast<long>(start) - 1, -1, -1);
  return out;
}

std::string frame_range(const std::vector<fs::path>& files, const std::vector<std::size_t>& used) {
  if (used.empty()) return "none";
  return fmt::format("{} to {} ({} frames)", files[used.front()].filename().string(),
                     files[used.back()].filename().string(), used.size());
}

void write_overlay(const fs::path& file, const fs::path& out, const RepeatResult& r, std::size_t index,
                   const CameraView& view, const SegmentOptions& opt, const cv::Mat& fixed_background) {
  Workspace ws;
  read_frame(file, ws.frame);
  const cv::Mat& frame = ws.frame;
  const cv::Rect roi = roi_rect(view, frame.cols, frame.rows, file);
  const int window_px = static_cast<int>(std::ceil(2.0 * opt.grain_length_mm / view.mm_per_px));
  if (fixed_background.empty()) local_background(frame, window_px, ws);
  const Segmentation s =
      segment(ws, fixed_background, roi, opt, opt.min_area_mm2 / (view.mm_per_px * view.mm_per_px), file);
  cv::Mat grey;
  cv::Mat normalised;
  cv::normalize(frame, normalised, 0, 255, cv::NORM_MINMAX);
  normalised.convertTo(grey, CV_8U);
  cv::Mat canvas;
  cv::cvtColor(grey, canvas, cv::COLOR_GRAY2BGR);
  if (view.roi) cv::rectangle(canvas, roi, cv::Scalar(0, 200, 200), 1);
  const FrameResult& f = r.frames[index];
  const std::array<cv::Scalar, 2> colour = {cv::Scalar(0, 0, 255), cv::Scalar(255, 80, 0)};
  for (const Blob& b : s.blobs) {
    int grain = -1;
    for (int g = 0; g < 2; ++g) {
      const GrainSample& gs = f.grain[static_cast<std::size_t>(g)];
      if (gs.found && std::fabs(gs.u_px - b.cx) < 1e-6 && std::fabs(gs.v_px - b.cy) < 1e-6) grain = g;
    }
    const cv::Scalar c = grain < 0 ? cv::Scalar(0, 220, 220) : colour[static_cast<std::size_t>(grain)];
    std::vector<std::vector<cv::Point>> contours;
    cv::Mat own = s.labels == b.label;
    cv::findContours(own, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE, roi.tl());
    cv::drawContours(canvas, contours, -1, c, 1, cv::LINE_AA);
    cv::drawMarker(canvas, cv::Point(static_cast<int>(std::lround(b.cx)), static_cast<int>(std::lround(b.cy))), c,
                   cv::MARKER_CROSS, 12, 1);
    const double a = axis_angle_deg(b) / kRadToDeg;
    const double half = 2.0 * std::sqrt(0.5 * (b.mu20 + b.mu02) +
                                        std::sqrt(0.25 * (b.mu20 - b.mu02) * (b.mu20 - b.mu02) + b.mu11 * b.mu11));
    const cv::Point2d d(half * std::cos(a), half * std::sin(a));
    cv::line(canvas, cv::Point2d(b.cx, b.cy) - d, cv::Point2d(b.cx, b.cy) + d, c, 1, cv::LINE_AA);
    if (grain >= 0)
      cv::putText(canvas, std::to_string(grain + 1), cv::Point2d(b.cx + 6, b.cy - 6), cv::FONT_HERSHEY_SIMPLEX, 0.6,
                  c, 2);
  }
  cv::putText(canvas, fmt::format("{} {} {}", file.filename().string(), status_name(f.status), f.phase),
              cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 160, 0), 1);
  fs::create_directories(out.parent_path());
  if (!cv::imwrite(out.string(), canvas)) throw InputError(out.string(), 0, "", "cannot write the overlay image");
}

void require_positive(double v, const std::string& key) {
  if (!std::isfinite(v) || !(v > 0.0)) throw InputError("", 0, key, "must be a positive number");
}

}  // namespace

const char* status_name(FrameStatus s) {
  switch (s) {
    case FrameStatus::apart: return "apart";
    case FrameStatus::touching: return "touching";
    case FrameStatus::merged: return "merged";
    case FrameStatus::one_grain: return "one_grain";
    case FrameStatus::no_grain: return "no_grain";
  }
  return "unknown";
}

bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0;
  std::size_t j = 0;
  while (i < a.size() && j < b.size()) {
    const bool da = std::isdigit(static_cast<unsigned char>(a[i])) != 0;
    const bool db = std::isdigit(static_cast<unsigned char>(b[j])) != 0;
    if (da && db) {
      std::size_t ie = i;
      std::size_t je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      // Compare the digit runs as numbers without converting (they may exceed any integer type).
      std::size_t is = i;
      std::size_t js = j;
      while (is + 1 < ie && a[is] == '0') ++is;
      while (js + 1 < je && b[js] == '0') ++js;
      if (ie - is != je - js) return ie - is < je - js;
      const int c = a.compare(is, ie - is, b, js, je - js);
      if (c != 0) return c < 0;
      if (ie - i != je - j) return ie - i < je - j;  // fewer leading zeros first
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

std::vector<fs::path> list_frames(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir.string(), 0, "--frames", "not a folder of frames");
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file() && is_image_file(e.path())) out.push_back(e.path());
  if (out.empty())
    throw InputError(dir.string(), 0, "--frames", "no image files (png, tif, tiff, bmp, jpg, jpeg) in the folder");
  std::sort(out.begin(), out.end(),
            [](const fs::path& a, const fs::path& b) { return natural_less(a.filename().string(), b.filename().string()); });
  for (const fs::path& p : out)
    if (p.filename().string().find(',') != std::string::npos)
      throw InputError(p.string(), 0, "", "frame file names must not contain commas (they go into a CSV file)");
  return out;
}

std::vector<RepeatSequence> find_repeats(const std::vector<fs::path>& dirs, const std::vector<fs::path>& side_dirs) {
  auto expand = [](const std::vector<fs::path>& in, const char* flag) {
    std::vector<fs::path> out;
    for (const fs::path& d : in) {
      std::error_code ec;
      if (!fs::is_directory(d, ec)) throw InputError(d.string(), 0, flag, "not a folder of frames");
      if (holds_images(d)) {
        out.push_back(d);
        continue;
      }
      std::vector<fs::path> sub;
      for (const auto& e : fs::directory_iterator(d, ec))
        if (e.is_directory() && holds_images(e.path())) sub.push_back(e.path());
      if (sub.empty())
        throw InputError(d.string(), 0, flag, "no image files in the folder nor in any of its subfolders");
      std::sort(sub.begin(), sub.end(), [](const fs::path& a, const fs::path& b) {
        return natural_less(a.filename().string(), b.filename().string());
      });
      out.insert(out.end(), sub.begin(), sub.end());
    }
    return out;
  };
  const std::vector<fs::path> front = expand(dirs, "--frames");
  const std::vector<fs::path> side = side_dirs.empty() ? std::vector<fs::path>{} : expand(side_dirs, "--side-frames");
  if (!side.empty() && side.size() != front.size())
    throw InputError(side_dirs.front().string(), 0, "--side-frames",
                     fmt::format("{} side-view repeats for {} front-view repeats: give one per repeat, in the same "
                                 "order",
                                 side.size(), front.size()));
  std::vector<RepeatSequence> out;
  std::set<std::string> ids;
  for (std::size_t i = 0; i < front.size(); ++i) {
    RepeatSequence r;
    r.dir = front[i];
    r.repeat = fs::absolute(front[i]).lexically_normal().filename().string();
    if (r.repeat.empty()) r.repeat = fs::absolute(front[i]).lexically_normal().parent_path().filename().string();
    if (r.repeat.empty() || r.repeat.find(',') != std::string::npos)
      throw InputError(front[i].string(), 0, "--frames", "the folder name is the repeat id: it must be non-empty, "
                                                         "without commas");
    if (!ids.insert(r.repeat).second)
      throw InputError(front[i].string(), 0, "--frames",
                       fmt::format("repeat id '{}' (the folder name) is given twice", r.repeat));
    r.frames = list_frames(front[i]);
    if (!side.empty()) {
      r.side_dir = side[i];
      r.side_frames = list_frames(side[i]);
      if (r.side_frames.size() != r.frames.size())
        throw InputError(side[i].string(), 0, "--side-frames",
                         fmt::format("{} side-view frames for {} front-view frames in {}: the two cameras must "
                                     "film the same frames",
                                     r.side_frames.size(), r.frames.size(), front[i].string()));
    }
    out.push_back(std::move(r));
  }
  return out;
}

RepeatResult track_repeat(const RepeatSequence& seq, const CameraView& front, const std::optional<CameraView>& side,
                          const TrackerOptions& options, const fs::path& overlay_dir) {
  require_positive(options.frame_rate_hz, "--frame-rate");
  require_positive(front.mm_per_px, "--mm-per-px");
  if (side) require_positive(side->mm_per_px, "--side-mm-per-px");
  require_positive(options.segment.min_area_mm2, "--min-area-mm2");
  require_positive(options.segment.grain_length_mm, "--grain-length-mm");
  if (options.segment.edge_px < 1) throw InputError("", 0, "--edge-px", "must be at least 1 pixel");
  if (options.segment.threshold && !(*options.segment.threshold > 0.0 && *options.segment.threshold < 1.0))
    throw InputError("", 0, "--threshold", "the opacity threshold lies between 0 and 1");
  if (options.min_frames < 2) throw InputError("", 0, "--min-frames", "Eq. 37-40 need at least two frames");
  if (seq.frames.empty()) throw InputError(seq.dir.string(), 0, "--frames", "no frames");

  RepeatResult r;
  r.repeat = seq.repeat;
  r.dir = seq.dir;
  r.side_dir = seq.side_dir;
  const ViewFrames fv = measure_view(seq.frames, front, options.segment);
  r.width = fv.width;
  r.height = fv.height;
  const std::size_t n = seq.frames.size();
  r.frames.resize(n);
  const ViewGeometry geo = view_geometry(front, fv.height);
  const double px_area = front.mm_per_px * front.mm_per_px;

  // Frames with two separate silhouettes fix the size of a grain and the first identities.
  std::optional<std::size_t> first_apart;
  std::vector<double> larger_area;
  std::vector<double> smaller_area;
  std::size_t most_blobs = 0;
  std::size_t most_blobs_frame = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Segmentation& s = fv.frames[i];
    if (s.blobs.size() > most_blobs) {
      most_blobs = s.blobs.size();
      most_blobs_frame = i;
    }
    if (s.blobs.size() == 2 && !s.touching) {
      if (!first_apart) first_apart = i;
      if (!s.blobs[0].at_edge && !s.blobs[1].at_edge) {
        larger_area.push_back(std::max(s.blobs[0].area_px, s.blobs[1].area_px));
        smaller_area.push_back(std::min(s.blobs[0].area_px, s.blobs[1].area_px));
      }
    }
  }
  if (!first_apart)
    throw InputError(seq.frames[most_blobs_frame].string(), 0, "",
                     fmt::format("fewer than two grains: no frame of {} shows two separate grains (at most {} "
                                 "silhouette(s) per frame, here); check the back light, --threshold and --min-area-mm2",
                                 seq.dir.string(), most_blobs));
  const double grain_area = larger_area.empty() ? 0.0 : median(larger_area);

  std::vector<bool> usable(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    const Segmentation& s = fv.frames[i];
    FrameResult& f = r.frames[i];
    f.image = seq.frames[i];
    f.blobs = s.blobs.size();
    f.threshold = s.threshold;
    if (s.blobs.empty()) {
      f.status = FrameStatus::no_grain;
    } else if (s.blobs.size() == 2) {
      f.status = s.touching ? FrameStatus::touching : FrameStatus::apart;
      usable[i] = true;
    } else {
      // One silhouette: one grain (the other outside the field) if it has a grain's size, else both
      // grains seen as one (touching, or one in front of the other).
      const Blob& b = s.blobs[0];
      const bool grain_sized = b.at_edge || grain_area <= 0.0 || b.area_px <= 1.25 * grain_area;
      f.status = grain_sized ? FrameStatus::one_grain : FrameStatus::merged;
      usable[i] = grain_sized;
    }
  }

  const Segmentation& s0 = fv.frames[*first_apart];
  const bool zero_left = geo.horizontal_mm(s0.blobs[0].cx) <= geo.horizontal_mm(s0.blobs[1].cx);
  const auto assignment =
      assign_by_continuity(fv.frames, usable, *first_apart, zero_left ? std::array<int, 2>{0, 1} : std::array<int, 2>{1, 0});

  std::array<std::optional<double>, 2> previous_angle;
  for (std::size_t i = 0; i < n; ++i) {
    FrameResult& f = r.frames[i];
    for (std::size_t g = 0; g < 2; ++g) {
      if (assignment[i][g] < 0) continue;
      const Blob& b = fv.frames[i].blobs[static_cast<std::size_t>(assignment[i][g])];
      GrainSample& gs = f.grain[g];
      gs.found = true;
      gs.at_edge = b.at_edge;
      gs.u_px = b.cx;
      gs.v_px = b.cy;
      gs.x_mm = geo.horizontal_mm(b.cx);
      gs.z_mm = geo.vertical_mm(b.cy);
      gs.area_mm2 = b.area_px * px_area;
      // World angle atan2(-dz, dx) of the axis: with v down and X along +u that is the image angle.
      double a = axis_angle_deg(b) * geo.sign_x;
      if (previous_angle[g]) a += 180.0 * std::round((*previous_angle[g] - a) / 180.0);
      gs.angle_deg = a;
      previous_angle[g] = a;
    }
  }
  for (std::size_t g = 0; g < 2; ++g) {
    std::vector<double> areas;
    for (const FrameResult& f : r.frames)
      if (f.status == FrameStatus::apart && f.grain[g].found && !f.grain[g].at_edge) areas.push_back(f.grain[g].area_mm2);
    r.grain_area_mm2[g] = median(areas);
  }

  if (side) {
    const ViewFrames sv = measure_view(seq.side_frames, *side, options.segment);
    const ViewGeometry sgeo = view_geometry(*side, sv.height);
    std::vector<bool> side_usable(n, false);
    std::optional<std::size_t> side_start;
    for (std::size_t i = 0; i < n; ++i) {
      const Segmentation& s = sv.frames[i];
      r.frames[i].side_status = s.blobs.empty()      ? FrameStatus::no_grain
                                : s.blobs.size() == 1 ? FrameStatus::merged
                                : s.touching          ? FrameStatus::touching
                                                      : FrameStatus::apart;
      side_usable[i] = r.frames[i].side_status == FrameStatus::apart;
      if (!side_start && side_usable[i] && r.frames[i].grain[0].found && r.frames[i].grain[1].found) side_start = i;
    }
    if (!side_start)
      throw InputError(seq.side_frames.front().string(), 0, "--side-frames",
                       fmt::format("no frame of {} shows both grains apart in the side view while the front view "
                                   "sees both",
                                   seq.side_dir->string()));
    // Both views see Z: the grain higher in the front view is the higher one from the side.
    const Segmentation& ss = sv.frames[*side_start];
    const bool zero_is_first = (ss.blobs[0].cy <= ss.blobs[1].cy) ==
                               (r.frames[*side_start].grain[0].v_px <= r.frames[*side_start].grain[1].v_px);
    const auto side_assignment = assign_by_continuity(
        sv.frames, side_usable, *side_start, zero_is_first ? std::array<int, 2>{0, 1} : std::array<int, 2>{1, 0});
    for (std::size_t i = 0; i < n; ++i) {
      if (!side_usable[i]) continue;
      for (std::size_t g = 0; g < 2; ++g) {
        if (side_assignment[i][g] < 0) continue;
        const Blob& b = sv.frames[i].blobs[static_cast<std::size_t>(side_assignment[i][g])];
        if (b.at_edge) continue;
        r.frames[i].grain[g].y_found = true;
        r.frames[i].grain[g].y_mm = sgeo.horizontal_mm(b.cx);
      }
    }
  }

  // Contact: the grains are not separately measurable from the first to the last frame where they
  // touch or overlap; frames after that are the free flight of Eq. 37-40.
  for (std::size_t i = 0; i < n; ++i) {
    const FrameStatus st = r.frames[i].status;
    if (st == FrameStatus::touching || st == FrameStatus::merged) {
      if (!r.first_contact) r.first_contact = i;
      r.last_contact = i;
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    r.frames[i].phase = !r.first_contact ? "after" : i < *r.first_contact ? "before" : i <= *r.last_contact ? "contact" : "after";
  if (r.last_contact && *r.last_contact + 1 == n)
    throw InputError(seq.frames.back().string(), 0, "",
                     fmt::format("the grains still touch in the last frame: no frame of {} shows them apart after "
                                 "the contact (frames {} to {} touch or overlap)",
                                 seq.dir.string(), seq.frames[*r.first_contact].filename().string(),
                                 seq.frames.back().filename().string()));

  for (std::size_t g = 0; g < 2; ++g) {
    const int grain = static_cast<int>(g) + 1;
    std::optional<std::size_t> first_edge;
    for (std::size_t i = 0; i < n; ++i) {
      const FrameResult& f = r.frames[i];
      if (f.phase != "after") continue;
      const GrainSample& gs = f.grain[g];
      std::string why;
      if (!gs.found)
        why = "not found (outside the field of view?)";
      else if (gs.at_edge)
        why = "partly outside the field of view";
      else if (side && !gs.y_found)
        why = "not separately seen in the side view";
      if (why.empty()) {
        r.used[g].push_back(i);
      } else {
        if (!first_edge && (!gs.found || gs.at_edge)) first_edge = i;
        r.excluded.push_back(Exclusion{i, grain, why});
      }
    }
    if (r.used[g].size() < options.min_frames) {
      const std::size_t at = first_edge ? *first_edge : (r.used[g].empty() ? n - 1 : r.used[g].back());
      throw InputError(seq.frames[at].string(), 0, fmt::format("grain {}", grain),
                       fmt::format("{}{} frame(s) after separation usable, {} needed (--min-frames); frames used: {}",
                                   first_edge ? "the grain leaves the field of view here: " : "only ",
                                   r.used[g].size(), options.min_frames, frame_range(seq.frames, r.used[g])));
    }
    if (first_edge)
      r.notes.push_back(fmt::format("repeat {} grain {}: partly or wholly outside the field of view from {}; frames "
                                    "used: {}",
                                    r.repeat, grain, seq.frames[*first_edge].filename().string(),
                                    frame_range(seq.frames, r.used[g])));
  }
  if (r.first_contact)
    r.notes.push_back(fmt::format("repeat {}: the grains touch or overlap in {} to {}; left out", r.repeat,
                                  seq.frames[*r.first_contact].filename().string(),
                                  seq.frames[*r.last_contact].filename().string()));

  if (!overlay_dir.empty() && options.overlay_every > 0) {
    cv::Mat fixed_background;
    if (options.segment.background == "median")
      fixed_background = median_background(seq.frames, cv::Size(r.width, r.height));
    else if (options.segment.background != "local")
      fixed_background = read_frame(options.segment.background);
    for (std::size_t i = 0; i < n; i += static_cast<std::size_t>(options.overlay_every))
      write_overlay(seq.frames[i], overlay_dir / r.repeat / (seq.frames[i].stem().string() + ".png"), r, i, front,
                    options.segment, fixed_background);
  }
  return r;
}

std::string tracks_csv(const std::vector<RepeatResult>& repeats, const CameraView& front,
                       const std::optional<CameraView>& side, const TrackerOptions& options) {
  using io::format_double;
  std::string out = "# tracks from image sequences (cordem track --frames; docs/laboratory.md)\n";
  out += fmt::format("# front view: {} mm/px, X {} in the image, Z up; {} frames/s\n", format_double(front.mm_per_px),
                     front.flip_x ? "to the left" : "to the right", format_double(options.frame_rate_hz));
  if (side) out += fmt::format("# side view: {} mm/px, Y {} in the image\n", format_double(side->mm_per_px),
                               side->flip_x ? "to the left" : "to the right");
  else
    out += "# no side view: Y is not measured\n";
  for (const RepeatResult& r : repeats)
    out += fmt::format("# repeat {}: {} ({} frames, {}x{} px)\n", r.repeat, r.dir.string(), r.frames.size(), r.width,
                       r.height);
  out += "# units: length=mm angle=deg time=s\n";
  out += side ? "repeat,grain,t_s,x_mm,y_mm,z_mm,angle_deg,phase,image\n" : "repeat,grain,t_s,x_mm,z_mm,angle_deg,phase,image\n";
  for (const RepeatResult& r : repeats) {
    for (std::size_t i = 0; i < r.frames.size(); ++i) {
      const FrameResult& f = r.frames[i];
      const std::string t = format_double(static_cast<double>(i) / options.frame_rate_hz);
      for (std::size_t g = 0; g < 2; ++g) {
        const GrainSample& gs = f.grain[g];
        const bool measured = gs.found && !gs.at_edge && (!side || gs.y_found);
        if (f.phase == "after" && !measured) continue;  // listed in r.excluded
        std::vector<std::string> row{r.repeat, std::to_string(g + 1), t};
        if (measured) {
          row.push_back(format_double(gs.x_mm));
          if (side) row.push_back(format_double(gs.y_mm));
          row.push_back(format_double(gs.z_mm));
          row.push_back(format_double(gs.angle_deg));
        } else {
          // Before separation the time alone places the separation instant.
          for (int k = 0; k < (side ? 4 : 3); ++k) row.emplace_back();
        }
        row.push_back(f.phase);
        row.push_back(f.image.filename().string());
        out += io::csv_line(row);
      }
    }
  }
  return out;
}

std::string frames_csv(const std::vector<RepeatResult>& repeats, const TrackerOptions& options) {
  using io::format_double;
  std::vector<std::string> header{"repeat", "frame", "image", "t_s", "status", "blobs", "threshold", "phase"};
  for (int g = 1; g <= 2; ++g)
    for (const char* q : {"found", "at_edge", "x_mm", "z_mm", "angle_deg", "area_mm2", "y_mm"})
      header.push_back(fmt::format("grain{}_{}", g, q));
  std::string out = io::csv_line(header);
  for (const RepeatResult& r : repeats)
    for (std::size_t i = 0; i < r.frames.size(); ++i) {
      const FrameResult& f = r.frames[i];
      std::vector<std::string> row{r.repeat,
                                   std::to_string(i),
                                   f.image.filename().string(),
                                   format_double(static_cast<double>(i) / options.frame_rate_hz),
                                   status_name(f.status),
                                   std::to_string(f.blobs),
                                   format_double(f.threshold),
                                   f.phase};
      for (const GrainSample& gs : f.grain) {
        row.push_back(gs.found ? "1" : "0");
        row.push_back(gs.at_edge ? "1" : "0");
        for (double v : {gs.x_mm, gs.z_mm, gs.angle_deg, gs.area_mm2}) row.push_back(gs.found ? format_double(v) : "");
        row.push_back(gs.y_found ? format_double(gs.y_mm) : "");
      }
      out += io::csv_line(row);
    }
  return out;
}

nlohmann::json images_json(const std::vector<RepeatResult>& repeats, const TrackerOptions& options) {
  nlohmann::json list = nlohmann::json::array();
  for (const RepeatResult& r : repeats) {
    nlohmann::json j;
    j["repeat"] = r.repeat;
    j["folder"] = r.dir.string();
    if (r.side_dir) j["side_folder"] = r.side_dir->string();
    j["frames"] = r.frames.size();
    j["size_px"] = {r.width, r.height};
    j["grain_area_mm2"] = {r.grain_area_mm2[0], r.grain_area_mm2[1]};
    if (r.first_contact)
      j["contact_frames"] = {r.frames[*r.first_contact].image.filename().string(),
                             r.frames[*r.last_contact].image.filename().string()};
    else
      j["contact_frames"] = nullptr;
    for (std::size_t g = 0; g < 2; ++g) {
      nlohmann::json used = nlohmann::json::array();
      for (std::size_t i : r.used[g]) used.push_back(r.frames[i].image.filename().string());
      j[fmt::format("grain{}_frames_used", g + 1)] = std::move(used);
    }
    nlohmann::json ex = nlohmann::json::array();
    for (const Exclusion& e : r.excluded)
      ex.push_back({{"image", r.frames[e.frame].image.filename().string()}, {"grain", e.grain}, {"reason", e.reason}});
    j["excluded_after_separation"] = std::move(ex);
    j["notes"] = r.notes;
    list.push_back(std::move(j));
  }
  return {{"frame_rate_hz", options.frame_rate_hz},
          {"background", options.segment.background},
          {"repeats", std::move(list)}};
}

}  // namespace cordem::vision
