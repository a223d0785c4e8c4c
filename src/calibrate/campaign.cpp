// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Per-condition drivers (paper and robust method) and the parallel, journaled campaign runner.
#include "calibrate/campaign.hpp"

#include "calibrate/journal.hpp"
#include "calibrate/mpi_farm.hpp"
#include "calibrate/outputs.hpp"
#include "calibrate/scheduler.hpp"
#include "calibrate/sha256.hpp"
#include "core/atomic_file.hpp"
#include "core/random.hpp"
#include "core/version.hpp"
#include "io/csv.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>
#include <tuple>

namespace cordem::calibrate {

namespace {

std::vector<double> targets(const RepeatSet& set, CorDefinition cor) {
  std::vector<double> out;
  for (const auto& ev : set.evaluations) out.push_back(target_value(ev, cor));
  return out;
}

double mean_of(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;  // in repeat order, so the sum is the same bits for any --jobs
  return s / static_cast<double>(v.size());
}

// Keeps every simulated stage of the condition and hands batches to the evaluator.
struct StageLog {
  const ConditionEvaluator& evaluate;
  std::vector<StageResult>& stages;
  std::vector<RepeatSet> run(const std::vector<StageRequest>& requests) {
    std::vector<RepeatSet> sets = evaluate(requests);
    if (sets.size() != requests.size()) throw std::logic_error("evaluator returned the wrong number of results");
    for (std::size_t i = 0; i < requests.size(); ++i)
      stages.push_back(StageResult{requests[i].stage, requests[i].input_cor, sets[i], requests[i].variant});
    return sets;
  }
};

// "0.1234 (restitution_work_negative)": an input without a valid repeat and why, for messages.
std::string no_value_label(const StageResult& s, CorDefinition cor) {
  InvalidRepeats inv = invalid_repeats({s}, cor);
  return fmt::format("{:.4f} ({})", s.input_cor, inv.most_common().empty() ? "no reason given" : inv.most_common());
}

// Appends a sentence to a condition's message.
void append(std::string& message, const std::string& sentence) {
  if (sentence.empty()) return;
  message += (message.empty() ? "" : "; ") + sentence;
}

// F(e) - e over every input the paper method evaluated, and what its signs say (issue 14 item 4).
UnitIntervalDiagnosis diagnose_unit_interval(const std::vector<StageResult>& stages, CorDefinition cor) {
  UnitIntervalDiagnosis d;
  std::map<double, const StageResult*> by_input;  // an input requested twice has the same repeats
  for (const auto& s : stages) by_input.emplace(s.input_cor, &s);
  for (const auto& [input, s] : by_input) {
    const MeanSd f = mean_sd(targets(s->repeats, cor));
    const double se = std::isfinite(f.sd) ? f.sd / std::sqrt(static_cast<double>(f.valid)) : 0.0;
    d.points.push_back({input, f, std::max(kDiagnosisTolerance, 2.0 * se)});
  }
  int above = 0, below = 0;
  std::vector<std::string> within, missing;
  for (const auto& p : d.points) {
    const double g = p.f.mean - p.input;
    if (!std::isfinite(g)) missing.push_back(no_value_label(*by_input.at(p.input), cor));
    else if (g > p.band) ++above;
    else if (g < -p.band) ++below;
    else within.push_back(fmt::format("{:.4f}", p.input));
  }
  d.sign_change = above > 0 && below > 0;
  const auto f_at = [&](double e) {
    for (const auto& p : d.points)
      if (p.input == e) return std::isfinite(p.f.mean) ? fmt::format("F({:g}) = {:.4f}", e, p.f.mean)
                                                       : fmt::format("F({:g}) has no value", e);
    return std::string();
  };
  const std::string ends = fmt::format("{}, {}", f_at(kDiagnoseLow), f_at(kDiagnoseHigh));
  const std::size_t valued = d.points.size() - missing.size();
  if (d.sign_change) {
    // The crossing nearest below: the first valued neighbours with opposite signs.
    std::string where;
    const UnitIntervalDiagnosis::Point* last = nullptr;
    for (const auto& p : d.points) {
      const double g = p.f.mean - p.input;
      if (!std::isfinite(g) || std::abs(g) <= p.band) continue;
      if (last && (g > 0) != (last->f.mean - last->input > 0) && where.empty())
        where = fmt::format("between e = {:.4f} and {:.4f}", last->input, p.input);
      last = &p;
    }
    d.sentence = fmt::format("F(e) - e changes sign over (0, 1], {}, so F(e) = e somewhere there ({})", where, ends);
  } else if (above + below == 0) {
    d.sentence = valued == 0 ? "F(e) has no valid value at any evaluated input, so the sign of F(e) - e is unknown"
                             : fmt::format("F(e) = e within two standard errors (at least {}) at every evaluated "
                                           "input with a value ({})", kDiagnosisTolerance, ends);
  } else {
    d.sentence = below > 0 ? "F(e) - e does not change sign over (0, 1]: F < e everywhere (the grain-level contact "
                             "is damped more than the input says)"
                           : "F(e) - e does not change sign over (0, 1]: F > e everywhere (the grain-level contact "
                             "is damped less than the input says)";
    d.sentence += fmt::format("; F(e) - e is {} beyond two standard errors at {} of the {} inputs evaluated from "
                              "{:.4f} to {:.4f} ({})", below > 0 ? "negative" : "positive", above + below,
                              d.points.size(), d.points.front().input, d.points.back().input, ends);
    if (!within.empty()) d.sentence += fmt::format("; within the noise of e at e = {}", fmt::join(within, ", "));
  }
  // What the model says about the damping (scene::PairDamping): with k > 1 every grain-grain touch is damped more
  // than one contact of the input COR, which pulls F below e wherever it acts.
  std::vector<double> k;
  std::set<std::pair<double, std::size_t>> seen;
  for (const auto& s : stages)
    for (std::size_t r = 0; r < s.repeats.evaluations.size(); ++r)
      if (seen.insert({s.input_cor, r}).second) k.push_back(s.repeats.evaluations[r].damping_scale_k);
  d.damping_scale_k = mean_sd(k);
  if (d.damping_scale_k.valid > 0) {
    const MeanSd& m = d.damping_scale_k;
    d.sentence += fmt::format("; damping scale k (grain-level damping ratio over the input's) {:.3f} +- {:.3f} over "
                              "{} simulations", m.mean, std::isfinite(m.sd) ? m.sd : 0.0, m.valid);
    if (m.mean > 1.0) d.sentence += ": k > 1 damps each grain-grain touch more than one contact of the input COR";
    if (m.mean < 1.0) d.sentence += ": k < 1 damps each grain-grain touch less than one contact of the input COR";
  }
  if (!missing.empty()) d.sentence += fmt::format("; no valid repeat at e = {}", fmt::join(missing, ", "));
  return d;
}

void paper_method(ConditionResult& result, const MethodOptions& options, StageLog& log, std::uint64_t bootstrap_seed) {
  const Condition& c = result.condition;
  Interval range = initial_range(c.kinematic_cor_mean);
  bool kinematic_done = false;
  std::vector<std::string> remarks;  // what the valid-repeat rule changed, for the message
  for (int it = 1; it <= options.golden_iterations; ++it) {
    const GoldenPoints pts = golden_points(range);
    std::vector<StageRequest> batch;
    // The kinematic input is independent of the search: it rides with the first batch.
    if (!kinematic_done) batch.push_back({"kinematic_input", c.kinematic_cor_mean});
    batch.push_back({fmt::format("golden_{}_a", it), pts.a});
    batch.push_back({fmt::format("golden_{}_b", it), pts.b});
    const auto sets = log.run(batch);
    const std::size_t off = kinematic_done ? 0 : 1;
    kinematic_done = true;
    GoldenIteration g;
    g.iteration = it;
    g.range = range;
    g.points = pts;
    g.f_a = mean_sd(targets(sets[off], options.cor)).mean;
    g.f_b = mean_sd(targets(sets[off + 1], options.cor)).mean;
    g.next = golden_next(range, pts, g.f_a, g.f_b);
    const std::size_t first_stage = result.stages.size() - sets.size();
    for (const auto& [f, k] : {std::pair{g.f_a, off}, std::pair{g.f_b, off + 1}})
      if (std::isnan(f))
        remarks.push_back(fmt::format("golden iteration {}: no valid repeat at {}, which counts as the point farther "
                                      "from a fixed point", it, no_value_label(result.stages[first_stage + k], options.cor)));
    result.golden.push_back(g);
    range = g.next;
  }
  result.range = range;

  std::vector<StageRequest> sweep;
  if (!kinematic_done) sweep.push_back({"kinematic_input", c.kinematic_cor_mean});
  const std::size_t off = kinematic_done ? 0 : 1;
  const int k = options.sweep_points;
  for (int j = 0; j < k; ++j) {
    // Ends included, and the last point set to the end exactly (no rounding past it).
    const double e = j == k - 1 ? range.high : range.low + range.width() * j / (k - 1);
    sweep.push_back({fmt::format("sweep_{}", j + 1), e});
  }
  const auto sets = log.run(sweep);
  const std::size_t first_sweep_stage = result.stages.size() - sets.size() + off;
  // The fit uses the mean of each input's valid repeats; an input with none is left out and named.
  std::vector<int> included;
  std::vector<std::string> excluded;
  for (int j = 0; j < k; ++j) {
    if (mean_sd(targets(sets[off + static_cast<std::size_t>(j)], options.cor)).valid > 0)
      included.push_back(j);
    else
      excluded.push_back(no_value_label(result.stages[first_sweep_stage + static_cast<std::size_t>(j)], options.cor));
  }
  const int fitted = static_cast<int>(included.size());
  std::vector<double> x, y;
  std::vector<RepeatedPoint> points;
  double mean_square_se = 0.0;
  for (int j : included) {
    const auto& set = sets[off + static_cast<std::size_t>(j)];
    const auto values = targets(set, options.cor);
    const MeanSd ms = mean_sd(values);
    x.push_back(sweep[off + static_cast<std::size_t>(j)].input_cor);
    y.push_back(ms.mean);
    points.push_back({x.back(), values});
    if (std::isfinite(ms.sd)) mean_square_se += ms.sd * ms.sd / static_cast<double>(ms.valid) / fitted;
  }
  if (!excluded.empty())
    remarks.push_back(fmt::format("{} of the {} sweep inputs have no valid repeat and are left out of the fit: {}",
                                  excluded.size(), k, fmt::join(excluded, ", ")));
  if (std::set<double>(x.begin(), x.end()).size() < 3) {
    result.status = CalibrationStatus::too_few_valid_inputs;
    result.message = fmt::format("no quadratic fitted: it needs 3 sweep inputs with a valid repeat, and {} of {} have one",
                                 fitted, k);
  } else {
    result.fit = fit_quadratic(x, y);
    const FixedPointReport report = fixed_points_in_range(*result.fit, range, std::sqrt(mean_square_se));
    result.status = report.status;
    result.value = report.value;
    result.message = report.message;
    result.roots = report.roots;
    result.roots_in_range = report.roots_in_range;
    result.ci = bootstrap_sweep(points, result.value, options.bootstrap_resamples, bootstrap_seed, options.confidence);
  }
  for (const auto& r : remarks) append(result.message, r);
  if (result.status != CalibrationStatus::ok && result.status != CalibrationStatus::multiple_fixed_points) {
    // No fixed point: whether F(e) - e changes sign anywhere in (0, 1] says whether one exists at all.
    log.run({{"diagnose_low", kDiagnoseLow, {}}, {"diagnose_high", kDiagnoseHigh, {}}});
    result.diagnosis = diagnose_unit_interval(result.stages, options.cor);
    append(result.message, result.diagnosis->sentence);
  }
}

// Thrown by the robust method's g when an input has no valid repeat: the bracket cannot use it.
struct NoValidRepeat {
  std::string label;
};

void robust_method(ConditionResult& result, const MethodOptions& options, StageLog& log, std::uint64_t bootstrap_seed) {
  const Condition& c = result.condition;
  std::vector<RepeatedPoint> points;
  int evaluation = 0;
  bool kinematic_done = false;
  NoisyFunction g = [&](const std::vector<double>& inputs) {
    std::vector<StageRequest> batch;
    if (!kinematic_done) batch.push_back({"kinematic_input", c.kinematic_cor_mean});
    for (double e : inputs) batch.push_back({fmt::format("robust_{}", ++evaluation), e});
    const auto sets = log.run(batch);
    const std::size_t off = kinematic_done ? 0 : 1;
    kinematic_done = true;
    std::vector<NoisyValue> out;
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      const auto values = targets(sets[off + i], options.cor);
      points.push_back({inputs[i], values});
      std::vector<double> diff;
      for (double v : values) diff.push_back(v - inputs[i]);
      const MeanSd ms = mean_sd(diff);
      if (ms.valid == 0)
        throw NoValidRepeat{no_value_label(result.stages[result.stages.size() - sets.size() + off + i], options.cor)};
      out.push_back({ms.mean, std::isfinite(ms.sd) ? ms.sd / std::sqrt(static_cast<double>(ms.valid)) : 0.0});
    }
    return out;
  };
  RobustResult r;
  try {
    r = find_fixed_point(initial_range(c.kinematic_cor_mean), g, options.robust);
  } catch (const NoValidRepeat& e) {
    result.status = CalibrationStatus::too_few_valid_inputs;
    result.message = fmt::format("the search stopped: no valid repeat at input {}, so F(e) - e has no value there "
                                 "to bracket a root with", e.label);
    result.range = Interval{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
    return;
  }
  result.status = r.status;
  result.value = r.value;
  result.message = r.message;
  result.range = r.bracket;
  result.robust_steps = std::move(r.steps);
  result.ci = bootstrap_points(points, result.value, options.bootstrap_resamples, bootstrap_seed, options.confidence);
}


// Golden-section minimisation of f over [low, high] with `iterations` reductions after the first two points.
template <class F>
std::pair<double, double> golden_minimum(F f, double low, double high, int iterations) {
  constexpr double kInvPhi = 0.6180339887498949;
  double x1 = high - kInvPhi * (high - low), x2 = low + kInvPhi * (high - low);
  double f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < iterations; ++i) {
    if (f1 < f2) {
      high = x2, x2 = x1, f2 = f1;
      x1 = high - kInvPhi * (high - low);
      f1 = f(x1);
    } else {
      low = x1, x1 = x2, f1 = f2;
      x2 = low + kInvPhi * (high - low);
      f2 = f(x2);
    }
  }
  return f1 < f2 ? std::pair{x1, f1} : std::pair{x2, f2};
}

// The reference camera centre the fit simulations are measured with (ms); the fitted one replaces it afterwards.
constexpr double kReferenceCameraCentreMs = 1.5;

std::string pose_variant(double pitch_deg, double camera_centre_ms) {
  // ";" between options: the variant is a CSV cell of trace.csv.
  return fmt::format("pitch={};pitch2={};camera-centre={}", io::format_double(pitch_deg), io::format_double(pitch_deg),
                     io::format_double(camera_centre_ms));
}

// Per condition: the input COR and the mean long-axis pitch that make the simulated V_X and w_Y of both grains
// match the measured ones (weighted by the experiment's sd), by alternating golden sections (COR, pitch, then both
// again in narrower ranges), then the camera window from V_Z, then the verification at the optimum.
void measured_method(ConditionResult& result, const MethodOptions& options, StageLog& log) {
  const Condition& c = result.condition;
  const auto m = measurements_for(options.measurements, c, options.measurements_source);
  int evaluation = 0;
  std::vector<std::pair<double, double>> cor_profile;  // (input COR, objective) at the final pitch
  double pitch = options.initial_pitch_deg, cor = std::clamp(c.kinematic_cor_mean * 1.4, 0.05, 1.0);
  const auto objective = [&](double e, double p) {
    const auto sets = log.run({{fmt::format("measured_{}", ++evaluation), e, pose_variant(p, kReferenceCameraCentreMs)}});
    double value = measured_objective(sets.front().evaluations, m);
    if (options.kinematic_weight > 0.0 && c.kinematic_cor_stdev > 0.0) {
      std::vector<double> k;
      for (const auto& ev : sets.front().evaluations)
        if (std::isfinite(ev.kinematic)) k.push_back(ev.kinematic);
      const MeanSd ks = mean_sd(k);
      value += std::isfinite(ks.mean) ? options.kinematic_weight * std::pow((ks.mean - c.kinematic_cor_mean) / c.kinematic_cor_stdev, 2)
                                      : std::numeric_limits<double>::infinity();
    }
    return value;
  };
  struct Round {
    bool cor;
    double half_width;  // <= 0: the whole range
    int iterations;
  };
  const Round all_rounds[] = {{true, 0, 10}, {false, 0, 10}, {true, 0.08, 8}, {false, 2.0, 8}, {true, 0.03, 6}};
  std::vector<Round> rounds;
  for (const Round& r : all_rounds)
    if (r.cor || options.fit_pitch) rounds.push_back(r);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < rounds.size(); ++k) {
    const Round& r = rounds[k];
    const bool last = k + 1 == rounds.size();
    if (r.cor) {
      const double lo = r.half_width > 0 ? std::max(0.02, cor - r.half_width) : 0.05;
      const double hi = r.half_width > 0 ? std::min(1.0, cor + r.half_width) : 1.0;
      const auto [x, fx] = golden_minimum([&](double e) {
        const double v = objective(e, pitch);
        if (last) cor_profile.emplace_back(e, v);
        return v;
      }, lo, hi, r.iterations);
      cor = x, best = fx;
    } else {
      const double lo = r.half_width > 0 ? pitch - r.half_width : 2.0, hi = r.half_width > 0 ? pitch + r.half_width : 35.0;
      const auto [x, fx] = golden_minimum([&](double p) { return objective(cor, p); }, lo, hi, r.iterations);
      pitch = x, best = fx;
    }
  }
  MeasuredFit fit;
  fit.pitch_deg = pitch;
  fit.objective = best;
  // The camera centre from the reference runs at the optimum (the last request with these values is in the log).
  const auto reference = log.run({{"measured_optimum", cor, pose_variant(pitch, kReferenceCameraCentreMs)}});
  fit.camera_centre_ms = 1e3 * fitted_camera_centre(reference.front().evaluations, m, kReferenceCameraCentreMs * 1e-3);
  fit.variant = pose_variant(pitch, fit.camera_centre_ms);
  const auto verification = log.run({{"calibrated_input", cor, fit.variant}});
  const auto& ev = verification.front().evaluations;
  fit.comparisons = compare_with_measurements(ev, m);
  std::vector<double> energetic;
  for (const auto& e : ev)
    if (std::isfinite(e.energetic)) energetic.push_back(e.energetic);
  fit.energetic = mean_sd(energetic);
  fit.energetic_valid = static_cast<int>(energetic.size());
  std::vector<double> kinematic;
  for (const auto& e : ev)
    if (std::isfinite(e.kinematic)) kinematic.push_back(e.kinematic);
  fit.kinematic = mean_sd(kinematic);
  // Profile interval of the COR at the fitted pose: the objective weights single repeats by the experiment's sd, so
  // with R = 5 measured repeats its chi-square for the means is R times larger; 95 % is a rise of 3.84 / R.
  const double rise = 3.84 / std::max(1, options.repeats);
  if (cor_profile.size() >= 3) {
    std::vector<double> x, y;
    for (const auto& [e, v] : cor_profile) x.push_back(e), y.push_back(v);
    const QuadraticFit q = fit_quadratic(x, y);
    if (q.k[2] > 0) {
      const double half = std::sqrt(rise / q.k[2]);
      result.ci.low = std::max(0.0, cor - half);
      result.ci.high = std::min(1.0, cor + half);
    }
  }
  result.range = {std::max(0.02, cor - 0.03), std::min(1.0, cor + 0.03)};
  result.status = CalibrationStatus::ok;
  result.value = cor;
  result.message = fmt::format(
      "input COR {:.4f} at a long-axis pitch of {:.2f} deg (camera window centred {:.2f} ms after separation): "
      "{} of 8 measured values inside mean +- 2 sd, mean relative error {:.2f} % on V_X, V_Z, w_Y; energetic COR of "
      "the calibrated collision {:.4f} +- {:.4f} ({} of {} repeats)",
      cor, pitch, fit.camera_centre_ms, fit.inside(), 100 * fit.mean_relative_error(), fit.energetic.mean,
      fit.energetic.sd, fit.energetic_valid, ev.size());
  result.measured = std::move(fit);
}

