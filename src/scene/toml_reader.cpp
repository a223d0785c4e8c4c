// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "scene/toml_reader.hpp"

#include "core/error.hpp"

#include <fmt/format.h>

#include <cmath>

namespace cordem::scene {

namespace {
// The source name of values parsed from --set: their errors name the flag, not the scene file.
constexpr std::string_view kOverrideSource = "--set";
}  // namespace

TomlReader::TomlReader(const toml::table& table, std::string prefix, std::string file)
    : table_(table), prefix_(std::move(prefix)), file_(std::move(file)) {}

long TomlReader::line_of(const toml::node& node) const { return static_cast<long>(node.source().begin.line); }

void TomlReader::fail(const std::string& key, const std::string& message) const {
  throw InputError(file_, static_cast<long>(table_.source().begin.line), full_key(key), message);
}

void TomlReader::fail_at(const toml::node& node, const std::string& key, const std::string& message) const {
  // Nodes set by --set overrides are parsed under the source name kOverrideSource (apply_override).
  const bool from_override = node.source().path && *node.source().path == kOverrideSource;
  throw InputError(from_override ? std::string("--set") : file_, from_override ? 0 : line_of(node), full_key(key),
                   message);
}

bool TomlReader::has(const std::string& key) const { return table_.contains(key); }

const toml::node* TomlReader::use(const std::string& key) const {
  used_.insert(key);
  return table_.get(key);
}

const toml::node* TomlReader::node(const std::string& key) const { return use(key); }

std::optional<double> TomlReader::optional_number(const std::string& key) const {
  const toml::node* n = use(key);
  if (!n) return std::nullopt;
  if (!n->is_number()) fail_at(*n, key, "expected a number");
  const double v = n->value<double>().value();
  if (!std::isfinite(v)) fail_at(*n, key, "must be finite");
  return v;
}

double TomlReader::number(const std::string& key) const {
  if (auto v = optional_number(key)) return *v;
  fail(key, "missing required number");
}

double TomlReader::number(const std::string& key, double fallback) const { return optional_number(key).value_or(fallback); }

std::string TomlReader::string(const std::string& key) const {
  const toml::node* n = use(key);
  if (!n) fail(key, "missing required string");
  if (!n->is_string()) fail_at(*n, key, "expected a string");
  return *n->value<std::string>();
}

std::string TomlReader::string(const std::string& key, const std::string& fallback) const {
  return has(key) ? string(key) : (used_.insert(key), fallback);
}

bool TomlReader::boolean(const std::string& key, bool fallback) const {
  const toml::node* n = use(key);
  if (!n) return fallback;
  if (!n->is_boolean()) fail_at(*n, key, "expected true or false");
  return *n->value<bool>();
}

std::int64_t TomlReader::integer(const std::string& key, std::int64_t fallback) const {
  const toml::node* n = use(key);
  if (!n) return fallback;
  if (!n->is_integer()) fail_at(*n, key, "expected an integer");
  return *n->value<std::int64_t>();
}

std::vector<double> TomlReader::numbers(const std::string& key) const {
  const toml::node* n = use(key);
  if (!n) fail(key, "missing required array");
  const toml::array* a = n->as_array();
  if (!a) fail_at(*n, key, "expected an array of numbers");
  std::vector<double> out;
  for (const toml::node& e : *a) {
    if (!e.is_number()) fail_at(e, key, "expected an array of numbers");
    const double v = e.value<double>().value();
    if (!std::isfinite(v)) fail_at(e, key, "must be finite");
    out.push_back(v);
  }
  return out;
}

Vec3 TomlReader::vec3(const std::string& key) const {
  const auto v = numbers(key);
  if (v.size() != 3) fail_at(*table_.get(key), key, fmt::format("expected 3 numbers, got {}", v.size()));
  return {v[0], v[1], v[2]};
}

Vec3 TomlReader::vec3(const std::string& key, const Vec3& fallback) const {
  return has(key) ? vec3(key) : (used_.insert(key), fallback);
}

const toml::table* TomlReader::table(const std::string& key) const {
  const toml::node* n = use(key);
  if (!n) return nullptr;
  if (!n->is_table()) fail_at(*n, key, "expected a table");
  return n->as_table();
}

const toml::array* TomlReader::array(const std::string& key) const {
  const toml::node* n = use(key);
  if (!n) return nullptr;
  if (!n->is_array()) fail_at(*n, key, "expected an array");
  return n->as_array();
}

void TomlReader::reject_unknown_keys() const {
  for (const auto& [k, v] : table_) {
    const std::string key(k.str());
    if (!used_.count(key)) fail_at(v, key, "unknown key");
  }
}

void apply_override(toml::table& doc, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set", 0, assignment, "expected key=value (value in TOML syntax)");
  const std::string path = assignment.substr(0, eq);
  const std::string value_text = assignment.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value_text, kOverrideSource);
  } catch (const toml::parse_error&) {
    // Bare words are strings: --set contact.rolling=none.
    try {
      parsed = toml::parse("v = \"" + value_text + "\"", kOverrideSource);
    } catch (const toml::parse_error& e) {
      throw InputError("--set", 0, path, fmt::format("cannot parse value '{}': {}", value_text, e.description()));
    }
  }
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const auto dot = path.find('.', start);
    parts.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  toml::node* current = &doc;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    const std::string& part = parts[i];
    if (auto* t = current->as_table()) {
      if (!t->contains(part)) t->insert(part, toml::table{});
      current = t->get(part);
    } else if (auto* a = current->as_array()) {
      std::size_t idx = 0;
      try {
        idx = std::stoul(part);
      } catch (const std::exception&) {
        throw InputError("--set", 0, path, fmt::format("'{}' is not an array index", part));
      }
      if (idx >= a->size()) throw InputError("--set", 0, path, fmt::format("index {} is out of range", idx));
      current = a->get(idx);
    } else {
      throw InputError("--set", 0, path, fmt::format("'{}' is not a table", part));
    }
  }
  const std::string& last = parts.back();
  toml::node* value = parsed.get("v");
  if (auto* t = current->as_table()) {
    value->visit([&](auto&& v) { t->insert_or_assign(last, std::move(v)); });
  } else if (auto* a = current->as_array()) {
    std::size_t idx = 0;
    try {
      idx = std::stoul(last);
    } catch (const std::exception&) {
      throw InputError("--set", 0, path, fmt::format("'{}' is not an array index", last));
    }
    if (idx >= a->size()) throw InputError("--set", 0, path, fmt::format("index {} is out of range", idx));
    value->visit([&](auto&& v) { a->replace(a->cbegin() + static_cast<std::ptrdiff_t>(idx), std::move(v)); });
  } else {
    throw InputError("--set", 0, path, "target is not a table");
  }
}

}  // namespace cordem::scene
