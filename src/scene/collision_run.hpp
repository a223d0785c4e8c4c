// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Runs the collision test (collision_config.hpp): the approach to just before the first grain-grain contact, the
// sampled collision, the camera window after it (camera.hpp), the element pairs' damping (pair_damping.hpp) and
// the analyser's COR (analysis::analyze_collisions).
#pragma once

#include "analysis/collision_analysis.hpp"
#include "integrate/world.hpp"
#include "scene/collision_config.hpp"

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace cordem::scene {

/// Impact conditions measured just before the first grain-grain contact.
struct ImpactMeasurement {
  Vec3 v1 = Vec3::Zero(), v2 = Vec3::Zero();
  double velocity = 0;   // mean speed of the two grains
  double angle_deg = 0;  // mean angle of their velocities below the horizontal
  double time = 0;
};

/// What the record's PairContact does not carry but cordem's contacts.csv does (docs/formats.md).
struct ContactExtras {
  std::uint32_t sphere_1 = 0, sphere_2 = 0;  // sphere indices in the grain template
  double normal_elastic = 0, normal_damping = 0;
  Vec3 relative_velocity = Vec3::Zero();
};

struct CollisionTestResult {
  ImpactMeasurement impact;
  std::vector<std::vector<ContactExtras>> contact_extras;  // parallel to record.samples[i].contacts
  analysis::CollisionResult collision;
  analysis::CollisionRecord record;  // the sampled collision (for reports and exports)
  Vec3 post_v1, post_w1, post_v2, post_w2;  // camera-style (Eq. 37-40 analogue) over post_window
  int camera_axis1 = 1, camera_axis2 = 1;   // body principal axis whose front-view angle gave post_w1, post_w2
  double simulated_s = 0;
  std::uint64_t steps = 0;
  double wall_s = 0;
  RigGeometry rig;
  // Grain-grain element pairs and their damping, step by step over the collision (PairDamping).
  int max_pairs = 0;
  double mean_pairs = std::numeric_limits<double>::quiet_NaN();
  std::array<double, 2> lever_arm{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};  // PairDamping
  double damping_scale_k = std::numeric_limits<double>::quiet_NaN();
  std::shared_ptr<const geometry::ClumpTemplate> grain;  // both grains' template
  std::string grain_material;                             // both grains' material name (the parameters file's)
  std::vector<body::Wall> walls;                          // rig mode: the plates, shafts and trestle
};

/// State of both grains just before their first contact; independent of the grain-grain COR, so it is
/// computed once per condition and repeat and reused for every input COR (issue 7's approach reuse).
struct Approach {
  integrate::WorldState state;
  ImpactMeasurement impact;
  std::uint64_t steps = 0;
};

/// Runs the approach (rig slide + flight, or the direct start) up to just before the first grain-grain contact.
Approach run_approach(const CollisionTestConfig& config);

/// Runs the collision from an approach with config.input_cor and analyses it.
CollisionTestResult run_collision(const CollisionTestConfig& config, const Approach& approach);

/// The same test in one world from start to end, with no stored approach: what run_collision from a stored
/// approach reproduces bit for bit (tested), and the campaign's "no reuse" mode.
CollisionTestResult run_collision_unsplit(const CollisionTestConfig& config);

/// solve_rig (rig mode, unless config.rig_solved) + run_approach + run_collision.
CollisionTestResult run_collision_test(const CollisionTestConfig& config);

/// One analyser sample of a two-body world (bodies 0 and 1) with their body-body element contacts; the
/// contact normals point from body 1's sphere into body 0's. extras, if given, receives what the sample lacks.
analysis::Sample collision_sample(const integrate::World& world, std::vector<ContactExtras>* extras = nullptr);

/// Fills the record's two bodies (ids first_id and first_id + 1) with the masses and principal moments of bodies 0 and
/// 1 of the world, as the analyser needs them next to collision_sample's samples.
void describe_two_bodies(analysis::CollisionRecord& record, const integrate::World& world, long first_id);

}  // namespace cordem::scene
