// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The image tracker against rendered sequences of known free flights: velocities through the tracks
// file and Eq. 37-40 as `cordem track` computes them, contact frames left out, the long axis through
// vertical, a grain leaving the field, a side view, and rejected input naming the frame file.
#include "analysis/lab_data.hpp"
#include "analysis/tracking.hpp"
#include "core/error.hpp"
#include "support/grain_render.hpp"
#include "vision/grain_tracker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

namespace cordem::vision {
namespace {

namespace fs = std::filesystem;
using testing::Camera;
using testing::Flight;

constexpr double kRate = 4000.0;
constexpr double kMmPerPx = 0.08;
constexpr double kG = 9.81;
constexpr int kFrames = 48;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(CORDEM_BINARY_DIR) / "test-scratch" / "vision" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Tip to tip, overlapping by 0.15 mm at t = 0 and flying apart at 0.59 m/s: the first frames show one
// silhouette, then two closer than the blur, then two apart.
std::vector<Flight> colliding_pair() {
  double tip = 0.0;
  for (const auto& d : testing::wedge_silhouette()) tip = std::max(tip, d.a + d.r);
  const double half = tip - 0.075;
  return {Flight{25.6 - half, 10.0, 24.0, -0.28, 0.0, -0.62, 24.0, 0.0},
          Flight{25.6 + half, 30.0, 24.0, 0.31, 0.0, -0.57, -21.0, std::numbers::pi}};
}

struct Velocities {
  RepeatResult images;
  analysis::TrackSet tracks;
  std::vector<analysis::RepeatVelocity> v;  // per grain, grain 1 first
};

CameraView front_view() {
  CameraView v;
  v.mm_per_px = kMmPerPx;
  return v;
}

// The CLI's path: tracker -> tracks file text -> the tracks-file reader -> Eq. 37-40 and the fit.
Velocities track(const fs::path& dir, const TrackerOptions& options = {}, const CameraView& front = front_view(),
                 const std::optional<CameraView>& side = std::nullopt, const fs::path& side_dir = {}) {
  TrackerOptions opt = options;
  opt.frame_rate_hz = kRate;
  RepeatSequence seq;
  seq.repeat = "1";
  seq.dir = dir;
  seq.frames = list_frames(dir);
  if (side) {
    seq.side_dir = side_dir;
    seq.side_frames = list_frames(side_dir);
  }
  Velocities out{track_repeat(seq, front, side, opt, {}), {}, {}};
  const std::string csv = tracks_csv({out.images}, front, side, opt);
  out.tracks = analysis::parse_tracks(analysis::parse_lab_csv(csv, "tracks.csv"), analysis::TrackOptions{});
  out.v = analysis::track_velocities(out.tracks, analysis::TrackOptions{});
  return out;
}

// V_X and w_Y within the given fractions of the known flight, V_Z at the mid time of the frames used.
void expect_flight(const analysis::RepeatVelocity& v, const Flight& f, double v_tol, double w_tol,
                   const std::string& what) {
  const double t_mid = 0.5 * (v.t0 + v.t1);
  const double vz_mid = f.vz - kG * t_mid;
  for (const auto& [name, vx, vz, wy] :
       {std::tuple{"Eq. 37-40", v.two_frame[0], v.two_frame[2], v.two_frame[3]},
        std::tuple{"fit", v.fit[0].slope, v.fit[2].slope, v.fit[3].slope}}) {
    // The errors go to the log too: docs/laboratory.md quotes them.
    std::printf("[accuracy] %s grain %d %s: VX %+.3f %%, VZ(t_mid) %+.3f %%, wY %+.3f %% (%zu frames)\n", what.c_str(),
                v.grain, name, 100.0 * (vx - f.vx) / std::fabs(f.vx), 100.0 * (vz - vz_mid) / std::fabs(vz_mid),
                100.0 * (wy - f.wy) / std::fabs(f.wy), v.frames);
    EXPECT_NEAR(vx, f.vx, v_tol * std::fabs(f.vx)) << what << " grain " << v.grain << " " << name << " VX";
    EXPECT_NEAR(vz, vz_mid, v_tol * std::fabs(vz_mid)) << what << " grain " << v.grain << " " << name << " VZ";
    EXPECT_NEAR(wy, f.wy, w_tol * std::fabs(f.wy)) << what << " grain " << v.grain << " " << name << " wY";
  }
}

TEST(FrameOrder, DigitRunsCompareAsNumbers) {
  EXPECT_TRUE(natural_less("f2.png", "f10.png"));
  EXPECT_FALSE(natural_less("f10.png", "f2.png"));
  EXPECT_TRUE(natural_less("f002.png", "f10.png"));
  EXPECT_TRUE(natural_less("a.png", "b.png"));
  EXPECT_TRUE(natural_less("f1.png", "f1a.png"));
  EXPECT_FALSE(natural_less("f1.png", "f1.png"));
  const fs::path dir = scratch("order");
  for (const char* n : {"img10.png", "img9.png", "img100.TIF", "notes.txt", "img0.bmp"}) std::ofstream(dir / n) << "x";
  std::vector<std::string> names;
  for (const auto& p : list_frames(dir)) names.push_back(p.filename().string());
  EXPECT_EQ(names, (std::vector<std::string>{"img0.bmp", "img9.png", "img10.png", "img100.TIF"}));
}

// The acceptance case: 4000 frames/s, 0.08 mm/px, noise, blur, uneven light, first frames touching.
TEST(GrainTracker, RecoversVelocitiesOfTheRenderedFlight) {
  const fs::path dir = scratch("must_show");
  const auto flights = colliding_pair();
  testing::write_sequence(dir, Camera{}, flights, kFrames, kRate, 17);
  const Velocities r = track(dir);
  ASSERT_EQ(r.v.size(), 2u);
  for (const auto& v : r.v) expect_flight(v, flights[static_cast<std::size_t>(v.grain - 1)], 0.01, 0.02, "must show");
  EXPECT_FALSE(r.tracks.y_measured);
  EXPECT_TRUE(std::isnan(r.v[0].two_frame[1]));
  EXPECT_TRUE(std::isnan(r.v[0].fit[1].slope));

  // Every frame where the true silhouettes touch or overlap is left out, and no more than the blur's
  // reach beyond them: the first frame used has the grains apart, by less than three blur widths.
  const auto silhouette = testing::wedge_silhouette();
  ASSERT_TRUE(r.images.first_contact.has_value());
  EXPECT_EQ(*r.images.first_contact, 0u);
  const std::size_t first_used = *r.images.last_contact + 1;
  for (std::size_t i = 0; i < r.images.frames.size(); ++i) {
    const auto scene = testing::scene_at(silhouette, flights, static_cast<double>(i) / kRate, false);
    const double gap = testing::silhouette_gap(scene[0], scene[1]);
    if (gap <= 0.0) {
      EXPECT_NE(r.images.frames[i].phase, "after") << "frame " << i << " gap " << gap << " mm";
    }
    if (i == first_used) {
      EXPECT_GT(gap, 0.0);
      EXPECT_LT(gap, 3.0 * 4 * kMmPerPx);
    }
  }
  EXPECT_EQ(r.images.used[0].size(), kFrames - first_used);
  EXPECT_EQ(r.images.used[1].size(), kFrames - first_used);
  // The tracker's separation instant falls between the last contact frame and the first one apart.
  EXPECT_NEAR(r.v[0].t_sep, (first_used - 0.5) / kRate, 1e-12);
}

// Axes turning through vertical (where the second-moment angle jumps from 90 to -90 degrees): the
// continuity rule keeps the angle smooth and wY right.
TEST(GrainTracker, LongAxisTurnsThroughVertical) {
  const fs::path dir = scratch("vertical");
  const std::vector<Flight> flights = {Flight{15.0, 0.0, 20.0, 0.2, 0.0, -0.4, 60.0, 70.0 * std::numbers::pi / 180.0},
                                       Flight{37.0, 0.0, 20.0, -0.2, 0.0, -0.4, -60.0, -70.0 * std::numbers::pi / 180.0}};
  testing::write_sequence(dir, Camera{}, flights, kFrames, kRate, 5);
  const Velocities r = track(dir);
  ASSERT_EQ(r.v.size(), 2u);
  for (const auto& v : r.v) expect_flight(v, flights[static_cast<std::size_t>(v.grain - 1)], 0.01, 0.02, "vertical");
  // The axes really pass vertical: 70 + 60 rad/s x 11.75 ms = 110 degrees.
  const double turned = 60.0 * (kFrames - 1) / kRate * 180.0 / std::numbers::pi;
  ASSERT_GT(70.0 + turned, 90.0);
  for (std::size_t g = 0; g < 2; ++g)
    for (std::size_t i = 1; i < r.images.frames.size(); ++i)
      EXPECT_LT(std::fabs(r.images.frames[i].grain[g].angle_deg - r.images.frames[i - 1].grain[g].angle_deg), 2.0);
  EXPECT_FALSE(r.images.first_contact.has_value());
}

// A grain flying out of the right edge: frames where any of it is outside are left out and said.
TEST(GrainTracker, GrainLeavingTheFieldIsCutWhereItReachesTheEdge) {
  const fs::path dir = scratch("leaving");
  const std::vector<Flight> flights = {Flight{20.0, 0.0, 20.0, -0.1, 0.0, -0.3, 10.0, 0.2},
                                       Flight{36.0, 0.0, 20.0, 1.5, 0.0, -0.3, -12.0, 0.1}};
  Camera cam;
  testing::write_sequence(dir, cam, flights, kFrames, kRate, 9);
  const Velocities r = track(dir);
  const auto silhouette = testing::wedge_silhouette();
  // The last frame whose true silhouette (plus the ring the moments read) lies inside the frame.
  std::size_t inside = 0;
  for (std::size_t i = 0; i < kFrames; ++i) {
    double right = -1e300;
    for (const auto& d : testing::posed_disks(silhouette, testing::pose_at(flights[1], i / kRate), false))
      right = std::max(right, testing::to_pixel(cam, d.a + d.r, 0).x);
    if (right + 4 + 3 * cam.blur_sigma_px < cam.width - 1) inside = i;
  }
  ASSERT_GT(inside, 10u);
  ASSERT_LT(inside, kFrames - 5u);
  ASSERT_FALSE(r.images.used[1].empty());
  EXPECT_GE(r.images.used[1].back(), inside - 2);  // blur's reach: up to two frames earlier
  EXPECT_LE(r.images.used[1].back(), inside + 2);
  EXPECT_EQ(r.images.used[0].size(), static_cast<std::size_t>(kFrames));
  ASSERT_EQ(r.images.notes.size(), 1u);
  EXPECT_NE(r.images.notes[0].find("grain 2"), std::string::npos) << r.images.notes[0];
  EXPECT_NE(r.images.notes[0].find(fmt::format("frame_{:04d}.png", r.images.used[1].back() + 1)), std::string::npos)
      << r.images.notes[0];
  for (const auto& v : r.v) expect_flight(v, flights[static_cast<std::size_t>(v.grain - 1)], 0.01, 0.02, "leaving");

  // Asking for more frames than the grain stays in view is an error at the frame where it leaves.
  TrackerOptions strict;
  strict.min_frames = r.images.used[1].size() + 1;
  try {
    track(dir, strict);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(e.path().find(fmt::format("frame_{:04d}.png", r.images.used[1].back() + 1)), std::string::npos) << e.what();
    EXPECT_EQ(e.key(), "grain 2");
    EXPECT_NE(e.message().find("frames used"), std::string::npos) << e.what();
  }
}

// A camera on the +Y side sees the scene mirrored: the mirrored frames with --flip-x (and the origin
// in the mirrored corner) give the same flight, grain 1 still the one at negative X.
TEST(GrainTracker, MirroredViewWithFlipXGivesTheSameFlight) {
  const fs::path dir = scratch("mirror");
  const fs::path mirrored = scratch("mirror_flipped");
  const auto flights = colliding_pair();
  testing::write_sequence(dir, Camera{}, flights, 24, kRate, 21);
  for (const fs::path& f : list_frames(dir)) {
    cv::Mat img = cv::imread(f.string(), cv::IMREAD_UNCHANGED);
    cv::flip(img, img, 1);
    cv::imwrite((mirrored / f.filename()).string(), img);
  }
  CameraView flipped = front_view();
  flipped.flip_x = true;
  flipped.origin_px = std::array<double, 2>{639.0, 479.0};
  const Velocities a = track(dir);
  const Velocities b = track(mirrored, {}, flipped);
  ASSERT_EQ(b.v.size(), 2u);
  for (std::size_t g = 0; g < 2; ++g) {
    EXPECT_EQ(b.v[g].grain, a.v[g].grain);
    for (std::size_t k : {0u, 2u, 3u}) {
      EXPECT_NEAR(b.v[g].two_frame[k], a.v[g].two_frame[k], 2e-3 * std::fabs(a.v[g].two_frame[k])) << g << " " << k;
      EXPECT_NEAR(b.v[g].fit[k].slope, a.v[g].fit[k].slope, 2e-3 * std::fabs(a.v[g].fit[k].slope)) << g << " " << k;
    }
  }
  EXPECT_NEAR(b.tracks.tracks[0].frames.back().position.x(), a.tracks.tracks[0].frames.back().position.x(), 5e-6);
}

// 16-bit TIFF frames and the per-pixel median background, which needs grains that cross the field
// (each pixel clear of them in most frames): 1 mm per frame, on rows of their own.
TEST(GrainTracker, SixteenBitFramesWithMedianBackground) {
  const fs::path dir = scratch("tiff16");
  const std::vector<Flight> flights = {Flight{7.0, 0.0, 27.0, 4.0, 0.0, 0.1, 8.0, 0.1},
                                       Flight{44.0, 0.0, 12.0, -4.0, 0.0, 0.2, -8.0, -0.1}};
  Camera cam;
  cam.sixteen_bit = true;
  testing::write_sequence(dir, cam, flights, 36, kRate, 3, "tif");
  TrackerOptions opt;
  opt.segment.background = "median";
  const Velocities r = track(dir, opt);
  ASSERT_EQ(r.v.size(), 2u);
  for (const auto& v : r.v) expect_flight(v, flights[static_cast<std::size_t>(v.grain - 1)], 0.01, 0.02, "16 bit");
}

// A second camera on the +X side gives Y; its own scale and origin.
TEST(GrainTracker, SideViewMeasuresVY) {
  const fs::path front_dir = scratch("side_front");
  const fs::path side_dir = scratch("side_side");
  const std::vector<Flight> flights = {Flight{16.0, 12.0, 22.0, -0.25, 0.08, -0.6, 20.0, 0.1},
                                       Flight{36.0, 30.0, 24.0, 0.25, -0.12, -0.5, -20.0, -0.1}};
  testing::write_sequence(front_dir, Camera{}, flights, kFrames, kRate, 11);
  Camera side_cam;
  side_cam.side = true;
  side_cam.mm_per_px = 0.1;
  side_cam.u0 = 40.0;
  side_cam.v0 = 460.0;
  testing::write_sequence(side_dir, side_cam, flights, kFrames, kRate, 12);
  CameraView side;
  side.mm_per_px = 0.1;
  side.origin_px = std::array<double, 2>{40.0, 460.0};
  const Velocities r = track(front_dir, {}, front_view(), side, side_dir);
  ASSERT_TRUE(r.tracks.y_measured);
  ASSERT_EQ(r.v.size(), 2u);
  for (const auto& v : r.v) {
    const Flight& f = flights[static_cast<std::size_t>(v.grain - 1)];
    expect_flight(v, f, 0.01, 0.02, "side");
    std::printf("[accuracy] side grain %d: VY %+.3f %% (Eq. 37-40), %+.3f %% (fit)\n", v.grain,
                100.0 * (v.two_frame[1] - f.vy) / std::fabs(f.vy), 100.0 * (v.fit[1].slope - f.vy) / std::fabs(f.vy));
    EXPECT_NEAR(v.two_frame[1], f.vy, 0.02 * std::fabs(f.vy)) << "grain " << v.grain;
    EXPECT_NEAR(v.fit[1].slope, f.vy, 0.02 * std::fabs(f.vy)) << "grain " << v.grain;
  }
  // Y positions in the side camera's world frame.
  EXPECT_NEAR(r.tracks.tracks[0].frames.front().position.y(), 12e-3, 0.05e-3);
}

void expect_input_error(const fs::path& dir, const std::string& file, const std::string& words) {
  try {
    track(dir);
    FAIL() << "expected InputError for " << file;
  } catch (const InputError& e) {
    EXPECT_NE(e.path().find(file), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(GrainTracker, RejectsBadSequencesNamingTheFrame) {
  const Camera cam;
  const std::vector<Flight> apart = {Flight{15.0, 0, 20.0, 0.1, 0, 0, 0, 0}, Flight{35.0, 0, 20.0, 0.1, 0, 0, 0, 0}};
  {
    const fs::path dir = scratch("unreadable");
    testing::write_sequence(dir, cam, apart, 6, kRate, 1);
    std::ofstream(dir / "frame_0003.png", std::ios::trunc) << "not a png";
    expect_input_error(dir, "frame_0003.png", "cannot read the image");
  }
  {
    const fs::path dir = scratch("size");
    testing::write_sequence(dir, cam, apart, 6, kRate, 1);
    Camera small = cam;
    small.width = 600;
    testing::write_sequence(dir / "tmp", small, apart, 1, kRate, 1);
    fs::rename(dir / "tmp" / "frame_0000.png", dir / "frame_0004.png");
    fs::remove_all(dir / "tmp");
    expect_input_error(dir, "frame_0004.png", "600x480");
  }
  {
    const fs::path dir = scratch("one_grain");
    testing::write_sequence(dir, cam, std::vector<Flight>{apart[0]}, 6, kRate, 1);
    expect_input_error(dir, "frame_0000.png", "fewer than two grains");
  }
  {
    const fs::path dir = scratch("three");
    const std::vector<Flight> three = {apart[0], apart[1], Flight{25.0, 0, 33.0, 0.1, 0, 0, 0, 0}};
    testing::write_sequence(dir, cam, three, 6, kRate, 1);
    expect_input_error(dir, "frame_0000.png", "3 dark blobs");
  }
  {
    // Overlapping in every frame: one silhouette throughout.
    const fs::path dir = scratch("always_touching");
    testing::write_sequence(dir, cam, std::vector<Flight>{Flight{20.0, 0, 20.0, 0, 0, 0, 0, 0},
                                                          Flight{30.5, 0, 20.0, 0, 0, 0, 0, 0}},
                            6, kRate, 1);
    expect_input_error(dir, "frame_0000.png", "two separate grains");
  }
}

}  // namespace
}  // namespace cordem::vision
