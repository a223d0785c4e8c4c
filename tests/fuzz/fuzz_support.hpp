// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Shared by the libFuzzer targets: one input split into the files a reader needs, and the rule that the only
// acceptable way to refuse an input is cordem::InputError.
#pragma once

#include "core/error.hpp"

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace cordem::fuzz {

/// Separates the files of a multi-file input (a line of its own, so seeds stay readable text).
inline constexpr std::string_view kFileSeparator = "\n--8<--\n";

/// The input as text, split into exactly `count` parts at kFileSeparator (missing parts are empty, the last part
/// keeps any further separators).
inline std::vector<std::string> split_files(const std::uint8_t* data, std::size_t size, std::size_t count) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (parts.size() + 1 < count) {
    const std::size_t at = all.find(kFileSeparator, start);
    if (at == std::string_view::npos) break;
    parts.emplace_back(all.substr(start, at - start));
    start = at + kFileSeparator.size();
  }
  parts.emplace_back(start <= all.size() ? all.substr(start) : std::string_view{});
  parts.resize(count);
  return parts;
}

/// A folder private to this fuzzing process, emptied for every input, for readers that take paths.
class ScratchFolder {
 public:
  ScratchFolder()
      : path_(std::filesystem::temp_directory_path() / ("cordem-fuzz-" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  ~ScratchFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  const std::filesystem::path& path() const { return path_; }

  /// Removes what the previous input left, then writes each (name, content) pair.
  void reset(const std::vector<std::pair<std::string, std::string>>& files) const {
    for (const auto& entry : std::filesystem::directory_iterator(path_)) std::filesystem::remove_all(entry.path());
    for (const auto& [name, content] : files) std::ofstream(path_ / name, std::ios::binary) << content;
  }

 private:
  std::filesystem::path path_;
};

/// Runs one reader call. InputError is the reader refusing the input, which is correct; anything else escapes to
/// libFuzzer, which reports it (an uncaught exception aborts) together with every sanitizer finding.
template <class Read>
void expect_accept_or_input_error(Read&& read) {
  try {
    read();
  } catch (const InputError&) {
  }
}

}  // namespace cordem::fuzz
