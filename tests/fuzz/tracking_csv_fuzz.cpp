// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Fuzz target: laboratory tracking CSV, through everything `cordem track` computes from it (tracks, velocities,
// their summary and the CSV and JSON outputs). The file must declare its units, as no options are given.
#include "analysis/tracking.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  cordem::fuzz::expect_accept_or_input_error([&] {
    namespace analysis = cordem::analysis;
    const analysis::TrackOptions options;
    const analysis::TrackSet tracks = analysis::parse_tracks(analysis::parse_lab_csv(text, "tracks.csv"), options);
    const auto velocities = analysis::track_velocities(tracks, options);
    const auto summaries = analysis::summarize_velocities(velocities);
    analysis::velocities_csv(velocities, analysis::ImpactCondition{60.0, 0.9});
    analysis::velocity_summary_csv(summaries);
    analysis::tracking_json(tracks, velocities, summaries, options).dump();
  });
  return 0;
}
