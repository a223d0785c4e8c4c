// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The checkpoint file (format "cordem-checkpoint-1", docs/formats.md): everything that evolves in a World (bodies,
// contact histories and last forces, clock) for an exact restart, as plain records and their JSON.
#pragma once

#include "core/types.hpp"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <vector>

namespace cordem::io {

struct CheckpointBody {
  std::int64_t id = 0;
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Quat orientation = Quat::Identity();
  Vec3 angular_velocity = Vec3::Zero();
  Eigen::Vector4d rotor_momentum = Eigen::Vector4d::Zero();
  Vec3 force = Vec3::Zero();
  Vec3 torque = Vec3::Zero();
};

/// One element contact: identity, history and the results of its latest force evaluation.
struct CheckpointContact {
  std::uint32_t a = 0, b = 0;
  std::int32_t wall = -1;
  Vec3 history = Vec3::Zero();
  Vec3 normal = Vec3::Zero();
  double overlap = 0;
  Vec3 point = Vec3::Zero();
  double normal_elastic = 0, normal_damping = 0;
  // Written since the damping rules were named; outputs only, so older checkpoints read as 0 without them.
  double normal_stiffness = 0, normal_damping_coefficient = 0, damping_mass = 0;
  Vec3 tangential = Vec3::Zero();
  Vec3 relative_velocity = Vec3::Zero();
  Vec3 torque_a = Vec3::Zero(), torque_b = Vec3::Zero();
  bool sliding = false;
};

struct Checkpoint {
  double time = 0, time_offset = 0, time_step = 0;
  std::uint64_t steps = 0, step_offset = 0;
  std::vector<CheckpointBody> bodies;
  std::vector<CheckpointContact> contacts;
};

/// The checkpoint as JSON (a "sampling" key or others may be added beside it by the caller).
nlohmann::json checkpoint_json(const Checkpoint& c);
/// Reads what checkpoint_json wrote; throws std::invalid_argument for another format and nlohmann::json's
/// exceptions for a missing or mistyped key.
Checkpoint parse_checkpoint(const nlohmann::json& j);

}  // namespace cordem::io
