// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "integrate/world.hpp"

#include "contact/hertz_mindlin.hpp"
#include "core/hash.hpp"
#include "integrate/invariants.hpp"
#include "integrate/rotation.hpp"
#include "integrate/sphere_steps.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>
#include <tuple>
#include <type_traits>
#include <variant>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace cordem::integrate {

namespace {
// Runs f(0..n) on `threads` OpenMP threads when there is enough work to pay for entering a parallel region
// (each index writes only its own data, so results do not depend on the thread count), else serially.
template <class F>
void parallel_for(int threads, std::size_t n, std::size_t serial_below, F&& f) {
  const auto count = static_cast<std::ptrdiff_t>(n);
  if (threads > 1 && n >= serial_below) {
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::ptrdiff_t i = 0; i < count; ++i) f(static_cast<std::size_t>(i));
  } else {
    for (std::ptrdiff_t i = 0; i < count; ++i) f(static_cast<std::size_t>(i));
  }
}
constexpr std::size_t kParallelContacts = 256;

// Rotational kinetic energy sum_k L_k^2 / (2 I_k) of a NO_SQUISH rotor (q, p).
double rotor_energy(const Quat4& q, const Quat4& p, const Vec3& inertia) {
  const Vec3 l = no_squish_body_momentum(q, p);
  double k = 0;
  for (int i = 0; i < 3; ++i)
    if (inertia[i] > 0.0) k += 0.5 * l[i] * l[i] / inertia[i];
  return k;
}
constexpr std::size_t kParallelBodies = 1024;
}  // namespace

World::World(WorldConfig config, std::vector<body::Material> materials, body::PairTable pairs,
             std::vector<body::Shape> shapes)
    : config_(std::move(config)),
      law_(contact::make_law(config_.contact)),
      materials_(std::move(materials)),
      pairs_(std::move(pairs)),
      shapes_(std::move(shapes)) {
  // sum r^3 over each shape's spheres, in sphere order: the sphere-share dashpot mass divides by it per contact.
  for (const body::Shape& shape : shapes_) {
    double total = 0;
    for (double q : shape.radius) total += q * q * q;
    shape_cubed_radii_.push_back(total);
  }
}

std::size_t World::add_body(body::TemplateId shape, body::MaterialId material, const Vec3& position,
                            const Vec3& velocity, const Quat& orientation, const Vec3& angular_velocity,
                            std::int64_t user_id) {
  const body::Shape& s = shapes_.at(shape);
  const std::size_t i = bodies_.add(s, shape, material, materials_.at(material).density, position, velocity,
                                    orientation, angular_velocity, user_id);
  body_first_sphere_.push_back(static_cast<std::uint32_t>(sphere_center_.size()));
  body_bound_.push_back(s.bounding_radius);
  body_sphere_count_.push_back(static_cast<std::uint32_t>(s.radius.size()));
  sphere_at_centre_.push_back(s.radius.size() == 1 && s.local_center[0].isZero());
  if (!sphere_at_centre_.back()) ++bodies_off_centre_;
  centred_sphere_.push_back(sphere_at_centre_.back() && s.bounding_radius == s.radius[0]);
  if (!centred_sphere_.back()) ++bodies_not_centred_spheres_;
  for (std::size_t k = 0; k < s.radius.size(); ++k) {
    sphere_center_.push_back(position + bodies_.orientation[i] * s.local_center[k]);
    sphere_radius_.push_back(s.radius[k]);
    sphere_body_.push_back(static_cast<std::uint32_t>(i));
  }
  rotation_error_.push_back(0.0);
  return i;
}

void World::add_wall(body::Wall wall) {
  walls_.push_back(std::move(wall));
  wall_grids_.push_back(nullptr);
}

double World::smallest_sphere_radius() const {
  return sphere_radius_.empty() ? 0.0 : *std::min_element(sphere_radius_.begin(), sphere_radius_.end());
}

void World::initialize() {
  const double max_r = sphere_radius_.empty() ? 0.0 : *std::max_element(sphere_radius_.begin(), sphere_radius_.end());
  if (config_.cell_size > 0.0 && config_.cell_size < 2.0 * max_r)
    throw std::invalid_argument("cell size is smaller than the largest sphere diameter");
  // The broad phase works on bodies: a clump's bounding sphere must fit a cell as a single sphere does.
  const double max_bound = body_bound_.empty() ? 0.0 : *std::max_element(body_bound_.begin(), body_bound_.end());
  cell_size_ = std::max(config_.cell_size, 2.0 * max_bound);
  neighbours_.reset(config_.neighbour_skin >= 0.0 ? config_.neighbour_skin : 0.1 * smallest_sphere_radius());
  // Recomputing a contact's results needs only what the sweep's lanes take (the rules with a mass per side); the
  // energy account reads them every step.
  using contact::DampingMass;
  const DampingMass rule = config_.contact.damping_mass;
  results_on_request_ = config_.contact_results_on_request && !config_.track_energy &&
                        (rule == DampingMass::edem || rule == DampingMass::element || rule == DampingMass::sphere_share);
  for (std::size_t w = 0; w < walls_.size(); ++w)
    if (const auto* mesh = std::get_if<body::MeshWall>(&walls_[w].geometry))
      wall_grids_[w] = std::make_unique<contact::TriangleGrid>(*mesh->mesh, std::max(cell_size_, 1e-9));
  update_spheres();
  compute_forces();
  if (config_.track_energy) account_energy(true);
  energy_primed_ = config_.track_energy;
  initialized_ = true;
}

void World::place_spheres(std::size_t b) {
  const std::uint32_t first = body_first_sphere_[b];
  if (sphere_at_centre_[b]) {
    sphere_center_[first] = bodies_.position[b];
    return;
  }
  const body::Shape& s = shapes_[bodies_.shape[b]];
  const Mat3 r = bodies_.orientation[b].toRotationMatrix();
  for (std::size_t k = 0; k < s.radius.size(); ++k)
    sphere_center_[first + k] = bodies_.position[b] + r * s.local_center[k];
}

void World::update_spheres() {
  parallel_for(config_.threads, bodies_.size(), kParallelBodies, [&](std::size_t b) { place_spheres(b); });
}

void World::add_sphere_pairs(std::uint32_t bi, std::uint32_t bj) {
  const auto push_if_touching = [&](std::uint32_t i, std::uint32_t j) {
    const double reach = sphere_radius_[i] + sphere_radius_[j];
    if ((sphere_center_[i] - sphere_center_[j]).squaredNorm() >= reach * reach) return;
    keys_.push_back({-1, std::min(i, j), std::max(i, j)});
  };
  const std::uint32_t fi = body_first_sphere_[bi], fj = body_first_sphere_[bj];
  const std::uint32_t ni = body_sphere_count_[bi], nj = body_sphere_count_[bj];
  if (ni == 1 && nj == 1) return push_if_touching(fi, fj);
  // Only the spheres of one body that reach into the other's bounding sphere can touch it: for two clumps
  // meeting tip to tip that is a few of each body's spheres, not all ni * nj pairs.
  const auto reaching = [&](std::uint32_t first, std::uint32_t count, std::uint32_t other,
                            std::vector<std::uint32_t>& out) {
    out.clear();
    const Vec3& centre = bodies_.position[other];
    for (std::uint32_t s = first; s < first + count; ++s) {
      const double reach = sphere_radius_[s] + body_bound_[other];
      if ((sphere_center_[s] - centre).squaredNorm() < reach * reach) out.push_back(s);
    }
  };
  reaching(fi, ni, bj, reaching_a_);
  if (reaching_a_.empty()) return;
  reaching(fj, nj, bi, reaching_b_);
  for (std::uint32_t i : reaching_a_)
    for (std::uint32_t j : reaching_b_) push_if_touching(i, j);
}

