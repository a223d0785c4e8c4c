// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The collision test's pose and camera settings as named text options: one table read by `cordem collide` (as
// --NAME flags), by the calibration's DEM model (`--model dem:NAME=VALUE,...`) and by `cordem sweep` (keys of a
// collide sweep), so the three spell and check them the same way.
#pragma once

#include "scene/collision_config.hpp"

#include <string>
#include <utility>
#include <vector>

namespace cordem::scene {

struct CollisionOption {
  const char* name;  // as written after -- on the command line, in a model spec and in a sweep file
  const char* help;
};

/// Every option, in the order `cordem collide --help` lists them.
const std::vector<CollisionOption>& collision_options();

/// True when `name` is one of collision_options().
bool is_collision_option(const std::string& name);

/// Sets one option from its text; InputError(source, line, name, why) for an unknown name or a bad value.
void set_collision_option(CollisionTestConfig& config, const std::string& name, const std::string& value,
                          const std::string& source, long line = 0);

/// Every option's value in `config`, as text, in table order.
std::vector<std::pair<std::string, std::string>> collision_option_values(const CollisionTestConfig& config);

/// Every option's value in `config`, as NAME=VALUE joined by ';' in table order: the part of a forward model's
/// identity (and so of its journal keys) that these options decide.
std::string collision_options_identity(const CollisionTestConfig& config);

}  // namespace cordem::scene
