// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Portable deterministic random numbers: seeds for repeats, bootstrap resampling, synthetic noise, the collision
// test's pose scatter. The <random> engines are portable but their distributions are not (uniform_int_distribution
// and normal_distribution differ between standard libraries), and results must be the same bits everywhere, so
// the few distributions needed are here.
#pragma once

#include "core/types.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>

namespace cordem {

/// SplitMix64 finaliser: a bijective 64-bit mix (Steele, Lea, Flood 2014).
inline std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// Combines a value into a running seed (order matters).
inline std::uint64_t mix_in(std::uint64_t seed, std::uint64_t value) { return mix64(seed ^ mix64(value)); }
inline std::uint64_t mix_in(std::uint64_t seed, double value) { return mix_in(seed, std::bit_cast<std::uint64_t>(value)); }

/// A standard normal deviate from two uniforms by the Box-Muller transform (one of the pair; simplicity over
/// speed). u1 in (0, 1], so the log is finite; u2 in [0, 1).
inline double box_muller(double u1, double u2) { return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2); }

/// SplitMix64 generator: the calibration's seeds, resampling and synthetic noise.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    const std::uint64_t out = mix64(state_);
    state_ += 0x9e3779b97f4a7c15ULL;
    return out;
  }
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1p-53; }
  /// Uniform integer in [0, n), n > 0, without modulo bias (rejection of the short last block).
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    for (;;) {
      const std::uint64_t x = next();
      if (x < limit) return x % n;
    }
  }
  /// Standard normal (box_muller); the two uniforms are drawn in this order.
  double normal() {
    const double u1 = 1.0 - uniform();
    const double u2 = uniform();
    return box_muller(u1, u2);
  }

 private:
  std::uint64_t state_;
};

/// Normal deviates from the Mersenne twister mt19937_64 (whose output the standard fixes) by Box-Muller on 53-bit
/// uniforms: the collision test's pose scatter (docs/collision-test.md). A stream of its own besides Rng, because
/// drawing the scatter from Rng would change every perturbed result that has been computed with this one.
class NormalDeviates {
 public:
  explicit NormalDeviates(std::uint64_t seed) : engine_(seed) {}
  double next() {
    const double u1 = (static_cast<double>(engine_() >> 11) + 0.5) * 0x1.0p-53;  // in (0, 1): never 0
    const double u2 = static_cast<double>(engine_() >> 11) * 0x1.0p-53;
    return box_muller(u1, u2);
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace cordem
