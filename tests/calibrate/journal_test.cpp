// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Journal entries round-trip exactly; a changed manifest discards the journal and says so.
#include "calibrate/journal.hpp"
#include "calibrate/outputs.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <fstream>
#include <string>
#include <cmath>

namespace cordem::calibrate {
namespace {

Evaluation sample() {
  Evaluation ev;
  ev.energetic = 0.1 + 0.2;  // not a short decimal: checks round-trip
  ev.energetic_direct_work = 1.0 / 3.0;
  ev.kinematic = 0.4738211;
  ev.kinetic = 5e-324;  // subnormal
  ev.v1 = {-0.25, 1e-17, 3.0};
  ev.w2 = {0.0, -12.5, 7.0};
  ev.steps = 154321;
  return ev;  // kinematic_centroid, w1, v2 stay NaN
}

void expect_same_bits(double a, double b) {
  if (std::isnan(a)) {
    EXPECT_TRUE(std::isnan(b));
  } else {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a), std::bit_cast<std::uint64_t>(b)) << a << " vs " << b;
  }
}

TEST(Journal, EvaluationsRoundTripBitForBit) {
  const Evaluation ev = sample();
  const auto back = parse_evaluation(format_evaluation(ev));
  ASSERT_TRUE(back.has_value());
  expect_same_bits(back->energetic, ev.energetic);
  expect_same_bits(back->energetic_direct_work, ev.energetic_direct_work);
  expect_same_bits(back->kinetic, ev.kinetic);
  expect_same_bits(back->kinematic_centroid, ev.kinematic_centroid);
  for (int i = 0; i < 3; ++i) {
    expect_same_bits(back->v1[static_cast<std::size_t>(i)], ev.v1[static_cast<std::size_t>(i)]);
    expect_same_bits(back->w2[static_cast<std::size_t>(i)], ev.w2[static_cast<std::size_t>(i)]);
  }
  EXPECT_EQ(back->steps, ev.steps);
  EXPECT_FALSE(parse_evaluation("energetic=0.5\n").has_value());
}

TEST(Journal, CorNoteRoundTripsAndAnEntryWithoutOneReadsAsEmpty) {
  Evaluation ev = sample();
  ev.energetic = Evaluation::kNaN;
  ev.cor_note = "energetic: restitution_work_negative; kinematic_centroid: no_centroid_approach";
  const std::string text = format_evaluation(ev);
  const auto back = parse_evaluation(text);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->cor_note, ev.cor_note);
  EXPECT_EQ(cor_note_code(*back, "energetic"), "restitution_work_negative");
  EXPECT_EQ(cor_note_code(*back, "kinematic_centroid"), "no_centroid_approach");
  EXPECT_EQ(cor_note_code(*back, "kinetic"), "");
  // An entry written before cor_note existed: everything up to and including steps.
  const std::string old = text.substr(0, text.find("cor_note="));
  const auto old_back = parse_evaluation(old);
  ASSERT_TRUE(old_back.has_value());
  EXPECT_EQ(old_back->cor_note, "");
  EXPECT_EQ(old_back->steps, ev.steps);
  // A line break in a note would end the field: it is written as a space.
  ev.cor_note = "energetic: a\nb";
  EXPECT_EQ(parse_evaluation(format_evaluation(ev))->cor_note, "energetic: a b");
}

TEST(Journal, CompletedCorNoteExplainsEveryNanCor) {
  Evaluation ev = sample();  // kinematic_centroid is NaN, with no note
  ev.energetic = Evaluation::kNaN;
  ev.cor_note = "energetic: synthetic_invalid";
  complete_cor_note(ev);
  EXPECT_EQ(ev.cor_note, "energetic: synthetic_invalid; kinematic_centroid: no_reason_given");
  complete_cor_note(ev);  // idempotent
  EXPECT_EQ(ev.cor_note, "energetic: synthetic_invalid; kinematic_centroid: no_reason_given");
}

