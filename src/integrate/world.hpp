// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The simulated world: bodies, walls, contacts and the fixed-step integrator (velocity Verlet for spheres,
// NO_SQUISH for clumps, spec §4).
#pragma once

#include "body/body_store.hpp"
#include "body/material.hpp"
#include "body/wall.hpp"
#include "contact/contact_set.hpp"
#include "contact/energy.hpp"
#include "contact/law_sweep.hpp"
#include "contact/laws.hpp"
#include "contact/neighbour_lists.hpp"
#include "contact/options.hpp"
#include "contact/wall_contact.hpp"
#include "core/types.hpp"
#include "io/checkpoint.hpp"

#include <compare>
#include <cstdint>
#include <memory>
#include <tuple>
#include <utility>
#include <vector>

namespace cordem::integrate {

struct WorldConfig {
  double time_step = 0;
  Vec3 gravity = Vec3::Zero();
  contact::ContactOptions contact;
  contact::ClumpIntegrator clump_integrator = contact::ClumpIntegrator::no_squish;
  /// Broad-phase cell edge, at least the largest sphere diameter; raised to the largest body bounding diameter
  /// (the broad phase pairs bodies). 0 = that diameter.
  double cell_size = 0;
  /// Verlet skin (m): the neighbour lists hold the body pairs whose bounding spheres were within this distance of
  /// each other, and the bodies whose bounding sphere was within it of each wall, and are rebuilt once a body has
  /// moved by nearly skin/2 since. Results do not depend on it (for any skin above the round-off of the
  /// coordinates, about 1e-15 of them). < 0: a tenth of the smallest sphere radius; 0: rebuilt every step.
  double neighbour_skin = -1;
  /// OpenMP threads for the contact loop; results do not depend on it.
  int threads = 1;
  /// Free-flight fast-forward in advance(): while no contact can start (the real gap between the bodies' sphere
  /// sets and to the walls, against a proven bound of their translation and rotation), the bodies are moved
  /// without contact detection (how: exact_free_flight).
  bool fast_forward = true;
  /// A fast-forward takes one exact step (the default): the parabola, and a torque-free rotation of a clump accurate
  /// to round-off where NO_SQUISH's own error per step is below round-off (|omega| dt <= 1e-6; a faster clump is
  /// replayed). Results agree with fixed steps to round-off, not bit for bit. false: the integrator's own steps are
  /// replayed, bit-identical to fixed steps (what fast_forward = false gives, in fewer force evaluations).
  bool exact_free_flight = true;
  /// Clearance a fast-forward keeps between bounding spheres, and to walls, when it ends (m); a recorder that
  /// samples by proximity sets its trigger margin here so no sample inside that margin is skipped.
  double fast_forward_margin = 0;
  /// Keep the energy account (docs/energy.md): per contact and per world, the elastic energy stored, the energy
  /// dissipated by each term, and the budget that closes with them. Reads the state, never changes it; off by
  /// default because it costs about 20 ns per contact and step (a quarter of a contact's force evaluation).
  bool track_energy = false;
  /// Compute each contact's results (geometry, forces, torques, relative velocity) for contacts() only when asked
  /// for, from the evaluation's own inputs (saved velocities and histories): the same bits as keeping them, without
  /// writing them for every contact every step (a sixth of a bulk step). For callers that read the contacts now and
  /// then (scene runs sample them at output times). Applies to the damping-mass rules with a mass per side and
  /// without the energy budget; otherwise the results are kept every step.
  bool contact_results_on_request = false;
};

using contact::Contact;

/// In-memory copy of everything that evolves (bodies, contacts, clock); restoring it into a World built from the
/// same scene continues bit-identically. Cheaper than a JSON checkpoint for in-process reuse.
struct WorldState {
  body::BodyStore bodies;
  contact::ContactSet contacts;
  double time = 0, time_offset = 0;
  std::uint64_t steps = 0, step_offset = 0;
  // The energy account (WorldConfig::track_energy).
  std::vector<contact::ContactEnergy> contact_energy;
  contact::EnergyAccount ended_energy;
  std::vector<double> rotation_error;
  // What recomputing the contacts' results needs when they are not kept (WorldConfig::contact_results_on_request).
  bool results_kept = true;
  std::vector<Vec3> evaluated_velocity, evaluated_angular_velocity;
};

/// The energy budget of a world (docs/energy.md). Over fixed steps total() stays constant to round-off: the
/// contact terms are minus the work the contact forces did on the bodies, summed exactly as the integrator's kicks
/// apply them.
struct EnergyBudget {
  double kinetic = 0;    // translational and rotational, moving bodies
  double potential = 0;  // -sum m g . x
  /// dt^2/8 sum_b (|F_b - m_b g|^2 / m_b + T_b . I_b^-1 T_b): velocity Verlet's half-kick term, zero without contact
  /// forces (docs/energy.md).
  double verlet = 0;
  contact::EnergyAccount contacts;  // all contacts, ended ones included
  /// Kinetic energy the rotation integrator itself changed (NO_SQUISH's split free rotor, Richardson's
  /// extrapolation; zero for single spheres): an error of the integrator, O(dt^2), not of a contact law.
  double rotation_integrator = 0;
  double total() const { return kinetic + potential + verlet + contacts.total() - rotation_integrator; }
};

class World {
 public:
  World(WorldConfig config, std::vector<body::Material> materials, body::PairTable pairs,
        std::vector<body::Shape> shapes);