void World::find_contacts() {
  if (neighbours_.stale(bodies_.position, walls_.size()))
    neighbours_.build(bodies_.position, body_bound_, cell_size_, walls_, wall_grids_);
  keys_.clear();
  wall_hits_.clear();
  const auto& candidates = neighbours_.body_pairs();
  // Pairs of single spheres at their centres of mass, with their bounds as radii: the bounding test is the sphere
  // test, on the same numbers (the step places them at the position). Their keys are written whether they touch or
  // not, and kept by advancing the count: no branch on an unpredictable test.
  sphere_pair_keys_.resize(candidates.size());
  std::size_t sphere_pairs = 0;
  // In a packing of such spheres with none fixed (packing), every pair is one: no per-pair lookups. The columns
  // are read from locals (Eigen's stores may alias anything).
  const Vec3* const position = bodies_.position.data();
  const double* const bound = body_bound_.data();
  const std::uint32_t* const first_sphere = body_first_sphere_.data();
  contact::ContactId* const keys = sphere_pair_keys_.data();
  const auto pair_candidates = [&](auto packing) {
    for (const auto& [bi, bj] : candidates) {
      if constexpr (!decltype(packing)::value)
        if (bodies_.fixed[bi] && bodies_.fixed[bj]) continue;
      const double reach = bound[bi] + bound[bj];
      const bool touching = !((position[bi] - position[bj]).squaredNorm() >= reach * reach);
      if (decltype(packing)::value || (centred_sphere_[bi] && centred_sphere_[bj])) {
        keys[sphere_pairs] = {-1, first_sphere[bi], first_sphere[bj]};
        sphere_pairs += touching ? 1 : 0;
      } else if (touching) {
        add_sphere_pairs(bi, bj);
      }
    }
  };
  list_moving_bodies();
  if (bodies_not_centred_spheres_ == 0 && fixed_bodies_.empty())
    pair_candidates(std::true_type{});
  else
    pair_candidates(std::false_type{});
  // Spheres of lower bodies have lower indices, so pairs of single spheres are in (a, b) order already; a clump's
  // spheres pair with several bodies in turn and need the sort.
  if (keys_.empty()) {
    keys_.swap(sphere_pair_keys_);
    keys_.resize(sphere_pairs);
  } else {
    keys_.insert(keys_.end(), sphere_pair_keys_.begin(),
                 sphere_pair_keys_.begin() + static_cast<std::ptrdiff_t>(sphere_pairs));
    if (!std::is_sorted(keys_.begin(), keys_.end())) std::sort(keys_.begin(), keys_.end());
  }

  thread_local std::vector<contact::WallHit> hits;
  thread_local std::vector<std::pair<std::uint32_t, contact::WallHit>> body_hits;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const contact::TriangleGrid* grid = wall_grids_[w].get();
    for (const std::uint32_t b : neighbours_.wall_bodies(w)) {
      if (bodies_.fixed[b]) continue;
      const std::uint32_t first = body_first_sphere_[b];
      const std::uint32_t count = body_sphere_count_[b];
      if (count > 1) {
        // A clump whose bounding sphere misses the wall cannot touch it: one test instead of one per sphere.
        hits.clear();
        contact::sphere_wall_contacts(bodies_.position[b], body_bound_[b], walls_[w], grid, hits);
        if (hits.empty()) continue;
      }
      body_hits.clear();
      contact::spheres_wall_contacts(std::span(sphere_center_).subspan(first, count),
                                     std::span(sphere_radius_).subspan(first, count), walls_[w], grid, body_hits);
      for (const auto& [s, h] : body_hits) {
        keys_.push_back({static_cast<std::int32_t>(w), first + s, h.element});
        wall_hits_.push_back(h);
      }
    }
  }
  // Wall contacts come out ordered by (wall, sphere, element) already, which is the key order.
  merge_contacts();
}

void World::merge_contacts() {
  const std::size_t n = keys_.size(), walls_from = n - wall_hits_.size();
  contact_rows_valid_ = false;
  // A contact that continues keeps its history; a new one starts from zero. Mostly the contacts are those of the
  // last step: then nothing moves. The other columns are the evaluation's to write (or to leave, results on request).
  const std::vector<contact::ContactId>& old_ids = contacts_.id;
  // The contacts before the first that differs are the last step's at the same places.
  const std::size_t same = static_cast<std::size_t>(
      std::mismatch(keys_.begin(), keys_.end(), old_ids.begin(), old_ids.end()).first - keys_.begin());
  if (same != n || old_ids.size() != n) {
    // Both lists are in key order: one merge pass carries every continuing contact over. The energy accounts
    // travel with their contacts in the same pass; a contact that ended closes its account.
    const bool energy = config_.track_energy;
    if (energy) {
      energy_.resize(contacts_.size());
      next_energy_.assign(n, contact::ContactEnergy{});
      std::copy(energy_.begin(), energy_.begin() + static_cast<std::ptrdiff_t>(same), next_energy_.begin());
    }
    next_history_.resize(n);
    const auto copy_leading = [same](const std::vector<double>& from, std::vector<double>& to) {
      std::copy(from.begin(), from.begin() + static_cast<std::ptrdiff_t>(same), to.begin());
    };
    copy_leading(contacts_.tangential_overlap.x, next_history_.x);
    copy_leading(contacts_.tangential_overlap.y, next_history_.y);
    copy_leading(contacts_.tangential_overlap.z, next_history_.z);
    std::size_t old = same;
    for (std::size_t k = same; k < n; ++k) {
      for (; old < old_ids.size() && old_ids[old] < keys_[k]; ++old)
        if (energy) close_energy(old);
      Vec3 xi = Vec3::Zero();
      if (old < old_ids.size() && old_ids[old] == keys_[k]) {
        if (energy) next_energy_[k] = energy_[old];
        xi = contacts_.tangential_overlap.get(old++);
      }
      next_history_.set(k, xi);
    }
    if (energy) {
      for (; old < old_ids.size(); ++old) close_energy(old);
      energy_.swap(next_energy_);
    }
    contacts_.id.swap(keys_);
    std::swap(contacts_.tangential_overlap, next_history_);
    contacts_.resize_results(n);
  }
  for (std::size_t k = walls_from; k < n; ++k) {
    contacts_.normal.set(k, wall_hits_[k - walls_from].normal);
    contacts_.overlap[k] = wall_hits_[k - walls_from].overlap;
  }
}

const std::vector<Contact>& World::contacts() const {
  if (!contact_rows_valid_) {
    if (results_kept_) {
      contact_rows_.resize(contacts_.size());
      for (std::size_t k = 0; k < contacts_.size(); ++k) contact_rows_[k] = contacts_.get(k);
    } else {
      recompute_rows();
    }
    contact_rows_valid_ = true;
  }
  return contact_rows_;
}

void World::recompute_rows() const {
  // The latest evaluation again, from its own inputs: the sphere centres and body positions (unchanged since),
  // the velocities it saw and the histories it started from. The same code on the same numbers: the same bits.
  using contact::DampingMass;
  const std::size_t n = contacts_.size();
  contact_rows_.resize(n);
  thread_local contact::LawBlock block;  // about 19 KB: not on the stack
  // The block serves every World this thread steps: another World's pair parameters, whose table may have been
  // freed and this World's put in its place, must not count as held (contact::set_pair).
  contact::forget_pairs(block);
  thread_local contact::ContactSet scratch;
  scratch.resize(n);
  scratch.id = contacts_.id;
  for (std::size_t begin = 0; begin < n; begin += contact::kLawBlock) {
    const std::size_t end = std::min(n, begin + contact::kLawBlock);
    switch (config_.contact.damping_mass) {
      case DampingMass::element:
        gather_raw<DampingMass::element>(begin, end, block, evaluated_velocity_, evaluated_angular_velocity_);
        break;
      case DampingMass::sphere_share:
        gather_raw<DampingMass::sphere_share>(begin, end, block, evaluated_velocity_, evaluated_angular_velocity_);
        break;
      default: gather_raw<DampingMass::edem>(begin, end, block, evaluated_velocity_, evaluated_angular_velocity_);
    }
    std::visit([&](const auto& law) { contact::sweep(law, block, end - begin, config_.time_step, true, false); }, law_);
    contact::store_results(block, begin, end - begin, scratch);
  }
  for (std::size_t k = 0; k < n; ++k) contact_rows_[k] = scratch.get(k);
}

void World::close_energy(std::size_t k) {
  // A contact that ended did the first half of the step's work with its last force and the second with none;
  // its stored energy left without work (it is in the residual). Called in key order: deterministic.
  contact::EnergyAccount a = energy_[k].account;
  contact::advance(a, energy_[k].power, contact::ContactPower{}, 0.0, 0.0, 0.0, config_.time_step);
  ended_energy_ += a;
}

template <contact::DampingMass Rule>
[[gnu::always_inline]] inline double World::side_mass(std::uint32_t body, std::uint32_t sphere) const {
  // The rules that give each side of a contact a mass, combined as m1 m2 / (m1 + m2); a fixed body is infinite.
  if (bodies_.fixed[body]) return std::numeric_limits<double>::infinity();
  const double r = sphere_radius_[sphere];
  if constexpr (Rule == contact::DampingMass::element) {
    return materials_[bodies_.material[body]].density * (4.0 / 3.0) * kPi * r * r * r;
  } else if constexpr (Rule == contact::DampingMass::sphere_share) {
    // Per-sphere share of the body mass (V14 alternative), by sphere volume.
    return bodies_.mass[body] * r * r * r / shape_cubed_radii_[bodies_.shape[body]];
  } else {
    return bodies_.mass[body];
  }
}

template <contact::DampingMass Rule>
[[gnu::always_inline]] inline double World::damping_mass(std::size_t k) const {
  // The rules with a mass per side combine theirs in the sweep's lanes (contact/law_sweep.cpp).
  static_assert(Rule == contact::DampingMass::contact_point || Rule == contact::DampingMass::contact_point_shared);
  // 1/m = sum over both bodies of 1/M + (r x n)^T I^-1 (r x n); a wall or fixed body adds nothing.
  const contact::ContactId& id = contacts_.id[k];
  const Vec3 point = contacts_.point.get(k), normal = contacts_.normal.get(k);
  double inverse = bodies_.inverse_mass_at(sphere_body_[id.sphere_a], point, normal);
  if (id.wall < 0) inverse += bodies_.inverse_mass_at(sphere_body_[id.sphere_b], point, normal);
  return inverse > 0.0 ? 1.0 / inverse : std::numeric_limits<double>::infinity();
}

