// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Journal entries as small key=value files; loading, validation and invalidation.
#include "calibrate/journal.hpp"

#include "core/atomic_file.hpp"
#include "io/csv.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

namespace cordem::calibrate {

namespace {

constexpr const char* kEntryHeader = "cordem-journal-entry 1";
constexpr const char* kManifestName = "manifest.txt";
constexpr const char* kEntrySuffix = ".sim";

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Named fields of an Evaluation, in file order; the same table drives writing and reading.
template <class F>
void for_each_field(Evaluation& ev, F&& f) {
  f("energetic", ev.energetic);
  f("energetic_direct_work", ev.energetic_direct_work);
  f("kinematic", ev.kinematic);
  f("kinematic_centroid", ev.kinematic_centroid);
  f("kinetic", ev.kinetic);
  const char* axes[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) f(fmt::format("v1{}", axes[i]), ev.v1[static_cast<std::size_t>(i)]);
  for (int i = 0; i < 3; ++i) f(fmt::format("w1{}", axes[i]), ev.w1[static_cast<std::size_t>(i)]);
  for (int i = 0; i < 3; ++i) f(fmt::format("v2{}", axes[i]), ev.v2[static_cast<std::size_t>(i)]);
  for (int i = 0; i < 3; ++i) f(fmt::format("w2{}", axes[i]), ev.w2[static_cast<std::size_t>(i)]);
}

// Fields added after journals were first written: written after steps (so tables derived from the entry order
// keep their columns), read as NaN when an entry lacks them.
template <class F>
void for_each_optional_field(Evaluation& ev, F&& f) {
  f("pairs_max", ev.pairs_max);
  f("damping_scale_k", ev.damping_scale_k);
  f("lever_arm_1", ev.lever_arm_1);
  f("lever_arm_2", ev.lever_arm_2);
}

bool parse_number(const std::string& s, double& v) {
  if (s == "nan" || s == "-nan") {
    v = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && ptr == s.data() + s.size();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

}  // namespace

std::string format_evaluation(const Evaluation& ev_in) {
  Evaluation ev = ev_in;
  std::string out;
  for_each_field(ev, [&](const std::string& name, double& v) { out += fmt::format("{}={}\n", name, io::format_double(v)); });
  out += fmt::format("steps={}\n", ev.steps);
  for_each_optional_field(ev, [&](const std::string& name, double& v) { out += fmt::format("{}={}\n", name, io::format_double(v)); });
  // One line: a note never holds a line break that would end the entry's field early.
  std::string note = ev.cor_note;
  std::replace(note.begin(), note.end(), '\n', ' ');
  out += fmt::format("cor_note={}\n", note);
  return out;
}

bool optional_evaluation_field(std::string_view name) {
  bool found = false;
  Evaluation ev;
  for_each_optional_field(ev, [&](const std::string& field, double&) { found = found || field == name; });
  return found;
}

std::optional<Evaluation> parse_evaluation(const std::string& text) {
  std::map<std::string, std::string> kv;
  for (const auto& line : lines_of(text)) {
    const auto eq = line.find('=');
    if (eq != std::string::npos) kv[line.substr(0, eq)] = line.substr(eq + 1);
  }
  Evaluation ev;
  bool ok = true;
  for_each_field(ev, [&](const std::string& name, double& v) {
    auto it = kv.find(name);
    if (it == kv.end()) {
      ok = false;
      return;
    }
    if (!parse_number(it->second, v)) ok = false;
  });
  for_each_optional_field(ev, [&](const std::string& name, double& v) {
    auto it = kv.find(name);
    if (it != kv.end() && !parse_number(it->second, v)) ok = false;
  });
  auto it = kv.find("steps");
  if (it == kv.end()) return std::nullopt;
  const auto [ptr, ec] = std::from_chars(it->second.data(), it->second.data() + it->second.size(), ev.steps);
  if (!ok || ec != std::errc() || ptr != it->second.data() + it->second.size()) return std::nullopt;
  // Entries written before cor_note existed have none: they read as an empty note.
  if (auto note = kv.find("cor_note"); note != kv.end()) ev.cor_note = note->second;
  return ev;
}

Journal::Journal(std::filesystem::path dir, const std::string& manifest, std::string& message, EntryCheck complete)
    : dir_(std::move(dir)) {
  if (!complete) complete = [](const std::string& text) { return parse_evaluation(text).has_value(); };
  namespace fs = std::filesystem;
  fs::create_directories(dir_);
  const fs::path manifest_path = dir_ / kManifestName;
  bool valid = true;
  if (fs::exists(manifest_path)) {
    const std::string old = slurp(manifest_path);
    if (old != manifest) {
      valid = false;
      std::vector<std::string> changed;
      const auto old_lines = lines_of(old), new_lines = lines_of(manifest);
      std::map<std::string, std::string> old_kv;
      for (const auto& l : old_lines) old_kv[l.substr(0, l.find('='))] = l;
      for (const auto& l : new_lines) {
        const std::string key = l.substr(0, l.find('='));
        auto found = old_kv.find(key);
        if (found == old_kv.end() || found->second != l) changed.push_back(key);
      }
      std::size_t stale = 0;
      for (const auto& e : fs::directory_iterator(dir_))
        if (e.path().extension() == kEntrySuffix) ++stale;
      message = fmt::format(
          "the journal in {} was recorded for different inputs (changed: {}); its {} finished "
          "simulations are discarded and the campaign starts afresh",
          dir_.string(), changed.empty() ? std::string("manifest format") : fmt::format("{}", fmt::join(changed, ", ")),
          stale);
    }
  }
  // Temporaries left by a kill during write_file_atomic are never complete entries.
  remove_stale_temporaries(dir_);
  std::vector<fs::path> to_remove;
  for (const auto& e : fs::directory_iterator(dir_)) {
    const fs::path& p = e.path();
    if (is_atomic_temporary(p) || p.extension() != kEntrySuffix) continue;
    if (!valid) {
      to_remove.push_back(p);
      continue;
    }
    const std::string text = slurp(p);
    const std::string header = std::string(kEntryHeader) + "\n";
    if (text.rfind(header, 0) != 0) {
      to_remove.push_back(p);
      continue;
    }
    std::string body = text.substr(header.size());
    if (complete(body)) {
      entries_[p.stem().string()] = std::move(body);
    } else {
      to_remove.push_back(p);
    }
  }
  for (const auto& p : to_remove) fs::remove(p);
  loaded_ = entries_.size();
  if (!valid || !fs::exists(manifest_path)) write_file_atomic(manifest_path, manifest);
}

std::optional<Evaluation> Journal::find(const std::string& key) const {
  const auto text = find_text(key);
  if (!text) return std::nullopt;
  return parse_evaluation(*text);
}

void Journal::record(const std::string& key, const std::string& description, const Evaluation& ev) {
  record_text(key, description, format_evaluation(ev));
}

std::optional<std::string> Journal::find_text(const std::string& key) const {
  const std::lock_guard lock(mutex_);
  auto it = entries_.find(key);
  if (it == entries_.end()) return std::nullopt;
  return it->second;
}

void Journal::record_text(const std::string& key, const std::string& description, const std::string& result) {
  const std::string body = description + result;
  write_file_atomic(dir_ / (key + kEntrySuffix), fmt::format("{}\n{}", kEntryHeader, body));
  const std::lock_guard lock(mutex_);
  entries_[key] = body;
}

}  // namespace cordem::calibrate