std::string hex_double(double v) { return fmt::format("{:a}", v); }

// A simulation as payload lines (round-trip numbers), the only thing a worker rank receives.
std::string simulation_payload(const Condition& c, double input_cor, int repeat, std::uint64_t seed) {
  return (c.model_variant.empty() ? std::string() : "model_variant=" + c.model_variant + "\n") + fmt::format("impact_angle_deg={}\nimpact_velocity_m_s={}\nkinematic_cor_mean={}\nkinematic_cor_stdev={}\n"
                     "line={}\ninput_cor={}\nrepeat={}\nseed={}\n",
                     io::format_double(c.impact_angle_deg), io::format_double(c.impact_velocity_m_s),
                     io::format_double(c.kinematic_cor_mean), io::format_double(c.kinematic_cor_stdev), c.line,
                     io::format_double(input_cor), repeat, seed);
}

template <class T>
T payload_value(const std::map<std::string, std::string>& kv, const std::string& name) {
  const auto it = kv.find(name);
  T v{};
  if (it == kv.end()) throw std::runtime_error(fmt::format("simulation payload lacks {}", name));
  const std::string& s = it->second;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size())
    throw std::runtime_error(fmt::format("simulation payload: bad {} '{}'", name, s));
  return v;
}

std::uint64_t bootstrap_seed_for(std::uint64_t campaign_seed, const Condition& c) {
  return mix_in(mix_in(mix_in(campaign_seed, std::uint64_t{0xb0075742}), c.impact_angle_deg), c.impact_velocity_m_s);
}

}  // namespace

