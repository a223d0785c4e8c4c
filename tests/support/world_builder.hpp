// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Test helper: small worlds built in code (one or two materials, spheres, clumps, a rigid plane).
#pragma once

#include "geometry/clump_template.hpp"
#include "integrate/world.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace cordem::testing {

inline body::Material make_material(double youngs, double poisson, double density, const char* name = "m") {
  body::Material m;
  m.name = name;
  m.density = density;
  m.poisson_ratio = poisson;
  m.shear_modulus = youngs / (2.0 * (1.0 + poisson));
  return m;
}

/// A wall material stiff enough to act as the analytically rigid plane of spec verification §0.
inline body::Material rigid_material(double poisson) {
  body::Material m;
  m.name = "rigid";
  m.density = 1e30;
  m.poisson_ratio = poisson;
  m.shear_modulus = 1e25;
  return m;
}

inline body::Shape sphere_shape(double radius) {
  const Vec3 c = Vec3::Zero();
  return geometry::make_clump_template("sphere", std::span(&c, 1), std::span(&radius, 1));
}

inline body::Shape clump_shape(const std::vector<Vec3>& centers, const std::vector<double>& radii) {
  return geometry::make_clump_template("clump", centers, radii);
}

/// The engine switches a test may set, named (make_world's last argument): positional flags let a bool be read
/// as the neighbour skin in metres without a warning.
struct EngineSwitches {
  bool fast_forward = true;
  bool exact_free_flight = true;  // WorldConfig::exact_free_flight
  double neighbour_skin = -1;  // WorldConfig::neighbour_skin
  bool track_energy = false;
  bool contact_results_on_request = false;  // WorldConfig::contact_results_on_request
};

/// Builds a world with materials[0..n) and one interaction used for every material pair.
inline integrate::World make_world(const std::vector<body::Material>& materials, const body::Interaction& interaction,
                                   std::vector<body::Shape> shapes, double dt, Vec3 gravity = Vec3::Zero(),
                                   contact::ContactOptions options = {}, int threads = 1, EngineSwitches switches = {}) {
  body::PairTable pairs(materials.size());
  for (std::size_t a = 0; a < materials.size(); ++a)
    for (std::size_t b = a; b < materials.size(); ++b)
      pairs.set(static_cast<body::MaterialId>(a), static_cast<body::MaterialId>(b),
                body::make_pair_params(materials[a], materials[b], interaction));
  integrate::WorldConfig config;
  config.time_step = dt;
  config.gravity = gravity;
  config.contact = options;
  config.threads = threads;
  config.fast_forward = switches.fast_forward;
  config.exact_free_flight = switches.exact_free_flight;
  config.neighbour_skin = switches.neighbour_skin;
  config.track_energy = switches.track_energy;
  config.contact_results_on_request = switches.contact_results_on_request;
  return integrate::World(config, materials, pairs, std::move(shapes));
}

inline void add_ground(integrate::World& world, body::MaterialId material) {
  body::Wall w;
  w.name = "ground";
  w.material = material;
  w.geometry = body::PlaneWall{Vec3::Zero(), Vec3::UnitZ()};
  world.add_wall(w);
}

/// What one impact did: measured over the steps in contact.
struct ImpactRecord {
  double duration = 0;
  double max_overlap = 0;
  double max_normal_force = 0;
  int contact_steps = 0;
};

/// Steps until the bodies have touched and separated again (or max_steps); returns contact statistics.
inline ImpactRecord run_impact(integrate::World& world, long max_steps = 10'000'000) {
  ImpactRecord r;
  bool touched = false;
  double first = 0, last = 0;
  for (long s = 0; s < max_steps; ++s) {
    world.step();
    const auto& cs = world.contacts();
    if (!cs.empty()) {
      if (!touched) first = world.time() - world.config().time_step;
      touched = true;
      last = world.time();
      ++r.contact_steps;
      double f = 0;
      for (const auto& c : cs) {
        r.max_overlap = std::max(r.max_overlap, c.overlap);
        f += c.normal_elastic + c.normal_damping;
      }
      r.max_normal_force = std::max(r.max_normal_force, f);
    } else if (touched) {
      break;
    }
  }
  r.duration = last - first;
  return r;
}

}  // namespace cordem::testing
