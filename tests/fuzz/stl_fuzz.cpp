// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Fuzz target: STL meshes, ASCII and binary (io::parse_stl recognises the kind; both kinds are in the corpus).
#include "fuzz_support.hpp"
#include "io/stl.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  cordem::fuzz::expect_accept_or_input_error([&] {
    cordem::io::StlReadInfo info;
    cordem::io::parse_stl(bytes, "mesh.stl", 1e-3, info);
  });
  return 0;
}
