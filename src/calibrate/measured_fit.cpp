// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "calibrate/measured_fit.hpp"

#include "core/error.hpp"
#include "core/types.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cordem::calibrate {

namespace {


bool valid(const Evaluation& e) {
  return std::isfinite(e.v1[0]) && std::isfinite(e.v2[0]) && std::isfinite(e.w1[1]) && std::isfinite(e.w2[1]);
}

const std::array<double, 3>& velocity(const Evaluation& e, int grain) { return grain == 1 ? e.v1 : e.v2; }
const std::array<double, 3>& spin(const Evaluation& e, int grain) { return grain == 1 ? e.w1 : e.w2; }

struct Magnitude {
  double mean = std::numeric_limits<double>::quiet_NaN(), sd = 0;
};

// Mean magnitude over the valid repeats, in repeat order (same bits for any --jobs).
template <class Get>
Magnitude magnitude(const std::vector<Evaluation>& repeats, Get get) {
  double sum = 0, sq = 0;
  int n = 0;
  for (const auto& e : repeats)
    if (valid(e)) sum += std::abs(get(e)), ++n;
  Magnitude m;
  if (n == 0) return m;
  m.mean = sum / n;
  for (const auto& e : repeats)
    if (valid(e)) sq += (std::abs(get(e)) - m.mean) * (std::abs(get(e)) - m.mean);
  m.sd = n > 1 ? std::sqrt(sq / (n - 1)) : 0.0;
  return m;
}

double square(double x) { return x * x; }

}  // namespace

std::array<GrainMeasurement, 2> measurements_for(const std::vector<GrainMeasurement>& all, const Condition& c,
                                                 const std::string& source) {
  std::array<GrainMeasurement, 2> out;
  for (int g = 1; g <= 2; ++g) {
    const auto it = std::find_if(all.begin(), all.end(), [&](const GrainMeasurement& m) {
      return m.grain == g && m.impact_angle_deg == c.impact_angle_deg && m.impact_velocity_m_s == c.impact_velocity_m_s;
    });
    if (it == all.end())
      throw InputError(source, 0, "",
                       fmt::format("no measurement of grain {} at {} deg, {} m/s (condition on line {}): the measured "
                                   "calibration needs both grains of every condition",
                                   g, c.impact_angle_deg, c.impact_velocity_m_s, c.line));
    out[static_cast<std::size_t>(g - 1)] = *it;
  }
  return out;
}

double measured_objective(const std::vector<Evaluation>& repeats, const std::array<GrainMeasurement, 2>& m) {
  double sum = 0;
  for (int g = 1; g <= 2; ++g) {
    const GrainMeasurement& gm = m[static_cast<std::size_t>(g - 1)];
    const Magnitude vx = magnitude(repeats, [g](const Evaluation& e) { return velocity(e, g)[0]; });
    const Magnitude wy = magnitude(repeats, [g](const Evaluation& e) { return spin(e, g)[1]; });
    if (!std::isfinite(vx.mean) || !std::isfinite(wy.mean)) return std::numeric_limits<double>::infinity();
    sum += square((vx.mean - gm.vx.mean) / gm.vx.sd) + square((wy.mean - gm.wy.mean) / gm.wy.sd);
  }
  return sum;
}

double fitted_camera_centre(const std::vector<Evaluation>& repeats, const std::array<GrainMeasurement, 2>& m,
                            double reference) {
  double shift = 0;
  for (int g = 1; g <= 2; ++g) {
    const Magnitude vz = magnitude(repeats, [g](const Evaluation& e) { return velocity(e, g)[2]; });
    if (!std::isfinite(vz.mean)) return reference;
    shift += 0.5 * (m[static_cast<std::size_t>(g - 1)].vz.mean - vz.mean) / kGravity;
  }
  return std::clamp(reference + shift, 0.5e-3, 50e-3);
}

std::vector<MeasuredComparison> compare_with_measurements(const std::vector<Evaluation>& repeats,
                                                          const std::array<GrainMeasurement, 2>& m) {
  std::vector<MeasuredComparison> out;
  for (int g = 1; g <= 2; ++g) {
    const GrainMeasurement& gm = m[static_cast<std::size_t>(g - 1)];
    const struct {
      const char* name;
      const MeasuredValue& measured;
      Magnitude simulated;
    } rows[] = {
        {"vx", gm.vx, magnitude(repeats, [g](const Evaluation& e) { return velocity(e, g)[0]; })},
        {"vy", gm.vy, magnitude(repeats, [g](const Evaluation& e) { return velocity(e, g)[1]; })},
        {"vz", gm.vz, magnitude(repeats, [g](const Evaluation& e) { return velocity(e, g)[2]; })},
        {"wy", gm.wy, magnitude(repeats, [g](const Evaluation& e) { return spin(e, g)[1]; })},
    };
    for (const auto& r : rows) {
      MeasuredComparison c;
      c.grain = g;
      c.quantity = r.name;
      c.simulated = r.simulated.mean;
      c.simulated_sd = r.simulated.sd;
      c.measured_mean = r.measured.mean;
      c.measured_sd = r.measured.sd;
      c.inside = std::abs(c.simulated - c.measured_mean) <= 2.0 * c.measured_sd;
      c.relative_error = std::abs(c.simulated - c.measured_mean) / c.measured_mean;
      out.push_back(c);
    }
  }
  return out;
}

}  // namespace cordem::calibrate