std::string_view to_string(Method m) {
  switch (m) {
    case Method::paper: return "paper";
    case Method::robust: return "robust";
    case Method::measured: return "measured";
  }
  return "paper";
}

int MeasuredFit::inside() const {
  int n = 0;
  for (const auto& c : comparisons) n += c.inside ? 1 : 0;
  return n;
}

double MeasuredFit::mean_relative_error() const {
  double sum = 0;
  int n = 0;
  for (const auto& c : comparisons)
    if (c.quantity != "vy") sum += c.relative_error, ++n;
  return n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
}
std::string_view to_string(CorDefinition c) {
  return c == CorDefinition::energetic ? "energetic" : "energetic_direct_work";
}
double target_value(const Evaluation& ev, CorDefinition c) {
  return c == CorDefinition::energetic ? ev.energetic : ev.energetic_direct_work;
}

MeanSd mean_sd(const std::vector<double>& all) {
  MeanSd out;
  std::vector<double> values;
  for (double v : all)
    if (std::isfinite(v)) values.push_back(v);
  out.valid = static_cast<int>(values.size());
  if (values.empty()) return out;
  out.mean = mean_of(values);
  if (values.size() < 2) return out;
  double ss = 0.0;
  for (double v : values) ss += (v - out.mean) * (v - out.mean);
  out.sd = std::sqrt(ss / static_cast<double>(values.size() - 1));
  return out;
}

