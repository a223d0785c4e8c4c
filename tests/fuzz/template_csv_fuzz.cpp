// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Fuzz target: clump template CSV (io::parse_template_csv, what a scene's `csv = ...` template reads).
// The clump's mass properties are left out: their exact union-of-spheres integration has three nested loops over
// the caps of each sphere, so a large mutated template becomes a libFuzzer timeout that says nothing about the
// reader; the scene target reaches them through small inline templates.
#include "fuzz_support.hpp"
#include "io/template_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  cordem::fuzz::expect_accept_or_input_error([&] { cordem::io::parse_template_csv(text, "template.csv", 1e-3); });
  return 0;
}
