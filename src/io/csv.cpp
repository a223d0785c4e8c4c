// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "io/csv.hpp"

#include "core/atomic_file.hpp"
#include "core/error.hpp"

#include <charconv>
#include <cmath>

#include <fmt/format.h>

namespace cordem::io {

namespace {

std::vector<std::string> split_fields(std::string_view line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.emplace_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

CsvTable CsvTable::parse(std::string_view text, std::string source_name) {
  CsvTable table;
  table.source_ = std::move(source_name);
  long line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::string_view raw = text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    ++line_no;
    pos = (nl == std::string_view::npos) ? text.size() + 1 : nl + 1;
    const std::string_view line = trim(raw);
    if (line.empty()) continue;
    if (line.front() == '#') {
      if (table.header_.empty()) table.preamble_.emplace_back(trim(line.substr(1)));
      continue;
    }
    if (line.find('\0') != std::string_view::npos)
      throw InputError(table.source_, line_no, "", "binary data in a CSV file");
    auto fields = split_fields(line);
    if (table.header_.empty()) {
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (fields[i].empty()) throw InputError(table.source_, line_no, "", fmt::format("header column {} has no name", i + 1));
        for (std::size_t j = 0; j < i; ++j)
          if (fields[j] == fields[i]) throw InputError(table.source_, line_no, fields[i], "duplicate column name");
      }
      table.header_ = std::move(fields);
      continue;
    }
    if (fields.size() != table.header_.size())
      throw InputError(table.source_, line_no, "",
                       fmt::format("{} fields, but the header has {}", fields.size(), table.header_.size()));
    table.cells_.push_back(std::move(fields));
    table.lines_.push_back(line_no);
  }
  if (table.header_.empty()) throw InputError(table.source_, 0, "", "no header line (empty CSV file)");
  return table;
}

CsvTable CsvTable::read(const std::filesystem::path& path) { return parse(read_file(path), path.string()); }

std::optional<std::size_t> CsvTable::find_column(std::string_view name) const {
  for (std::size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == name) return i;
  return std::nullopt;
}

std::size_t CsvTable::column(std::string_view name) const {
  if (auto c = find_column(name)) return *c;
  throw InputError(source_, 1, std::string(name), "missing column");
}

double CsvTable::number(std::size_t row, std::size_t col) const {
  const std::string& s = cells_[row][col];
  const std::string& key = header_[col];
  if (s.empty()) throw InputError(source_, lines_[row], key, "empty value");
  double value = 0.0;
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (*first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec != std::errc() || ptr != last)
    throw InputError(source_, lines_[row], key, fmt::format("'{}' is not a number", s));
  if (!std::isfinite(value)) throw InputError(source_, lines_[row], key, fmt::format("'{}' is not finite", s));
  return value;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::optional<long> exact_integer(double value) {
  constexpr double kLargestExact = 9007199254740992.0;  // 2^53
  if (!(std::abs(value) <= kLargestExact) || value != std::floor(value)) return std::nullopt;
  return static_cast<long>(value);
}

std::string format_double(double value) { return fmt::format("{}", value); }

std::string csv_line(const std::vector<std::string>& fields) {
  std::string out;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i) out += ',';
    out += fields[i];
  }
  out += '\n';
  return out;
}

}  // namespace cordem::io