template <contact::DampingMass Rule>
[[gnu::always_inline]] inline void World::contact_geometry(std::size_t k) {
  contact::ContactSet& c = contacts_;
  const contact::ContactId& id = c.id[k];
  const double ra = sphere_radius_[id.sphere_a];
  const Vec3& xa = sphere_center_[id.sphere_a];
  Vec3 normal;
  double overlap;
  if (id.wall < 0) {
    // A wall contact's normal and overlap come from the wall's narrow phase (find_contacts).
    const Vec3 d = xa - sphere_center_[id.sphere_b];
    const double dist = d.norm();
    normal = d / dist;
    overlap = ra + sphere_radius_[id.sphere_b] - dist;
    c.normal.set(k, normal);
    c.overlap[k] = overlap;
  } else {
    normal = c.normal.get(k);
    overlap = c.overlap[k];
  }
  c.point.set(k, xa - (ra - 0.5 * overlap) * normal);
  c.damping_mass[k] = damping_mass<Rule>(k);
}

void World::share_damping_mass() {
  // The pairs of one body pair are not adjacent in contacts_ (sorted by sphere index): group them by
  // (wall, body a, body b) and sum each group in contact order, serially, so the shares do not depend on the
  // thread count.
  const std::size_t n = contacts_.size();
  share_order_.resize(n);
  share_stiffness_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const contact::ContactId& id = contacts_.id[k];
    const bool wall = id.wall >= 0;
    const std::uint32_t ba = sphere_body_[id.sphere_a];
    const std::uint32_t bb = wall ? 0 : sphere_body_[id.sphere_b];
    const body::MaterialId mat_b = wall ? walls_[static_cast<std::size_t>(id.wall)].material : bodies_.material[bb];
    const double ra = sphere_radius_[id.sphere_a];
    const double radius_eff = wall ? ra : ra * sphere_radius_[id.sphere_b] / (ra + sphere_radius_[id.sphere_b]);
    share_stiffness_[k] =
        contact::hertz_normal_stiffness(pairs_.get(bodies_.material[ba], mat_b), radius_eff, contacts_.overlap[k]);
    share_order_[k] = {id.wall, ba, bb, static_cast<std::uint32_t>(k)};
  }
  std::sort(share_order_.begin(), share_order_.end());
  for (std::size_t g = 0; g < n;) {
    const auto same_group = [&](std::size_t j) {
      return std::get<0>(share_order_[j]) == std::get<0>(share_order_[g]) &&
             std::get<1>(share_order_[j]) == std::get<1>(share_order_[g]) &&
             std::get<2>(share_order_[j]) == std::get<2>(share_order_[g]);
    };
    std::size_t end = g;
    double total = 0;
    for (; end < n && same_group(end); ++end) total += share_stiffness_[std::get<3>(share_order_[end])];
    // c_k = 2 sqrt(5/6) |beta| sqrt(S_k m S_k / S) sums to 2 sqrt(5/6) |beta| sqrt(S m): one contact's damping.
    // A group touching at zero overlap has no stiffness and no damping to share.
    for (std::size_t j = g; total > 0.0 && j < end; ++j) {
      const std::uint32_t k = std::get<3>(share_order_[j]);
      contacts_.damping_mass[k] *= share_stiffness_[k] / total;
    }
    g = end;
  }
}

void World::evaluate_contacts() {
  contact_rows_valid_ = false;
  // Only the shared dashpot mass needs every contact's geometry (and stiffness) before any law runs; the other rules
  // get theirs block by block, right before the law.
  if (config_.contact.damping_mass == contact::DampingMass::contact_point_shared) {
    const std::size_t n = contacts_.size();
    parallel_for(config_.threads, (n + contact::kLawBlock - 1) / contact::kLawBlock, kParallelContacts / contact::kLawBlock,
                 [&](std::size_t blk) {
                   for (std::size_t k = blk * contact::kLawBlock; k < std::min(n, (blk + 1) * contact::kLawBlock); ++k)
                     contact_geometry<contact::DampingMass::contact_point_shared>(k);
                 });
    share_damping_mass();
  }
  std::visit([&](const auto& law) { evaluate_contacts_with(law); }, law_);
}

template <contact::DampingMass Rule>
void World::gather(std::size_t begin, std::size_t end, contact::LawBlock& b) {
  contact::ContactSet& c = contacts_;
  for (std::size_t k = begin, j = 0; k < end; ++k, ++j) {
    const contact::ContactId& id = c.id[k];
    const std::uint32_t ba = sphere_body_[id.sphere_a];
    const double ra = sphere_radius_[id.sphere_a];
    // The shared rule's geometry and masses were computed for all contacts first (evaluate_contacts).
    if constexpr (Rule != contact::DampingMass::contact_point_shared) contact_geometry<Rule>(k);
    const Vec3 point = c.point.get(k);
    const Vec3 arm_a = point - bodies_.position[ba];
    const Vec3 va = bodies_.velocity[ba] + bodies_.angular_velocity[ba].cross(arm_a);
    Vec3 vb = Vec3::Zero(), arm_b = Vec3::Zero(), omega_b = Vec3::Zero();
    double rb = 0, radius_eff;
    body::MaterialId mat_b;
    if (id.wall >= 0) {
      mat_b = walls_[static_cast<std::size_t>(id.wall)].material;
      radius_eff = ra;
    } else {
      const std::uint32_t bb = sphere_body_[id.sphere_b];
      rb = sphere_radius_[id.sphere_b];
      radius_eff = ra * rb / (ra + rb);
      mat_b = bodies_.material[bb];
      arm_b = point - bodies_.position[bb];
      omega_b = bodies_.angular_velocity[bb];
      vb = bodies_.velocity[bb] + omega_b.cross(arm_b);
    }
    const Vec3 v = va - vb;
    const Vec3& omega_a = bodies_.angular_velocity[ba];
    b.nx[j] = c.normal.x[k], b.ny[j] = c.normal.y[k], b.nz[j] = c.normal.z[k];
    b.overlap[j] = c.overlap[k];
    b.point_x[j] = point.x(), b.point_y[j] = point.y(), b.point_z[j] = point.z();
    b.vx[j] = v.x(), b.vy[j] = v.y(), b.vz[j] = v.z();
    b.effective_radius[j] = radius_eff;
    b.effective_mass[j] = c.damping_mass[k];
    contact::set_pair(b, j, pairs_.get(bodies_.material[ba], mat_b));
    b.arm_ax[j] = arm_a.x(), b.arm_ay[j] = arm_a.y(), b.arm_az[j] = arm_a.z();
    b.arm_bx[j] = arm_b.x(), b.arm_by[j] = arm_b.y(), b.arm_bz[j] = arm_b.z();
    b.omega_ax[j] = omega_a.x(), b.omega_ay[j] = omega_a.y(), b.omega_az[j] = omega_a.z();
    b.omega_bx[j] = omega_b.x(), b.omega_by[j] = omega_b.y(), b.omega_bz[j] = omega_b.z();
    b.radius_a[j] = ra, b.radius_b[j] = rb;
    b.wall[j] = id.wall >= 0 ? 1.0 : 0.0;
    b.xi_x[j] = c.previous_tangential_overlap.x[k], b.xi_y[j] = c.previous_tangential_overlap.y[k],
    b.xi_z[j] = c.previous_tangential_overlap.z[k];
  }
}

