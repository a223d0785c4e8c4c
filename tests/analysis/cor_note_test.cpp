// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Every COR the analyser cannot form says why, and the others stand: an analytic two-body impact analysed with a
// Coulomb ratio so large that Eq. 27's C changes sign during the collision.
#include "analysis/collision_analysis.hpp"
#include "analysis/collision_json.hpp"
#include "analysis/two_body_impact.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace cordem::analysis {
namespace {

// Eq. 27's C = m_zz - f_s m_z.d of the sliding contact at one sample, from the rigid-body formulas of METHOD.md §2
// written out here (the record holds one pair, so the contact point and normal are that pair's).
double sliding_c(const testing::TwoBodyCase& c, const Sample& s, double fs) {
  const PairContact& p = s.contacts.front();
  const std::array<Vec3, 2> r{p.point - s.body[0].position, p.point - s.body[1].position};
  const std::array<Vec3, 2> moments{c.moments1, c.moments2};
  Mat3 m = (1 / c.mass1 + 1 / c.mass2) * Mat3::Identity();
  Vec3 vc = Vec3::Zero();
  for (std::size_t i = 0; i < 2; ++i) {
    const Mat3 rot = s.body[i].orientation.toRotationMatrix();
    const Mat3 inv = rot * moments[i].cwiseInverse().asDiagonal() * rot.transpose();
    Mat3 rx;
    rx << 0, -r[i].z(), r[i].y(), r[i].z(), 0, -r[i].x(), -r[i].y(), r[i].x(), 0;
    m -= rx * inv * rx;
    vc += (i == 0 ? 1.0 : -1.0) * (s.body[i].velocity + s.body[i].angular_velocity.cross(r[i]));
  }
  const Vec3 z = p.normal;
  const Vec3 slide = (vc - vc.dot(z) * z).normalized();
  return z.dot(m * z) - fs * z.dot(m * slide);
}

// A sliding eccentric impact (mu 0.05: it slides throughout) with Stronge's loading k, unloading k/e^2 law, whose
// energetic COR is e exactly: W_r / -W_c = e^2 whatever the friction.
testing::TwoBodyCase sliding_case() {
  testing::TwoBodyCase c;
  c.mu = 0.05;
  c.e = 0.5;
  return c;
}

TEST(CorNote, RestitutionWorkOfTheWrongSignIsNamedAndTheDirectWorkCorStands) {
  const auto c = sliding_case();
  const CollisionRecord rec = testing::two_body_record(c);
  // f_s = 8 (far above the contact's real 0.05): C > 0 as the bodies meet, and C < 0 at every restitution sample,
  // so each restitution stage of Eq. 30, (v_m^2 - v_m-1^2) / 2 C_m with v_cz rising, is negative.
  const double fs = 8.0;
  bool first = true, restitution = false;
  for (const Sample& s : rec.samples) {
    if (s.contacts.empty()) continue;
    if (first) {
      EXPECT_GT(sliding_c(c, s, fs), 0.0);
    }
    first = false;
    const PairContact& p = s.contacts.front();
    const Vec3 r1 = p.point - s.body[0].position, r2 = p.point - s.body[1].position;
    const double vz = (s.body[0].velocity + s.body[0].angular_velocity.cross(r1) - s.body[1].velocity -
                       s.body[1].angular_velocity.cross(r2)).dot(p.normal);
    restitution = restitution || vz > 0.0;
    if (restitution) {
      EXPECT_LT(sliding_c(c, s, fs), 0.0) << s.time;
    }
  }
  ASSERT_TRUE(restitution);

  AnalysisOptions options;
  options.friction_coefficient = fs;
  const CollisionResult r = analyze_collision(rec, options);
  EXPECT_TRUE(std::isnan(r.cor.energetic));
  EXPECT_LT(r.work.paper_compression, 0.0);
  EXPECT_LT(r.work.paper_restitution, 0.0);
  const CorNote* note = r.cor.note("energetic");
  ASSERT_NE(note, nullptr);
  EXPECT_EQ(note->code, "restitution_work_negative");
  EXPECT_NE(note->text.find("C_m <= 0 in"), std::string::npos) << note->text;
  // The direct work integral does not assume sliding at f_s: Stronge's e, with no note.
  EXPECT_NEAR(r.cor.energetic_direct_work, c.e, 1e-3);
  EXPECT_EQ(r.cor.note("energetic_direct_work"), nullptr);
  EXPECT_TRUE(std::isfinite(r.cor.kinematic));
  EXPECT_TRUE(std::isfinite(r.cor.kinetic));

  const auto j = to_json(r);
  EXPECT_EQ(j["cor"]["energetic"], nullptr);
  EXPECT_EQ(j["cor"]["energetic_note"], "restitution_work_negative");
  EXPECT_EQ(j["cor"]["energetic_note_text"], note->text);
  bool listed = false;
  for (const auto& n : j["cor"]["notes"]) listed = listed || (n["cor"] == "energetic" && n["code"] == note->code);
  EXPECT_TRUE(listed);
  EXPECT_NE(format_table(r).find("no value (restitution_work_negative)"), std::string::npos);
}

TEST(CorNote, EveryFigureWithoutAValueHasANoteAndNoOtherHas) {
  // The paper's f_s, f_s = 8 (restitution work negative) and the real contact's 0.372 with f_s = 8 (C < 0 through most
  // of compression: compression work positive).
  for (const auto& [mu, fs] : {std::pair{0.05, 0.372}, std::pair{0.05, 8.0}, std::pair{0.372, 8.0}}) {
    auto c = sliding_case();
    c.mu = mu;
    AnalysisOptions options;
    options.friction_coefficient = fs;
    const CollisionResult r = analyze_collision(testing::two_body_record(c), options);
    const std::pair<const char*, double> figures[] = {
        {"energetic", r.cor.energetic}, {"energetic_direct_work", r.cor.energetic_direct_work},
        {"energetic_recorded_ratio", r.cor.energetic_recorded_ratio}, {"energetic_pair_sum", r.cor.energetic_pair_sum},
        {"kinetic", r.cor.kinetic}, {"kinematic", r.cor.kinematic}, {"kinematic_centroid", r.cor.kinematic_centroid},
        {"energetic_b_effect", r.cor.energetic_b_effect}};
    for (const auto& [name, value] : figures) EXPECT_EQ(std::isnan(value), r.cor.note(name) != nullptr) << name << " mu " << mu;
    if (mu == 0.372) {
      ASSERT_NE(r.cor.note("energetic"), nullptr);
      EXPECT_EQ(r.cor.note("energetic")->code, "compression_work_nonnegative");
      EXPECT_GE(r.work.paper_compression, 0.0);
    }
    if (fs < 1) {
      EXPECT_TRUE(r.cor.notes.empty());
    }
  }
}

}  // namespace
}  // namespace cordem::analysis