  std::size_t add_body(body::TemplateId shape, body::MaterialId material, const Vec3& position, const Vec3& velocity,
                       const Quat& orientation, const Vec3& angular_velocity, std::int64_t user_id);
  void add_wall(body::Wall wall);
  /// Computes the forces of the initial state; call once after adding everything, before step().
  void initialize();
  void step();
  /// Advances the clock by at most max_steps steps: a fast-forward over many steps when nothing can touch within
  /// them (config.fast_forward), otherwise one fixed step. Returns the steps advanced.
  std::uint64_t advance(std::uint64_t max_steps);
  /// Starts the clock at t (a scene whose initial state is at t != 0).
  void set_time(double t) { time_ = time_offset_ = t; step_offset_ = steps_; }
  /// Integrates until time >= t_end (never past it by more than one step).
  void run_until(double t_end);

  double time() const { return time_; }
  /// Steps of the clock (time = steps * dt), fast-forwarded ones included.
  std::uint64_t steps() const { return steps_; }
  /// Force evaluations actually made: fixed steps plus one per fast-forward.
  std::uint64_t steps_taken() const { return steps_taken_; }
  const WorldConfig& config() const { return config_; }
  body::BodyStore& bodies() { return bodies_; }
  const body::BodyStore& bodies() const { return bodies_; }
  const std::vector<body::Wall>& walls() const { return walls_; }
  const std::vector<body::Shape>& shapes() const { return shapes_; }
  const std::vector<body::Material>& materials() const { return materials_; }
  /// The contacts as rows, built when first asked for after a force evaluation: copied from the structure of
  /// arrays, or evaluated again from the evaluation's inputs (WorldConfig::contact_results_on_request). Not to be
  /// called from two threads at once on one World.
  const std::vector<Contact>& contacts() const;
  /// Body owning a global sphere index, and the sphere's index inside that body's shape.
  std::uint32_t sphere_body(std::uint32_t sphere) const { return sphere_body_[sphere]; }
  std::uint32_t sphere_local(std::uint32_t sphere) const { return sphere - body_first_sphere_[sphere_body_[sphere]]; }
  const Vec3& sphere_center(std::uint32_t sphere) const { return sphere_center_[sphere]; }
  double sphere_radius(std::uint32_t sphere) const { return sphere_radius_[sphere]; }
  double cell_size() const { return cell_size_; }
  /// The skin of the neighbour lists (WorldConfig::neighbour_skin resolved), and how often they have been built.
  double neighbour_skin() const { return neighbours_.skin(); }
  std::uint64_t neighbour_builds() const { return neighbours_.builds(); }
  double smallest_sphere_radius() const;

  WorldState state() const {
    return {bodies_,        contacts_,     time_,           time_offset_,  steps_,
            step_offset_,   energy_,       ended_energy_,   rotation_error_, results_kept_,
            evaluated_velocity_, evaluated_angular_velocity_};
  }
  /// Energy records parallel to contacts() (config.track_energy; empty otherwise).
  const std::vector<contact::ContactEnergy>& contact_energy() const { return energy_; }
  /// The budget at the current step (config.track_energy). A JSON restore starts a new account: the step across
  /// it is not counted (the checkpoint format keeps no energy terms).
  EnergyBudget energy_budget() const;
  /// Restores a state taken from a World with the same bodies and walls (contact parameters may differ).
  void restore(const WorldState& s);

