// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Energetic, kinematic and kinetic COR, durations, impulses and stages of a recorded collision (METHOD.md §2-3).
#pragma once

#include "analysis/collision_record.hpp"

#include <array>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cordem::analysis {

struct AnalysisOptions {
  /// Static friction coefficient f_s of the paper's sliding assumption (Eq. 21-27); unset: estimated from the
  /// record as the largest |F_t|/F_z where F_z exceeds 10% of its peak (the result says which).
  std::optional<double> friction_coefficient;
  /// Sticking when |v_s| < max(sticking_relative |v_cz,0|, sticking_absolute) (METHOD.md §3).
  double sticking_relative = 1e-3;
  double sticking_absolute = 1e-9;  // m/s
  /// Contact windows closer than this (s, last contact sample to next first contact sample) form one episode.
  double episode_gap = 1e-3;
  /// The recorded tangential/normal ratio is used only where F_z > this fraction of the peak F_z.
  double recorded_ratio_min_force = 1e-3;
  /// Stages shorter than this fraction of the contact duration join their neighbour of the same phase.
  double min_stage_fraction = 0.01;
  /// Include the velocity term B of Eq. 18-20 (off only to show that it does not matter).
  bool include_velocity_term = true;
  /// Local x axis of the contact frame (projected on each contact plane); unset: the initial sliding direction.
  /// The results do not depend on it; it exists so that tests can show that.
  std::optional<Vec3> x_axis;
};

/// Several sphere-pair contacts reduced to one (METHOD.md §2): normal = mean of the pair normals weighted by
/// max(F_n, 0) (by overlap when no pair pushes, equally when no overlap is known either), point = mean of the pair
/// points with the same weights, normal force = sum of pair normal forces projected on the normal, tangential
/// force = the contact-plane part of the summed pair forces.
struct ReducedContact {
  Vec3 normal = Vec3::UnitZ();
  Vec3 point = Vec3::Zero();
  double normal_force = 0.0;
  Vec3 tangential_force = Vec3::Zero();
  double overlap = std::numeric_limits<double>::quiet_NaN();  // largest pair overlap
};
ReducedContact reduce_contacts(const std::vector<PairContact>& pairs);

/// Sample range of one collision episode in a record.
struct Episode {
  std::size_t first = 0;  // last sample before contact (or the first contact sample if none precedes it)
  std::size_t last = 0;   // first sample after contact (or the last contact sample)
  int windows = 0;        // contact windows merged into this episode
};

enum class Phase { compression, restitution };
enum class SlipState { sticking, positive_deceleration, positive_acceleration, reverse_acceleration, reverse_deceleration };

const char* to_string(Phase phase);
const char* to_string(SlipState slip);

/// Energy changes of one body over one stage (J).
struct StageBodyEnergy {
  double delta_translational = 0.0;  // change of 1/2 M V^2
  double delta_rotational = 0.0;     // change of 1/2 w.I w
  double work_normal_force = 0.0;    // integral of F_n . V dt (normal pair forces on this body)
  double work_tangential_force = 0.0;  // integral of F_t . V dt
  double work_torque = 0.0;          // integral of T . w dt, T = sum (C_k - G) x F_k of the contact forces
};

/// A maximal run of sample intervals with the same deformation phase and slip state (METHOD.md §3).
struct Stage {
  Phase phase = Phase::compression;
  SlipState slip = SlipState::sticking;
  double start_time = 0.0;
  double end_time = 0.0;
  std::size_t first_sample = 0;
  std::size_t last_sample = 0;
  double work_normal = 0.0;      // integral of F_z v_cz dt (contact normal work)
  double work_tangential = 0.0;  // integral of F_t . v_s dt (friction work, <= 0 when sliding)
  std::array<StageBodyEnergy, 2> body;
};

/// Why a COR of CorFigures has no value (NaN); docs/analysis.md lists the codes.
struct CorNote {
  std::string cor;   // the CorFigures field, e.g. "energetic"
  std::string code;  // machine-readable reason, e.g. "restitution_work_negative"
  std::string text;  // the same in words, with the numbers
};

struct CorFigures {
  double energetic = 0.0;               // Eq. 30-31, Coulomb sliding ratio (the paper's)
  double energetic_direct_work = 0.0;   // sqrt(-W_r/W_c) from the trapezoid of F_z v_cz dt
  double energetic_recorded_ratio = 0.0;  // Eq. 30-31 with C from the recorded F_t/F_z
  double energetic_pair_sum = 0.0;      // from the sum over sphere pairs of each pair's own normal work
  double kinetic = 0.0;                 // (p_f - p_c)/p_c
  double kinematic = 0.0;               // -v_cz(end)/v_cz(start) at the contact point
  double kinematic_centroid = 0.0;      // -(V1-V2)_after.n / (V1-V2)_before.n, n = normal impulse direction
  double energetic_b_effect = 0.0;      // |e_E - e_E(B = 0)|
  std::vector<CorNote> notes;           // one for each figure above that is NaN
  /// The note of figure `cor` ("energetic", ...), or nullptr when it has a value.
  const CorNote* note(std::string_view cor) const;
};

struct WorkFigures {  // J; compression < 0, restitution > 0
  double paper_compression = 0.0, paper_restitution = 0.0;
  double direct_compression = 0.0, direct_restitution = 0.0;
  double recorded_compression = 0.0, recorded_restitution = 0.0;
  double pair_sum_compression = 0.0, pair_sum_restitution = 0.0;
  int recorded_ratio_fallback_stages = 0;  // stages where F_z was too small and the sliding ratio was used
};

struct ContactFigures {
  double start_time = 0.0, end_time = 0.0;
  double duration = 0.0;              // s
  double compression_duration = 0.0;  // s, start to the first v_cz zero crossing
  double peak_normal_force = 0.0;     // N
  double peak_tangential_force = 0.0;  // N
  double normal_impulse = 0.0;        // N s, p_f
  double compression_impulse = 0.0;   // N s, p_c
  double approach_velocity = 0.0;     // v_cz at the start (m/s, < 0)
  double separation_velocity = 0.0;   // v_cz at the end
  double initial_sliding_speed = 0.0;  // |v_s| at the start
  int windows = 0;                    // contact windows in the episode
  int vcz_crossings = 0;              // sign changes of v_cz in the episode
  int samples_in_contact = 0;
  int max_pairs = 0;                  // most sphere pairs in contact at one sample
};

struct CollisionResult {
  std::array<long, 2> body_ids{};
  std::size_t first_sample = 0, last_sample = 0;
  CorFigures cor;
  WorkFigures work;
  ContactFigures contact;
  double friction_coefficient = 0.0;
  bool friction_estimated = false;
  double sticking_tolerance = 0.0;  // m/s
  std::vector<Stage> stages;
  std::vector<std::string> notes;   // fallbacks and oddities, in words
};

/// Every collision episode of the record (METHOD.md §2: close windows form one episode).
std::vector<Episode> find_episodes(const CollisionRecord& record, const AnalysisOptions& options = {});

/// Analyses one episode. Throws InputError for unusable data (fewer than 3 samples in contact, no approach,
/// no separation).
CollisionResult analyze_episode(const CollisionRecord& record, const Episode& episode, const AnalysisOptions& options = {});

/// Analyses every episode of the record; throws InputError if the bodies never touch.
std::vector<CollisionResult> analyze_collisions(const CollisionRecord& record, const AnalysisOptions& options = {});

/// Analyses the record's first (usually only) collision episode.
CollisionResult analyze_collision(const CollisionRecord& record, const AnalysisOptions& options = {});

}  // namespace cordem::analysis