InvalidRepeats invalid_repeats(const std::vector<StageResult>& stages, CorDefinition cor) {
  InvalidRepeats out;
  std::set<std::pair<double, std::size_t>> seen;
  std::map<std::string, int> count;
  for (const auto& s : stages)
    for (std::size_t r = 0; r < s.repeats.evaluations.size(); ++r) {
      if (!seen.insert({s.input_cor, r}).second) continue;
      ++out.total;
      const Evaluation& ev = s.repeats.evaluations[r];
      if (std::isfinite(target_value(ev, cor))) continue;
      ++out.invalid;
      const std::string code = cor_note_code(ev, to_string(cor));
      ++count[code.empty() ? "no_reason_given" : code];
    }
  out.reasons.assign(count.begin(), count.end());
  std::stable_sort(out.reasons.begin(), out.reasons.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  return out;
}

long ConditionResult::simulations() const {
  // The model variant is part of a simulation (the measured method evaluates one COR at several poses).
  std::set<std::tuple<double, std::string, std::size_t>> distinct;
  for (const auto& s : stages)
    for (std::size_t r = 0; r < s.repeats.evaluations.size(); ++r) distinct.insert({s.input_cor, s.variant, r});
  return static_cast<long>(distinct.size());
}

const StageResult* ConditionResult::stage(std::string_view name) const {
  for (const auto& s : stages)
    if (s.stage == name) return &s;
  return nullptr;
}

ConditionResult calibrate_condition(const Condition& condition, const MethodOptions& options,
                                    const ConditionEvaluator& evaluate, std::uint64_t bootstrap_seed) {
  ConditionResult result;
  result.condition = condition;
  StageLog log{evaluate, result.stages};
  if (options.method == Method::measured) {
    measured_method(result, options, log);
    return result;  // its verification runs at the calibrated pose and camera window already
  }
  if (options.method == Method::paper)
    paper_method(result, options, log, bootstrap_seed);
  else
    robust_method(result, options, log, bootstrap_seed);
  if (std::isfinite(result.value)) log.run({{"calibrated_input", result.value}});
  const InvalidRepeats inv = invalid_repeats(result.stages, options.cor);
  if (inv.invalid > 0)
    append(result.message, fmt::format("{} of {} simulations have no {} COR (most common reason: {}); means use the "
                                       "valid repeats", inv.invalid, inv.total, to_string(options.cor), inv.most_common()));
  return result;
}

long planned_simulations(const MethodOptions& o) {
  const long per_point = o.repeats;
  // Either the calibrated input (a fixed point) or the two diagnosis inputs (none).
  if (o.method == Method::paper) return per_point * (1 + 2L * o.golden_iterations + o.sweep_points + 2);
  if (o.method == Method::measured) return per_point * (12 + 12 + 10 + 10 + 8 + 2);  // golden rounds, optimum, verification
  return per_point * (1 + 2 + 6 + 1);  // kinematic, start, ~6 steps, verification
}

std::uint64_t repeat_seed(std::uint64_t campaign_seed, const Condition& c, int repeat) {
  std::uint64_t s = mix_in(campaign_seed, std::uint64_t{0x5eed});
  s = mix_in(s, c.impact_angle_deg);
  s = mix_in(s, c.impact_velocity_m_s);
  return mix_in(s, static_cast<std::uint64_t>(repeat));
}

std::string campaign_manifest(const CampaignInputs& inputs, const CampaignOptions& options, const ForwardModelInfo& model) {
  const MethodOptions& m = options.method;
  const RobustOptions& r = m.robust;
  std::string out;
  out += fmt::format("cordem_version={}\n", kVersion);
  out += fmt::format("conditions_sha256={}\n", inputs.conditions_file.sha256);
  out += fmt::format("parameters_sha256={}\n", inputs.parameters_file.sha256);
  // Only when given, so that journals of campaigns with the default grain stay valid.
  if (!inputs.grain_template_file.path.empty())
    out += fmt::format("grain_template_sha256={}\n", inputs.grain_template_file.sha256);
  out += fmt::format("model={}\n", model.identity);
  out += fmt::format("method={}\n", to_string(m.method));
  out += fmt::format("cor={}\n", to_string(m.cor));
  out += fmt::format("repeats={}\n", m.repeats);
  out += fmt::format("seed={}\n", options.seed);
  if (m.method == Method::measured) {
    out += fmt::format("measurements_sha256={}\n", m.measurements_sha256);
    out += fmt::format("initial_pitch_deg={}\n", io::format_double(m.initial_pitch_deg));
    out += fmt::format("fit_pitch={}\n", m.fit_pitch ? 1 : 0);
    out += fmt::format("kinematic_weight={}\n", io::format_double(m.kinematic_weight));
  } else if (m.method == Method::paper) {
    out += fmt::format("golden_iterations={}\n", m.golden_iterations);
    out += fmt::format("sweep_points={}\n", m.sweep_points);
  } else {
    out += fmt::format("robust_tolerance={}\n", io::format_double(r.tolerance));
    out += fmt::format("robust_max_evaluations={}\n", r.max_evaluations);
    out += fmt::format("robust_lower_limit={}\n", io::format_double(r.lower_limit));
    out += fmt::format("robust_upper_limit={}\n", io::format_double(r.upper_limit));
    out += fmt::format("robust_noise_fraction={}\n", io::format_double(r.noise_fraction));
    out += fmt::format("robust_identifiability_z={}\n", io::format_double(r.identifiability_z));
  }
  return out;
}

TaskEvaluator simulation_evaluator(ForwardModel model) {
  return [model = std::move(model)](const std::string& payload) {
    std::map<std::string, std::string> kv;
    std::size_t pos = 0;
    while (pos < payload.size()) {
      const auto nl = std::min(payload.find('\n', pos), payload.size());
      const std::string line = payload.substr(pos, nl - pos);
      const auto eq = line.find('=');
      if (eq != std::string::npos) kv[line.substr(0, eq)] = line.substr(eq + 1);
      pos = nl + 1;
    }
    Condition c;
    c.impact_angle_deg = payload_value<double>(kv, "impact_angle_deg");
    c.impact_velocity_m_s = payload_value<double>(kv, "impact_velocity_m_s");
    c.kinematic_cor_mean = payload_value<double>(kv, "kinematic_cor_mean");
    c.kinematic_cor_stdev = payload_value<double>(kv, "kinematic_cor_stdev");
    c.line = payload_value<long>(kv, "line");
    if (const auto it = kv.find("model_variant"); it != kv.end()) c.model_variant = it->second;
    const auto input_cor = payload_value<double>(kv, "input_cor");
    const auto repeat = payload_value<int>(kv, "repeat");
    const auto seed = payload_value<std::uint64_t>(kv, "seed");
    return format_evaluation(model(c, input_cor, repeat, seed));
  };
}

CampaignRun run_campaign(const CampaignInputs& inputs, const CampaignOptions& options, const ForwardModelInfo& model,
                         const MpiSession* session) {
  const auto start = std::chrono::steady_clock::now();
  CampaignRun run;
  const MethodOptions& m = options.method;
  Journal journal(options.out_dir / "journal", campaign_manifest(inputs, options, model), run.journal_message);
  // An earlier run killed while writing its outputs leaves temporaries beside them.
  remove_stale_temporaries(options.out_dir);
  Progress progress(options.progress, stderr);
  if (!run.journal_message.empty()) fmt::print(stderr, "calibrate: {}\n", run.journal_message);
  else if (journal.loaded_entries() > 0)
    fmt::print(stderr, "calibrate: resuming: {} finished simulations in the journal\n", journal.loaded_entries());
  progress.plan(planned_simulations(m) * static_cast<long>(inputs.conditions.size()), m.method == Method::robust);

  Scheduler scheduler(options.jobs, simulation_evaluator(model.evaluate), journal, progress);
  // Declared after the scheduler, so it stops the other ranks before the scheduler goes.
  std::optional<RemoteRanks> remote;
  if (session && session->size() > 1) remote.emplace(*session, scheduler);
  if (session) scheduler.set_local_host(session->host());
  const std::size_t n = inputs.conditions.size();
  run.results.resize(n);
  std::vector<std::exception_ptr> errors(n);
  std::vector<std::thread> drivers;
  // One driver thread per condition: each is sequential (a golden iteration needs the F values
  // of the previous one) and spends its time waiting; the pool does the simulating.
  for (std::size_t i = 0; i < n; ++i) {
    drivers.emplace_back([&, i] {
      const Condition& base = inputs.conditions[i];
      ConditionEvaluator evaluate = [&](const std::vector<StageRequest>& requests) {
        std::vector<Task> sims;
        for (const auto& req : requests)
          for (int r = 0; r < m.repeats; ++r) {
            Condition c = base;
            c.model_variant = req.variant;
            const std::uint64_t seed = repeat_seed(options.seed, c, r);
            Task s;
            s.description = fmt::format(
                "cordem_version={}\nmodel={}\nparameters_sha256={}\nimpact_angle_deg={}\nimpact_velocity_m_s={}\n"
                "kinematic_cor_mean={}\nkinematic_cor_stdev={}\ninput_cor={}\ninput_cor_hex={}\nrepeat={}\nseed={}\n",
                kVersion, model.identity, inputs.parameters_file.sha256, io::format_double(c.impact_angle_deg),
                io::format_double(c.impact_velocity_m_s), io::format_double(c.kinematic_cor_mean),
                io::format_double(c.kinematic_cor_stdev), io::format_double(req.input_cor), hex_double(req.input_cor), r,
                seed);
            // Only a request with its own model options has them in its key: the other keys stay as they were.
            if (!req.variant.empty()) s.description += fmt::format("model_variant={}\n", req.variant);
            s.key = Sha256::hex(s.description);
            s.payload = simulation_payload(c, req.input_cor, r, seed);
            s.affinity = {fmt::format("{},{}", io::format_double(c.impact_angle_deg),
                                      io::format_double(c.impact_velocity_m_s)),
                          r};
            s.label = fmt::format("{} deg, {} m/s, input COR {}{}, repeat {}", c.impact_angle_deg,
                                  c.impact_velocity_m_s, req.input_cor, req.variant.empty() ? "" : " (" + req.variant + ")", r);
            sims.push_back(std::move(s));
          }
        const auto texts = scheduler.run(sims);
        std::vector<RepeatSet> out(requests.size());
        for (std::size_t q = 0; q < requests.size(); ++q)
          for (int r = 0; r < m.repeats; ++r) {
            const std::size_t idx = q * static_cast<std::size_t>(m.repeats) + static_cast<std::size_t>(r);
            auto ev = parse_evaluation(texts[idx]);
            if (!ev) throw std::runtime_error(fmt::format("incomplete result for {}", sims[idx].label));
            complete_cor_note(*ev);  // no empty COR in trace.csv without a reason in its row
            out[q].evaluations.push_back(*ev);
            out[q].seeds.push_back(repeat_seed(options.seed, base, r));
            out[q].keys.push_back(sims[idx].key);
          }
        return out;
      };
      try {
        run.results[i] = calibrate_condition(base, m, evaluate, bootstrap_seed_for(options.seed, base));
        progress.plan(run.results[i].simulations() - planned_simulations(m), false);
      } catch (...) {
        errors[i] = std::current_exception();
        scheduler.cancel();
      }
    });
  }
  for (auto& t : drivers) t.join();
  if (auto first = scheduler.first_error()) std::rethrow_exception(first);
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
  progress.done();

  run.simulations_run = scheduler.simulations_run();
  run.simulations_from_journal = scheduler.simulations_from_journal();
  run.ranks = scheduler.ranks();
  for (const auto& r : run.results) run.simulations += r.simulations();
  write_outputs(options.out_dir, inputs, options, model, run.results);
  run.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_timing(options.out_dir, options, run);
  return run;
}

}  // namespace cordem::calibrate