  /// Bitwise hash of time, body state and contact histories (determinism tests).
  std::uint64_t state_hash() const;
  /// Full state (bodies, contact histories and last forces) for an exact restart; io::checkpoint_json writes it.
  io::Checkpoint checkpoint() const;
  /// Restores a checkpoint taken by checkpoint() for the same scene (io::parse_checkpoint reads one); throws
  /// std::invalid_argument on mismatch.
  void restore(const io::Checkpoint& state);

 private:
  void update_spheres();
  void place_spheres(std::size_t body);  // body's sphere centres from its pose
  void reset_loads(std::size_t body);    // force = its weight, torque = 0 (before the contacts add theirs)
  /// The weights, the contacts and their loads. prepared_by_step: step()'s first half has already set the loads to
  /// the weights and kept the velocities the evaluation sees (contact results on request).
  void compute_forces(bool prepared_by_step = false);
  void find_contacts();
  /// Appends the keys of the touching sphere pairs of two bodies whose bounding spheres overlap.
  void add_sphere_pairs(std::uint32_t body_i, std::uint32_t body_j);
  /// Makes contacts_ the contacts of keys_ (and wall_hits_), in that order, carrying each continuing contact's
  /// history over.
  void merge_contacts();
  void evaluate_contacts();
  /// Normal, overlap, contact point and dashpot mass (contact-point rule Rule, before any sharing) of contact k.
  template <contact::DampingMass Rule>
  void contact_geometry(std::size_t k);
  /// The dashpot mass of contact k by a contact-point rule Rule, before any sharing.
  template <contact::DampingMass Rule>
  double damping_mass(std::size_t k) const;
  /// One side's mass of a contact, for the rules that combine two (infinite for a fixed body).
  template <contact::DampingMass Rule>
  double side_mass(std::uint32_t body, std::uint32_t sphere) const;
  /// Forces and torques of every contact: gather into blocks, the law's sweep, scatter, reduction.
  template <class Law>
  void evaluate_contacts_with(const Law& law);
  /// Contacts [begin, end) into block's columns with their geometry and dashpot mass by contact-point rule Rule
  /// (computed here, or for the shared rule already); scatter puts the law's results (and energy terms) back.
  template <contact::DampingMass Rule>
  void gather(std::size_t begin, std::size_t end, contact::LawBlock& block);
  /// The raw inputs of contacts [begin, end) for a sweep that computes their geometry and kinematics itself (the
  /// rules with a mass per side).
  template <contact::DampingMass Rule>
  void gather_raw(std::size_t begin, std::size_t end, contact::LawBlock& block, const std::vector<Vec3>& velocity,
                  const std::vector<Vec3>& angular_velocity) const;
  /// The rows of contacts() from the latest evaluation's inputs (results not kept).
  void recompute_rows() const;
  void scatter(std::size_t begin, std::size_t end, const contact::LawBlock& block);
  /// Adds the forces and torques of contacts [begin, end) to their bodies, in contact order: from the contact
  /// set, or from the block that has just been swept.
  void reduce(std::size_t begin, std::size_t end);
  void reduce(std::size_t begin, std::size_t end, const contact::LawBlock& block);
  template <class ContactLoads>
  void add_contact_loads(std::size_t begin, std::size_t end, ContactLoads loads);
  /// Closes the energy account of contacts_[k], which has ended, into the ended contacts' total.
  void close_energy(std::size_t k);
  /// Advances every contact's energy account to this evaluation (start: only records it).
  void account_energy(bool start);
  /// contact_point_shared: scales each contact's mass by its share S_k / sum S_j of its body pair's stiffness.
  void share_damping_mass();
  /// Steps (<= max_steps) over which no contact can start, or 0 when fast-forwarding is not worth it.
  std::uint64_t free_flight_steps(std::uint64_t max_steps) const;
  void fast_forward(std::uint64_t steps);
  void first_half(std::size_t body);
  void second_half(std::size_t body);
  /// The bodies that move, free single spheres apart (they step in vector lanes, integrate/sphere_steps.hpp).
  void list_moving_bodies();
  /// One half step of every moving body: the spheres' in lanes, each other body's by body_step.
  template <class SphereStep, class BodyStep>
  void half_step(const SphereStep& spheres, const BodyStep& body_step, bool keep_velocities, bool place);

