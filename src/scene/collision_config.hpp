// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The paper's grain-grain collision test (METHOD.md §4): two wedge maize grains slide down the two plates
// of a mirror-symmetric platform and meet in mid-air (rig mode), or start just before contact (direct mode).
// Its settings; collision_run.hpp runs it, rig_solver.hpp finds the rig for an impact condition.
#pragma once

#include "contact/options.hpp"
#include "geometry/clump_template.hpp"
#include "scene/collision_materials.hpp"
#include "scene/rig_geometry.hpp"

#include <cstdint>
#include <memory>

namespace cordem::scene {

enum class CollisionMode { rig, direct };

struct CollisionTestConfig {
  CollisionMaterials materials;
  std::shared_ptr<const geometry::ClumpTemplate> grain;
  double input_cor = 0.5;
  CollisionMode mode = CollisionMode::direct;
  double impact_angle_deg = 60;
  double impact_velocity = 0.9;
  RigGeometry rig;              // a and beta found by solve_rig() unless given
  bool rig_solved = false;      // true when rig.a and rig.beta_deg are set
  bool perturb = false;
  Perturbation perturbation;
  std::uint64_t seed = 1;
  CollisionPose pose;
  double direct_gap = 0.2e-3;   // direct mode: surface gap along X at the start (m)
  double post_window = 2e-3;    // camera window after separation for Eq. 37-40 (s)
  /// Centre of the camera window after the grains separate (s): the window is [centre - post_window/2,
  /// centre + post_window/2]. What the paper does not state; the measured calibration identifies it (docs/calibration.md).
  double camera_centre = 1.5e-3;
  bool fast_forward = true;     // free flight without contact detection (integrate::WorldConfig::fast_forward)
  bool exact_free_flight = true;  // ... in one exact step; false: replayed step by step (WorldConfig::exact_free_flight)
  /// Mass in the grain-grain and grain-plate dashpots (docs/collision-test.md, "Damping of clump contacts").
  contact::DampingMass damping = contact::DampingMass::edem;
};

/// The default grain: the wedge maize kernel of docs/grain.md (42 spheres, r_min 1.9 mm).
std::shared_ptr<const geometry::ClumpTemplate> default_grain();

}  // namespace cordem::scene
