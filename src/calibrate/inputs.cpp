// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Reading and validating the conditions CSV and the parameters TOML at the input boundary.
#include "calibrate/inputs.hpp"

#include "calibrate/sha256.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/csv.hpp"
#include "io/parameters.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <optional>

namespace cordem::calibrate {

namespace {

InputFile make_input(std::string path, std::string content) {
  InputFile f;
  f.path = std::move(path);
  f.content = std::move(content);
  f.sha256 = Sha256::hex(f.content);
  return f;
}

struct Range {
  double low;
  double high;
  bool low_open;
  bool high_open;
  const char* text;
};
constexpr Range kCor{0.0, 1.0, true, false, "must be in (0, 1]"};

bool in_range(double v, const Range& r) {
  const bool above = r.low_open ? v > r.low : v >= r.low;
  const bool below = r.high_open ? v < r.high : v <= r.high;
  return above && below;
}

}  // namespace

InputFile read_conditions_file(const std::string& path) {
  if (path.empty()) return make_input(kBuiltinConditionsName, std::string(builtin_conditions_csv()));
  return make_input(path, read_file(path));
}

InputFile read_parameters_file(const std::string& path) {
  if (path.empty()) return make_input(kBuiltinParametersName, std::string(builtin_parameters_toml()));
  return make_input(path, read_file(path));
}

InputFile read_measurements_file(const std::string& path) {
  if (path.empty()) return make_input(kBuiltinMeasurementsName, std::string(builtin_measurements_csv()));
  return make_input(path, read_file(path));
}

std::vector<GrainMeasurement> parse_measurements(const InputFile& file) {
  const io::CsvTable table = io::CsvTable::parse(file.content, file.path);
  const std::size_t c_angle = table.column("impact_angle_deg");
  const std::size_t c_velocity = table.column("impact_velocity_m_s");
  const std::size_t c_grain = table.column("grain");
  struct Quantity {
    const char* name;
    MeasuredValue GrainMeasurement::* field;
  };
  const Quantity quantities[] = {{"vx_m_s", &GrainMeasurement::vx}, {"vy_m_s", &GrainMeasurement::vy},
                                 {"vz_m_s", &GrainMeasurement::vz}, {"wy_rad_s", &GrainMeasurement::wy}};
  std::vector<std::pair<std::size_t, std::size_t>> columns;
  for (const auto& q : quantities)
    columns.emplace_back(table.column(std::string(q.name) + "_mean"), table.column(std::string(q.name) + "_sd"));
  if (table.rows() == 0) throw InputError(file.path, 0, "", "no measurements: the file has a header but no data rows");
  std::vector<GrainMeasurement> out;
  for (std::size_t row = 0; row < table.rows(); ++row) {
    GrainMeasurement m;
    m.line = table.line_of(row);
    m.impact_angle_deg = table.number(row, c_angle);
    m.impact_velocity_m_s = table.number(row, c_velocity);
    const double grain = table.number(row, c_grain);
    if (grain != 1.0 && grain != 2.0)
      throw InputError(file.path, m.line, "grain", fmt::format("must be 1 or 2, got {}", table.cell(row, c_grain)));
    m.grain = static_cast<int>(grain);
    for (std::size_t q = 0; q < columns.size(); ++q) {
      MeasuredValue& v = m.*quantities[q].field;
      v.mean = table.number(row, columns[q].first);
      v.sd = table.number(row, columns[q].second);
      if (!(v.sd > 0.0))
        throw InputError(file.path, m.line, std::string(quantities[q].name) + "_sd",
                         fmt::format("must be > 0 (it weights the fit), got {}", v.sd));
    }
    for (const GrainMeasurement& prev : out)
      if (prev.impact_angle_deg == m.impact_angle_deg && prev.impact_velocity_m_s == m.impact_velocity_m_s &&
          prev.grain == m.grain)
        throw InputError(file.path, m.line, "", fmt::format("duplicate measurement ({} deg, {} m/s, grain {}): already on line {}",
                                                            m.impact_angle_deg, m.impact_velocity_m_s, m.grain, prev.line));
    out.push_back(m);
  }
  return out;
}

std::vector<Condition> parse_conditions(const InputFile& file) {
  const io::CsvTable table = io::CsvTable::parse(file.content, file.path);
  const std::size_t c_angle = table.column("impact_angle_deg");
  const std::size_t c_velocity = table.column("impact_velocity_m_s");
  const std::size_t c_mean = table.column("kinematic_cor_mean");
  const std::size_t c_sd = table.column("kinematic_cor_stdev");
  if (table.rows() == 0)
    throw InputError(file.path, 0, "", "no conditions: the file has a header but no data rows");
  std::vector<Condition> out;
  for (std::size_t row = 0; row < table.rows(); ++row) {
    Condition c;
    c.line = table.line_of(row);
    c.impact_angle_deg = table.number(row, c_angle);
    c.impact_velocity_m_s = table.number(row, c_velocity);
    c.kinematic_cor_mean = table.number(row, c_mean);
    c.kinematic_cor_stdev = table.number(row, c_sd);
    if (!(c.impact_angle_deg > 0.0 && c.impact_angle_deg < 90.0))
      throw InputError(file.path, c.line, "impact_angle_deg", fmt::format("must be in (0, 90), got {}", c.impact_angle_deg));
    if (!(c.impact_velocity_m_s > 0.0))
      throw InputError(file.path, c.line, "impact_velocity_m_s", fmt::format("must be > 0, got {}", c.impact_velocity_m_s));
    if (!in_range(c.kinematic_cor_mean, kCor))
      throw InputError(file.path, c.line, "kinematic_cor_mean",
                       fmt::format("a coefficient of restitution must be in (0, 1], got {}", c.kinematic_cor_mean));
    if (!(c.kinematic_cor_stdev >= 0.0))
      throw InputError(file.path, c.line, "kinematic_cor_stdev", fmt::format("must be >= 0, got {}", c.kinematic_cor_stdev));
    for (const Condition& prev : out)
      if (prev.impact_angle_deg == c.impact_angle_deg && prev.impact_velocity_m_s == c.impact_velocity_m_s)
        throw InputError(file.path, c.line, "",
                         fmt::format("duplicate condition ({} deg, {} m/s): already given on line {}",
                                     c.impact_angle_deg, c.impact_velocity_m_s, prev.line));
    out.push_back(c);
  }
  return out;
}

void validate_parameters(const InputFile& file) {
  io::ParameterRules rules;
  rules.grain_restitution_allowed = false;  // the calibrated quantity
  (void)io::read_parameters(file.content, file.path, rules);
}

InputFile read_grain_template_file(const std::string& path) {
  if (path.empty()) return {};
  return make_input(path, read_file(path));
}

}  // namespace cordem::calibrate
