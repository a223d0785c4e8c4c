// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Both methods against synthetic forward models with known fixed points, and the runner's files.
#include "calibrate/campaign.hpp"
#include "core/error.hpp"
#include "calibrate/synthetic_model.hpp"
#include "io/csv.hpp"
#include "support/run_command.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace cordem::calibrate {
namespace {

Condition condition(double angle, double velocity, double e_k) {
  Condition c;
  c.impact_angle_deg = angle;
  c.impact_velocity_m_s = velocity;
  c.kinematic_cor_mean = e_k;
  c.kinematic_cor_stdev = 0.03;
  return c;
}

// Evaluates the model directly, one simulation after the other, with common random numbers.
ConditionEvaluator direct(const ForwardModelInfo& model, const Condition& c, int repeats, std::uint64_t seed, long& count) {
  return [&model, c, repeats, seed, &count](const std::vector<StageRequest>& requests) {
    std::vector<RepeatSet> out;
    for (const auto& req : requests) {
      RepeatSet set;
      Condition with_variant = c;
      with_variant.model_variant = req.variant;
      for (int r = 0; r < repeats; ++r) {
        set.seeds.push_back(repeat_seed(seed, c, r));
        set.evaluations.push_back(model.evaluate(with_variant, req.input_cor, r, set.seeds.back()));
        ++count;
      }
      out.push_back(set);
    }
    return out;
  };
}

ConditionResult calibrate(const std::string& spec, Method method, const Condition& c, std::uint64_t seed = 1,
                          int repeats = 5, long* count = nullptr) {
  const ForwardModelInfo model = make_forward_model(spec, {});
  MethodOptions o;
  o.method = method;
  o.repeats = repeats;
  long n = 0;
  ConditionResult r = calibrate_condition(c, o, direct(model, c, repeats, seed, n), 99);
  if (count) *count = n;
  return r;
}

const Condition k60 = condition(60, 0.9, 0.438);

TEST(Calibration, BothMethodsFindThePapersFixedPointOfANoisyQuadraticModel) {
  const double truth = (13.0 - std::sqrt(169.0 - 4 * 11.41 * 3.598)) / (2 * 11.41);  // 0.47382
  for (Method m : {Method::paper, Method::robust}) {
    long count = 0;
    const ConditionResult r = calibrate("synthetic-quadratic:noise=0.004,jitter=0.001", m, k60, 1, 5, &count);
    ASSERT_EQ(r.status, CalibrationStatus::ok) << to_string(m) << ": " << r.message;
    EXPECT_NEAR(r.value, truth, 0.006) << to_string(m);
    EXPECT_LT(r.ci.low, r.value);
    EXPECT_GT(r.ci.high, r.value);
    EXPECT_LT(r.ci.high - r.ci.low, 0.03);
    // Requests can repeat an input (the sweep's ends are golden points): those are counted once.
    EXPECT_GE(count, r.simulations());
    if (m == Method::robust) {
      EXPECT_EQ(count, r.simulations());
    }
    ASSERT_NE(r.stage("kinematic_input"), nullptr);
    ASSERT_NE(r.stage("calibrated_input"), nullptr);
    EXPECT_DOUBLE_EQ(r.stage("calibrated_input")->input_cor, r.value);
  }
}

// The measured method with measurements made by the closed-form impact model at a known COR, pitch and camera
// window, both grains alike (sd as the paper's, roughly), one repeat per evaluation.
MethodOptions measured_options(double e, double pitch_deg, double camera_ms, double angle, double speed) {
  const SyntheticImpact s = synthetic_impact(e, pitch_deg, camera_ms * 1e-3, angle, speed);
  MethodOptions o;
  o.method = Method::measured;
  o.repeats = 1;
  for (int g = 1; g <= 2; ++g) {
    GrainMeasurement m;
    m.impact_angle_deg = angle;
    m.impact_velocity_m_s = speed;
    m.grain = g;
    m.vx = {std::abs(s.vx), 0.01};
    m.vy = {0.01, 0.01};
    m.vz = {std::abs(s.vz), 0.01};
    m.wy = {std::abs(s.wy), 2.0};
    o.measurements.push_back(m);
  }
  return o;
}

// Measurements made by the closed-form impact model itself at a known COR, pitch and camera window: the measured
// method must find all three, and its verification must put every value inside (it reproduces them exactly).
TEST(Calibration, MeasuredMethodRecoversTheCorPitchAndCameraWindowThatMadeTheMeasurements) {
  struct Truth {
    double angle, speed, e, pitch, camera_ms;
  };
  for (const Truth& t : {Truth{60, 0.9, 0.62, 18.0, 6.0}, Truth{40, 0.9, 0.45, 14.0, 9.0}, Truth{60, 1.7, 0.8, 21.0, 4.0}}) {
    MethodOptions o = measured_options(t.e, t.pitch, t.camera_ms, t.angle, t.speed);
    const Condition c = condition(t.angle, t.speed, 0.4);
    long n = 0;
    const ForwardModelInfo model = make_forward_model("synthetic-impact", {});
    const ConditionResult r = calibrate_condition(c, o, direct(model, c, 1, 1, n), 1);
    ASSERT_EQ(r.status, CalibrationStatus::ok) << r.message;
    ASSERT_TRUE(r.measured.has_value());
    // Golden sections of 6-10 reductions on ranges of 0.06-1 wide end within a few thousandths of the optimum.
    EXPECT_NEAR(r.value, t.e, 0.005) << t.angle << " " << t.speed;
    EXPECT_NEAR(r.measured->pitch_deg, t.pitch, 0.1);
    // V_Z depends on the window alone here: g dt = 0.01 m/s needs 1 ms, so the window is found to far better.
    EXPECT_NEAR(r.measured->camera_centre_ms, t.camera_ms, 1e-6);
    EXPECT_EQ(r.measured->inside(), 8);  // V_Y: the impact leaves it at 0, inside 0.01 +- 2 x 0.01
    EXPECT_LT(r.measured->mean_relative_error(), 0.01);
    EXPECT_LT(r.ci.low, r.value);
    EXPECT_GT(r.ci.high, r.value);
    ASSERT_NE(r.stage("calibrated_input"), nullptr);
    EXPECT_EQ(r.stage("calibrated_input")->variant, r.measured->variant);
  }
}

// With one shared pitch the measured method fits the COR alone: given the true pitch it finds the true COR, and
// the pitch it reports is the one it was given.
TEST(Calibration, MeasuredMethodWithASharedPitchFitsTheCorAlone) {
  MethodOptions o = measured_options(0.62, 18.0, 6.0, 60, 0.9);
  o.fit_pitch = false;
  o.initial_pitch_deg = 18.0;
  const Condition c = condition(60, 0.9, 0.4);
  long n = 0;
  const ForwardModelInfo model = make_forward_model("synthetic-impact", {});
  const ConditionResult r = calibrate_condition(c, o, direct(model, c, 1, 1, n), 1);
  ASSERT_TRUE(r.measured.has_value());
  EXPECT_EQ(r.measured->pitch_deg, 18.0);
  EXPECT_NEAR(r.value, 0.62, 0.005);
  for (const auto& st : r.stages) EXPECT_NE(st.variant.find("pitch=18;"), std::string::npos) << st.variant;
}

// The impact model's kinematic COR is its input: weighting a measured e_K of 0.5 +- 0.01 far above the velocities
// pulls the fitted COR from the velocities' 0.62 to e_K, and a zero weight leaves it at 0.62.
TEST(Calibration, MeasuredMethodWeighsTheKinematicCorOnlyWhenAsked) {
  Condition c = condition(60, 0.9, 0.5);
  c.kinematic_cor_stdev = 0.01;
  const ForwardModelInfo model = make_forward_model("synthetic-impact", {});
  for (const double weight : {0.0, 1e4}) {
    MethodOptions o = measured_options(0.62, 18.0, 6.0, 60, 0.9);
    o.kinematic_weight = weight;
    long n = 0;
    const ConditionResult r = calibrate_condition(c, o, direct(model, c, 1, 1, n), 1);
    EXPECT_NEAR(r.value, weight > 0 ? 0.5 : 0.62, 0.01) << weight;
    EXPECT_NEAR(r.measured->kinematic.mean, r.value, 1e-12);
  }
}

TEST(Calibration, PaperMethodRunsThePlannedSimulationsAndShrinksTheRange) {
  long count = 0;
  const ConditionResult r = calibrate("synthetic-quadratic", Method::paper, k60, 1, 5, &count);
  MethodOptions o;
  // 5 x (1 + 2 x 3 + 11 + 1) requested; the plan also allows for the two diagnosis inputs that replace the
  // calibrated input when there is no fixed point.
  EXPECT_EQ(count, planned_simulations(o) - 5);
  // Both ends of the final range are golden points of earlier iterations: 2 x 5 reused.
  EXPECT_EQ(r.simulations(), planned_simulations(o) - 15);
  EXPECT_FALSE(r.diagnosis.has_value());
  ASSERT_EQ(r.golden.size(), 3u);
  EXPECT_NEAR(r.golden[0].range.low, 0.3285, 1e-12);
  EXPECT_NEAR(r.range.width(), 0.219 * std::pow(0.618, 3), 1e-12);
  ASSERT_TRUE(r.fit.has_value());
  EXPECT_NEAR(r.fit->k[2], 11.41, 1e-6);  // noise-free model: the fit is exact
  EXPECT_NEAR(r.fit->r_squared, 1.0, 1e-9);
}

TEST(Calibration, BothMethodsFindAKnownFixedPointPerCondition) {
  // Fixed point 1.1 e_K at every condition, noisy repeats.
  for (const Condition& c : {condition(40, 0.9, 0.304), condition(60, 1.7, 0.257), k60})
    for (Method m : {Method::paper, Method::robust}) {
      const ConditionResult r = calibrate("synthetic-affine:ratio=1.1,slope=0.35,noise=0.005", m, c);
      ASSERT_EQ(r.status, CalibrationStatus::ok) << to_string(m) << ": " << r.message;
      EXPECT_NEAR(r.value, 1.1 * c.kinematic_cor_mean, 0.01) << to_string(m) << " at e_K " << c.kinematic_cor_mean;
    }
}

TEST(Calibration, IdentityModelIsNotIdentifiableByEitherMethod) {
  for (Method m : {Method::paper, Method::robust}) {
    const ConditionResult exact = calibrate("synthetic-identity", m, k60);
    EXPECT_EQ(exact.status, CalibrationStatus::not_identifiable) << to_string(m) << ": " << exact.message;
    EXPECT_TRUE(std::isnan(exact.value));
    EXPECT_EQ(exact.stage("calibrated_input"), nullptr);
    ASSERT_NE(exact.stage("kinematic_input"), nullptr);
  }
  // With noise, a repeat offset shifts F by about noise / sqrt(R): the report should still say
  // "not identifiable" for nearly every seed (it is a 2- or 3-sigma band), never pick a value
  // that is then confidently wrong.
  for (Method m : {Method::paper, Method::robust}) {
    int flagged = 0;
    for (std::uint64_t seed = 1; seed <= 20; ++seed)
      if (calibrate("synthetic-identity:noise=0.01", m, k60, seed).status == CalibrationStatus::not_identifiable)
        ++flagged;
    EXPECT_GE(flagged, 16) << to_string(m);
  }
}

TEST(Calibration, ModelWithoutFixedPointIsReportedPlainly) {
  // F(e) = 1 + 0.5 e - ... = 2 + 0.5 (e - 2): F > e on (0, 1], the only fixed point is 2.
  const ConditionResult paper = calibrate("synthetic-affine:fixed=2,slope=0.5", Method::paper, k60);
  EXPECT_EQ(paper.status, CalibrationStatus::no_fixed_point);
  ASSERT_EQ(paper.roots.size(), 1u);
  EXPECT_NEAR(paper.roots[0], 2.0, 1e-9);
  EXPECT_NE(paper.message.find("no solution in"), std::string::npos) << paper.message;
  const ConditionResult robust = calibrate("synthetic-affine:fixed=2,slope=0.5", Method::robust, k60);
  EXPECT_EQ(robust.status, CalibrationStatus::no_fixed_point);
  EXPECT_NE(robust.message.find("no fixed point found"), std::string::npos) << robust.message;
  EXPECT_TRUE(std::isnan(robust.value));
  EXPECT_TRUE(std::isnan(robust.ci.low));
}

TEST(Calibration, TwoFixedPointsInTheSweepAreBothListed) {
  // fit(e) - e = 30 (e - 0.42)(e - 0.46) with no golden iterations: the sweep spans both.
  const ForwardModelInfo model = make_forward_model("synthetic-quadratic:k2=30,k1=-25.4,k0=5.796", {});
  MethodOptions o;
  o.golden_iterations = 0;
  long n = 0;
  const Condition c = condition(60, 0.9, 0.44);
  const ConditionResult r = calibrate_condition(c, o, direct(model, c, 5, 1, n), 1);
  EXPECT_EQ(r.status, CalibrationStatus::multiple_fixed_points) << r.message;
  ASSERT_EQ(r.roots_in_range.size(), 2u);
  EXPECT_NEAR(r.roots_in_range[0], 0.42, 1e-9);
  EXPECT_NEAR(r.roots_in_range[1], 0.46, 1e-9);
}

TEST(Calibration, CommonRandomNumbersGiveEachRepeatOneSeedAtEveryInput) {
  long n = 0;
  const ConditionResult r = calibrate("synthetic-quadratic:noise=0.01", Method::paper, k60, 3, 4, &n);
  for (const auto& s : r.stages) EXPECT_EQ(s.repeats.seeds, r.stages.front().repeats.seeds) << s.stage;
  EXPECT_NE(repeat_seed(3, k60, 0), repeat_seed(3, k60, 1));
  EXPECT_NE(repeat_seed(3, k60, 0), repeat_seed(3, condition(55, 0.9, 0.418), 0));
  EXPECT_NE(repeat_seed(3, k60, 0), repeat_seed(4, k60, 0));
}

TEST(Calibration, DirectWorkDefinitionCalibratesTheOtherCor) {
  const ForwardModelInfo model = make_forward_model("synthetic-affine:fixed=0.47,slope=0.3,direct_offset=0.035", {});
  MethodOptions o;
  o.cor = CorDefinition::energetic_direct_work;
  long n = 0;
  const ConditionResult r = calibrate_condition(k60, o, direct(model, k60, 3, 1, n), 1);
  // 0.47 + 0.3 (e - 0.47) + 0.035 = e  =>  e = 0.47 + 0.035 / 0.7 = 0.52
  ASSERT_EQ(r.status, CalibrationStatus::ok) << r.message;
  EXPECT_NEAR(r.value, 0.52, 1e-9);
}

TEST(Calibration, RepeatsWithoutAValueAreLeftOutOfTheMeansAndCounted) {
  // Repeats 1 and 3 of 5 have no energetic COR at any input (what Eq. 30 does to some DEM repeats).
  const std::string spec = "synthetic-quadratic:noise=0.004,invalid_every=2";
  const double truth = (13.0 - std::sqrt(169.0 - 4 * 11.41 * 3.598)) / (2 * 11.41);
  const ConditionResult r = calibrate(spec, Method::paper, k60);
  ASSERT_EQ(r.status, CalibrationStatus::ok) << r.message;
  EXPECT_NEAR(r.value, truth, 0.01);
  // F(a) of the first golden iteration is the mean of the valid repeats 0, 2 and 4, evaluated here directly.
  const ForwardModelInfo model = make_forward_model(spec, {});
  double sum = 0;
  for (int rep : {0, 2, 4}) sum += model.evaluate(k60, r.golden[0].points.a, rep, repeat_seed(1, k60, rep)).energetic;
  EXPECT_DOUBLE_EQ(r.golden[0].f_a, sum / 3);
  const InvalidRepeats inv = invalid_repeats(r.stages, CorDefinition::energetic);
  EXPECT_EQ(inv.invalid, 2 * inv.total / 5);
  EXPECT_EQ(inv.most_common(), "synthetic_invalid");
  EXPECT_NE(r.message.find(fmt::format("{} of {} simulations have no energetic COR (most common reason: "
                                       "synthetic_invalid)", inv.invalid, inv.total)), std::string::npos) << r.message;
  // The direct-work COR has a value in every repeat: calibrating it counts no invalid repeat.
  EXPECT_EQ(invalid_repeats(r.stages, CorDefinition::energetic_direct_work).invalid, 0);
}

TEST(Calibration, InputsWithoutAValidRepeatAreLeftOutOfTheFitByName) {
  // Below 0.46 no repeat has a value: the lowest sweep inputs drop out, the rest still bracket the 0.474 root.
  const ConditionResult r = calibrate("synthetic-quadratic:invalid_below=0.46", Method::paper, k60);
  ASSERT_EQ(r.status, CalibrationStatus::ok) << r.message;
  ASSERT_TRUE(r.fit.has_value());
  int below = 0;
  for (int j = 1; j <= 11; ++j) below += r.stage(fmt::format("sweep_{}", j))->input_cor < 0.46;
  ASSERT_GT(below, 0);
  EXPECT_EQ(r.fit->points, 11 - below);
  EXPECT_NE(r.message.find(fmt::format("{} of the 11 sweep inputs have no valid repeat and are left out of the fit: "
                                       "{:.4f} (synthetic_invalid)", below, r.stage("sweep_1")->input_cor)),
            std::string::npos)
      << r.message;
  EXPECT_NEAR(r.value, (13.0 - std::sqrt(169.0 - 4 * 11.41 * 3.598)) / (2 * 11.41), 1e-6);  // noise-free
}

TEST(Calibration, TooFewValidSweepInputsAreReportedNotSkipped) {
  const ConditionResult r = calibrate("synthetic-quadratic:invalid_below=0.9", Method::paper, k60);
  EXPECT_EQ(r.status, CalibrationStatus::too_few_valid_inputs);
  EXPECT_FALSE(r.fit.has_value());
  EXPECT_TRUE(std::isnan(r.value));
  EXPECT_NE(r.message.find("no quadratic fitted: it needs 3 sweep inputs with a valid repeat, and 0 of 11 have one"),
            std::string::npos) << r.message;
  // The diagnosis still runs: F(1) = 3.008 has a value, F(0.05) has none.
  ASSERT_TRUE(r.diagnosis.has_value());
  EXPECT_NE(r.message.find("no valid repeat at e = 0.0500 (synthetic_invalid)"), std::string::npos) << r.message;
  const ConditionResult robust = calibrate("synthetic-quadratic:invalid_below=0.9", Method::robust, k60);
  EXPECT_EQ(robust.status, CalibrationStatus::too_few_valid_inputs);
  EXPECT_NE(robust.message.find("no valid repeat at input"), std::string::npos) << robust.message;
}

TEST(Calibration, WithoutAFixedPointThePaperMethodSaysWhetherFMinusEChangesSignOnTheUnitInterval) {
  struct Case {
    const char* spec;
    bool sign_change;
    const char* says;
  };
  for (const Case& c : {Case{"synthetic-affine:fixed=2,slope=0.5", false, "F > e everywhere (the grain-level contact "
                                                                            "is damped less than the input says)"},
                        Case{"synthetic-affine:fixed=-0.5,slope=0.5", false, "F < e everywhere (the grain-level "
                                                                              "contact is damped more than the input says)"},
                        // The root 0.9 lies far above the searched [0.33, 0.55]: found by the check at e = 1.
                        Case{"synthetic-affine:fixed=0.9,slope=0.3", true, "changes sign over (0, 1], between e = "}}) {
    const ConditionResult r = calibrate(c.spec, Method::paper, k60);
    EXPECT_EQ(r.status, CalibrationStatus::no_fixed_point) << c.spec << ": " << r.message;
    ASSERT_TRUE(r.diagnosis.has_value()) << c.spec;
    EXPECT_EQ(r.diagnosis->sign_change, c.sign_change) << c.spec;
    EXPECT_NE(r.message.find(c.says), std::string::npos) << c.spec << ": " << r.message;
    EXPECT_NE(r.message.find("no solution in"), std::string::npos) << r.message;  // the fit's own sentence stays
    ASSERT_NE(r.stage("diagnose_low"), nullptr);
    ASSERT_NE(r.stage("diagnose_high"), nullptr);
    EXPECT_EQ(r.stage("diagnose_low")->input_cor, kDiagnoseLow);
    EXPECT_EQ(r.stage("diagnose_high")->input_cor, kDiagnoseHigh);
    EXPECT_EQ(r.stage("calibrated_input"), nullptr);
    // Every evaluated input, in order, with F from the model's closed form (noise-free).
    const auto& pts = r.diagnosis->points;
    ASSERT_GE(pts.size(), 2u);
    EXPECT_EQ(pts.front().input, kDiagnoseLow);
    EXPECT_EQ(pts.back().input, kDiagnoseHigh);
    const double fixed = c.sign_change ? 0.9 : (c.says[2] == '>' ? 2.0 : -0.5);
    const double slope = c.sign_change ? 0.3 : 0.5;
    for (const auto& p : pts) EXPECT_NEAR(p.f.mean, fixed + slope * (p.input - fixed), 1e-12) << p.input;
  }
  // A model that reports the damping scale k (the DEM does, scene::PairDamping): the message quotes it.
  {
    const ForwardModelInfo base = make_forward_model("synthetic-affine:fixed=-0.5,slope=0.5", {});
    ForwardModelInfo with_k;
    with_k.identity = base.identity;
    with_k.evaluate = [base](const Condition& c, double e, int repeat, std::uint64_t seed) {
      Evaluation ev = base.evaluate(c, e, repeat, seed);
      ev.damping_scale_k = e < 1.0 ? 1.5 + 0.1 * repeat : Evaluation::kNaN;  // nothing is damped at e = 1
      return ev;
    };
    long n = 0;
    const ConditionResult r = calibrate_condition(k60, MethodOptions{}, direct(with_k, k60, 5, 1, n), 1);
    ASSERT_TRUE(r.diagnosis.has_value());
    EXPECT_NEAR(r.diagnosis->damping_scale_k.mean, 1.7, 1e-12);  // repeats 0..4: 1.5 .. 1.9
    EXPECT_EQ(r.diagnosis->damping_scale_k.valid, static_cast<int>(r.simulations()) - 5);
    EXPECT_NE(r.message.find("F < e everywhere"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("damping scale k (grain-level damping ratio over the input's) 1.700 +- 0.142"),
              std::string::npos) << r.message;
    EXPECT_NE(r.message.find("k > 1 damps each grain-grain touch more"), std::string::npos) << r.message;
  }
  // F(e) = e^2 < e below 1 and F(1) = 1, with repeat noise: at e = 1 F - e is within its two standard errors,
  // which must not read as a sign change (the DEM's Eq. 30 scatters by ~0.01 around F(1) = 1).
  const ConditionResult square = calibrate("synthetic-quadratic:k2=1,k1=0,k0=0,jitter=0.005", Method::paper, k60);
  ASSERT_TRUE(square.diagnosis.has_value()) << square.message;
  EXPECT_FALSE(square.diagnosis->sign_change) << square.message;
  EXPECT_NE(square.message.find("F < e everywhere"), std::string::npos) << square.message;
  EXPECT_NE(square.message.find("within the noise of e at e = 1.0000"), std::string::npos) << square.message;
  EXPECT_GT(square.diagnosis->points.back().band, kDiagnosisTolerance);
  // F = e everywhere: neither sign.
  const ConditionResult identity = calibrate("synthetic-identity", Method::paper, k60);
  ASSERT_TRUE(identity.diagnosis.has_value());
  EXPECT_FALSE(identity.diagnosis->sign_change);
  EXPECT_NE(identity.message.find("F(e) = e within two standard errors (at least 0.001) at every evaluated input"),
            std::string::npos)
      << identity.message;
}

// Every row of trace.csv: an empty COR field has a reason in the same row's cor_note, naming that COR.
void expect_every_empty_cor_explained(const std::filesystem::path& trace, int& empty_rows) {
  const auto t = io::CsvTable::read(trace);
  ASSERT_EQ(t.header().back(), "cor_note");
  const std::size_t note = t.column("cor_note");
  for (std::size_t row = 0; row < t.rows(); ++row)
    for (const char* cor : kEvaluationCors) {
      if (!t.cell(row, t.column(cor)).empty()) continue;
      ++empty_rows;
      EXPECT_NE(t.cell(row, note).find(std::string(cor) + ": "), std::string::npos)
          << "line " << t.line_of(row) << ": " << cor << " empty, cor_note '" << t.cell(row, note) << "'";
    }
}

TEST(CampaignRunner, EveryEmptyCorInTraceHasItsReasonAndTheOutputsCountTheInvalidRepeats) {
  const auto dir = testing::scratch_dir("CampaignRunner.InvalidRepeats");
  CampaignInputs in;
  in.conditions_file = read_conditions_file("");
  in.parameters_file = read_parameters_file("");
  in.conditions = {k60, condition(60, 1.7, 0.257)};
  CampaignOptions o;
  o.method.repeats = 4;
  o.method.golden_iterations = 1;
  o.method.sweep_points = 4;
  o.jobs = 2;
  o.progress = ProgressMode::none;
  o.out_dir = dir;
  // Repeats 1 and 3 invalid everywhere; at 1.7 m/s (e_K 0.257) every input below 0.3 has no value at all.
  const ForwardModelInfo model = make_forward_model("synthetic-affine:ratio=1.1,noise=0.01,invalid_every=2,invalid_below=0.3", {});
  const CampaignRun run = run_campaign(in, o, model);
  int empty = 0;
  expect_every_empty_cor_explained(dir / "trace.csv", empty);
  EXPECT_GT(empty, 0);
  // k60 still calibrates from the valid half of its repeats.
  EXPECT_EQ(run.results[0].status, CalibrationStatus::ok) << run.results[0].message;

  const auto summary = nlohmann::json::parse(testing::slurp(dir / "summary.json"));
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& c = summary["conditions"][i];
    const InvalidRepeats inv = invalid_repeats(run.results[i].stages, CorDefinition::energetic);
    EXPECT_EQ(c["invalid_repeats"]["count"], inv.invalid);
    EXPECT_EQ(c["invalid_repeats"]["simulations"], inv.total);
    EXPECT_EQ(c["invalid_repeats"]["most_common_reason"], "synthetic_invalid");
    EXPECT_GT(inv.invalid, 0);
  }
  const auto ivc = io::CsvTable::read(dir / "input_vs_calculated.csv");
  const std::vector<std::string> tail(ivc.header().end() - 16, ivc.header().end());
  EXPECT_EQ(tail[0], "calculated_valid");
  EXPECT_EQ(tail[1], "invalid_repeats");
  EXPECT_EQ(tail[2], "invalid_reason");
  EXPECT_EQ(tail[3], "energetic_valid");
  EXPECT_EQ(ivc.header().back(), "w2y_valid");
  for (std::size_t row = 0; row < ivc.rows(); ++row) {
    const double valid = ivc.number(row, ivc.column("calculated_valid"));
    EXPECT_EQ(valid + ivc.number(row, ivc.column("invalid_repeats")), 4.0);
    EXPECT_LE(valid, 2.0);  // repeats 1 and 3 never count
    EXPECT_EQ(ivc.cell(row, ivc.column("invalid_reason")), "synthetic_invalid");
    EXPECT_EQ(ivc.number(row, ivc.column("energetic_direct_work_valid")), 4.0);
  }
  const std::string report = testing::slurp(dir / "report.md");
  EXPECT_NE(report.find("simulations have no `energetic` COR (synthetic_invalid x "), std::string::npos);
}

TEST(CampaignRunner, SecondRunTakesEverythingFromTheJournalAndWritesTheSameFiles) {
  const auto dir = testing::scratch_dir("CampaignRunner.Journal");
  CampaignInputs in;
  in.conditions_file = read_conditions_file("");
  in.parameters_file = read_parameters_file("");
  in.conditions = {k60, condition(40, 0.9, 0.304)};
  CampaignOptions o;
  o.method.repeats = 3;
  o.method.golden_iterations = 1;
  o.method.sweep_points = 3;
  o.jobs = 2;
  o.progress = ProgressMode::none;
  o.out_dir = dir;
  const ForwardModelInfo model = make_forward_model("synthetic-affine:ratio=1.1,noise=0.01", {});
  const CampaignRun first = run_campaign(in, o, model);
  // Per condition and repeat: kinematic input, 2 golden points, 3 sweep points of which one end
  // is a golden point, the calibrated input.
  EXPECT_EQ(first.simulations, 2 * 3 * (1 + 2 + 3 - 1 + 1));
  EXPECT_EQ(first.simulations_run, first.simulations);
  const std::string summary = testing::slurp(dir / "summary.json");
  const CampaignRun second = run_campaign(in, o, model);
  EXPECT_EQ(second.simulations_run, 0);
  EXPECT_EQ(second.simulations_from_journal, first.simulations);
  EXPECT_EQ(testing::slurp(dir / "summary.json"), summary);
  for (const char* f : {"calibration.csv", "trace.csv", "input_vs_calculated.csv", "report.md", "timing.json"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
}

// The calibration library alone (this binary, without the command line's DEM registration) has no DEM model:
// the default model is then a clear refusal that names it, not an unknown-model input error.
TEST(ForwardModels, TheDefaultModelWithoutTheDemRegistrationSaysTheDemModelIsMissing) {
  ASSERT_FALSE(has_forward_model(kDemModelName));
  try {
    make_forward_model(kDemModelName, {});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    ADD_FAILURE() << "an input error: " << e.what();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("the DEM forward model (the collision test) is not available"),
              std::string::npos)
        << e.what();
  }
  // Once registered, the same name builds that model.
  register_forward_model(kDemModelName, [](const ModelContext&) {
    return make_forward_model("synthetic-affine:fixed=0.47,slope=0.3", {});
  });
  EXPECT_TRUE(has_forward_model(kDemModelName));
  EXPECT_EQ(make_forward_model(kDemModelName, {}).identity,
            make_forward_model("synthetic-affine:fixed=0.47,slope=0.3", {}).identity);
}

}  // namespace
}  // namespace cordem::calibrate
