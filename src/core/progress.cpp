// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Progress display; the ETA counts only recomputed work (journal hits cost nothing).
#include "core/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace cordem {

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  if (s >= 3600) return fmt::format("{} h {:02} min", s / 3600, (s % 3600) / 60);
  if (s >= 60) return fmt::format("{} min {:02} s", s / 60, s % 60);
  return fmt::format("{} s", s);
}

Progress::Progress(ProgressMode mode, std::FILE* out, std::string label, std::string unit, double silent_seconds)
    : silent_seconds_(silent_seconds), mode_(mode), out_(out), label_(std::move(label)), unit_(std::move(unit)) {
  if (mode_ == ProgressMode::automatic) mode_ = ::isatty(::fileno(out_)) ? ProgressMode::bar : ProgressMode::lines;
  start_ = last_draw_ = std::chrono::steady_clock::now();
}

void Progress::plan(long amount, bool estimate) {
  const std::lock_guard lock(mutex_);
  planned_ += amount;
  estimate_ = estimate_ || estimate;
}

void Progress::finished(bool from_journal) {
  const std::lock_guard lock(mutex_);
  ++done_;
  if (from_journal) ++from_journal_;
  draw(false);
}

void Progress::reached(long done) {
  const std::lock_guard lock(mutex_);
  done_ = std::max(done_, done);
  draw(false);
}

void Progress::done() {
  const std::lock_guard lock(mutex_);
  // Silent runs stay silent; a line log that already says 100 % needs no second line.
  if (!shown_ || (mode_ == ProgressMode::lines && shown_fraction_ >= 1.0 && done_ >= planned_)) return;
  planned_ = done_;
  estimate_ = false;
  draw(true);
  if (mode_ == ProgressMode::bar) std::fputc('\n', out_);
  std::fflush(out_);
}

void Progress::draw(bool force) {
  if (mode_ == ProgressMode::none) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (!force && elapsed < silent_seconds_) return;
  const long planned = std::max(planned_, done_);
  // A corrected plan must not move the display backwards: the shown fraction only grows, and an
  // estimated plan stays below 1 until the run says it is done.
  const double fraction = planned > 0 ? static_cast<double>(done_) / static_cast<double>(planned) : 0.0;
  shown_fraction_ = force ? 1.0 : std::max(shown_fraction_, std::min(fraction, estimate_ ? 0.99 : 1.0));
  const long computed = done_ - from_journal_;
  const double computed_fraction = shown_fraction_ * (1.0 - static_cast<double>(from_journal_) / std::max(1.0, static_cast<double>(done_)));
  const double eta = computed > 0 && computed_fraction > 0 ? elapsed * (1.0 - shown_fraction_) / computed_fraction : NAN;
  const std::string journal = from_journal_ > 0 ? fmt::format(", {} from the journal", from_journal_) : "";
  const std::string eta_text = force ? "0 s" : (estimate_ ? "~" : "") + format_duration(eta);
  const int percent = static_cast<int>(std::floor(100.0 * shown_fraction_));
  if (mode_ == ProgressMode::bar) {
    if (!force && shown_ && now - last_draw_ < std::chrono::milliseconds(200)) return;
    last_draw_ = now;
    shown_ = true;
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(std::lround(kWidth * shown_fraction_));
    fmt::print(out_, "\r{}: [{}{}] {:3d} % ({} {}{}), elapsed {}, ETA {}   ", label_,
               std::string(static_cast<std::size_t>(filled), '#'), std::string(static_cast<std::size_t>(kWidth - filled), '.'),
               percent, done_, unit_, journal, format_duration(elapsed), eta_text);
    std::fflush(out_);
    return;
  }
  // Plain lines: one per tenth of the plan or every 10 s, so a log stays short.
  const long decile = static_cast<long>(10 * shown_fraction_);
  if (!force && shown_ && decile == last_line_decile_ && now - last_draw_ < std::chrono::seconds(10)) return;
  last_line_decile_ = decile;
  last_draw_ = now;
  shown_ = true;
  fmt::print(out_, "{}: {:3d} % ({} {}{}), elapsed {}, ETA {}\n", label_, percent, done_, unit_, journal,
             format_duration(elapsed), eta_text);
  std::fflush(out_);
}

}  // namespace cordem
