// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "io/csv.hpp"
#include "core/error.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace cordem::io {
namespace {

TEST(CsvTable, ParsesHeaderRowsAndComments) {
  auto t = CsvTable::parse("# units: m\nx, y\n1,2\n\n3.5,-4e-3\n", "t.csv");
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.preamble().at(0), "units: m");
  EXPECT_EQ(t.column("y"), 1u);
  EXPECT_DOUBLE_EQ(t.number(1, 1), -4e-3);
  EXPECT_EQ(t.line_of(1), 5);
}

TEST(CsvTable, ErrorsNameFileLineAndColumn) {
  auto t = CsvTable::parse("a,b\n1,nan\n2,x\n", "d.csv");
  try {
    t.number(0, 1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "d.csv:2: b: 'nan' is not finite");
  }
  EXPECT_THROW(t.number(1, 1), InputError);
  EXPECT_THROW(t.column("c"), InputError);
  EXPECT_THROW(CsvTable::parse("a,b\n1\n", "e.csv"), InputError);
  EXPECT_THROW(CsvTable::parse("", "f.csv"), InputError);
}

TEST(ExactInteger, AcceptsIntegersUpToTwoToThe53) {
  EXPECT_EQ(exact_integer(-42.0), -42L);
  EXPECT_EQ(exact_integer(9007199254740992.0), 9007199254740992L);
  EXPECT_FALSE(exact_integer(9007199254740994.0));  // an integer, but one of every other beyond 2^53
  EXPECT_FALSE(exact_integer(1.7e125));
  EXPECT_FALSE(exact_integer(0.5));
  EXPECT_FALSE(exact_integer(std::nan("")));
  EXPECT_FALSE(exact_integer(-HUGE_VAL));
}

TEST(FormatDouble, RoundTrips) {
  const double v = 0.1 + 0.2;
  EXPECT_EQ(std::stod(format_double(v)), v);
}

}  // namespace
}  // namespace cordem::io
