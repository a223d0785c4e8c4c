// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Synthetic forward models: closed-form F(e) with seeded noise, instantaneous unless asked to wait.
#include "calibrate/synthetic_model.hpp"

#include "core/error.hpp"
#include "core/random.hpp"
#include "core/types.hpp"

#include <fmt/format.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <map>
#include <thread>

namespace cordem::calibrate {

namespace {

std::map<std::string, double> parse_options(const std::string& options) {
  std::map<std::string, double> out;
  std::size_t pos = 0;
  while (pos < options.size()) {
    std::size_t comma = options.find(',', pos);
    if (comma == std::string::npos) comma = options.size();
    const std::string item = options.substr(pos, comma - pos);
    pos = comma + 1;
    if (item.empty()) continue;
    const auto eq = item.find('=');
    if (eq == std::string::npos)
      throw InputError("--model", 0, item, "synthetic model options are key=value pairs");
    const std::string key = item.substr(0, eq);
    const std::string text = item.substr(eq + 1);
    double value = 0.0;
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || ptr != text.data() + text.size() || !std::isfinite(value))
      throw InputError("--model", 0, key, fmt::format("'{}' is not a finite number", text));
    out[key] = value;
  }
  return out;
}

}  // namespace

double synthetic_value(const SyntheticSpec& spec, double e, std::uint64_t seed) {
  double f = spec.k0 + e * (spec.k1 + e * spec.k2);
  if (spec.noise > 0.0) {
    // Smooth in e for a fixed seed, as a DEM repeat is: same grain orientation, slightly
    // different contact force history.
    Rng rng(mix_in(seed, std::uint64_t{1}));
    const double z0 = rng.normal();
    const double z1 = rng.normal();
    f += spec.noise * (z0 + z1 * (e - 0.5));
  }
  if (spec.jitter > 0.0) {
    Rng rng(mix_in(mix_in(seed, std::uint64_t{2}), e));
    f += spec.jitter * rng.normal();
  }
  return f;
}

SyntheticImpact synthetic_impact(double e, double pitch_deg, double camera_centre_s, double angle_deg, double speed) {
  // Two mirrored rigid grains, a frictionless impulse P along X at height h = L sin(pitch) above each centre of
  // mass: the pair's effective mass along X is 1 / (2 (1/M + h^2/I)), so P = (1 + e) V0 / (1/M + h^2/I) for the
  // approach speed V0 = V cos(angle) of each grain; dV_X = P / M, w_Y = P h / I. V_Z is the impact's plus the free
  // fall until the camera window's centre (the collision adds none: the impulse is horizontal).
  constexpr double kMass = 3.09e-4, kInertia = 3.14e-9, kHalfLength = 6e-3, kDeg = kPi / 180;
  const double h = kHalfLength * std::sin(pitch_deg * kDeg);
  const double v0 = speed * std::cos(angle_deg * kDeg);
  const double impulse = (1.0 + e) * v0 / (1.0 / kMass + h * h / kInertia);
  SyntheticImpact out;
  out.vx = v0 - impulse / kMass;
  out.wy = impulse * h / kInertia;
  out.vz = -(speed * std::sin(angle_deg * kDeg) + kGravity * camera_centre_s);
  return out;
}

namespace {

// The measured calibration's per-request options (Condition::model_variant) that the impact model reads.
std::map<std::string, double> variant_values(const std::string& variant) {
  std::map<std::string, double> out;
  std::size_t pos = 0;
  while (pos < variant.size()) {
    const std::size_t end = std::min(variant.find(';', pos), variant.size());
    const std::string item = variant.substr(pos, end - pos);
    pos = end + 1;
    const auto eq = item.find('=');
    if (eq == std::string::npos) continue;
    double v = 0;
    const std::string text = item.substr(eq + 1);
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec == std::errc() && ptr == text.data() + text.size()) out[item.substr(0, eq)] = v;
  }
  return out;
}

ForwardModelInfo make_impact_model(const std::string& options) {
  auto opts = parse_options(options);
  const double pitch = opts.count("pitch") ? opts["pitch"] : 17.0;
  opts.erase("pitch");
  if (!opts.empty()) throw InputError("--model", 0, opts.begin()->first, "unknown option of synthetic-impact (known: pitch)");
  ForwardModelInfo info;
  info.identity = fmt::format("synthetic-impact:pitch={}", pitch);
  info.evaluate = [pitch](const Condition& c, double input, int, std::uint64_t) {
    const auto v = variant_values(c.model_variant);
    const double p = v.count("pitch") ? v.at("pitch") : pitch;
    const double camera = (v.count("camera-centre") ? v.at("camera-centre") : 1.5) * 1e-3;
    const SyntheticImpact s = synthetic_impact(input, p, camera, c.impact_angle_deg, c.impact_velocity_m_s);
    Evaluation ev;
    ev.energetic = ev.energetic_direct_work = ev.kinematic = ev.kinetic = input;  // frictionless point impulse
    ev.kinematic_centroid = -s.vx / (c.impact_velocity_m_s * std::cos(c.impact_angle_deg * kPi / 180));
    ev.v1 = {s.vx, 0.0, s.vz};
    ev.v2 = {-s.vx, 0.0, s.vz};
    ev.w1 = {0.0, s.wy, 0.0};
    ev.w2 = {0.0, -s.wy, 0.0};
    ev.steps = 1;
    return ev;
  };
  return info;
}

}  // namespace