template <contact::DampingMass Rule>
void World::gather_raw(std::size_t begin, std::size_t end, contact::LawBlock& b, const std::vector<Vec3>& velocity,
                       const std::vector<Vec3>& angular_velocity) const {
  // Three passes over the block's contacts (a side; b side or wall; pair and history), each with few enough
  // source columns to keep its pointers in registers.
  const contact::ContactSet& c = contacts_;
  const std::size_t n = end - begin;
  const contact::ContactId* ids = c.id.data() + begin;
  // Single spheres at their bodies' centres (placed there by the step or update_spheres()): their centres of mass are
  // their centres, which the sweep then reads for both.
  // Where every body is such a sphere, so is every block (a packing of spheres): nothing to look up.
  char centred = 1;
  if (bodies_off_centre_ > 0)
    for (std::size_t j = 0; j < n; ++j)
      centred &= sphere_at_centre_[sphere_body_[ids[j].sphere_a]] &
                 (ids[j].wall >= 0 || sphere_at_centre_[sphere_body_[ids[j].sphere_b]]);
  b.centred = centred != 0;
  for (std::size_t j = 0; j < n; ++j) {
    const std::uint32_t sa = ids[j].sphere_a, ba = sphere_body_[sa];
    const Vec3& xa = sphere_center_[sa];
    const Vec3& va = velocity[ba];
    const Vec3& omega_a = angular_velocity[ba];
    b.center_ax[j] = xa.x(), b.center_ay[j] = xa.y(), b.center_az[j] = xa.z();
    if (!centred) {
      const Vec3& pa = bodies_.position[ba];
      b.com_ax[j] = pa.x(), b.com_ay[j] = pa.y(), b.com_az[j] = pa.z();
    }
    b.body_vax[j] = va.x(), b.body_vay[j] = va.y(), b.body_vaz[j] = va.z();
    b.omega_ax[j] = omega_a.x(), b.omega_ay[j] = omega_a.y(), b.omega_az[j] = omega_a.z();
    b.radius_a[j] = sphere_radius_[sa];
    b.mass_a[j] = side_mass<Rule>(ba, sa);
  }
  for (std::size_t j = 0; j < n; ++j) {
    const contact::ContactId& id = ids[j];
    if (id.wall >= 0) {
      const std::size_t k = begin + j;
      b.wall[j] = 1.0;
      b.nx[j] = c.normal.x[k], b.ny[j] = c.normal.y[k], b.nz[j] = c.normal.z[k];
      b.overlap[j] = c.overlap[k];
      continue;
    }
    const std::uint32_t sb = id.sphere_b, bb = sphere_body_[sb];
    const Vec3& xb = sphere_center_[sb];
    const Vec3& vb = velocity[bb];
    const Vec3& omega_b = angular_velocity[bb];
    b.wall[j] = 0.0;
    b.center_bx[j] = xb.x(), b.center_by[j] = xb.y(), b.center_bz[j] = xb.z();
    if (!centred) {
      const Vec3& pb = bodies_.position[bb];
      b.com_bx[j] = pb.x(), b.com_by[j] = pb.y(), b.com_bz[j] = pb.z();
    }
    b.body_vbx[j] = vb.x(), b.body_vby[j] = vb.y(), b.body_vbz[j] = vb.z();
    b.omega_bx[j] = omega_b.x(), b.omega_by[j] = omega_b.y(), b.omega_bz[j] = omega_b.z();
    b.radius_b[j] = sphere_radius_[sb];
    b.mass_b[j] = side_mass<Rule>(bb, sb);
  }
  const contact::Vec3Column& xi = c.previous_tangential_overlap;
  for (std::size_t j = 0; j < n; ++j) {
    const contact::ContactId& id = ids[j];
    // With one material every pair is that material's with itself.
    if (pairs_.material_count() == 1) {
      contact::set_pair(b, j, pairs_.get(0, 0));
    } else {
      const body::MaterialId mat_b = id.wall >= 0 ? walls_[static_cast<std::size_t>(id.wall)].material
                                                  : bodies_.material[sphere_body_[id.sphere_b]];
      contact::set_pair(b, j, pairs_.get(bodies_.material[sphere_body_[id.sphere_a]], mat_b));
    }
    const std::size_t k = begin + j;
    b.xi_x[j] = xi.x[k], b.xi_y[j] = xi.y[k], b.xi_z[j] = xi.z[k];
  }
}

void World::scatter(std::size_t begin, std::size_t end, const contact::LawBlock& b) {
  contact::store_results(b, begin, end - begin, contacts_);
  if (config_.track_energy)
    for (std::size_t k = begin, j = 0; k < end; ++k, ++j) {
      contact::ContactEnergy& e = energy_[k];
      e.tangential_stiffness = b.tangential_stiffness[j];
      e.sliding_dissipation = b.sliding_dissipation[j];
      e.rolling_a = Vec3(b.rolling_ax[j], b.rolling_ay[j], b.rolling_az[j]);
      e.rolling_b = Vec3(b.rolling_bx[j], b.rolling_by[j], b.rolling_bz[j]);
    }
}

template <class ContactLoads>
void World::add_contact_loads(std::size_t begin, std::size_t end, ContactLoads loads) {
  // Sequential in contact order: bit-identical whatever the thread count. Contacts come ordered by their a side,
  // and a contact's two bodies differ, so the a body's sums stay in registers over its run of contacts: the same
  // additions in the same order as adding to memory each time, without waiting for each store.
  // The arrays are held in locals: Eigen's stores go through SSE types that may alias anything, which would make
  // every iteration reload them from the World.
  const contact::ContactId* const ids = contacts_.id.data();
  const std::uint32_t* const body_of = sphere_body_.data();
  Vec3* const force = bodies_.force.data();
  Vec3* const torque = bodies_.torque.data();
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::uint32_t run = kNone;
  Vec3 force_a = Vec3::Zero(), torque_a = Vec3::Zero();
  for (std::size_t k = begin, j = 0; k < end; ++k, ++j) {
    const contact::ContactId& id = ids[k];
    const std::uint32_t ba = body_of[id.sphere_a];
    if (ba != run) {
      if (run != kNone) force[run] = force_a, torque[run] = torque_a;
      run = ba, force_a = force[ba], torque_a = torque[ba];
    }
    const Vec3 f = loads.force_on_a(k, j);
    force_a += f;
    torque_a += loads.torque_a(k, j);
    if (id.wall < 0) {
      const std::uint32_t bb = body_of[id.sphere_b];
      force[bb] -= f;
      torque[bb] += loads.torque_b(k, j);
    }
  }
  if (run != kNone) force[run] = force_a, torque[run] = torque_a;
}

void World::reduce(std::size_t begin, std::size_t end) {
  struct FromSet {
    const contact::ContactSet& c;
    Vec3 force_on_a(std::size_t k, std::size_t) const {
      return (c.normal_elastic[k] + c.normal_damping[k]) * c.normal.get(k) + c.tangential.get(k);
    }
    Vec3 torque_a(std::size_t k, std::size_t) const { return c.torque_a.get(k); }
    Vec3 torque_b(std::size_t k, std::size_t) const { return c.torque_b.get(k); }
  };
  add_contact_loads(begin, end, FromSet{contacts_});
}

void World::reduce(std::size_t begin, std::size_t end, const contact::LawBlock& b) {
  // The same sums from the block's columns while they are in cache; the sweep's force is the same expression
  // (Contact::force_on_a), so the bits are those of the other path.
  struct FromBlock {
    const contact::LawBlock& b;
    Vec3 force_on_a(std::size_t, std::size_t j) const { return {b.f_x[j], b.f_y[j], b.f_z[j]}; }
    Vec3 torque_a(std::size_t, std::size_t j) const { return {b.torque_ax[j], b.torque_ay[j], b.torque_az[j]}; }
    Vec3 torque_b(std::size_t, std::size_t j) const { return {b.torque_bx[j], b.torque_by[j], b.torque_bz[j]}; }
  };
  add_contact_loads(begin, end, FromBlock{b});
}

template <class Law>
void World::evaluate_contacts_with(const Law& law) {
  using contact::DampingMass;
  const double dt = config_.time_step;
  const bool energy = config_.track_energy;
  const std::size_t n = contacts_.size();
  const std::size_t blocks = (n + contact::kLawBlock - 1) / contact::kLawBlock;
  const int threads = config_.threads > 1 && n >= kParallelContacts ? config_.threads : 1;
  if (law_blocks_.size() < static_cast<std::size_t>(threads)) law_blocks_.resize(static_cast<std::size_t>(threads));
  // The histories this evaluation starts from stay as they are (recomputing its results needs them); the updated
  // ones are written into the other buffer.
  std::swap(contacts_.tangential_overlap, contacts_.previous_tangential_overlap);
  contacts_.tangential_overlap.resize(n);
  // The parallel reduction reads the results from the set, so only the serial path may leave them unwritten.
  results_kept_ = !results_on_request_ || threads > 1;
  const std::vector<Vec3>& v = bodies_.velocity;
  const std::vector<Vec3>& w = bodies_.angular_velocity;
  // One block: geometry and gather, the law's vector sweep, scatter; the block's columns stay in cache throughout.
  const auto evaluate_block = [&](std::size_t blk, contact::LawBlock& block) {
    const std::size_t begin = blk * contact::kLawBlock, end = std::min(n, begin + contact::kLawBlock);
    // The rules with a mass per side have their geometry and kinematics computed in the sweep's vector lanes; the
    // contact-point rules need each body's inertia along the normal, which the gather computes.
    bool kinematics = true;
    switch (config_.contact.damping_mass) {
      case DampingMass::edem: gather_raw<DampingMass::edem>(begin, end, block, v, w); break;
      case DampingMass::element: gather_raw<DampingMass::element>(begin, end, block, v, w); break;
      case DampingMass::sphere_share: gather_raw<DampingMass::sphere_share>(begin, end, block, v, w); break;
      case DampingMass::contact_point:
        gather<DampingMass::contact_point>(begin, end, block), kinematics = false;
        break;
      case DampingMass::contact_point_shared:
        gather<DampingMass::contact_point_shared>(begin, end, block), kinematics = false;
        break;
    }
    contact::sweep(law, block, end - begin, dt, kinematics, energy, results_kept_);
    if (results_kept_) {
      scatter(begin, end, block);
    } else {
      contact::Vec3Column& xi = contacts_.tangential_overlap;
      for (std::size_t k = begin, j = 0; k < end; ++k, ++j)
        xi.x[k] = block.xi_x[j], xi.y[k] = block.xi_y[j], xi.z[k] = block.xi_z[j];
    }
  };
  if (threads > 1) {
    parallel_for(threads, blocks, 1, [&](std::size_t blk) {
#ifdef _OPENMP
      contact::LawBlock& block = law_blocks_[static_cast<std::size_t>(omp_get_thread_num())];
#else
      contact::LawBlock& block = law_blocks_[0];
#endif
      evaluate_block(blk, block);
    });
    reduce(0, n);
  } else {
    for (std::size_t blk = 0; blk < blocks; ++blk) {
      evaluate_block(blk, law_blocks_[0]);
      reduce(blk * contact::kLawBlock, std::min(n, (blk + 1) * contact::kLawBlock), law_blocks_[0]);
    }
  }
}

