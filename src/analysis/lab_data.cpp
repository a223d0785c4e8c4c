// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Shared pieces of the laboratory tools: CSV files that know their header line, grain ids, quantity names.
#include "analysis/lab_data.hpp"

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/csv.hpp"

#include <fmt/format.h>

namespace cordem::analysis {

namespace {

}  // namespace

std::string to_lower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

std::optional<std::size_t> LabCsv::find(std::string_view name) const {
  const std::string wanted = to_lower(name);
  for (std::size_t i = 0; i < table.header().size(); ++i)
    if (to_lower(table.header()[i]) == wanted) return i;
  return std::nullopt;
}

std::size_t LabCsv::require(std::string_view name) const {
  if (auto c = find(name)) return *c;
  throw InputError(path(), header_line, std::string(name), "missing column");
}

LabCsv parse_lab_csv(std::string_view text, std::string source) {
  LabCsv csv{io::CsvTable::parse(text, source), 0, {}};
  // io::CsvTable keeps the preamble text but not its line numbers; the same scan as its parser
  // (blank lines skipped, '#' lines before the header) recovers them.
  long line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::string_view line =
        io::trim(text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos));
    ++line_no;
    pos = (nl == std::string_view::npos) ? text.size() + 1 : nl + 1;
    if (line.empty()) continue;
    if (line.front() == '#') {
      csv.preamble.emplace_back(line_no, std::string(io::trim(line.substr(1))));
      continue;
    }
    csv.header_line = line_no;
    break;
  }
  return csv;
}

LabCsv read_lab_csv(const std::filesystem::path& path) { return parse_lab_csv(read_file(path), path.string()); }

int parse_grain_id(const LabCsv& csv, std::size_t row, std::size_t col) {
  const std::string& s = csv.table.cell(row, col);
  // The paper's experiment has exactly two grains; "grain1" is accepted because the JSON keys use it.
  const std::string lower = to_lower(s);
  if (lower == "1" || lower == "grain1") return 1;
  if (lower == "2" || lower == "grain2") return 2;
  throw InputError(csv.path(), csv.table.line_of(row), csv.table.header()[col],
                   fmt::format("unknown grain id '{}' (expected 1 or 2)", s));
}

}  // namespace cordem::analysis
