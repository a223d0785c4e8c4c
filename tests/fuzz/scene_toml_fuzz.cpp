// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Fuzz target: a scene file (scene::load_scene_text, what `cordem simulate` loads), followed by the template CSV
// and the STL mesh it may name (template.csv, mesh.stl), separated by kFileSeparator. Loading builds and
// initialises the World, so the engine's first force evaluation runs on every accepted scene.
#include "fuzz_support.hpp"
#include "scene/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const cordem::fuzz::ScratchFolder folder;
  const auto files = cordem::fuzz::split_files(data, size, 3);
  folder.reset({{"template.csv", files[1]}, {"mesh.stl", files[2]}});
  cordem::fuzz::expect_accept_or_input_error(
      [&] { cordem::scene::load_scene_text(files[0], folder.path() / "scene.toml"); });
  return 0;
}