void World::account_energy(bool start) {
  const double dt = config_.time_step;
  parallel_for(config_.threads, contacts_.size(), kParallelContacts, [&](std::size_t k) {
    const Contact c = contacts_.get(k);
    contact::ContactEnergy& e = energy_[k];
    const std::uint32_t ba = sphere_body_[c.sphere_a];
    const Vec3& wa = bodies_.angular_velocity[ba];
    Vec3 v = bodies_.velocity[ba] + wa.cross(c.point - bodies_.position[ba]);
    Vec3 wb = Vec3::Zero();
    if (!c.is_wall()) {
      const std::uint32_t bb = sphere_body_[c.sphere_b];
      wb = bodies_.angular_velocity[bb];
      v -= bodies_.velocity[bb] + wb.cross(c.point - bodies_.position[bb]);
    }
    const contact::ContactForces f{c.normal,  c.normal_elastic, c.normal_damping,
                                   c.tangential, Vec3(-e.tangential_stiffness * c.tangential_overlap),
                                   c.sliding, e.rolling_a, e.rolling_b};
    const contact::ContactPower now = contact::contact_power(f, v, wa, wb);
    const double normal_energy = 0.4 * c.normal_elastic * c.overlap;  // (2/5) F_n^el delta
    const double tangential_energy = 0.5 * e.tangential_stiffness * c.tangential_overlap.squaredNorm();
    if (start) {
      e.account.normal_elastic = normal_energy;
      e.account.tangential_elastic = tangential_energy;
    } else {
      contact::advance(e.account, e.power, now, normal_energy, tangential_energy, e.sliding_dissipation, dt);
    }
    e.power = now;
  });
}

EnergyBudget World::energy_budget() const {
  EnergyBudget e;
  const double dt = config_.time_step;
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    if (bodies_.fixed[b]) continue;
    e.kinetic += bodies_.translational_energy(b) + bodies_.rotational_energy(b);
    e.potential -= bodies_.mass[b] * config_.gravity.dot(bodies_.position[b]);
    const Vec3 contact_force = bodies_.force[b] - bodies_.mass[b] * config_.gravity;
    const Vec3 body_torque = bodies_.orientation[b].conjugate() * bodies_.torque[b];
    double kick = contact_force.squaredNorm() / bodies_.mass[b];
    for (int k = 0; k < 3; ++k)
      if (bodies_.principal_inertia[b][k] > 0.0) kick += body_torque[k] * body_torque[k] / bodies_.principal_inertia[b][k];
    e.verlet += 0.125 * dt * dt * kick;
    e.rotation_integrator += rotation_error_[b];
  }
  e.contacts = ended_energy_;
  for (const contact::ContactEnergy& c : energy_) e.contacts += c.account;
  return e;
}

void World::reset_loads(std::size_t b) {
  bodies_.force[b] = bodies_.mass[b] * config_.gravity;
  bodies_.torque[b].setZero();
}

void World::compute_forces(bool prepared_by_step) {
  if (!prepared_by_step)
    for (std::size_t b = 0; b < bodies_.size(); ++b) reset_loads(b);
  find_contacts();
  // Recomputing no contact needs no velocities (a scene in free flight copies nothing).
  if (results_on_request_ && !contacts_.empty() && !prepared_by_step) {
    evaluated_velocity_.assign(bodies_.velocity.begin(), bodies_.velocity.end());
    evaluated_angular_velocity_.assign(bodies_.angular_velocity.begin(), bodies_.angular_velocity.end());
  }
  evaluate_contacts();  // adds the contact forces and torques
}

void World::first_half(std::size_t b) {
  const double dt = config_.time_step;
  kick_and_drift(bodies_.position[b], bodies_.velocity[b], bodies_.force[b], bodies_.mass[b], dt);
  const Vec3& inertia = bodies_.principal_inertia[b];
  if (body_sphere_count_[b] == 1) {
    // Isotropic inertia: no gyroscopic term; orientation only matters for output (spec §4.4).
    sphere_turn(bodies_.angular_velocity[b], bodies_.torque[b], inertia.x(), dt);
    bodies_.orientation[b] = rotate_by(bodies_.orientation[b], bodies_.angular_velocity[b], dt);
    return;
  }
  if (config_.clump_integrator == contact::ClumpIntegrator::no_squish) {
    Quat4 q = to_quat4(bodies_.orientation[b]);
    Quat4& p = bodies_.rotor_momentum[b];
    // A zero torque (free flight) would add exactly zero: skipping it keeps the bits and a third of the cost.
    if (!bodies_.torque[b].isZero(0.0)) no_squish_kick(q, p, bodies_.orientation[b].conjugate() * bodies_.torque[b], 0.5 * dt);
    const bool track = config_.track_energy && track_rotation_;
    const double before = track ? rotor_energy(q, p, inertia) : 0.0;
    no_squish_free_rotation(q, p, inertia, dt);
    q.normalize();
    if (track) rotation_error_[b] += rotor_energy(q, p, inertia) - before;
    bodies_.orientation[b] = to_quat(q);
    const Vec3 wb = no_squish_body_momentum(q, p).cwiseQuotient(inertia.cwiseMax(1e-300));
    bodies_.angular_velocity[b] = bodies_.orientation[b] * wb;
  } else {
    Vec3 l = bodies_.angular_momentum(b) + 0.5 * dt * bodies_.torque[b];
    const bool track = config_.track_energy && track_rotation_;
    const double before =
        track ? 0.5 * l.dot(angular_velocity_from_momentum(bodies_.orientation[b], l, inertia)) : 0.0;
    bodies_.orientation[b] = richardson_rotate(bodies_.orientation[b], l, inertia, dt);
    bodies_.angular_velocity[b] = angular_velocity_from_momentum(bodies_.orientation[b], l, inertia);
    if (track) rotation_error_[b] += 0.5 * l.dot(bodies_.angular_velocity[b]) - before;
  }
}

void World::second_half(std::size_t b) {
  const double dt = config_.time_step;
  kick(bodies_.velocity[b], bodies_.force[b], bodies_.mass[b], dt);
  const Vec3& inertia = bodies_.principal_inertia[b];
  if (body_sphere_count_[b] == 1) {
    sphere_turn(bodies_.angular_velocity[b], bodies_.torque[b], inertia.x(), dt);
    return;
  }
  if (config_.clump_integrator == contact::ClumpIntegrator::no_squish) {
    // Without torque p is what first_half left, and so is the angular velocity computed from it.
    if (bodies_.torque[b].isZero(0.0)) return;
    const Quat4 q = to_quat4(bodies_.orientation[b]);
    Quat4& p = bodies_.rotor_momentum[b];
    no_squish_kick(q, p, bodies_.orientation[b].conjugate() * bodies_.torque[b], 0.5 * dt);
    const Vec3 wb = no_squish_body_momentum(q, p).cwiseQuotient(inertia.cwiseMax(1e-300));
    bodies_.angular_velocity[b] = bodies_.orientation[b] * wb;
  } else {
    const Vec3 l = bodies_.angular_momentum(b) + 0.5 * dt * bodies_.torque[b];
    bodies_.angular_velocity[b] = angular_velocity_from_momentum(bodies_.orientation[b], l, inertia);
  }
}

void World::list_moving_bodies() {
  // The lists change only with the bodies' fixed flags (bodies() lets a caller set them): comparing the flags the
  // lists were made from costs less than making them again.
  if (listed_fixed_ == bodies_.fixed) return;
  listed_fixed_ = bodies_.fixed;
  free_spheres_.clear();
  other_moving_bodies_.clear();
  fixed_bodies_.clear();
  for (std::uint32_t b = 0; b < bodies_.size(); ++b)
    (bodies_.fixed[b] ? fixed_bodies_ : sphere_at_centre_[b] ? free_spheres_ : other_moving_bodies_).push_back(b);
}

