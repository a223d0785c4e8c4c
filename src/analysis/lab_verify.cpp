// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Simulated against measured post-collision velocities per impact condition (Wang et al. 2020,
// Section 4.2.2, Tables 5-8): mean +- sd on both sides, errors, a 2-sd band and Welch's t-test.
#include "analysis/lab_verify.hpp"

#include "core/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

namespace cordem::analysis {

namespace {

std::string condition_text(const ImpactCondition& c) {
  return fmt::format("{} deg, {} m/s", c.impact_angle_deg, c.impact_velocity_m_s);
}

bool close(double a, double b) { return std::fabs(a - b) <= 1e-9 * std::max({1.0, std::fabs(a), std::fabs(b)}); }

std::string cell(double v) { return std::isfinite(v) ? io::format_double(v) : std::string(); }

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json mean_sd_json(const MeanSd& m) {
  return {{"mean", number_or_null(m.mean)}, {"sd", number_or_null(m.sd)}, {"n", m.n}};
}

std::string short_number(double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : std::string("-"); }

}  // namespace

bool same_condition(const ImpactCondition& a, const ImpactCondition& b) {
  return close(a.impact_angle_deg, b.impact_angle_deg) && close(a.impact_velocity_m_s, b.impact_velocity_m_s);
}

VelocitySamples parse_velocity_samples(const LabCsv& csv, std::string_view prefix, bool allow_not_measured) {
  const io::CsvTable& t = csv.table;
  const std::size_t angle_col = csv.require("impact_angle_deg");
  const std::size_t speed_col = csv.require("impact_velocity_m_s");
  const std::size_t grain_col = csv.require("grain");
  const std::optional<std::size_t> repeat_col = csv.find("repeat");
  const std::optional<std::size_t> t_ref_col = csv.find("t_ref_after_separation");
  std::array<std::size_t, kLabQuantityCount> q_col{};
  for (std::size_t k = 0; k < kLabQuantityCount; ++k) q_col[k] = csv.require(fmt::format("{}{}", prefix, kLabQuantityColumns[k]));

  VelocitySamples out;
  out.source = csv.path();
  // (condition index, repeat, grain) -> line, to catch a repeat written twice.
  std::vector<ImpactCondition> conditions;
  std::map<std::tuple<std::size_t, std::string, int>, long> seen;
  for (std::size_t row = 0; row < t.rows(); ++row) {
    VelocitySample s;
    s.line = t.line_of(row);
    s.condition.impact_angle_deg = t.number(row, angle_col);
    s.condition.impact_velocity_m_s = t.number(row, speed_col);
    s.grain = parse_grain_id(csv, row, grain_col);
    for (std::size_t k = 0; k < kLabQuantityCount; ++k)
      s.values[k] = allow_not_measured && io::trim(t.cell(row, q_col[k])).empty()
                        ? std::numeric_limits<double>::quiet_NaN()
                        : t.number(row, q_col[k]);
    if (t_ref_col) {
      s.t_ref = t.number(row, *t_ref_col);
      if (s.t_ref < 0.0)
        throw InputError(csv.path(), s.line, t.header()[*t_ref_col], "time after separation must not be negative");
    }
    if (repeat_col) {
      s.repeat = t.cell(row, *repeat_col);
      if (s.repeat.empty()) throw InputError(csv.path(), s.line, t.header()[*repeat_col], "empty repeat id");
      std::size_t ci = 0;
      while (ci < conditions.size() && !same_condition(conditions[ci], s.condition)) ++ci;
      if (ci == conditions.size()) conditions.push_back(s.condition);
      auto [it, inserted] = seen.try_emplace({ci, s.repeat, s.grain}, s.line);
      if (!inserted)
        throw InputError(csv.path(), s.line, t.header()[*repeat_col],
                         fmt::format("repeat {} of grain {} at {} already given at line {}", s.repeat, s.grain,
                                     condition_text(s.condition), it->second));
    }
    out.rows.push_back(std::move(s));
  }
  if (out.rows.empty()) throw InputError(csv.path(), csv.header_line, "", "no rows");
  return out;
}

VelocitySamples read_simulation_samples(const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / kVerificationFile;
  if (!std::filesystem::is_regular_file(file))
    throw InputError(file.string(), 0, "",
                     fmt::format("missing file: the simulation folder has no {} (one row per simulated repeat and "
                                 "grain; see docs/laboratory.md)",
                                 kVerificationFile));
  return parse_velocity_samples(read_lab_csv(file), "");
}

VerifyTable compare_with_experiment(const VelocitySamples& simulation, const VelocitySamples& experiment,
                                    const VerifyOptions& options) {
  VerifyTable table;
  table.gravity_m_s2 = options.gravity_m_s2;
  table.simulation_source = simulation.source;
  table.experiment_source = experiment.source;

  // Experiment conditions in file order, each with its first line for messages.
  std::vector<const VelocitySample*> first_of_condition;
  for (const VelocitySample& s : experiment.rows) {
    bool known = false;
    for (const VelocitySample* f : first_of_condition) known = known || same_condition(f->condition, s.condition);
    if (!known) first_of_condition.push_back(&s);
  }

  const double g = options.gravity_m_s2;
  constexpr auto kVz = static_cast<std::size_t>(LabQuantity::vz);
  // Values of one quantity, VZ referred to the separation instant; shift is the mean correction.
  auto collect = [g](const VelocitySamples& samples, const ImpactCondition& c, int grain, std::size_t k,
                     double* shift = nullptr) {
    std::vector<double> v;
    double total = 0.0;
    for (const VelocitySample& s : samples.rows) {
      if (s.grain != grain || !same_condition(s.condition, c) || std::isnan(s.values[k])) continue;
      const double d = k == kVz ? g * s.t_ref : 0.0;
      v.push_back(s.values[k] + d);
      total += d;
    }
    if (shift) *shift = v.empty() ? 0.0 : total / static_cast<double>(v.size());
    return v;
  };

  for (const VelocitySample* first : first_of_condition) {
    const ImpactCondition& c = first->condition;
    bool simulated = false;
    for (const VelocitySample& s : simulation.rows) simulated = simulated || same_condition(s.condition, c);
    if (!simulated)
      throw InputError(experiment.source, first->line, "impact_angle_deg",
                       fmt::format("condition {} has no simulated repeats in {}", condition_text(c), simulation.source));
    for (int grain = 1; grain <= 2; ++grain) {
      const VelocitySample* first_grain = nullptr;
      for (const VelocitySample& s : experiment.rows)
        if (!first_grain && s.grain == grain && same_condition(s.condition, c)) first_grain = &s;
      if (!first_grain) continue;
      if (collect(simulation, c, grain, 0).empty())
        throw InputError(experiment.source, first_grain->line, "grain",
                         fmt::format("grain {} at {} has no simulated repeats in {}", grain, condition_text(c),
                                     simulation.source));
      for (std::size_t k = 0; k < kLabQuantityCount; ++k) {
        VerifyRow r;
        r.condition = c;
        r.quantity = static_cast<LabQuantity>(k);
        r.grain = grain;
        r.simulation = mean_sd(collect(simulation, c, grain, k, &r.simulation_shift));
        r.experiment = mean_sd(collect(experiment, c, grain, k, &r.experiment_shift));
        r.difference = r.simulation.mean - r.experiment.mean;
        r.relative_error = r.experiment.mean != 0.0 ? std::fabs(r.difference) / std::fabs(r.experiment.mean)
                                                    : std::numeric_limits<double>::quiet_NaN();
        if (r.experiment.n >= 2) r.inside_2sd = std::fabs(r.difference) <= 2.0 * r.experiment.sd;
        r.welch = welch_t_test(r.simulation, r.experiment);
        table.rows.push_back(r);
      }
    }
  }

  for (const VelocitySample& s : simulation.rows) {
    bool measured = false;
    for (const VelocitySample* f : first_of_condition) measured = measured || same_condition(f->condition, s.condition);
    bool listed = false;
    for (const ImpactCondition& c : table.simulation_only) listed = listed || same_condition(c, s.condition);
    if (!measured && !listed) table.simulation_only.push_back(s.condition);
  }

  VerifySummary& sum = table.summary;
  double rel_total = 0.0;
  std::array<double, kLabQuantityCount> rel_by_q{};
  std::array<std::size_t, kLabQuantityCount> n_by_q{};
  for (const VerifyRow& r : table.rows) {
    ++sum.rows;
    if (r.inside_2sd) {
      ++sum.judged;
      if (*r.inside_2sd) ++sum.inside;
    }
    if (std::isfinite(r.relative_error)) {
      rel_total += r.relative_error;
      ++sum.relative_error_rows;
      rel_by_q[static_cast<std::size_t>(r.quantity)] += r.relative_error;
      ++n_by_q[static_cast<std::size_t>(r.quantity)];
    }
  }
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  sum.mean_relative_error = sum.relative_error_rows ? rel_total / static_cast<double>(sum.relative_error_rows) : kNaN;
  for (std::size_t k = 0; k < kLabQuantityCount; ++k)
    sum.mean_relative_error_by_quantity[k] = n_by_q[k] ? rel_by_q[k] / static_cast<double>(n_by_q[k]) : kNaN;
  return table;
}

nlohmann::json verify_json(const VerifyTable& table) {
  nlohmann::json rows = nlohmann::json::array();
  for (const VerifyRow& r : table.rows) {
    const auto k = static_cast<std::size_t>(r.quantity);
    nlohmann::json j = {{"impact_angle_deg", r.condition.impact_angle_deg},
                        {"impact_velocity_m_s", r.condition.impact_velocity_m_s},
                        {"quantity", kLabQuantityNames[k]},
                        {"unit", kLabQuantityUnits[k]},
                        {"grain", r.grain},
                        {"simulation", mean_sd_json(r.simulation)},
                        {"experiment", mean_sd_json(r.experiment)},
                        {"difference", number_or_null(r.difference)},
                        {"relative_error", number_or_null(r.relative_error)},
                        {"inside_2sd", r.inside_2sd ? nlohmann::json(*r.inside_2sd) : nlohmann::json(nullptr)}};
    if (r.quantity == LabQuantity::vz)
      j["vz_shift_to_separation"] = {{"simulation", r.simulation_shift}, {"experiment", r.experiment_shift}};
    if (r.welch)
      j["welch"] = {{"t", r.welch->t}, {"df", r.welch->df}, {"p", r.welch->p}};
    else
      j["welch"] = nullptr;
    rows.push_back(std::move(j));
  }
  nlohmann::json only = nlohmann::json::array();
  for (const ImpactCondition& c : table.simulation_only)
    only.push_back({{"impact_angle_deg", c.impact_angle_deg}, {"impact_velocity_m_s", c.impact_velocity_m_s}});
  const VerifySummary& s = table.summary;
  nlohmann::json by_quantity;
  for (std::size_t k = 0; k < kLabQuantityCount; ++k)
    by_quantity[std::string(kLabQuantityNames[k])] = number_or_null(s.mean_relative_error_by_quantity[k]);
  return {{"gravity_m_s2", table.gravity_m_s2},
          {"vz_reference", "separation instant (vz + g t_ref_after_separation)"},
          {"simulation", table.simulation_source},
          {"experiment", table.experiment_source},
          {"rows", std::move(rows)},
          {"simulation_only", std::move(only)},
          {"summary",
           {{"rows", s.rows},
            {"judged", s.judged},
            {"inside_2sd", s.inside},
            {"mean_relative_error", number_or_null(s.mean_relative_error)},
            {"mean_relative_error_by_quantity", by_quantity},
            {"relative_error_rows", s.relative_error_rows}}}};
}

std::string verify_text(const VerifyTable& table) {
  std::string out = fmt::format("simulation: {}\nexperiment: {}\n", table.simulation_source, table.experiment_source);
  out += fmt::format("{:<22} {:<4} {:>5}  {:>24}  {:>24}  {:>10}  {:>8}  {:>6}  {:>8}\n", "condition", "qty",
                     "grain", "simulated mean +- sd (n)", "measured mean +- sd (n)", "difference", "rel.err",
                     "in 2sd", "Welch p");
  for (const VerifyRow& r : table.rows) {
    const auto k = static_cast<std::size_t>(r.quantity);
    auto ms = [](const MeanSd& m) {
      return fmt::format("{} +- {} ({})", short_number(m.mean), short_number(m.sd), m.n);
    };
    out += fmt::format("{:<22} {:<4} {:>5}  {:>24}  {:>24}  {:>10}  {:>8}  {:>6}  {:>8}\n", condition_text(r.condition),
                       kLabQuantityNames[k], r.grain, ms(r.simulation), ms(r.experiment), short_number(r.difference),
                       short_number(r.relative_error), r.inside_2sd ? (*r.inside_2sd ? "yes" : "no") : "-",
                       r.welch ? short_number(r.welch->p) : std::string("-"));
  }
  double max_shift = 0.0;
  for (const VerifyRow& r : table.rows)
    max_shift = std::max({max_shift, std::fabs(r.simulation_shift), std::fabs(r.experiment_shift)});
  if (max_shift > 0.0)
    out += fmt::format("VZ referred to the separation instant (+ g t_ref, g = {} m/s^2; largest mean shift {} m/s)\n",
                       table.gravity_m_s2, short_number(max_shift));
  const VerifySummary& s = table.summary;
  out += fmt::format("inside measured mean +- 2 sd: {} of {}", s.inside, s.judged);
  if (s.judged != s.rows) out += fmt::format(" ({} rows without a measured sd)", s.rows - s.judged);
  out += fmt::format("\nmean relative error: {} over {} rows (", short_number(s.mean_relative_error),
                     s.relative_error_rows);
  for (std::size_t k = 0; k < kLabQuantityCount; ++k)
    out += fmt::format("{}{} {}", k ? ", " : "", kLabQuantityNames[k], short_number(s.mean_relative_error_by_quantity[k]));
  out += ")\n";
  for (const ImpactCondition& c : table.simulation_only)
    out += fmt::format("simulated only (no experiment): {}\n", condition_text(c));
  return out;
}

std::string verify_csv(const VerifyTable& table) {
  std::string out = io::csv_line({"impact_angle_deg", "impact_velocity_m_s", "quantity", "grain", "sim_mean", "sim_sd",
                                  "sim_n", "exp_mean", "exp_sd", "exp_n", "difference", "relative_error", "inside_2sd",
                                  "welch_t", "welch_df", "welch_p", "sim_vz_shift", "exp_vz_shift"});
  for (const VerifyRow& r : table.rows) {
    const auto k = static_cast<std::size_t>(r.quantity);
    out += io::csv_line({io::format_double(r.condition.impact_angle_deg),
                         io::format_double(r.condition.impact_velocity_m_s), std::string(kLabQuantityColumns[k]),
                         std::to_string(r.grain), cell(r.simulation.mean), cell(r.simulation.sd),
                         std::to_string(r.simulation.n), cell(r.experiment.mean), cell(r.experiment.sd),
                         std::to_string(r.experiment.n), cell(r.difference), cell(r.relative_error),
                         r.inside_2sd ? (*r.inside_2sd ? "1" : "0") : "", r.welch ? cell(r.welch->t) : "",
                         r.welch ? cell(r.welch->df) : "", r.welch ? cell(r.welch->p) : "",
                         cell(r.simulation_shift), cell(r.experiment_shift)});
  }
  return out;
}

}  // namespace cordem::analysis
