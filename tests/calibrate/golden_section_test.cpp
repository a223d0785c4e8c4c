// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The golden-section step against the paper's Table 3 (60 deg, 0.9 m/s, e_K = 0.438).
#include "calibrate/golden_section.hpp"
#include "io/csv.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <map>

namespace cordem::calibrate {
namespace {

// F values of the paper's Table 3, by iteration: {a, F(a)}, {b, F(b)}.
struct PaperIteration {
  double a, f_a, b, f_b;
};
std::vector<PaperIteration> paper_table3() {
  const auto t = io::CsvTable::read(testing::source_dir() / "data/paper/table3_golden_section.csv");
  std::map<int, std::vector<std::pair<double, double>>> rows;
  for (std::size_t r = 0; r < t.rows(); ++r)
    rows[static_cast<int>(t.number(r, t.column("iteration")))].push_back(
        {t.number(r, t.column("input_cor")), t.number(r, t.column("calculated_energetic_cor"))});
  std::vector<PaperIteration> out;
  for (auto& [it, v] : rows) {
    EXPECT_EQ(v.size(), 2u);
    out.push_back({v[0].first, v[0].second, v[1].first, v[1].second});
  }
  return out;
}

// The ranges the paper prints (Section 4.2.1), the oracle of this test.
const std::vector<Interval> kPaperRanges = {{0.3285, 0.5475}, {0.412, 0.5475}, {0.412, 0.4956}, {0.443, 0.4956}};

TEST(GoldenSection, InitialRangeIsPaperRangeClippedToOne) {
  const Interval r = initial_range(0.438);
  EXPECT_NEAR(r.low, 0.3285, 1e-12);
  EXPECT_NEAR(r.high, 0.5475, 1e-12);
  EXPECT_DOUBLE_EQ(initial_range(0.9).high, 1.0);
}

TEST(GoldenSection, EachStepFromThePapersRangeReproducesItsNextRange) {
  const auto table = paper_table3();
  ASSERT_EQ(table.size(), 3u);
  for (std::size_t i = 0; i < table.size(); ++i) {
    const GoldenPoints p = golden_points(kPaperRanges[i]);
    // The paper rounds its points to three decimals.
    EXPECT_NEAR(p.a, table[i].a, 1e-3) << "iteration " << i + 1;
    EXPECT_NEAR(p.b, table[i].b, 1e-3) << "iteration " << i + 1;
    const Interval next = golden_next(kPaperRanges[i], p, table[i].f_a, table[i].f_b);
    EXPECT_NEAR(next.low, kPaperRanges[i + 1].low, 1e-3) << "iteration " << i + 1;
    EXPECT_NEAR(next.high, kPaperRanges[i + 1].high, 1e-3) << "iteration " << i + 1;
  }
}

TEST(GoldenSection, ChainedFromTheInitialRangeKeepsThePapersDecisions) {
  // Propagating cordem's own unrounded ranges takes the same side at every iteration; the ends
  // drift from the paper's rounded ones by at most 0.0011 (0.4441 against its 0.443 after the
  // third step, because the paper computed from rounded ranges).
  const auto table = paper_table3();
  Interval range = initial_range(0.438);
  for (std::size_t i = 0; i < table.size(); ++i) {
    const GoldenPoints p = golden_points(range);
    const Interval next = golden_next(range, p, table[i].f_a, table[i].f_b);
    const bool kept_upper_paper = kPaperRanges[i + 1].high == kPaperRanges[i].high;
    EXPECT_EQ(next.high == range.high, kept_upper_paper) << "iteration " << i + 1;
    EXPECT_NEAR(next.low, kPaperRanges[i + 1].low, 1.2e-3);
    EXPECT_NEAR(next.high, kPaperRanges[i + 1].high, 1.2e-3);
    range = next;
  }
}

TEST(GoldenSection, TieKeepsTheLowerPart) {
  const Interval r{0.2, 0.6};
  const GoldenPoints p = golden_points(r);
  const Interval next = golden_next(r, p, p.a + 0.01, p.b - 0.01);
  EXPECT_DOUBLE_EQ(next.low, r.low);
  EXPECT_DOUBLE_EQ(next.high, p.b);
}

TEST(GoldenSection, APointWithoutAValueCountsAsTheFartherOne) {
  // No valid repeat at a point: it cannot be the input closest to reproducing itself, however far the other is.
  const Interval r{0.3, 0.5};
  const GoldenPoints p = golden_points(r);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Interval a_missing = golden_next(r, p, nan, p.b + 0.2);
  EXPECT_DOUBLE_EQ(a_missing.low, p.a);
  EXPECT_DOUBLE_EQ(a_missing.high, r.high);
  const Interval b_missing = golden_next(r, p, p.a + 0.2, nan);
  EXPECT_DOUBLE_EQ(b_missing.low, r.low);
  EXPECT_DOUBLE_EQ(b_missing.high, p.b);
  const Interval both = golden_next(r, p, nan, nan);  // a tie
  EXPECT_DOUBLE_EQ(both.low, r.low);
  EXPECT_DOUBLE_EQ(both.high, p.b);
}

}  // namespace
}  // namespace cordem::calibrate
