// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Conditions and parameters at the input boundary: the built-in paper data and every rejection class.
#include "calibrate/inputs.hpp"
#include "core/error.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>

namespace cordem::calibrate {
namespace {

InputFile text_file(const std::string& name, const std::string& text) {
  InputFile f;
  f.path = name;
  f.content = text;
  return f;
}

// Runs f, expecting an InputError; returns its what().
template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return {};
}

const char* kHeader = "impact_angle_deg,impact_velocity_m_s,kinematic_cor_mean,kinematic_cor_stdev\n";

TEST(CalibrateInputs, BuiltInDataIsThePapersAndMatchesTheDataFolder) {
  const InputFile c = read_conditions_file("");
  EXPECT_EQ(c.path, kBuiltinConditionsName);
  EXPECT_EQ(c.content, testing::slurp(testing::source_dir() / "data/paper/table1_kinematic_cor.csv"));
  const auto conditions = parse_conditions(c);
  ASSERT_EQ(conditions.size(), 9u);
  EXPECT_DOUBLE_EQ(conditions[4].impact_angle_deg, 60.0);
  EXPECT_DOUBLE_EQ(conditions[4].kinematic_cor_mean, 0.438);
  EXPECT_EQ(conditions[4].line, 6);
  const InputFile p = read_parameters_file("");
  EXPECT_EQ(p.content, testing::slurp(testing::source_dir() / "data/paper/parameters.toml"));
  EXPECT_NO_THROW(validate_parameters(p));
  EXPECT_EQ(p.sha256.size(), 64u);
}

TEST(CalibrateInputs, CorOutsideZeroOneIsRejectedWithFileLineAndColumn) {
  EXPECT_EQ(input_error([&] { parse_conditions(text_file("c.csv", std::string(kHeader) + "40,0.9,0.3,0.01\n60,0.9,1.2,0.03\n")); }),
            "c.csv:3: kinematic_cor_mean: a coefficient of restitution must be in (0, 1], got 1.2");
  EXPECT_NE(input_error([&] { parse_conditions(text_file("c.csv", std::string(kHeader) + "40,0.9,0,0.01\n")); })
                .find("c.csv:2: kinematic_cor_mean"),
            std::string::npos);
}

TEST(CalibrateInputs, DuplicateConditionNamesBothLines) {
  EXPECT_EQ(input_error([&] {
              parse_conditions(text_file("c.csv", std::string(kHeader) + "60,0.9,0.4,0.01\n60,1.1,0.4,0.01\n60,0.9,0.5,0.01\n"));
            }),
            "c.csv:4: duplicate condition (60 deg, 0.9 m/s): already given on line 2");
}

TEST(CalibrateInputs, EmptyConditionsFileIsRejected) {
  EXPECT_EQ(input_error([&] { parse_conditions(text_file("c.csv", kHeader)); }),
            "c.csv: no conditions: the file has a header but no data rows");
  EXPECT_EQ(input_error([&] { parse_conditions(text_file("c.csv", "")); }), "c.csv: no header line (empty CSV file)");
  EXPECT_EQ(input_error([&] { parse_conditions(text_file("c.csv", "impact_angle_deg,impact_velocity_m_s\n40,0.9\n")); }),
            "c.csv:1: kinematic_cor_mean: missing column");
}

TEST(CalibrateInputs, ParametersMissingARequiredValueNameTheKey) {
  std::string text(builtin_parameters_toml());
  const auto pos = text.find("shear_modulus = 1.37e8");
  ASSERT_NE(pos, std::string::npos);
  text.erase(pos, text.find('\n', pos) - pos);
  EXPECT_EQ(input_error([&] { validate_parameters(text_file("p.toml", text)); }),
            "p.toml:5: materials.maize.shear_modulus: required value is missing");
  // Every problem at once (io::read_parameters): here the two tables the file lacks.
  EXPECT_EQ(input_error([&] { validate_parameters(text_file("p.toml", "[simulation]\ntime_step = 1e-6\n")); }),
            "p.toml: materials: required table is missing\np.toml: interactions: required table is missing");
}

TEST(CalibrateInputs, ParametersOutOfRangeOrMalformedAreRejected) {
  std::string text(builtin_parameters_toml());
  text.replace(text.find("restitution = 0.613"), 19, "restitution = 1.613");
  EXPECT_NE(input_error([&] { validate_parameters(text_file("p.toml", text)); })
                .find("interactions.maize_galvanized_steel.restitution: must be in (0, 1], got 1.613"),
            std::string::npos);
  EXPECT_NE(input_error([&] { validate_parameters(text_file("p.toml", "[materials\n")); }).find("p.toml:1:"),
            std::string::npos);
  std::string calibrated(builtin_parameters_toml());
  calibrated.insert(calibrated.find("static_friction = 0.372"), "restitution = 0.4\n");
  EXPECT_NE(input_error([&] { validate_parameters(text_file("p.toml", calibrated)); }).find("calibrated quantity"),
            std::string::npos);
}

}  // namespace
}  // namespace cordem::calibrate