template <class SphereStep, class BodyStep>
void World::half_step(const SphereStep& spheres, const BodyStep& body, bool keep_velocities, bool place) {
  parallel_for(config_.threads, other_moving_bodies_.size(), kParallelBodies, [&](std::size_t i) {
    const std::uint32_t b = other_moving_bodies_[i];
    body(b);
    if (keep_velocities) evaluated_velocity_[b] = bodies_.velocity[b], evaluated_angular_velocity_[b] = bodies_.angular_velocity[b];
    if (place) place_spheres(b), reset_loads(b);
  });
  // Each body's step is its own: chunks in any order and on any thread give the same bits.
  integrate::SphereColumns columns{bodies_.position.data(),         bodies_.velocity.data(),
                                   bodies_.angular_velocity.data(), bodies_.orientation.data(),
                                   bodies_.force.data(),            bodies_.torque.data(),
                                   bodies_.mass.data(),             bodies_.principal_inertia.data()};
  if (keep_velocities) {
    columns.kept_velocity = evaluated_velocity_.data();
    columns.kept_angular_velocity = evaluated_angular_velocity_.data();
  }
  if (place) {
    columns.sphere_centre = sphere_center_.data();
    columns.first_sphere = body_first_sphere_.data();
    columns.gravity = &config_.gravity;
  }
  const std::size_t n = free_spheres_.size(), chunks = (n + kParallelBodies - 1) / kParallelBodies;
  parallel_for(config_.threads, chunks, 2, [&](std::size_t c) {
    const std::size_t begin = c * kParallelBodies;
    spheres(columns, free_spheres_.data() + begin, std::min(kParallelBodies, n - begin), config_.time_step);
  });
}

void World::step() {
  if (!initialized_) initialize();
  // Free single spheres take their steps in vector lanes (sphere_steps.hpp), the same arithmetic as first_half and
  // second_half.
  list_moving_bodies();
  // With contact results on request, the evaluation's velocities are kept as the first half writes them (instead
  // of a copy of every body's afterwards); fixed bodies keep whatever velocity they were given.
  const bool keep_velocities = results_on_request_;
  if (keep_velocities) {
    evaluated_velocity_.resize(bodies_.size());
    evaluated_angular_velocity_.resize(bodies_.size());
    for (const std::uint32_t b : fixed_bodies_)
      evaluated_velocity_[b] = bodies_.velocity[b], evaluated_angular_velocity_[b] = bodies_.angular_velocity[b];
  }
  // The first half also places the moved bodies' spheres and sets their forces to the weight, once it has used the
  // last ones; a fixed body's spheres are placed again, as a caller may have moved it.
  half_step(sphere_first_half, [&](std::uint32_t b) { first_half(b); }, keep_velocities, true);
  for (const std::uint32_t b : fixed_bodies_) place_spheres(b), reset_loads(b);
  compute_forces(true);
  half_step(sphere_second_half, [&](std::uint32_t b) { second_half(b); }, false, false);
  if (config_.track_energy) {
    account_energy(!energy_primed_);
    energy_primed_ = true;
  }
  ++steps_;
  ++steps_taken_;
  // time = steps * dt rather than accumulated sums, so long runs and restarts agree exactly.
  time_ = time_offset_ + static_cast<double>(steps_ - step_offset_) * config_.time_step;
#ifdef CORDEM_VALIDATE
  check_invariants(*this);
#endif
}

void World::run_until(double t_end) {
  while (time_ < t_end - 0.5 * config_.time_step) {
    const double remaining = std::ceil((t_end - time_) / config_.time_step - 0.5);
    advance(static_cast<std::uint64_t>(std::max(1.0, remaining)));
  }
}

std::uint64_t World::advance(std::uint64_t max_steps) {
  if (!initialized_) initialize();
  if (const std::uint64_t k = free_flight_steps(max_steps); k > 0) {
    fast_forward(k);
    return k;
  }
  step();
  return 1;
}

namespace {
// Fast-forwarding pays only over many steps, and the pair test is O(N^2): small scenes in flight only.
constexpr std::size_t kMaxFastForwardBodies = 64;
constexpr std::uint64_t kMinFastForwardSteps = 32;
// Fixed steps resume at least this many steps before the earliest possible contact.
constexpr std::uint64_t kFastForwardSafetySteps = 16;
// Largest rotation per step (rad) for which the Richardson step-angle bound below holds with its 3 % slack.
constexpr double kMaxBoundedStepAngle = 0.01;
// Largest |omega| dt (rad) for which exact_free_flight rotates a clump in one exact step (fast_forward()).
constexpr double kMaxExactFlightStepAngle = 1e-6;

// Smallest t >= 0 with speed t + accel t^2 / 2 = distance (distance > 0); the worst-case travel of a body.
double time_to_travel(double distance, double speed, double accel) {
  if (accel <= 0.0) return speed > 0.0 ? distance / speed : std::numeric_limits<double>::infinity();
  return 2.0 * distance / (speed + std::sqrt(speed * speed + 2.0 * accel * distance));
}

double closing_distance(double time, double speed, double accel) { return speed * time + 0.5 * accel * time * time; }

// How far a sphere can travel in free flight (docs/performance.md, "Fast-forward on the real gap").
//
// In free flight every body feels only its weight, so over a time t:
// * Translation. Velocity Verlet with a constant force reproduces the parabola x0 + v0 t + g t^2/2 exactly (up to
//   round-off), so the centres of two bodies i, j approach each other by at most |v_i - v_j| t + (a_i + a_j) t^2/2,
//   a = |g| for a moving body and 0 for a fixed one (a fixed body does not move; its v counts as 0).
// * Rotation. A sphere centre at rho from the centre of mass moves by at most (rotation angle) |rho|: the chord of a
//   rotation never exceeds the arc. Without torque the angular momentum L (space frame) is conserved, by the
//   integrators too: NO_SQUISH's free rotor is five exact rotations about body axes k, each by omega_k h =
//   L_k h / I_k (h = dt/2, dt/2, dt, dt/2, dt/2), which leave L unchanged; so one step turns the body by at most
//   |L| dt (1/I_1 + 1/I_2 + 1/I_3) (triangle inequality over the five). Richardson's step is the extrapolation
//   2 q_half - q_full of two rotations by at most |omega| dt with |omega| = |I^-1 L| <= |L| / I_min; in quaternion
//   space both lie within |omega| dt / 2 of q, so the extrapolation lies within 3 |omega| dt / 2 and, normalised,
//   turns the body by at most 3 |omega| dt (1 + 3 |omega| dt): 3.1 |L| dt / I_min while |omega| dt <= 0.01.
//   A single sphere sits at its centre of mass: its rotation moves no sphere centre.
// Summing, the gap between any sphere of body i and any sphere of body j (or a wall) shrinks by at most
// (|v_i - v_j| + w_i rho_i + w_j rho_j) t + (a_i + a_j) t^2 / 2 with w the spin bound above and rho the largest
// sphere-centre distance of each body. While the real gap (the closest distance between the two sphere sets, a
// lower bound of it, less the proximity margin and a round-off allowance) exceeds that, no contact can start,
// and fixed steps resume kFastForwardSafetySteps before the earliest time one could. The bounding spheres give a
// second valid bound that ignores rotation (they contain the body whatever its orientation); each pair keeps the
// longer of the two.
// Worst-case free-flight motion of one body: velocity (zero if fixed), acceleration bound, a bound on its rotation
// per unit time (rad/s; infinite where none is proven) and the largest sphere-centre distance from its centre of mass.
struct FlightBound {
  Vec3 velocity = Vec3::Zero();
  double accel = 0;
  double spin = 0;
  double arm = 0;
};

// NO_SQUISH's turn per unit time is at most |L| (1/I_1 + 1/I_2 + 1/I_3) (see above); zero moments are skipped axes.
double rotor_spin_bound(double angular_momentum, const Vec3& inertia) {
  double inverse_moments = 0;
  for (int k = 0; k < 3; ++k)
    if (inertia[k] > 0.0) inverse_moments += 1.0 / inertia[k];
  return angular_momentum * inverse_moments;
}

FlightBound flight_bound(const body::BodyStore& bodies, std::size_t b, const body::Shape& s, const WorldConfig& config) {
  if (bodies.fixed[b]) return {};
  FlightBound f;
  f.velocity = bodies.velocity[b];
  f.accel = config.gravity.norm();
  for (const Vec3& c : s.local_center) f.arm = std::max(f.arm, c.norm());
  if (f.arm == 0.0) return f;
  const Vec3& inertia = bodies.principal_inertia[b];
  if (s.radius.size() > 1 && config.clump_integrator == contact::ClumpIntegrator::no_squish) {
    f.spin = rotor_spin_bound(no_squish_body_momentum(to_quat4(bodies.orientation[b]), bodies.rotor_momentum[b]).norm(),
                              inertia);
  } else {
    f.spin = 3.1 * bodies.angular_momentum(b).norm() / inertia.minCoeff();
    if (f.spin * config.time_step > kMaxBoundedStepAngle) f.spin = std::numeric_limits<double>::infinity();
  }
  // Conservation holds up to round-off: a relative 1e-9 covers it for 1e7 steps.
  f.spin *= 1.0 + 1e-9;
  return f;
}

// One body's spheres in space and its bounding sphere.
struct SphereSet {
  std::span<const Vec3> centres;
  std::span<const double> radii;
  Vec3 centre;
  double bound;
};

// A lower bound of the closest distance between the sphere surfaces of two bodies, exact below threshold (threshold
// when no pair is closer). The gap of any pair involving sphere k of body a is at least k's gap to b's bounding
// sphere, which holds all of b's spheres: pairs with either sphere's bound above the threshold are at least that
// far apart; the others are measured, closest candidates first, until no candidate can beat the closest pair found.
double sphere_set_gap(const SphereSet& a, const SphereSet& b, double threshold) {
  thread_local std::vector<std::pair<double, std::uint32_t>> near_a, near_b;
  const auto near_spheres = [&](const SphereSet& set, const SphereSet& other, auto& out) {
    out.clear();
    for (std::uint32_t k = 0; k < set.centres.size(); ++k) {
      const double bound = (set.centres[k] - other.centre).norm() - set.radii[k] - other.bound;
      if (bound < threshold) out.emplace_back(bound, k);
    }
    std::sort(out.begin(), out.end());
  };
  near_spheres(a, b, near_a);
  if (near_a.empty()) return threshold;
  near_spheres(b, a, near_b);
  double best = threshold;
  for (const auto& [bound_a, i] : near_a) {
    if (bound_a >= best) break;
    for (const auto& [bound_b, j] : near_b) {
      if (bound_b >= best) break;
      best = std::min(best, (a.centres[i] - b.centres[j]).norm() - a.radii[i] - b.radii[j]);
    }
  }
  return best;
}
}  // namespace

