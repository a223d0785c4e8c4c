// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Crash-safe journal of finished simulations: one atomically written file per simulation.
#pragma once

#include "calibrate/forward_model.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

namespace cordem::calibrate {

/// Text form of an Evaluation with round-trip doubles (NaN allowed), and its parser.
std::string format_evaluation(const Evaluation& ev);
/// Returns nothing when the text is not a complete entry.
std::optional<Evaluation> parse_evaluation(const std::string& text);
/// Fields an entry may lack (added after the first journals were written); they read as NaN.
bool optional_evaluation_field(std::string_view name);

/// Whether an entry's text (description and result lines) is complete; entries that are not
/// are removed when the journal is opened. The default accepts what parse_evaluation accepts.
using EntryCheck = std::function<bool(const std::string& text)>;

/// The journal folder holds manifest.txt (the inputs that determine every result) and one
/// <key>.sim per finished simulation, each written by write_file_atomic (temporary file,
/// fsync, rename), so a kill at any moment leaves only complete entries. One file per
/// simulation rather than one appended log: the folder's contents then do not depend on the
/// order in which simulations finished, so a resumed campaign ends byte-identical.
class Journal {
 public:
  /// Opens (creating) the folder. When an existing manifest differs from `manifest`, every
  /// entry is discarded and `message` says which manifest lines changed.
  Journal(std::filesystem::path dir, const std::string& manifest, std::string& message, EntryCheck complete = {});

  std::optional<Evaluation> find(const std::string& key) const;
  /// Records a finished simulation; `description` (the inputs, readable) is stored beside it.
  void record(const std::string& key, const std::string& description, const Evaluation& ev);
  /// The same for any result written as name=value lines (cordem sweep's rows). find_text returns
  /// the entry's description and result lines; readers pick the names they need.
  std::optional<std::string> find_text(const std::string& key) const;
  void record_text(const std::string& key, const std::string& description, const std::string& result);
  std::size_t loaded_entries() const { return loaded_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  mutable std::mutex mutex_;
  std::map<std::string, std::string> entries_;  // key -> text after the header line
  std::size_t loaded_ = 0;
};

}  // namespace cordem::calibrate
