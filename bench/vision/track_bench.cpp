// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Time to track a 48-frame 640x480 sequence (docs/laboratory.md: the issue asks for under 1 s):
// reading the PNG files, background, silhouettes, moments, identities, per background method.
#include "support/grain_render.hpp"
#include "vision/grain_tracker.hpp"

#include <benchmark/benchmark.h>

#include <filesystem>
#include <numbers>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;

// Rendered once per run, removed at exit.
struct Sequence {
  fs::path dir = fs::temp_directory_path() / ("cordem-track-bench-" + std::to_string(::getpid()));
  Sequence() {
    const std::vector<cordem::testing::Flight> flights = {
        {18.0, 0.0, 24.0, -0.28, 0.0, -0.62, 24.0, 0.0},
        {33.0, 0.0, 24.0, 0.31, 0.0, -0.57, -21.0, std::numbers::pi}};
    cordem::testing::write_sequence(dir, cordem::testing::Camera{}, flights, 48, 4000.0, 1);
  }
  ~Sequence() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

const fs::path& sequence() {
  static const Sequence s;
  return s.dir;
}

void track(benchmark::State& state, const char* background) {
  cordem::vision::RepeatSequence seq;
  seq.repeat = "1";
  seq.dir = sequence();
  cordem::vision::CameraView front;
  front.mm_per_px = 0.08;
  cordem::vision::TrackerOptions opt;
  opt.frame_rate_hz = 4000.0;
  opt.segment.background = background;
  for (auto _ : state) {
    seq.frames = cordem::vision::list_frames(seq.dir);
    auto r = cordem::vision::track_repeat(seq, front, std::nullopt, opt, {});
    benchmark::DoNotOptimize(r);
  }
  state.counters["frames"] = 48;
}

void BM_Track48Frames640x480Local(benchmark::State& state) { track(state, "local"); }
void BM_Track48Frames640x480Median(benchmark::State& state) { track(state, "median"); }
BENCHMARK(BM_Track48Frames640x480Local)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Track48Frames640x480Median)->Unit(benchmark::kMillisecond);

}  // namespace