ForwardModelInfo make_synthetic_model(const std::string& name, const std::string& options) {
  if (name == "synthetic-impact") return make_impact_model(options);
  auto opts = parse_options(options);
  auto take = [&](const std::string& key, double fallback) {
    auto it = opts.find(key);
    if (it == opts.end()) return fallback;
    const double v = it->second;
    opts.erase(it);
    return v;
  };
  SyntheticSpec spec;
  bool relative = false;  // affine with ratio: the fixed point is ratio * e_K of each condition
  double ratio = 0.0, slope = 0.0, fixed = 0.0;
  if (name == "synthetic-identity") {
    spec.k0 = 0.0, spec.k1 = 1.0, spec.k2 = 0.0;
  } else if (name == "synthetic-affine") {
    slope = take("slope", 0.3);
    if (opts.count("ratio") && opts.count("fixed"))
      throw InputError("--model", 0, "ratio", "give either fixed or ratio, not both");
    relative = opts.count("ratio") != 0;
    ratio = take("ratio", 1.0);
    fixed = take("fixed", 0.47);
    spec.k2 = 0.0, spec.k1 = slope, spec.k0 = fixed * (1.0 - slope);
  } else if (name == "synthetic-quadratic") {
    // Default: the paper's fit at 60 deg, 0.9 m/s (fixed point 0.474).
    spec.k2 = take("k2", 11.41), spec.k1 = take("k1", -12.0), spec.k0 = take("k0", 3.598);
  } else {
    throw InputError("--model", 0, "", fmt::format("unknown synthetic model '{}'", name));
  }
  spec.noise = take("noise", 0.0);
  spec.jitter = take("jitter", 0.0);
  spec.direct_offset = take("direct_offset", 0.0);
  const double invalid_every = take("invalid_every", 0.0);
  spec.invalid_below = take("invalid_below", 0.0);
  if (invalid_every < 0 || invalid_every > 1e6 || invalid_every != std::floor(invalid_every))
    throw InputError("--model", 0, "invalid_every", "must be a whole number in [0, 1000000]");
  spec.invalid_every = static_cast<int>(invalid_every);
  const double delay = take("delay_ms", 0.0);
  if (spec.noise < 0 || spec.jitter < 0 || delay < 0 || delay > 60000)
    throw InputError("--model", 0, "", "noise and jitter must be >= 0, delay_ms in [0, 60000]");
  spec.delay_ms = static_cast<int>(delay);
  if (!opts.empty()) throw InputError("--model", 0, opts.begin()->first, fmt::format("unknown option of {}", name));

  ForwardModelInfo info;
  info.identity = relative ? fmt::format("{}:ratio={},slope={}", name, ratio, slope)
                           : fmt::format("{}:k2={},k1={},k0={}", name, spec.k2, spec.k1, spec.k0);
  info.identity += fmt::format(",noise={},jitter={},direct_offset={}", spec.noise, spec.jitter, spec.direct_offset);
  // Appended only when set, so the identities (and journal keys) of every earlier synthetic campaign stand.
  if (spec.invalid_every > 0) info.identity += fmt::format(",invalid_every={}", spec.invalid_every);
  if (spec.invalid_below > 0) info.identity += fmt::format(",invalid_below={}", spec.invalid_below);
  info.evaluate = [spec, relative, ratio, slope](const Condition& c, double input, int repeat, std::uint64_t seed) {
    if (spec.delay_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(spec.delay_ms));
    SyntheticSpec s = spec;
    if (relative) s.k0 = ratio * c.kinematic_cor_mean * (1.0 - slope);
    Evaluation ev;
    ev.energetic = synthetic_value(s, input, seed);
    ev.energetic_direct_work = ev.energetic + s.direct_offset;
    // The remaining fields are placeholders with no physics, there so every output column is
    // exercised: the contact law's own COR for the kinematic and kinetic ones, and a mirror-
    // symmetric rebound in the X-Z plane for the velocities.
    ev.kinematic = input;
    ev.kinematic_centroid = input;
    ev.kinetic = input;
    const double angle = c.impact_angle_deg * 3.14159265358979323846 / 180.0;
    const double u = c.impact_velocity_m_s;
    ev.v1 = {-ev.energetic * u * std::cos(angle), 0.0, -u * std::sin(angle)};
    ev.v2 = {ev.energetic * u * std::cos(angle), 0.0, -u * std::sin(angle)};
    ev.w1 = {0.0, 50.0 * (1.0 - ev.energetic), 0.0};
    ev.w2 = {0.0, -50.0 * (1.0 - ev.energetic), 0.0};
    ev.steps = 1;
    if ((s.invalid_every > 0 && (repeat + 1) % s.invalid_every == 0) || input < s.invalid_below) {
      ev.energetic = Evaluation::kNaN;
      ev.cor_note = "energetic: synthetic_invalid";
    }
    return ev;
  };
  return info;
}

}  // namespace cordem::calibrate
