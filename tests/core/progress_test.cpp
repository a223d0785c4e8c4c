// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "core/progress.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

namespace cordem {
namespace {

// What a Progress wrote to its stream; the buffer belongs to us once the stream is closed.
struct Captured {
  char* buffer = nullptr;
  std::size_t size = 0;
  std::FILE* file = ::open_memstream(&buffer, &size);
  Captured() = default;
  Captured(const Captured&) = delete;
  Captured& operator=(const Captured&) = delete;
  ~Captured() {
    if (file) std::fclose(file);
    std::free(buffer);
  }
  std::string close() {
    std::fclose(file);
    file = nullptr;
    return std::string(buffer, size);
  }
};

// The percentages of the "sweep: NN % ..." lines, in order.
std::vector<int> percents(const std::string& text) {
  std::vector<int> out;
  const std::string label = "sweep: ";
  for (auto at = text.find(label); at != std::string::npos; at = text.find(label, at + 1))
    out.push_back(std::stoi(text.substr(at + label.size())));
  return out;
}

TEST(Progress, APlanCorrectedUpwardsNeverMovesTheDisplayBack) {
  Captured c;
  {
    Progress p(ProgressMode::lines, c.file, "sweep", "simulations", 0.0);
    p.plan(10, true);
    for (int i = 0; i < 6; ++i) p.finished(false);  // 60 % of the first plan
    p.plan(30, false);                              // the plan was four times too short: 6 of 40 is 15 %
    for (int i = 0; i < 10; ++i) p.finished(false);
    p.done();
  }
  const std::string text = c.close();
  const auto shown = percents(text);
  ASSERT_GE(shown.size(), 3u) << text;
  for (std::size_t i = 1; i < shown.size(); ++i) EXPECT_GE(shown[i], shown[i - 1]) << text;
  EXPECT_EQ(shown.back(), 100);
  for (std::size_t i = 0; i + 1 < shown.size(); ++i) EXPECT_LT(shown[i], 100) << "100 % before the end: " << text;
  EXPECT_NE(text.find("(16 simulations)"), std::string::npos) << text;
}

TEST(Progress, AQuickRunPrintsNothing) {
  Captured c;
  {
    Progress p(ProgressMode::lines, c.file, "sweep", "simulations");
    p.plan(5, false);
    for (int i = 0; i < 5; ++i) p.finished(false);
    p.done();
  }
  EXPECT_EQ(c.close(), "");
}

TEST(Progress, NoneModePrintsNothingEvenWhenForced) {
  Captured c;
  {
    Progress p(ProgressMode::none, c.file, "simulate", "steps", 0.0);
    p.plan(100, false);
    p.reached(50);
    p.done();
  }
  EXPECT_EQ(c.close(), "");
}

TEST(Progress, PositionProgressCountsTheStepsReached) {
  Captured c;
  {
    Progress p(ProgressMode::lines, c.file, "simulate", "steps", 0.0);
    p.plan(1000, false);
    p.reached(500);
    p.reached(400);  // a position never goes back
    p.done();
  }
  const std::string text = c.close();
  EXPECT_NE(text.find("simulate:  50 % (500 steps)"), std::string::npos) << text;
  EXPECT_NE(text.find("simulate: 100 % (500 steps)"), std::string::npos) << text;
}

}  // namespace
}  // namespace cordem
