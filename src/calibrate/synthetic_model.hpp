// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Synthetic forward models with known fixed points: they test the calibration without DEM.
#pragma once

#include "calibrate/forward_model.hpp"

#include <string>

namespace cordem::calibrate {

/// Parameters of a synthetic model: mean F(e) = k2 e^2 + k1 e + k0, plus noise.
struct SyntheticSpec {
  double k0 = 0.0, k1 = 1.0, k2 = 0.0;
  double noise = 0.0;   ///< sd of a per-repeat offset that varies smoothly with e (what CRN cancels)
  double jitter = 0.0;  ///< sd of noise drawn afresh for every (seed, e): non-smooth in e
  double direct_offset = 0.0;  ///< energetic_direct_work = energetic + this
  int delay_ms = 0;     ///< sleep per simulation, to test progress and kill-and-resume; not an input
  /// Testing the valid-repeat rule: the energetic COR is NaN (note "synthetic_invalid") for every
  /// repeat r with (r + 1) % invalid_every == 0 (0: never), and for every repeat at inputs below
  /// invalid_below, as the DEM's Eq. 30 fails at low e. The direct-work COR keeps its value.
  int invalid_every = 0;
  double invalid_below = 0.0;
};

/// Builds one of the synthetic models. Names and options (all optional, comma-separated):
///   synthetic-identity   F(e) = e                         noise, jitter, direct_offset, delay_ms
///   synthetic-affine     F(e) = fixed + slope (e - fixed) fixed (default 0.47) or ratio (fixed = ratio e_K),
///                                                         slope (default 0.3), and the above
///   synthetic-quadratic  F(e) = k2 e^2 + k1 e + k0        k2, k1, k0 (default the paper's fit), and the above
/// and, for every model, invalid_every and invalid_below (SyntheticSpec).
/// The identity string lists the options that change results (not delay_ms; the invalid_* only when set).
ForwardModelInfo make_synthetic_model(const std::string& name, const std::string& options);

/// Mean F(e) of a synthetic spec and its per-repeat noise; exposed for tests.
double synthetic_value(const SyntheticSpec& spec, double e, std::uint64_t seed);

/// `synthetic-impact`: post-collision velocities of grain 1 in closed form (a frictionless point impulse between
/// two mirrored rigid grains whose contact sits L sin(pitch) above the centres of mass; docs/calibration.md), for
/// testing the measured calibration. The model reads pitch and camera-centre (ms) from Condition::model_variant.
struct SyntheticImpact {
  double vx = 0, vz = 0, wy = 0;
};
SyntheticImpact synthetic_impact(double e, double pitch_deg, double camera_centre_s, double angle_deg, double speed);

}  // namespace cordem::calibrate
