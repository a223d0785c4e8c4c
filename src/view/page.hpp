// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// `cordem view`: a run folder (collide --out or simulate --out) as one self-contained HTML page that plays it in 3D
// (docs/view.md).
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <string>

namespace cordem::view {

/// What the page shows, read from a run folder: body_properties.csv, shapes.csv, bodies.csv, and when present
/// contacts.csv, walls.csv, collide.json or summary.json. At most max_frames frames (every k-th sample beyond that,
/// the last kept). Throws InputError naming the file (and line) of a missing file, column or value.
nlohmann::json read_run(const std::filesystem::path& dir, std::size_t max_frames = 4000);

/// The page: the data, three.js and the player in one HTML file that needs no network.
std::string page_html(const nlohmann::json& run);

/// RFC 4648 base64 of bytes (the page carries three.js as data: URLs).
std::string base64(std::string_view bytes);

}  // namespace cordem::view
