// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// `cordem track --frames` end to end on rendered repeats: the tracks file it writes gives the same
// velocities through `cordem track TRACKS.csv`, repeats are summarised per grain, VY is not measured
// without a side view, the output feeds `cordem verify`, and bad sequences exit 2 naming the frame.
#include "support/grain_render.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

namespace cordem::testing {
namespace {

namespace fs = std::filesystem;

constexpr double kRate = 4000.0;

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

// Repeat r (1..3): grain 1 VX = -0.28 - 0.01 r, grain 2 VX = 0.31 + 0.01 r; tip to tip, apart from frame 0.
std::vector<Flight> repeat_flights(int r) {
  return {Flight{18.0, 0.0, 24.0, -0.28 - 0.01 * r, 0.0, -0.62, 24.0, 0.0},
          Flight{33.0, 0.0, 24.0, 0.31 + 0.01 * r, 0.0, -0.57, -21.0, std::numbers::pi}};
}

fs::path render_repeats(const std::string& name) {
  const fs::path parent = scratch_dir(name) / "video";
  for (int r = 1; r <= 3; ++r)
    write_sequence(parent / fmt::format("repeat{}", r), Camera{}, repeat_flights(r), 32, kRate,
                   static_cast<unsigned>(100 + r));
  return parent;
}

TEST(CliTrackImages, RepeatsSummarisedAndSameAsTheTracksFile) {
  const fs::path parent = render_repeats("CliTrackImages.Repeats");
  const fs::path out = parent.parent_path() / "out";
  const CommandResult r = run_cordem("track --frames " + quoted(parent) +
                                     " --frame-rate 4000 --mm-per-px 0.08 --json --overlay-every 8 --out " + quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  // VX over the repeats: base -+ 0.01 r for r = 1, 2, 3 -> mean base -+ 0.02, sd 0.01.
  EXPECT_EQ(j["grain1"]["repeats"].get<int>(), 3);
  EXPECT_NEAR(j["grain1"]["v"]["mean"][0].get<double>(), -0.30, 0.003);
  EXPECT_NEAR(j["grain1"]["v"]["sd"][0].get<double>(), 0.01, 0.002);
  EXPECT_NEAR(j["grain2"]["v"]["mean"][0].get<double>(), 0.33, 0.0033);
  EXPECT_NEAR(j["grain1"]["wy"]["mean"].get<double>(), 24.0, 0.48);
  EXPECT_NEAR(j["grain2"]["fit"]["wy"]["mean"].get<double>(), -21.0, 0.42);
  // One camera: VY is null and said to be not measured, never 0.
  EXPECT_TRUE(j["grain1"]["v"]["mean"][1].is_null());
  EXPECT_TRUE(j["grain1"]["fit"]["v"]["mean"][1].is_null());
  EXPECT_EQ(j["not_measured"], nlohmann::json::array({"vy"}));
  ASSERT_EQ(j["images"]["repeats"].size(), 3u);
  EXPECT_EQ(j["images"]["repeats"][0]["repeat"], "repeat1");
  EXPECT_EQ(j["images"]["repeats"][0]["grain1_frames_used"].size(), 32u);
  for (const char* f : {"tracks.csv", "frames.csv", "velocities.csv", "velocity_summary.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  for (int i : {0, 8, 16, 24}) EXPECT_TRUE(fs::exists(out / "overlays" / "repeat2" / fmt::format("frame_{:04d}.png", i)));
  EXPECT_FALSE(fs::exists(out / "overlays" / "repeat2" / "frame_0001.png"));

  // The tracks file alone gives the same JSON (bar the source and what the tracker saw).
  const CommandResult again = run_cordem("track " + quoted(out / "tracks.csv") + " --json");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  nlohmann::json a = nlohmann::json::parse(again.out);
  nlohmann::json b = j;
  b.erase("images");
  EXPECT_EQ(a, b);

  // Text mode says VY is not measured and how long the tracking took.
  const CommandResult text = run_cordem("track --frames " + quoted(parent / "repeat1") + " --frame-rate 4000 --mm-per-px 0.08");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("not measured"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("tracked 32 frames in 1 repeat(s)"), std::string::npos) << text.out;
}

TEST(CliTrackImages, OutputFeedsVerify) {
  const fs::path parent = render_repeats("CliTrackImages.Verify");
  const fs::path out = parent.parent_path() / "out";
  const CommandResult r = run_cordem("track --frames " + quoted(parent / "repeat1") + " " + quoted(parent / "repeat2") +
                                     " " + quoted(parent / "repeat3") +
                                     " --frame-rate 4000 --mm-per-px 0.08 --impact-angle-deg 60 --impact-velocity 0.9"
                                     " --overlay-every 0 --out " + quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(out / "overlays"));
  const fs::path sim = parent.parent_path() / "sim";
  fs::create_directories(sim);
  std::ofstream(sim / "verification.csv") << "impact_angle_deg,impact_velocity_m_s,repeat,grain,vx,vy,vz,wy\n"
                                             "60,0.9,1,1,-0.30,0.01,-0.64,24\n60,0.9,2,1,-0.31,0.00,-0.65,23\n"
                                             "60,0.9,1,2,0.33,0.00,-0.59,-21\n60,0.9,2,2,0.34,-0.01,-0.60,-20\n";
  const CommandResult v =
      run_cordem("verify --simulation " + quoted(sim) + " --experiment " + quoted(out / "velocities.csv") + " --json");
  ASSERT_EQ(v.exit_code, 0) << v.err;
  const nlohmann::json j = nlohmann::json::parse(v.out);
  int vy_rows = 0;
  for (const auto& row : j["rows"]) {
    if (row["quantity"] != "VY") {
      EXPECT_EQ(row["experiment"]["n"].get<int>(), 3) << row.dump();
      continue;
    }
    ++vy_rows;
    // Not measured: no measured values, so nothing is compared (not a comparison against 0).
    EXPECT_EQ(row["experiment"]["n"].get<int>(), 0);
    EXPECT_TRUE(row["difference"].is_null());
  }
  EXPECT_EQ(vy_rows, 2);
}

TEST(CliTrackImages, BadSequencesExitTwoNamingTheFrame) {
  const fs::path dir = scratch_dir("CliTrackImages.Bad");
  const std::vector<Flight> apart = {Flight{15.0, 0, 20.0, 0.1, 0, 0, 0, 0}, Flight{35.0, 0, 20.0, 0.1, 0, 0, 0, 0}};
  write_sequence(dir / "seq", Camera{}, apart, 6, kRate, 1);
  std::ofstream(dir / "seq" / "frame_0002.png", std::ios::trunc) << "broken";
  const CommandResult r = run_cordem("track --frames " + quoted(dir / "seq") + " --frame-rate 4000 --mm-per-px 0.08");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("frame_0002.png"), std::string::npos) << r.err;

  const CommandResult no_scale = run_cordem("track --frames " + quoted(dir / "seq") + " --frame-rate 4000");
  EXPECT_EQ(no_scale.exit_code, 2);
  EXPECT_NE(no_scale.err.find("--mm-per-px"), std::string::npos) << no_scale.err;

  const CommandResult both = run_cordem("track x.csv --frames " + quoted(dir / "seq") + " --frame-rate 4000 --mm-per-px 0.08");
  EXPECT_EQ(both.exit_code, 2);

  const CommandResult wrong_mode = run_cordem("track x.csv --mm-per-px 0.08");
  EXPECT_EQ(wrong_mode.exit_code, 2);
  EXPECT_NE(wrong_mode.err.find("--mm-per-px"), std::string::npos) << wrong_mode.err;

  const CommandResult bad_roi =
      run_cordem("track --frames " + quoted(dir / "seq") + " --frame-rate 4000 --mm-per-px 0.08 --roi 1,2,3");
  EXPECT_EQ(bad_roi.exit_code, 2);
  EXPECT_NE(bad_roi.err.find("--roi"), std::string::npos) << bad_roi.err;
}

}  // namespace
}  // namespace cordem::testing
