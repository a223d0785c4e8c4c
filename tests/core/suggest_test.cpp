// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "core/suggest.hpp"

#include <gtest/gtest.h>

namespace cordem {
namespace {

TEST(EditDistance, TextbookValues) {
  // Levenshtein's classic pair: k->s, e->i, insert g.
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  // Optimal string alignment differs from unrestricted Damerau-Levenshtein here (3, not 2): a substring
  // may not be edited again after a transposition.
  EXPECT_EQ(edit_distance("ca", "abc"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
  EXPECT_EQ(edit_distance("simualte", "simulate"), 1u);  // one transposition
  EXPECT_EQ(edit_distance("Duration", "duration"), 0u);
}

TEST(EditDistance, IsSymmetric) {
  const char* words[] = {"duraton", "duration", "velcity", "velocity", "ab", "ba", "", "x"};
  for (const char* a : words)
    for (const char* b : words) EXPECT_EQ(edit_distance(a, b), edit_distance(b, a)) << a << " " << b;
}

TEST(NearestName, SuggestsTheIntendedNameAndNothingFarOff) {
  const std::vector<std::string> flags{"--angle", "--velocity", "--cor", "--repeats"};
  EXPECT_EQ(nearest_name("--velcity", flags).value_or(""), "--velocity");
  EXPECT_EQ(nearest_name("--repaets", flags).value_or(""), "--repeats");
  EXPECT_FALSE(nearest_name("--output-format", flags).has_value());
  EXPECT_EQ(did_you_mean("duraton", {"time_step", "duration"}), " (did you mean 'duration'?)");
  EXPECT_EQ(did_you_mean("zzz", {"duration"}), "");
}

}  // namespace
}  // namespace cordem
