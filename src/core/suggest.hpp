// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// "Did you mean ...?" for misspelt keys, flags and subcommands: the message names the nearest valid name.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cordem {

/// Edit distance with adjacent transpositions counted as one edit (optimal string alignment), ignoring case:
/// "simualte" is one edit from "simulate", as a typist would count it.
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The candidate nearest to word, if it is close enough to be the intended one (at most a third of the word's
/// length in edits, and at least one edit is always allowed); ties go to the first candidate.
std::optional<std::string> nearest_name(std::string_view word, const std::vector<std::string>& candidates);

/// " (did you mean 'X'?)" when a near candidate exists, else "".
std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace cordem
