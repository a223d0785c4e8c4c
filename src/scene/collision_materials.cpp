// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "scene/collision_materials.hpp"

namespace cordem::scene {

CollisionMaterials collision_materials(const io::Parameters& p) {
  CollisionMaterials m;
  m.grain = p.grain;
  m.plate = p.plate;
  m.grain_plate = p.grain_plate;
  m.grain_static_friction = p.grain_static_friction;
  m.grain_rolling_friction = p.grain_rolling_friction;
  m.time_step = p.simulation.time_step;
  m.sample_interval = p.simulation.sample_interval_collision;
  m.grain_restitution = p.grain_restitution;
  m.grain_grain_table = p.grain_grain_table;
  return m;
}

CollisionMaterials read_collision_materials(const std::string& toml_text, const std::string& source_name,
                                            const io::ParameterRules& rules) {
  return collision_materials(io::read_parameters(toml_text, source_name, rules));
}

}  // namespace cordem::scene
