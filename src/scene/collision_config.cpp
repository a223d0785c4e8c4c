// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "scene/collision_config.hpp"

#include "geometry/wedge_grain.hpp"

namespace cordem::scene {

std::shared_ptr<const geometry::ClumpTemplate> default_grain() {
  static const auto grain = std::make_shared<const geometry::ClumpTemplate>(
      geometry::wedge_maize_grain(geometry::default_wedge_grain_dims()));
  return grain;
}

}  // namespace cordem::scene
