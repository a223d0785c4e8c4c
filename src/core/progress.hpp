// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Progress of a long run on stderr: a bar with ETA on a terminal, plain lines otherwise. Used by every
// command that can run for more than a moment (calibrate, sweep, collide, simulate).
#pragma once

#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

namespace cordem {

enum class ProgressMode { automatic, bar, lines, none };

/// Thread-safe counter of planned and finished work. Plans can be estimates that the drivers correct as
/// they go (a calibration does not know how many simulations a condition needs): the display therefore
/// shows a percentage that never goes back and a count of finished work, never a total that would jump.
/// Nothing is shown for the first two seconds, so quick runs stay silent.
class Progress {
 public:
  static constexpr double kSilentSeconds = 2.0;
  /// label starts each line ("calibrate", "sweep"); unit names what is counted ("simulations", "steps").
  Progress(ProgressMode mode, std::FILE* out, std::string label = "calibrate", std::string unit = "simulations",
           double silent_seconds = kSilentSeconds);
  /// Adds to (or, negative, removes from) the planned total; `estimate` marks it approximate.
  void plan(long amount, bool estimate);
  /// One unit finished; from_journal when it was not recomputed (journal hits cost no time in the ETA).
  void finished(bool from_journal);
  /// For work measured as a position (steps of a run): `done` units are finished.
  void reached(long done);
  /// Final line (and the end of the bar), if anything was shown.
  void done();

 private:
  double silent_seconds_;
  void draw(bool force);
  ProgressMode mode_;
  std::FILE* out_;
  std::string label_;
  std::string unit_;
  std::mutex mutex_;
  long planned_ = 0;
  long done_ = 0;
  long from_journal_ = 0;
  bool estimate_ = false;
  bool shown_ = false;
  double shown_fraction_ = 0.0;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  long last_line_decile_ = -1;
};

/// "1 h 02 min", "3 min 10 s", "42 s".
std::string format_duration(double seconds);

}  // namespace cordem
