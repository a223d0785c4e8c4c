// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// CSV tables with a header line: every cell remembers its line so errors can name file, line and column.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cordem::io {

class CsvTable {
 public:
  /// Parses text; '#' lines and blank lines are skipped; the first other line is the header.
  static CsvTable parse(std::string_view text, std::string source_name);
  /// Reads and parses a file; throws InputError if it cannot be read or has no header.
  static CsvTable read(const std::filesystem::path& path);

  const std::string& source() const { return source_; }
  const std::vector<std::string>& header() const { return header_; }
  std::size_t rows() const { return cells_.size(); }
  /// Index of a column by exact (trimmed) name, if present.
  std::optional<std::size_t> find_column(std::string_view name) const;
  /// Index of a column; throws InputError naming the file and the missing column.
  std::size_t column(std::string_view name) const;
  long line_of(std::size_t row) const { return lines_[row]; }
  const std::string& cell(std::size_t row, std::size_t col) const { return cells_[row][col]; }
  /// Cell as a finite double; throws InputError (file:line: column: ...) if empty, malformed or not finite.
  double number(std::size_t row, std::size_t col) const;
  /// Comment lines ('#...') seen before the header, without the '#', trimmed.
  const std::vector<std::string>& preamble() const { return preamble_; }

 private:
  std::string source_;
  std::vector<std::string> header_;
  std::vector<std::string> preamble_;
  std::vector<std::vector<std::string>> cells_;
  std::vector<long> lines_;
};

/// The text without leading and trailing spaces, tabs and carriage returns (CRLF files).
std::string_view trim(std::string_view s);

/// The value as an integer, if it is one that a double holds exactly (|v| <= 2^53); an id or a count
/// read as a number beyond that is an input error, and beyond long's range even converting it is
/// undefined behaviour.
std::optional<long> exact_integer(double value);

/// Formats a double with round-trip precision (shortest representation that reads back exactly).
std::string format_double(double value);

/// Joins fields with commas; fields are written as given (callers avoid commas in text fields).
std::string csv_line(const std::vector<std::string>& fields);

}  // namespace cordem::io