  WorldConfig config_;
  contact::ContactLaw law_;  // config_.contact as a law, chosen once
  std::vector<body::Material> materials_;
  body::PairTable pairs_;
  std::vector<body::Shape> shapes_;
  std::vector<double> shape_cubed_radii_;  // per shape, sum of r^3 over its spheres (sphere-share dashpot mass)
  body::BodyStore bodies_;
  std::vector<body::Wall> walls_;
  std::vector<std::unique_ptr<contact::TriangleGrid>> wall_grids_;

  // World-space sphere cache, rebuilt every step; a body's spheres are contiguous.
  std::vector<Vec3> sphere_center_;
  std::vector<double> sphere_radius_;
  std::vector<std::uint32_t> sphere_body_;
  std::vector<std::uint32_t> body_first_sphere_;
  std::vector<double> body_bound_;  // bounding-sphere radius about the centre of mass, per body
  std::vector<std::uint32_t> body_sphere_count_;
  std::vector<std::uint32_t> free_spheres_, other_moving_bodies_, fixed_bodies_;  // list_moving_bodies()
  std::vector<char> listed_fixed_;                                  // the fixed flags the lists were made from
  std::vector<char> sphere_at_centre_;  // 1: one sphere, at the centre of mass
  std::size_t bodies_off_centre_ = 0;   // bodies that are not such a sphere
  std::size_t bodies_not_centred_spheres_ = 0;  // nor such a sphere whose bound is its radius (centred_sphere_)
  std::vector<char> centred_sphere_;  // 1: one sphere, at the centre of mass, of the bounding radius
  double cell_size_ = 0;
  std::vector<std::uint32_t> reaching_a_, reaching_b_;  // scratch of add_sphere_pairs

  contact::NeighbourLists neighbours_;  // the candidate body pairs and wall bodies

  // This step's contacts as found, in contacts_'s order: identities, and each wall contact's normal and overlap.
  std::vector<contact::ContactId> keys_;
  std::vector<contact::ContactId> sphere_pair_keys_;  // scratch of find_contacts
  std::vector<contact::WallHit> wall_hits_;

  contact::ContactSet contacts_;  // sphere-sphere by (a, b), then wall contacts by (wall, a, element)
  contact::Vec3Column next_history_;  // scratch for the merge
  std::vector<contact::LawBlock> law_blocks_;  // one per thread
  mutable std::vector<Contact> contact_rows_;  // contacts() (valid while contact_rows_valid_)
  mutable bool contact_rows_valid_ = false;
  // WorldConfig::contact_results_on_request in effect; whether contacts_'s result columns hold the latest
  // evaluation's results; the bodies' velocities that evaluation saw.
  bool results_on_request_ = false;
  bool results_kept_ = true;
  std::vector<Vec3> evaluated_velocity_, evaluated_angular_velocity_;
  std::vector<contact::ContactEnergy> energy_, next_energy_;  // parallel to contacts_, and scratch for the merge
  contact::EnergyAccount ended_energy_;
  std::vector<double> rotation_error_;  // per body
  bool energy_primed_ = false;  // energy_ holds the powers of the evaluation before the next one
  bool track_rotation_ = true;  // off inside fast_forward(), which accounts the rotation itself
  // Scratch of share_damping_mass: (wall, body a, body b, contact index), and each contact's S_n.
  std::vector<std::tuple<std::int32_t, std::uint32_t, std::uint32_t, std::uint32_t>> share_order_;
  std::vector<double> share_stiffness_;
  double time_ = 0;
  std::uint64_t steps_ = 0;
  std::uint64_t steps_taken_ = 0;
  // time = time_offset_ + (steps_ - step_offset_) dt; an offset is set when a scene starts at t != 0.
  double time_offset_ = 0;
  std::uint64_t step_offset_ = 0;
  bool initialized_ = false;
};

}  // namespace cordem::integrate
