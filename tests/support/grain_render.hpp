// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Test helper: renders back-lit high-speed frames of wedge grains in known free flight, with uneven
// light, optical blur, noise and 8- or 16-bit quantisation, so the tracker can be checked against the
// motion that made the pictures.
#pragma once

#include "geometry/wedge_grain.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

namespace cordem::testing {

/// A disk of the silhouette: a along the long axis, b across it, radius r (mm), about the silhouette's
/// area centroid.
struct Disk {
  double a = 0.0;
  double b = 0.0;
  double r = 0.0;
};

/// Area and centroid along a of a union of disks: exact along a (each row is a union of intervals),
/// midpoint rule across with `rows` rows. Independent of OpenCV and of the tracker.
inline std::pair<double, double> union_area_and_centroid_a(const std::vector<Disk>& disks, int rows = 20000) {
  double bmin = 1e300;
  double bmax = -1e300;
  for (const Disk& d : disks) {
    bmin = std::min(bmin, d.b - d.r);
    bmax = std::max(bmax, d.b + d.r);
  }
  const double db = (bmax - bmin) / rows;
  double area = 0.0;
  double moment = 0.0;
  std::vector<std::pair<double, double>> iv;
  for (int k = 0; k < rows; ++k) {
    const double b = bmin + (k + 0.5) * db;
    iv.clear();
    for (const Disk& d : disks) {
      const double h2 = d.r * d.r - (b - d.b) * (b - d.b);
      if (h2 > 0.0) iv.emplace_back(d.a - std::sqrt(h2), d.a + std::sqrt(h2));
    }
    std::sort(iv.begin(), iv.end());
    double lo = 0.0;
    double hi = 0.0;
    bool open = false;
    auto close = [&] {
      area += (hi - lo) * db;
      moment += 0.5 * (hi * hi - lo * lo) * db;
    };
    for (const auto& [l, h] : iv) {
      if (open && l <= hi) {
        hi = std::max(hi, h);
        continue;
      }
      if (open) close();
      lo = l;
      hi = h;
      open = true;
    }
    if (open) close();
  }
  return {area, moment / area};
}

/// The default wedge kernel (docs/grain.md) seen on its broad face: the projection of its spheres,
/// centred on the silhouette's area centroid (the point an image tracker can see). The model is
/// mirror-symmetric across the width, so the centroid lies on the long axis.
inline std::vector<Disk> wedge_silhouette() {
  std::vector<Vec3> c;
  std::vector<double> r;
  geometry::wedge_grain_spheres(geometry::default_wedge_grain_dims(), geometry::kDefaultGrainSpheres,
                                geometry::kDefaultGrainMinRadius, c, r);
  std::vector<Disk> disks;
  for (std::size_t i = 0; i < c.size(); ++i) disks.push_back({c[i].x() * 1e3, c[i].y() * 1e3, r[i] * 1e3});
  const double ca = union_area_and_centroid_a(disks).second;
  for (Disk& d : disks) d.a -= ca;
  return disks;
}

/// Free flight of one silhouette centroid (mm, m/s, rad/s); angle of the long axis right-handed about +Y.
struct Flight {
  double x0 = 0.0;
  double y0 = 0.0;
  double z0 = 0.0;
  double vx = 0.0;
  double vy = 0.0;
  double vz = 0.0;  ///< at t = 0
  double wy = 0.0;
  double angle0 = 0.0;
};

struct Pose {
  double x = 0.0;  // mm
  double y = 0.0;
  double z = 0.0;
  double angle = 0.0;  // rad
};

inline Pose pose_at(const Flight& f, double t, double g = 9.81) {
  return {f.x0 + 1e3 * f.vx * t, f.y0 + 1e3 * f.vy * t, f.z0 + 1e3 * (f.vz * t - 0.5 * g * t * t), f.angle0 + f.wy * t};
}

/// Disk centres of a posed grain in the world plane of a view: (X, Z) for the front, (Y, Z) for the side
/// (from the side the kernel shows its thickness: every sphere centre lies on its mid-plane).
inline std::vector<Disk> posed_disks(const std::vector<Disk>& silhouette, const Pose& p, bool side) {
  std::vector<Disk> out;
  const double c = std::cos(p.angle);
  const double s = std::sin(p.angle);
  for (const Disk& d : silhouette) {
    // Body long axis (cos, -sin) and width axis (sin, cos) in (X, Z): a rotation by angle about +Y.
    const double x = p.x + d.a * c + d.b * s;
    const double z = p.z - d.a * s + d.b * c;
    out.push_back(side ? Disk{p.y, z, d.r} : Disk{x, z, d.r});
  }
  return out;
}

/// Smallest distance between two silhouettes (mm); negative where they overlap.
inline double silhouette_gap(const std::vector<Disk>& one, const std::vector<Disk>& two) {
  double gap = 1e300;
  for (const Disk& a : one)
    for (const Disk& b : two) gap = std::min(gap, std::hypot(a.a - b.a, a.b - b.b) - a.r - b.r);
  return gap;
}

struct Camera {
  int width = 640;
  int height = 480;
  double mm_per_px = 0.08;
  double u0 = 0.0;  // pixel of the world origin
  double v0 = 479.0;
  bool side = false;
  double light = 0.85;       // back light at the centre (full scale 1)
  double vignette = 0.3;     // fall-off towards the corners
  double gradient = 0.15;    // left-right slope
  double opacity = 0.92;     // a kernel lets a little light through
  double blur_sigma_px = 1.2;
  double noise_sd = 0.02;    // of full scale
  int supersample = 4;
  bool sixteen_bit = false;
};

/// Pixel position of a world point of the view.
inline cv::Point2d to_pixel(const Camera& cam, double h_mm, double z_mm) {
  return {cam.u0 + h_mm / cam.mm_per_px, cam.v0 - z_mm / cam.mm_per_px};
}

/// One frame: coverage by supersampling, transmittance, uneven light, blur, noise, quantisation.
inline cv::Mat render_frame(const Camera& cam, const std::vector<std::vector<Disk>>& grains, cv::RNG& rng) {
  const int s = cam.supersample;
  cv::Mat canvas(cam.height * s, cam.width * s, CV_8U, cv::Scalar(255));
  constexpr int kShift = 4;
  constexpr double kUnit = 1 << kShift;
  for (const auto& disks : grains)
    for (const Disk& d : disks) {
      const cv::Point2d p = to_pixel(cam, d.a, d.b);
      const double cu = s * p.x + 0.5 * (s - 1);
      const double cv_ = s * p.y + 0.5 * (s - 1);
      cv::circle(canvas, cv::Point(static_cast<int>(std::lround(cu * kUnit)), static_cast<int>(std::lround(cv_ * kUnit))),
                 static_cast<int>(std::lround(s * d.r / cam.mm_per_px * kUnit)), cv::Scalar(0), cv::FILLED,
                 cv::LINE_8, kShift);
    }
  cv::Mat small;
  cv::resize(canvas, small, cv::Size(cam.width, cam.height), 0, 0, cv::INTER_AREA);
  cv::Mat image(cam.height, cam.width, CV_32F);
  const double cx = 0.5 * (cam.width - 1);
  const double cy = 0.5 * (cam.height - 1);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const double cover = 1.0 - small.at<unsigned char>(y, x) / 255.0;
      const double r2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (cx * cx + cy * cy);
      const double light = cam.light * (1.0 - cam.vignette * r2) * (1.0 + cam.gradient * (x - cx) / cx);
      image.at<float>(y, x) = static_cast<float>(light * (1.0 - cam.opacity * cover));
    }
  if (cam.blur_sigma_px > 0.0) cv::GaussianBlur(image, image, cv::Size(0, 0), cam.blur_sigma_px);
  if (cam.noise_sd > 0.0) {
    cv::Mat noise(image.size(), CV_32F);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, cam.noise_sd);
    image += noise;
  }
  cv::Mat out;
  if (cam.sixteen_bit)
    image.convertTo(out, CV_16U, 65535.0);
  else
    image.convertTo(out, CV_8U, 255.0);
  return out;
}

/// The silhouettes of all grains at frame time t in one view.
inline std::vector<std::vector<Disk>> scene_at(const std::vector<Disk>& silhouette, std::span<const Flight> flights,
                                               double t, bool side) {
  std::vector<std::vector<Disk>> out;
  for (const Flight& f : flights) out.push_back(posed_disks(silhouette, pose_at(f, t), side));
  return out;
}

/// Writes frames frame_0000.EXT ... of the flights into dir; frame i is at t = i / rate.
inline void write_sequence(const std::filesystem::path& dir, const Camera& cam, std::span<const Flight> flights,
                           int frames, double rate, unsigned seed, const std::string& ext = "png") {
  std::filesystem::create_directories(dir);
  const std::vector<Disk> silhouette = wedge_silhouette();
  cv::RNG rng(seed);
  for (int i = 0; i < frames; ++i) {
    const cv::Mat img = render_frame(cam, scene_at(silhouette, flights, i / rate, cam.side), rng);
    const auto file = dir / fmt::format("frame_{:04d}.{}", i, ext);
    if (!cv::imwrite(file.string(), img)) throw std::runtime_error("cannot write " + file.string());
  }
}

}  // namespace cordem::testing
