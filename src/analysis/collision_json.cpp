// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// JSON and text output of collision results; the key names are the ones docs/analysis.md lists.
#include "analysis/collision_json.hpp"

#include <fmt/format.h>

#include <cmath>

namespace cordem::analysis {

namespace {

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json body_energy(const StageBodyEnergy& e) {
  return {{"delta_translational_J", num(e.delta_translational)},
          {"delta_rotational_J", num(e.delta_rotational)},
          {"work_normal_force_J", num(e.work_normal_force)},
          {"work_tangential_force_J", num(e.work_tangential_force)},
          {"work_torque_J", num(e.work_torque)}};
}

}  // namespace

nlohmann::json to_json(const CollisionResult& r) {
  nlohmann::json j;
  j["bodies"] = {r.body_ids[0], r.body_ids[1]};
  j["samples"] = {{"first", r.first_sample}, {"last", r.last_sample}};
  j["cor"] = {{"energetic", num(r.cor.energetic)},
              {"energetic_direct_work", num(r.cor.energetic_direct_work)},
              {"energetic_recorded_ratio", num(r.cor.energetic_recorded_ratio)},
              {"energetic_pair_sum", num(r.cor.energetic_pair_sum)},
              {"energetic_b_effect", num(r.cor.energetic_b_effect)},
              {"kinetic", num(r.cor.kinetic)},
              {"kinematic", num(r.cor.kinematic)},
              {"kinematic_centroid", num(r.cor.kinematic_centroid)}};
  // The paper's figure gets its reason beside it; every figure without a value is listed with its reason.
  const CorNote* energetic_note = r.cor.note("energetic");
  j["cor"]["energetic_note"] = energetic_note ? nlohmann::json(energetic_note->code) : nlohmann::json(nullptr);
  j["cor"]["energetic_note_text"] = energetic_note ? nlohmann::json(energetic_note->text) : nlohmann::json(nullptr);
  j["cor"]["notes"] = nlohmann::json::array();
  for (const CorNote& n : r.cor.notes) j["cor"]["notes"].push_back({{"cor", n.cor}, {"code", n.code}, {"text", n.text}});
  j["work"] = {{"paper_compression_J", num(r.work.paper_compression)},
               {"paper_restitution_J", num(r.work.paper_restitution)},
               {"direct_compression_J", num(r.work.direct_compression)},
               {"direct_restitution_J", num(r.work.direct_restitution)},
               {"recorded_ratio_compression_J", num(r.work.recorded_compression)},
               {"recorded_ratio_restitution_J", num(r.work.recorded_restitution)},
               {"pair_sum_compression_J", num(r.work.pair_sum_compression)},
               {"pair_sum_restitution_J", num(r.work.pair_sum_restitution)},
               {"recorded_ratio_fallback_stages", r.work.recorded_ratio_fallback_stages}};
  const ContactFigures& c = r.contact;
  j["contact"] = {{"start_s", num(c.start_time)},
                  {"end_s", num(c.end_time)},
                  {"duration_s", num(c.duration)},
                  {"compression_s", num(c.compression_duration)},
                  {"peak_normal_force_N", num(c.peak_normal_force)},
                  {"peak_tangential_force_N", num(c.peak_tangential_force)},
                  {"normal_impulse_Ns", num(c.normal_impulse)},
                  {"compression_impulse_Ns", num(c.compression_impulse)},
                  {"approach_velocity_m_s", num(c.approach_velocity)},
                  {"separation_velocity_m_s", num(c.separation_velocity)},
                  {"initial_sliding_speed_m_s", num(c.initial_sliding_speed)},
                  {"windows", c.windows},
                  {"vcz_crossings", c.vcz_crossings},
                  {"samples_in_contact", c.samples_in_contact},
                  {"max_pairs", c.max_pairs}};
  j["friction"] = {{"coefficient", num(r.friction_coefficient)},
                   {"estimated", r.friction_estimated},
                   {"sticking_tolerance_m_s", num(r.sticking_tolerance)}};
  nlohmann::json stages = nlohmann::json::array();
  for (const Stage& s : r.stages) {
    stages.push_back({{"phase", to_string(s.phase)},
                      {"slip", to_string(s.slip)},
                      {"start_s", num(s.start_time)},
                      {"end_s", num(s.end_time)},
                      {"work_normal_J", num(s.work_normal)},
                      {"work_tangential_J", num(s.work_tangential)},
                      {"body1", body_energy(s.body[0])},
                      {"body2", body_energy(s.body[1])}});
  }
  j["stages"] = stages;
  j["notes"] = r.notes;
  return j;
}

std::string format_table(const CollisionResult& r) {
  std::string out;
  auto line = [&](const std::string& name, double v, const char* unit) {
    out += fmt::format("  {:<34} {:>14.6g} {}\n", name, v, unit);
  };
  out += fmt::format("collision of bodies {} and {} (samples {}..{})\n", r.body_ids[0], r.body_ids[1], r.first_sample,
                     r.last_sample);
  // A figure without a value shows its reason's code where the number would be (the words are in the notes).
  auto cor_line = [&](const std::string& name, double v, const char* field) {
    const CorNote* note = r.cor.note(field);
    if (std::isfinite(v) || !note) return line(name, v, "");
    out += fmt::format("  {:<34} {:>14} ({})\n", name, "no value", note->code);
  };
  out += " coefficients of restitution\n";
  cor_line("energetic (Eq. 31, sliding ratio)", r.cor.energetic, "energetic");
  cor_line("energetic, direct work integral", r.cor.energetic_direct_work, "energetic_direct_work");
  cor_line("energetic, recorded force ratio", r.cor.energetic_recorded_ratio, "energetic_recorded_ratio");
  cor_line("energetic, per-pair normal work", r.cor.energetic_pair_sum, "energetic_pair_sum");
  cor_line("kinetic (p_f - p_c)/p_c", r.cor.kinetic, "kinetic");
  cor_line("kinematic at contact point", r.cor.kinematic, "kinematic");
  cor_line("kinematic of centroids", r.cor.kinematic_centroid, "kinematic_centroid");
  cor_line("effect of B on energetic", r.cor.energetic_b_effect, "energetic_b_effect");
  out += " normal work (compression / restitution)\n";
  out += fmt::format("  {:<34} {:>14.6g} {:>14.6g} J\n", "Eq. 30", r.work.paper_compression, r.work.paper_restitution);
  out += fmt::format("  {:<34} {:>14.6g} {:>14.6g} J\n", "direct", r.work.direct_compression, r.work.direct_restitution);
  out += fmt::format("  {:<34} {:>14.6g} {:>14.6g} J\n", "recorded ratio", r.work.recorded_compression,
                     r.work.recorded_restitution);
  out += fmt::format("  {:<34} {:>14.6g} {:>14.6g} J\n", "sum over sphere pairs", r.work.pair_sum_compression,
                     r.work.pair_sum_restitution);
  out += " contact\n";
  line("duration", r.contact.duration, "s");
  line("compression", r.contact.compression_duration, "s");
  line("peak normal force", r.contact.peak_normal_force, "N");
  line("peak tangential force", r.contact.peak_tangential_force, "N");
  line("normal impulse", r.contact.normal_impulse, "N s");
  line("approach v_cz", r.contact.approach_velocity, "m/s");
  line("separation v_cz", r.contact.separation_velocity, "m/s");
  out += fmt::format("  {:<34} {:>14}\n", "windows / v_cz crossings / pairs",
                     fmt::format("{} / {} / {}", r.contact.windows, r.contact.vcz_crossings, r.contact.max_pairs));
  line(r.friction_estimated ? "friction coefficient (estimated)" : "friction coefficient", r.friction_coefficient, "");
  out += " stages (per body: dKE_trans dKE_rot W_normal W_tangential W_torque, J)\n";
  int k = 0;
  for (const Stage& s : r.stages) {
    out += fmt::format("  {:>2} {:<11} {:<21} {:.6g}..{:.6g} s  W_n {:.4g} J  W_t {:.4g} J\n", ++k, to_string(s.phase),
                       to_string(s.slip), s.start_time, s.end_time, s.work_normal, s.work_tangential);
    for (int i = 0; i < 2; ++i) {
      const auto& e = s.body[static_cast<std::size_t>(i)];
      out += fmt::format("       body {}: {:.4g} {:.4g} {:.4g} {:.4g} {:.4g}\n", r.body_ids[static_cast<std::size_t>(i)],
                         e.delta_translational, e.delta_rotational, e.work_normal_force, e.work_tangential_force,
                         e.work_torque);
    }
  }
  for (const auto& note : r.notes) out += "  note: " + note + "\n";
  return out;
}

}  // namespace cordem::analysis
