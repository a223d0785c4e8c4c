// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "calibrate/progress.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <regex>
#include <string>
#include <vector>

namespace cordem::calibrate {
namespace {

struct Captured {
  char* buffer = nullptr;
  std::size_t size = 0;
  std::FILE* file = ::open_memstream(&buffer, &size);
  ~Captured() { std::free(buffer); }
  std::string text() {
    std::fflush(file);
    return std::string(buffer, size);
  }
};

std::vector<int> percents(const std::string& text) {
  std::vector<int> out;
  const std::regex line(R"(sweep: +(\d+) %)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), line); it != std::sregex_iterator(); ++it)
    out.push_back(std::stoi((*it)[1]));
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
  std::fclose(c.file);
  const auto shown = percents(c.text());
  ASSERT_GE(shown.size(), 3u) << c.text();
  for (std::size_t i = 1; i < shown.size(); ++i) EXPECT_GE(shown[i], shown[i - 1]) << c.text();
  EXPECT_EQ(shown.back(), 100);
  for (std::size_t i = 0; i + 1 < shown.size(); ++i) EXPECT_LT(shown[i], 100) << "100 % before the end: " << c.text();
  EXPECT_NE(c.text().find("(16 simulations)"), std::string::npos) << c.text();
}

TEST(Progress, AQuickRunPrintsNothing) {
  Captured c;
  {
    Progress p(ProgressMode::lines, c.file, "sweep", "simulations");
    p.plan(5, false);
    for (int i = 0; i < 5; ++i) p.finished(false);
    p.done();
  }
  std::fclose(c.file);
  EXPECT_EQ(c.text(), "");
}

TEST(Progress, NoneModePrintsNothingEvenWhenForced) {
  Captured c;
  {
    Progress p(ProgressMode::none, c.file, "simulate", "steps", 0.0);
    p.plan(100, false);
    p.reached(50);
    p.done();
  }
  std::fclose(c.file);
  EXPECT_EQ(c.text(), "");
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
  std::fclose(c.file);
  const std::string text = c.text();
  EXPECT_NE(text.find("simulate:  50 % (500 steps)"), std::string::npos) << text;
  EXPECT_NE(text.find("simulate: 100 % (500 steps)"), std::string::npos) << text;
}

}  // namespace
}  // namespace cordem::calibrate