std::uint64_t World::free_flight_steps(std::uint64_t max_steps) const {
  if (!config_.fast_forward || max_steps < kMinFastForwardSteps || !contacts_.empty()) return 0;
  if (bodies_.size() > kMaxFastForwardBodies) return 0;
  const double dt = config_.time_step;
  const double margin = config_.fast_forward_margin;
  const double wanted = static_cast<double>(max_steps + kFastForwardSafetySteps) * dt;
  // Positions carry round-off of about one ulp per step; this many ulps of the coordinates cover the horizon.
  const double roundoff_ulps = 4.0 * static_cast<double>(max_steps + kFastForwardSafetySteps);
  double horizon = wanted;
  thread_local std::vector<FlightBound> bound;
  bound.resize(bodies_.size());
  for (std::size_t b = 0; b < bodies_.size(); ++b) bound[b] = flight_bound(bodies_, b, shapes_[bodies_.shape[b]], config_);
  const auto sphere_set = [&](std::size_t b) {
    const std::size_t first = body_first_sphere_[b], count = shapes_[bodies_.shape[b]].radius.size();
    return SphereSet{std::span(sphere_center_).subspan(first, count), std::span(sphere_radius_).subspan(first, count),
                     bodies_.position[b], body_bound_[b]};
  };
  const auto roundoff = [&](const Vec3& x, double extent) {
    return roundoff_ulps * std::numeric_limits<double>::epsilon() * (x.cwiseAbs().maxCoeff() + extent);
  };

  for (std::size_t i = 0; i < bodies_.size(); ++i)
    for (std::size_t j = i + 1; j < bodies_.size(); ++j) {
      if (bodies_.fixed[i] && bodies_.fixed[j]) continue;
      const FlightBound &fi = bound[i], &fj = bound[j];
      const double speed = (fi.velocity - fj.velocity).norm(), accel = fi.accel + fj.accel;
      const double slack = margin + roundoff(bodies_.position[i], body_bound_[i]) + roundoff(bodies_.position[j], body_bound_[j]);
      const double centre_gap = (bodies_.position[i] - bodies_.position[j]).norm() - body_bound_[i] - body_bound_[j] - slack;
      const double by_bounds = centre_gap > 0.0 ? time_to_travel(centre_gap, speed, accel) : 0.0;
      if (by_bounds >= horizon) continue;
      const double sphere_speed = speed + fi.spin * fi.arm + fj.spin * fj.arm;
      if (!std::isfinite(sphere_speed)) {
        if (by_bounds <= 0.0) return 0;
        horizon = by_bounds;
        continue;
      }
      const double reach = closing_distance(horizon, sphere_speed, accel) + slack;
      const double found = sphere_set_gap(sphere_set(i), sphere_set(j), reach);
      if (found >= reach) continue;  // no sphere pair can close its gap within the horizon
      const double gap = found - slack;
      if (gap <= 0.0 && by_bounds <= 0.0) return 0;
      horizon = std::min(horizon, std::max(by_bounds, gap > 0.0 ? time_to_travel(gap, sphere_speed, accel) : 0.0));
    }

  thread_local std::vector<contact::WallHit> hits;
  thread_local std::vector<std::pair<std::uint32_t, contact::WallHit>> sphere_hits;
  thread_local std::vector<double> search_radius;
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    if (bodies_.fixed[b]) continue;
    const FlightBound& f = bound[b];
    const double v = f.velocity.norm();
    const double slack = margin + roundoff(bodies_.position[b], body_bound_[b]);
    const double sphere_speed = v + f.spin * f.arm;
    const std::uint32_t first = body_first_sphere_[b];
    const std::size_t count = shapes_[bodies_.shape[b]].radius.size();
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      // Walls within the reach of the body's bounding sphere over the horizon; their nearest point bounds the flight.
      const double search = body_bound_[b] + slack + closing_distance(horizon, v, f.accel);
      hits.clear();
      contact::sphere_wall_contacts(bodies_.position[b], search, walls_[w], wall_grids_[w].get(), hits);
      if (hits.empty()) continue;
      double deepest = 0;
      for (const auto& h : hits) deepest = std::max(deepest, h.overlap);
      const double clearance = search - deepest - body_bound_[b] - slack;
      const double by_bounds = clearance > 0.0 ? time_to_travel(clearance, v, f.accel) : 0.0;
      if (by_bounds >= horizon) continue;
      if (!std::isfinite(sphere_speed) || count == 1) {
        if (by_bounds <= 0.0) return 0;
        horizon = by_bounds;
        continue;
      }
      // The spheres themselves: each one's distance to the wall, searched as far as the horizon's reach.
      const double reach = closing_distance(horizon, sphere_speed, f.accel) + slack;
      search_radius.assign(sphere_radius_.begin() + first, sphere_radius_.begin() + first + static_cast<std::ptrdiff_t>(count));
      for (double& r : search_radius) r += reach;
      sphere_hits.clear();
      contact::spheres_wall_contacts(std::span(sphere_center_).subspan(first, count), search_radius, walls_[w],
                                     wall_grids_[w].get(), sphere_hits);
      if (sphere_hits.empty()) continue;  // no sphere within the horizon's reach of the wall
      double gap = reach - slack;
      for (const auto& [k, h] : sphere_hits) gap = std::min(gap, reach - h.overlap - slack);
      if (gap <= 0.0 && by_bounds <= 0.0) return 0;
      horizon = std::min(horizon, std::max(by_bounds, gap > 0.0 ? time_to_travel(gap, sphere_speed, f.accel) : 0.0));
    }
  }
  const double whole_steps = std::floor(horizon / dt) - static_cast<double>(kFastForwardSafetySteps);
  if (!(whole_steps >= static_cast<double>(kMinFastForwardSteps))) return 0;
  return std::min(max_steps, static_cast<std::uint64_t>(whole_steps));
}