TEST(Journal, PairFieldsRoundTripAndOlderEntriesReadThemAsNaN) {
  Evaluation ev = sample();
  ev.pairs_max = 2;
  ev.damping_scale_k = 1.0 / 7.0;
  const std::string text = format_evaluation(ev);
  const auto back = parse_evaluation(text);
  ASSERT_TRUE(back.has_value());
  expect_same_bits(back->pairs_max, ev.pairs_max);
  expect_same_bits(back->damping_scale_k, ev.damping_scale_k);
  // They come after steps, so tables built in entry order (cordem sweep) keep their columns.
  EXPECT_LT(text.find("steps="), text.find("pairs_max="));
  // An entry written before the fields existed is still complete.
  const std::string old_entry = text.substr(0, text.find("pairs_max="));
  const auto old = parse_evaluation(old_entry);
  ASSERT_TRUE(old.has_value());
  EXPECT_TRUE(std::isnan(old->pairs_max));
  EXPECT_TRUE(std::isnan(old->damping_scale_k));
  EXPECT_EQ(old->steps, ev.steps);
  EXPECT_FALSE(parse_evaluation(old_entry + "damping_scale_k=x\n").has_value());
  EXPECT_TRUE(optional_evaluation_field("pairs_max"));
  EXPECT_FALSE(optional_evaluation_field("energetic"));
}

TEST(TraceCsv, NewColumnsComeAfterEveryExistingOne) {
  ConditionResult r;
  r.condition.impact_angle_deg = 60;
  r.condition.impact_velocity_m_s = 0.9;
  StageResult s;
  s.stage = "golden1a";
  s.input_cor = 0.4;
  Evaluation ev = sample();
  ev.pairs_max = 3;
  ev.damping_scale_k = 1.25;
  s.repeats.evaluations = {ev};
  s.repeats.seeds = {7};
  s.repeats.keys = {"abc"};
  r.stages = {s};
  const std::string csv = trace_csv({r});
  const std::string header = csv.substr(0, csv.find('\n'));
  // The columns users already read, in their order, then the added ones.
  EXPECT_EQ(header,
            "impact_angle_deg,impact_velocity_m_s,stage,input_cor,repeat,seed,energetic,energetic_direct_work,kinematic,"
            "kinematic_centroid,kinetic,v1x,v1y,v1z,w1x,w1y,w1z,v2x,v2y,v2z,w2x,w2y,w2z,steps,key,model_variant,"
            "pairs_max,damping_scale_k,lever_arm_1,lever_arm_2,cor_note");
  const std::string row = csv.substr(header.size() + 1);
  EXPECT_NE(row.find(",154321,abc,,3,1.25,,"), std::string::npos) << row;
}

TEST(Journal, ReopenedJournalFindsRecordedEntriesAndDropsTemporaries) {
  const auto dir = testing::scratch_dir("Journal.Reopen");
  std::string message;
  {
    Journal j(dir, "a=1\n", message);
    EXPECT_FALSE(j.find("k1").has_value());
    j.record("k1", "input_cor=0.4\n", sample());
  }
  const std::string temporary = "k2.sim.tmp." + std::to_string(testing::reaped_pid()) + ".0";  // a killed writer's
  std::ofstream(dir / temporary) << "partial";
  Journal j(dir, "a=1\n", message);
  EXPECT_TRUE(message.empty());
  EXPECT_EQ(j.loaded_entries(), 1u);
  ASSERT_TRUE(j.find("k1").has_value());
  EXPECT_EQ(j.find("k1")->steps, 154321);
  EXPECT_FALSE(std::filesystem::exists(dir / temporary));
}

TEST(Journal, ChangedManifestInvalidatesWithAMessageNamingTheChange) {
  const auto dir = testing::scratch_dir("Journal.Invalidate");
  std::string message;
  {
    Journal j(dir, "repeats=5\nseed=1\n", message);
    j.record("k1", "", sample());
    j.record("k2", "", sample());
  }
  Journal j(dir, "repeats=3\nseed=1\n", message);
  EXPECT_NE(message.find("changed: repeats"), std::string::npos) << message;
  EXPECT_NE(message.find("2 finished simulations are discarded"), std::string::npos) << message;
  EXPECT_EQ(j.loaded_entries(), 0u);
  EXPECT_FALSE(std::filesystem::exists(dir / "k1.sim"));
  EXPECT_EQ(testing::slurp(dir / "manifest.txt"), "repeats=3\nseed=1\n");
}

}  // namespace
}  // namespace cordem::calibrate