void World::fast_forward(std::uint64_t steps) {
  // No contact can act, so every step's force is the weight and its torque zero, as compute_forces() would find
  // them: the bodies are moved by the integrator's own update (velocity Verlet, exact for the parabola; the
  // free-rotor sequence for clumps) without detecting contacts, so the flight is bit-identical to fixed steps.
  // NO_SQUISH clumps take the same arithmetic as first_half() and second_half() without what a torque-free
  // step leaves unchanged or overwrites (the zero kicks, the angular velocity of every step but the last), and
  // step side by side so the CPU overlaps their rotor sequences.
  const double dt = config_.time_step;
  // exact_free_flight: one step for the whole flight, where it equals the per-step replay to round-off. Translation
  // always: velocity Verlet under a constant force is the parabola. Rotation: exactly for a single sphere (a
  // constant omega about a fixed axis); for a clump by torque_free_rotation (to round-off) while NO_SQUISH's and
  // Richardson's own error per step, O((|omega| dt)^3), is below round-off: |omega| dt <= 1e-6 puts it near 1e-18.
  const auto exact_flight = [&](std::size_t b) {
    const body::Shape& shape = shapes_[bodies_.shape[b]];
    const Vec3& inertia = bodies_.principal_inertia[b];
    const bool single = shape.radius.size() == 1;
    Quat4 q = to_quat4(bodies_.orientation[b]);
    Quat4 p = bodies_.rotor_momentum[b];
    if (!single) {
      if (config_.clump_integrator == contact::ClumpIntegrator::richardson)
        p = no_squish_momentum(q, bodies_.orientation[b].conjugate() * bodies_.angular_momentum(b));
      const double spin = rotor_spin_bound(no_squish_body_momentum(q, p).norm(), inertia);
      if (!(spin * dt <= kMaxExactFlightStepAngle)) return false;
      torque_free_rotation(q, p, inertia, static_cast<double>(steps) * dt, spin);
    }
    const double t = static_cast<double>(steps) * dt;
    const Vec3 accel = bodies_.force[b] / bodies_.mass[b];
    bodies_.position[b] += t * bodies_.velocity[b] + (0.5 * t * t) * accel;
    bodies_.velocity[b] += t * accel;
    if (single) {
      bodies_.orientation[b] = rotate_by(bodies_.orientation[b], bodies_.angular_velocity[b], t);
      return true;
    }
    bodies_.orientation[b] = to_quat(q);
    const Vec3 lb = no_squish_body_momentum(q, p);
    if (config_.clump_integrator == contact::ClumpIntegrator::no_squish) {
      bodies_.rotor_momentum[b] = p;
      bodies_.angular_velocity[b] = bodies_.orientation[b] * lb.cwiseQuotient(inertia.cwiseMax(1e-300));
    } else {
      bodies_.angular_velocity[b] = angular_velocity_from_momentum(bodies_.orientation[b], bodies_.orientation[b] * lb, inertia);
    }
    return true;
  };
  struct Rotor {
    std::size_t body;
    Quat4 q;
    Vec3 first_kick, second_kick;
  };
  thread_local std::vector<Rotor> rotors;
  rotors.clear();
  // Without torques the only change of rotational energy is the rotation integrator's own: measured over the
  // whole flight instead of per step.
  const bool track = config_.track_energy;
  thread_local std::vector<double> rotational_before;
  if (track) {
    rotational_before.resize(bodies_.size());
    for (std::size_t b = 0; b < bodies_.size(); ++b) rotational_before[b] = bodies_.rotational_energy(b);
    track_rotation_ = false;
  }
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    if (bodies_.fixed[b]) continue;
    if (config_.exact_free_flight && exact_flight(b)) continue;
    const bool rotor = shapes_[bodies_.shape[b]].radius.size() > 1 &&
                       config_.clump_integrator == contact::ClumpIntegrator::no_squish && bodies_.torque[b].isZero(0.0);
    if (rotor) {
      const double inv_m = 1.0 / bodies_.mass[b];
      rotors.push_back({b, to_quat4(bodies_.orientation[b]), (0.5 * dt * inv_m) * bodies_.force[b],
                        (0.5 * dt / bodies_.mass[b]) * bodies_.force[b]});
      continue;
    }
    for (std::uint64_t k = 0; k < steps; ++k) {
      first_half(b);
      second_half(b);
    }
  }
  for (std::uint64_t k = 0; k < steps; ++k)
    for (Rotor& r : rotors) {
      Vec3& v = bodies_.velocity[r.body];
      v += r.first_kick;
      bodies_.position[r.body] += dt * v;
      v += r.second_kick;
      no_squish_free_rotation(r.q, bodies_.rotor_momentum[r.body], bodies_.principal_inertia[r.body], dt);
      r.q.normalize();
    }
  for (const Rotor& r : rotors) {
    bodies_.orientation[r.body] = to_quat(r.q);
    const Vec3 wb = no_squish_body_momentum(r.q, bodies_.rotor_momentum[r.body])
                        .cwiseQuotient(bodies_.principal_inertia[r.body].cwiseMax(1e-300));
    bodies_.angular_velocity[r.body] = bodies_.orientation[r.body] * wb;
  }
  if (track) {
    track_rotation_ = true;
    for (std::size_t b = 0; b < bodies_.size(); ++b)
      if (!bodies_.fixed[b] && shapes_[bodies_.shape[b]].radius.size() > 1)
        rotation_error_[b] += bodies_.rotational_energy(b) - rotational_before[b];
  }
  update_spheres();
  compute_forces();
  if (track) account_energy(!energy_primed_);
  steps_ += steps;
  ++steps_taken_;
  time_ = time_offset_ + static_cast<double>(steps_ - step_offset_) * config_.time_step;
#ifdef CORDEM_VALIDATE
  check_invariants(*this);
#endif
}

std::uint64_t World::state_hash() const {
  StateHasher h;
  h.add(time_);
  h.add(steps_);
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    h.add(bodies_.position[b]);
    h.add(bodies_.velocity[b]);
    h.add(bodies_.orientation[b]);
    h.add(bodies_.angular_velocity[b]);
  }
  for (std::size_t k = 0; k < contacts_.size(); ++k) {
    h.add(static_cast<std::uint64_t>(contacts_.id[k].sphere_a) << 32 | contacts_.id[k].sphere_b);
    h.add(contacts_.tangential_overlap.get(k));
  }
  return h.value();
}

io::Checkpoint World::checkpoint() const {
  io::Checkpoint c;
  c.time = time_;
  c.steps = steps_;
  c.time_offset = time_offset_;
  c.step_offset = step_offset_;
  c.time_step = config_.time_step;
  for (std::size_t b = 0; b < bodies_.size(); ++b)
    c.bodies.push_back({bodies_.user_id[b], bodies_.position[b], bodies_.velocity[b], bodies_.orientation[b],
                        bodies_.angular_velocity[b], bodies_.rotor_momentum[b], bodies_.force[b], bodies_.torque[b]});
  for (const Contact& k : contacts())
    c.contacts.push_back({k.sphere_a, k.sphere_b, k.wall, k.tangential_overlap, k.normal, k.overlap, k.point,
                          k.normal_elastic, k.normal_damping, k.normal_stiffness, k.normal_damping_coefficient,
                          k.damping_mass, k.tangential, k.relative_velocity, k.torque_a, k.torque_b, k.sliding});
  return c;
}

void World::restore(const WorldState& s) {
  if (s.bodies.size() != bodies_.size()) throw std::invalid_argument("state has a different number of bodies");
  if (!initialized_) initialize();
  bodies_ = s.bodies;
  contacts_ = s.contacts;
  contact_rows_valid_ = false;
  results_kept_ = s.results_kept;
  evaluated_velocity_ = s.evaluated_velocity;
  evaluated_angular_velocity_ = s.evaluated_angular_velocity;
  time_ = s.time;
  time_offset_ = s.time_offset;
  steps_ = s.steps;
  step_offset_ = s.step_offset;
  energy_primed_ = config_.track_energy && s.contact_energy.size() == contacts_.size();
  if (energy_primed_) {
    energy_ = s.contact_energy;
    ended_energy_ = s.ended_energy;
    rotation_error_ = s.rotation_error;
  } else {
    energy_.assign(config_.track_energy ? contacts_.size() : 0, contact::ContactEnergy{});
    ended_energy_ = {};
    rotation_error_.assign(bodies_.size(), 0.0);
  }
  update_spheres();
}

void World::restore(const io::Checkpoint& j) {
  if (j.bodies.size() != bodies_.size())
    throw std::invalid_argument("checkpoint has " + std::to_string(j.bodies.size()) + " bodies, the scene " +
                                std::to_string(bodies_.size()));
  if (j.time_step != config_.time_step) throw std::invalid_argument("checkpoint time step differs from the scene's");
  if (!initialized_) initialize();
  time_ = j.time;
  steps_ = j.steps;
  time_offset_ = j.time_offset;
  step_offset_ = j.step_offset;
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const io::CheckpointBody& s = j.bodies[b];
    if (s.id != bodies_.user_id[b]) throw std::invalid_argument("checkpoint body " + std::to_string(b) + " has a different id");
    bodies_.position[b] = s.position;
    bodies_.velocity[b] = s.velocity;
    bodies_.orientation[b] = s.orientation;
    bodies_.angular_velocity[b] = s.angular_velocity;
    bodies_.rotor_momentum[b] = s.rotor_momentum;
    bodies_.force[b] = s.force;
    bodies_.torque[b] = s.torque;
  }
  contacts_.clear();
  contact_rows_valid_ = false;
  for (const io::CheckpointContact& s : j.contacts) {
    Contact c;
    c.sphere_a = s.a;
    c.sphere_b = s.b;
    c.wall = s.wall;
    if (c.sphere_a >= sphere_center_.size()) throw std::invalid_argument("checkpoint contact names an unknown sphere");
    c.tangential_overlap = s.history;
    c.normal = s.normal;
    c.overlap = s.overlap;
    c.point = s.point;
    c.normal_elastic = s.normal_elastic;
    c.normal_damping = s.normal_damping;
    c.normal_stiffness = s.normal_stiffness;
    c.normal_damping_coefficient = s.normal_damping_coefficient;
    c.damping_mass = s.damping_mass;
    c.tangential = s.tangential;
    c.relative_velocity = s.relative_velocity;
    c.torque_a = s.torque_a;
    c.torque_b = s.torque_b;
    c.sliding = s.sliding;
    contacts_.push_back(c);
  }
  contacts_.previous_tangential_overlap = contacts_.tangential_overlap;
  results_kept_ = true;  // the checkpoint holds every contact's results
  // The checkpoint format keeps no energy terms: a new account starts with the next step.
  energy_.assign(config_.track_energy ? contacts_.size() : 0, contact::ContactEnergy{});
  ended_energy_ = {};
  rotation_error_.assign(bodies_.size(), 0.0);
  energy_primed_ = false;
  update_spheres();
}

}  // namespace cordem::integrate
