// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Stronge's energetic COR by the paper's discretisation (Eq. 28-31) and by direct work, plus the other CORs and stages.
#include "analysis/collision_analysis.hpp"

#include "analysis/impulse_velocity.hpp"
#include "core/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

namespace cordem::analysis {

const char* to_string(Phase phase) { return phase == Phase::compression ? "compression" : "restitution"; }

const char* to_string(SlipState slip) {
  switch (slip) {
    case SlipState::sticking: return "sticking";
    case SlipState::positive_deceleration: return "positive_deceleration";
    case SlipState::positive_acceleration: return "positive_acceleration";
    case SlipState::reverse_acceleration: return "reverse_acceleration";
    case SlipState::reverse_deceleration: return "reverse_deceleration";
  }
  return "unknown";
}

const CorNote* CorFigures::note(std::string_view cor) const {
  for (const CorNote& n : notes)
    if (n.cor == cor) return &n;
  return nullptr;
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The sphere-pair contacts of one sample reduced to one contact (METHOD.md §2), with the kinematics there.
struct Frame {
  bool in_contact = false;
  Vec3 z = Vec3::UnitZ();            // reduced normal, into body 1
  std::array<Vec3, 2> lever;         // r = C - G, r' = C - G'
  double fz = 0.0;                   // sum of pair normal forces projected on z
  Vec3 ft = Vec3::Zero();            // tangential part (contact plane) of the summed pair forces
  std::array<Vec3, 2> normal_force;  // sum of pair normal force vectors on each body
  std::array<Vec3, 2> tangential_force;
  std::array<Vec3, 2> torque;        // contact torque about each centre of mass
  double pair_normal_power = 0.0;    // sum_k F_n,k (v_1(C_k) - v_2(C_k)).n_k
  double overlap = kNaN;             // largest pair overlap
  int pairs = 0;
  Vec3 vc = Vec3::Zero();            // relative contact-point velocity v - v'
  double vcz = 0.0;
  Vec3 vs = Vec3::Zero();            // sliding velocity (tangential part of vc)
  Mat3 m = Mat3::Identity();
  Vec3 b = Vec3::Zero();
};

Vec3 any_perpendicular(const Vec3& z) {
  const Vec3 trial = std::abs(z.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return (trial - trial.dot(z) * z).normalized();
}

/// Fills the frame of sample s from its pairs: the reduced contact plus exact per-body force and torque sums.
void reduce_pairs(const Sample& s, Frame& f) {
  const auto& pairs = s.contacts;
  const ReducedContact rc = reduce_contacts(pairs);
  f.in_contact = true;
  f.pairs = static_cast<int>(pairs.size());
  f.z = rc.normal;
  f.fz = rc.normal_force;
  f.ft = rc.tangential_force;
  f.overlap = rc.overlap;
  const std::array<const BodyState*, 2> b{&s.body[0], &s.body[1]};
  f.lever = {rc.point - b[0]->position, rc.point - b[1]->position};
  f.normal_force = {Vec3::Zero(), Vec3::Zero()};
  f.tangential_force = {Vec3::Zero(), Vec3::Zero()};
  f.torque = {Vec3::Zero(), Vec3::Zero()};
  f.pair_normal_power = 0.0;
  for (const PairContact& p : pairs) {
    const Vec3 fn = p.normal_force * p.normal;
    const Vec3 force = fn + p.tangential_force;
    f.normal_force[0] += fn;
    f.tangential_force[0] += p.tangential_force;
    f.torque[0] += (p.point - b[0]->position).cross(force);
    f.torque[1] += (p.point - b[1]->position).cross(-force);
    const Vec3 v1 = b[0]->velocity + b[0]->angular_velocity.cross(p.point - b[0]->position);
    const Vec3 v2 = b[1]->velocity + b[1]->angular_velocity.cross(p.point - b[1]->position);
    f.pair_normal_power += p.normal_force * (v1 - v2).dot(p.normal);
  }
  f.normal_force[1] = -f.normal_force[0];
  f.tangential_force[1] = -f.tangential_force[0];
}

/// Contact-point kinematics and m, B at the frame's geometry.
void kinematics(const CollisionRecord& record, const Sample& s, Frame& f) {
  std::array<RigidBodyAtContact, 2> rb;
  for (int i = 0; i < 2; ++i) {
    const auto u = static_cast<std::size_t>(i);
    rb[u].mass = record.body[u].mass;
    rb[u].inertia = space_inertia(record, s, i);
    rb[u].lever = f.lever[u];
    rb[u].angular_velocity = s.body[u].angular_velocity;
  }
  const Vec3 v1 = s.body[0].velocity + s.body[0].angular_velocity.cross(f.lever[0]);
  const Vec3 v2 = s.body[1].velocity + s.body[1].angular_velocity.cross(f.lever[1]);
  f.vc = v1 - v2;
  f.vcz = f.vc.dot(f.z);
  f.vs = f.vc - f.vcz * f.z;
  f.m = impulse_velocity_matrix(rb[0], rb[1]);
  f.b = velocity_term(rb[0], rb[1]);
}

/// Trapezoid of a linear integrand over [t0, t1], split at ts: {part on [t0, ts], part on [ts, t1]}.
std::pair<double, double> split_trapezoid(double t0, double f0, double t1, double f1, double ts) {
  const double fs = f0 + (f1 - f0) * (ts - t0) / (t1 - t0);
  return {0.5 * (f0 + fs) * (ts - t0), 0.5 * (fs + f1) * (t1 - ts)};
}

double trapezoid(double t0, double f0, double t1, double f1) { return 0.5 * (f0 + f1) * (t1 - t0); }

double cor_from_work(double compression, double restitution) {
  if (!(compression < 0.0) || restitution < 0.0) return kNaN;
  return std::sqrt(-restitution / compression);
}

// Why cor_from_work(compression, restitution) is NaN, in the order it tests; nothing when it has a value.
std::optional<CorNote> work_note(const char* cor, const char* form, double compression, double restitution) {
  if (!std::isfinite(compression) || !std::isfinite(restitution))
    return CorNote{cor, "work_not_finite",
                   fmt::format("{}: the work is not finite (compression {:.4g} J, restitution {:.4g} J)", form,
                               compression, restitution)};
  if (!(compression < 0.0))
    return CorNote{cor, "compression_work_nonnegative",
                   fmt::format("{}: the compression work is {:.4g} J, not negative, so -W_r/W_c has no meaning", form,
                               compression)};
  if (restitution < 0.0)
    return CorNote{cor, "restitution_work_negative",
                   fmt::format("{}: the restitution work is {:.4g} J, negative (compression {:.4g} J), so the square "
                               "root of -W_r/W_c is not real", form, restitution, compression)};
  return std::nullopt;
}

/// Eq. 30 for one stage: W_m = (v_m^2 - (v_{m-1} + B dt)^2) / (2 C_m); with the split at v_cz = 0 used for the
/// crossing stage (the two parts add up to W_m).
struct StageWork {
  double total = 0.0;
  double before_zero = 0.0;  // part while v_cz < 0
};
StageWork eq30(double v_prev, double v_now, double bz, double dt, double c) {
  const double u = v_prev + bz * dt;
  StageWork w;
  w.total = (v_now * v_now - u * u) / (2.0 * c);
  w.before_zero = u < 0.0 ? -(u * u) / (2.0 * c) : 0.0;
  return w;
}

}  // namespace

ReducedContact reduce_contacts(const std::vector<PairContact>& pairs) {
  ReducedContact rc;
  if (pairs.empty()) return rc;
  std::vector<double> w(pairs.size());
  double total = 0.0;
  for (std::size_t k = 0; k < pairs.size(); ++k) total += (w[k] = std::max(pairs[k].normal_force, 0.0));
  if (!(total > 0.0)) {
    // At the damped end of a contact every pair may pull: weigh by overlap instead.
    total = 0.0;
    for (std::size_t k = 0; k < pairs.size(); ++k)
      total += (w[k] = std::isfinite(pairs[k].overlap) ? std::max(pairs[k].overlap, 0.0) : 0.0);
  }
  if (!(total > 0.0)) {
    std::fill(w.begin(), w.end(), 1.0);
    total = static_cast<double>(w.size());
  }
  Vec3 n_sum = Vec3::Zero();
  Vec3 c_sum = Vec3::Zero();
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    n_sum += w[k] * pairs[k].normal;
    c_sum += w[k] * pairs[k].point;
  }
  if (n_sum.norm() < 1e-12 * total) {
    // Opposed normals cancel: take the heaviest pair's normal.
    const auto heaviest = static_cast<std::size_t>(std::max_element(w.begin(), w.end()) - w.begin());
    n_sum = pairs[heaviest].normal;
  }
  rc.normal = n_sum.normalized();
  rc.point = c_sum / total;
  Vec3 total_force = Vec3::Zero();
  for (const PairContact& p : pairs) {
    total_force += p.normal_force * p.normal + p.tangential_force;
    rc.normal_force += p.normal_force * p.normal.dot(rc.normal);
    if (std::isfinite(p.overlap)) rc.overlap = std::isfinite(rc.overlap) ? std::max(rc.overlap, p.overlap) : p.overlap;
  }
  rc.tangential_force = total_force - total_force.dot(rc.normal) * rc.normal;
  return rc;
}

std::vector<Episode> find_episodes(const CollisionRecord& record, const AnalysisOptions& options) {
  struct Window {
    std::size_t first, last;
  };
  std::vector<Window> windows;
  const auto& s = record.samples;
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (s[k].contacts.empty()) continue;
    if (!windows.empty() && windows.back().last + 1 == k)
      windows.back().last = k;
    else
      windows.push_back({k, k});
  }
  std::vector<Episode> episodes;
  std::size_t prev_last_contact = 0;
  for (const Window& w : windows) {
    if (!episodes.empty() && s[w.first].time - s[prev_last_contact].time <= options.episode_gap) {
      episodes.back().last = std::min(w.last + 1, s.size() - 1);
      ++episodes.back().windows;
    } else {
      episodes.push_back({w.first > 0 ? w.first - 1 : 0, std::min(w.last + 1, s.size() - 1), 1});
    }
    prev_last_contact = w.last;
  }
  return episodes;
}

namespace {
// Adds stage src (adjacent in time) to dst: dst spans both and carries both stages' works.
void absorb_stage(Stage& dst, const Stage& src) {
  dst.first_sample = std::min(dst.first_sample, src.first_sample);
  dst.last_sample = std::max(dst.last_sample, src.last_sample);
  dst.start_time = std::min(dst.start_time, src.start_time);
  dst.end_time = std::max(dst.end_time, src.end_time);
  dst.work_normal += src.work_normal;
  dst.work_tangential += src.work_tangential;
  for (std::size_t i = 0; i < 2; ++i) {
    dst.body[i].work_normal_force += src.body[i].work_normal_force;
    dst.body[i].work_tangential_force += src.body[i].work_tangential_force;
    dst.body[i].work_torque += src.body[i].work_torque;
  }
}
}  // namespace

CollisionResult analyze_episode(const CollisionRecord& record, const Episode& episode, const AnalysisOptions& options) {
  validate(record);
  const auto& samples = record.samples;
  const std::size_t i0 = episode.first;
  const std::size_t i1 = episode.last;
  CollisionResult res;
  res.body_ids = {record.body[0].id, record.body[1].id};
  res.first_sample = i0;
  res.last_sample = i1;
  res.contact.windows = episode.windows;

  // Reduce the pairs at every contact sample.
  const std::size_t n = i1 - i0 + 1;
  std::vector<Frame> fr(n);
  std::vector<std::size_t> contact_idx;
  for (std::size_t k = 0; k < n; ++k) {
    const Sample& s = samples[i0 + k];
    if (s.contacts.empty()) continue;
    reduce_pairs(s, fr[k]);
    contact_idx.push_back(k);
    res.contact.max_pairs = std::max(res.contact.max_pairs, fr[k].pairs);
  }
  res.contact.samples_in_contact = static_cast<int>(contact_idx.size());
  if (contact_idx.empty())
    throw InputError(record.contact_source, 0, "",
                     fmt::format("no contact between bodies {} and {}", record.body[0].id, record.body[1].id));
  const long first_contact_line = samples[i0 + contact_idx.front()].contacts.front().line;
  if (contact_idx.size() < 3)
    throw InputError(record.contact_source, first_contact_line, "t",
                     fmt::format("only {} sample(s) in contact between bodies {} and {} at t = {}; at least 3 are needed",
                                 contact_idx.size(), record.body[0].id, record.body[1].id,
                                 samples[i0 + contact_idx.front()].time));
  // Samples without contact keep the nearest contact geometry, carried with each body (METHOD.md §2: the contact
  // point is a material point of each body while no force acts).
  for (std::size_t k = 0; k < n; ++k) {
    if (fr[k].in_contact) continue;
    std::size_t j = contact_idx.front();
    for (std::size_t c : contact_idx)
      if (c < k) j = c;
    const Sample& sj = samples[i0 + j];
    const Sample& sk = samples[i0 + k];
    fr[k].z = fr[j].z;
    for (std::size_t i = 0; i < 2; ++i) {
      const Mat3 rot = sk.body[i].orientation.normalized().toRotationMatrix() *
                       sj.body[i].orientation.normalized().toRotationMatrix().transpose();
      fr[k].lever[i] = rot * fr[j].lever[i];
    }
    fr[k].normal_force = {Vec3::Zero(), Vec3::Zero()};
    fr[k].tangential_force = {Vec3::Zero(), Vec3::Zero()};
    fr[k].torque = {Vec3::Zero(), Vec3::Zero()};
  }
  for (std::size_t k = 0; k < n; ++k) kinematics(record, samples[i0 + k], fr[k]);
  if (fr[0].in_contact)
    res.notes.push_back("the record starts in contact: the approach velocity is taken at the first sample");
  if (fr[n - 1].in_contact)
    res.notes.push_back("the record ends in contact: the separation velocity is taken at the last sample");

  auto t = [&](std::size_t k) { return samples[i0 + k].time; };
  const double v0 = fr[0].vcz;
  if (!(v0 < 0.0))
    throw InputError(record.body_source, samples[i0].line, "t",
                     fmt::format("bodies {} and {} are not approaching at the start of contact (v_cz = {} m/s at t = {})",
                                 record.body[0].id, record.body[1].id, v0, t(0)));

  // Compression ends at the first crossing of v_cz from negative to positive (METHOD.md §2).
  std::size_t c = 0;
  for (std::size_t k = 1; k < n && c == 0; ++k)
    if (fr[k - 1].vcz < 0.0 && fr[k].vcz >= 0.0) c = k;
  if (c == 0)
    throw InputError(record.body_source, samples[i1].line, "t",
                     fmt::format("v_cz stays negative until t = {}: the record ends before bodies {} and {} separate",
                                 t(n - 1), record.body[0].id, record.body[1].id));
  const double t_zero = t(c - 1) + (t(c) - t(c - 1)) * (-fr[c - 1].vcz) / (fr[c].vcz - fr[c - 1].vcz);
  for (std::size_t k = 1; k < n; ++k)
    if ((fr[k - 1].vcz < 0.0) != (fr[k].vcz < 0.0)) ++res.contact.vcz_crossings;
  if (res.contact.vcz_crossings > 1)
    res.notes.push_back(fmt::format("v_cz changes sign {} times; compression ends at the first crossing",
                                    res.contact.vcz_crossings));
  if (episode.windows > 1)
    res.notes.push_back(fmt::format("{} contact windows form this episode (double impact)", episode.windows));

  // Peaks, impulse, friction coefficient.
  double peak = 0.0;
  for (const Frame& f : fr) {
    peak = std::max(peak, f.fz);
    res.contact.peak_tangential_force = std::max(res.contact.peak_tangential_force, f.ft.norm());
  }
  res.contact.peak_normal_force = peak;
  if (options.friction_coefficient) {
    res.friction_coefficient = *options.friction_coefficient;
  } else {
    double ratio = 0.0;
    for (const Frame& f : fr)
      if (f.fz > 0.1 * peak) ratio = std::max(ratio, f.ft.norm() / f.fz);
    res.friction_coefficient = ratio;
    res.friction_estimated = true;
    res.notes.push_back(fmt::format("friction coefficient not given: estimated from the record as {:.4g}", ratio));
  }
  const double fs = res.friction_coefficient;
  res.sticking_tolerance = std::max(options.sticking_relative * std::abs(v0), options.sticking_absolute);
  const double tol = res.sticking_tolerance;

  // Initial sliding direction: at the start, or the first time the contact slides (METHOD.md §3).
  // (Plain flags rather than std::optional<Vec3>: GCC 12 misreports those as uninitialised.)
  bool has_slide = false;
  Vec3 slide_dir = Vec3::Zero();
  for (std::size_t k = 0; k < n && !has_slide; ++k)
    if (fr[k].vs.norm() >= tol) {
      slide_dir = fr[k].vs.normalized();
      has_slide = true;
    }
  res.contact.initial_sliding_speed = fr[0].vs.norm();
  // Reference x axis of the local frame (Eq. 21-27); the results do not depend on it.
  const Vec3 x_ref = options.x_axis ? options.x_axis->normalized() : (has_slide ? slide_dir : any_perpendicular(fr[0].z));
  auto local_x = [&](const Vec3& z) {
    const Vec3 x = x_ref - x_ref.dot(z) * z;
    return x.norm() > 1e-6 ? Vec3(x.normalized()) : any_perpendicular(z);
  };

  // Stage works, Eq. 28-31, in three forms, and the direct integrals.
  bool has_last = false;
  Vec3 last_dir = Vec3::Zero();
  double w_paper[2] = {0, 0}, w_nob[2] = {0, 0}, w_rec[2] = {0, 0}, w_dir[2] = {0, 0}, w_pair[2] = {0, 0};
  double impulse[2] = {0, 0};
  Vec3 impulse_vec = Vec3::Zero();
  int fallback = 0;
  // What makes Eq. 30 give a restitution work of the wrong sign, for the note: stages whose sliding-ratio C_m
  // is not positive (Eq. 27 with a large f_s and an eccentric contact), and stages in which v_cz falls while
  // the contact acts (a damped force that pulls before separation), each counted per phase.
  int stages_in_phase[2] = {0, 0}, c_nonpositive[2] = {0, 0}, vcz_falling = 0;
  for (std::size_t k = 1; k < n; ++k) {
    const Frame& a = fr[k - 1];
    const Frame& b = fr[k];
    const double dt = t(k) - t(k - 1);  // each stage's own duration (samples need not fall on the step grid)
    // Sliding direction at tau_m; held through sticking samples, none before the contact first slides.
    if (b.vs.norm() >= tol) {
      last_dir = b.vs.normalized();
      has_last = true;
    }
    const Vec3 x = local_x(b.z);
    const Vec3 y = b.z.cross(x);
    Mat3 q;
    q.col(0) = x;
    q.col(1) = y;
    q.col(2) = b.z;
    const Mat3 ml = q.transpose() * b.m * q;
    double c_slide = ml(2, 2);
    if (has_last) {
      const Vec3 d = (last_dir - last_dir.dot(b.z) * b.z).normalized();
      const double theta = std::atan2(d.dot(y), d.dot(x));
      c_slide = ml(2, 2) - fs * std::cos(theta) * ml(2, 0) - fs * std::sin(theta) * ml(2, 1);  // Eq. 27
    }
    double c_rec = c_slide;
    if (b.fz > options.recorded_ratio_min_force * peak) {
      c_rec = b.z.dot(b.m * (b.z + b.ft / b.fz));  // dp_t = (F_t/F_z) dp_z
    } else if (a.in_contact || b.in_contact) {
      ++fallback;
    }
    const double bz = options.include_velocity_term ? b.b.dot(b.z) : 0.0;
    const bool no_force = !a.in_contact && !b.in_contact;
    const int phase = k < c ? 0 : 1;
    if (!no_force) {
      ++stages_in_phase[phase];
      if (!(c_slide > 0.0)) ++c_nonpositive[phase];
      if (k > c && b.vcz < a.vcz) ++vcz_falling;
    }
    auto add = [&](double* acc, const StageWork& w) {
      if (no_force) return;
      if (k == c) {
        acc[0] += w.before_zero;
        acc[1] += w.total - w.before_zero;
      } else {
        acc[phase] += w.total;
      }
    };
    add(w_paper, eq30(a.vcz, b.vcz, bz, dt, c_slide));
    add(w_nob, eq30(a.vcz, b.vcz, 0.0, dt, c_slide));
    add(w_rec, eq30(a.vcz, b.vcz, bz, dt, c_rec));
    auto add_trap = [&](double* acc, double f0, double f1) {
      if (k == c) {
        const auto [p0, p1] = split_trapezoid(t(k - 1), f0, t(k), f1, t_zero);
        acc[0] += p0;
        acc[1] += p1;
      } else {
        acc[phase] += trapezoid(t(k - 1), f0, t(k), f1);
      }
    };
    add_trap(w_dir, a.fz * a.vcz, b.fz * b.vcz);
    add_trap(w_pair, a.pair_normal_power, b.pair_normal_power);
    add_trap(impulse, a.fz, b.fz);
    impulse_vec += 0.5 * dt * (a.fz * a.z + b.fz * b.z);
  }
  res.work.paper_compression = w_paper[0];
  res.work.paper_restitution = w_paper[1];
  res.work.recorded_compression = w_rec[0];
  res.work.recorded_restitution = w_rec[1];
  res.work.direct_compression = w_dir[0];
  res.work.direct_restitution = w_dir[1];
  res.work.pair_sum_compression = w_pair[0];
  res.work.pair_sum_restitution = w_pair[1];
  res.work.recorded_ratio_fallback_stages = fallback;
  if (fallback > 0)
    res.notes.push_back(fmt::format(
        "recorded tangential/normal ratio undefined (F_z below {:g} of the peak) in {} stage(s): sliding ratio used there",
        options.recorded_ratio_min_force, fallback));

  res.cor.energetic = cor_from_work(w_paper[0], w_paper[1]);
  res.cor.energetic_direct_work = cor_from_work(w_dir[0], w_dir[1]);
  res.cor.energetic_recorded_ratio = cor_from_work(w_rec[0], w_rec[1]);
  res.cor.energetic_pair_sum = cor_from_work(w_pair[0], w_pair[1]);
  const double energetic_without_b = cor_from_work(w_nob[0], w_nob[1]);
  res.cor.energetic_b_effect = std::abs(res.cor.energetic - energetic_without_b);
  // Every figure that has no value says why (issue 14: no silent empty values); the others stand regardless.
  if (auto note = work_note("energetic", "Eq. 30 with the sliding ratio", w_paper[0], w_paper[1])) {
    for (int p = 0; p < 2; ++p) {
      const char* phase_name = p == 0 ? "compression" : "restitution";
      if (c_nonpositive[p] > 0)
        note->text += fmt::format("; C_m <= 0 in {} of {} {} stages", c_nonpositive[p], stages_in_phase[p], phase_name);
    }
    if (vcz_falling > 0)
      note->text += fmt::format("; v_cz falls in {} of {} restitution stages (the contact force pulls before "
                                "separation)", vcz_falling, stages_in_phase[1]);
    note->text += std::isfinite(res.cor.energetic_direct_work)
                      ? fmt::format("; the direct work integral gives {:.4f}", res.cor.energetic_direct_work)
                      : std::string("; the direct work integral has no value either");
    res.cor.notes.push_back(std::move(*note));
  }
  if (auto note = work_note("energetic_direct_work", "direct work integral", w_dir[0], w_dir[1]))
    res.cor.notes.push_back(std::move(*note));
  if (auto note = work_note("energetic_recorded_ratio", "Eq. 30 with the recorded force ratio", w_rec[0], w_rec[1]))
    res.cor.notes.push_back(std::move(*note));
  if (auto note = work_note("energetic_pair_sum", "sum of the pair normal works", w_pair[0], w_pair[1]))
    res.cor.notes.push_back(std::move(*note));
  if (std::isnan(res.cor.energetic_b_effect)) {
    const auto without_b = work_note("energetic_b_effect", "Eq. 30 with B = 0", w_nob[0], w_nob[1]);
    res.cor.notes.push_back(std::isfinite(res.cor.energetic) && without_b
                                ? *without_b
                                : CorNote{"energetic_b_effect", "energetic_not_formed",
                                          "the paper's energetic COR has no value, so neither has the effect of B on it"});
  }
  res.contact.compression_impulse = impulse[0];
  res.contact.normal_impulse = impulse[0] + impulse[1];
  res.cor.kinetic = impulse[0] > 0.0 ? impulse[1] / impulse[0] : kNaN;
  if (!(impulse[0] > 0.0))
    res.cor.notes.push_back({"kinetic", "compression_impulse_nonpositive",
                             fmt::format("the compression normal impulse p_c is {:.4g} N s, not positive", impulse[0])});
  res.contact.approach_velocity = v0;
  res.contact.separation_velocity = fr[n - 1].vcz;
  res.cor.kinematic = -fr[n - 1].vcz / v0;
  // Centroid COR along the direction of the normal impulse (the lab definition uses the contact-force direction).
  const Vec3 nd = impulse_vec.norm() > 0.0 ? Vec3(impulse_vec.normalized()) : fr[contact_idx.front()].z;
  const double vn0 = (samples[i0].body[0].velocity - samples[i0].body[1].velocity).dot(nd);
  const double vn1 = (samples[i1].body[0].velocity - samples[i1].body[1].velocity).dot(nd);
  res.cor.kinematic_centroid = vn0 != 0.0 ? -vn1 / vn0 : kNaN;
  if (vn0 == 0.0)
    res.cor.notes.push_back({"kinematic_centroid", "no_centroid_approach",
                             "the centroids do not approach along the normal impulse before contact"});
  for (const CorNote& note : res.cor.notes)
    res.notes.push_back(fmt::format("{} has no value ({}): {}", note.cor, note.code, note.text));

  // Contact start and end: where the overlap extrapolates to zero between samples, else half way.
  const std::size_t kf = contact_idx.front();
  const std::size_t kl = contact_idx.back();
  auto edge = [&](std::size_t inside, std::size_t next_inside, std::size_t outside, bool has_outside) {
    if (!has_outside) return t(inside);
    const double d0 = fr[inside].overlap;
    const double d1 = fr[next_inside].overlap;
    if (std::isfinite(d0) && std::isfinite(d1) && d1 != d0 && next_inside != inside) {
      const double te = t(inside) - d0 * (t(next_inside) - t(inside)) / (d1 - d0);
      const double lo = std::min(t(outside), t(inside));
      const double hi = std::max(t(outside), t(inside));
      if (te >= lo && te <= hi) return te;
    }
    return 0.5 * (t(inside) + t(outside));
  };
  res.contact.start_time = edge(kf, std::min(kf + 1, kl), kf > 0 ? kf - 1 : kf, kf > 0);
  res.contact.end_time = edge(kl, kl > kf ? kl - 1 : kl, kl + 1 < n ? kl + 1 : kl, kl + 1 < n);
  res.contact.duration = res.contact.end_time - res.contact.start_time;
  res.contact.compression_duration = t_zero - res.contact.start_time;

  // Stages (METHOD.md §3): phase crossed with slip state, per sample interval, merged while both stay the same.
  bool trend_valid = false, trend_falling = true, trend_positive = true;
  double trend_ref = 0.0;
  for (std::size_t k = 1; k < n; ++k) {
    const Frame& a = fr[k - 1];
    const Frame& b = fr[k];
    const Phase phase = k < c ? Phase::compression
                        : k > c ? Phase::restitution
                                : (0.5 * (a.vcz + b.vcz) < 0.0 ? Phase::compression : Phase::restitution);
    const double sa = a.vs.norm();
    const double sb = b.vs.norm();
    SlipState slip = SlipState::sticking;
    if (std::max(sa, sb) < tol) trend_valid = false;
    if (std::max(sa, sb) >= tol && has_slide) {
      const Vec3 d = sb >= sa ? b.vs : a.vs;
      const Vec3& zz = sb >= sa ? b.z : a.z;
      const Vec3 xs = slide_dir - slide_dir.dot(zz) * zz;
      const bool positive = d.dot(xs) >= 0.0;
      // Trend with hysteresis: it turns only once |v_s| has moved by the sticking tolerance from its extreme
      // since the last turn, so the ripple of a tangential spring is not a new stage but a steady change is.
      if (!trend_valid || positive != trend_positive) {
        trend_falling = sb < sa;
        trend_ref = sb;
        trend_valid = true;
        trend_positive = positive;
      } else if (trend_falling) {
        if (sb > trend_ref + tol) trend_falling = false;
        trend_ref = trend_falling ? std::min(trend_ref, sb) : sb;
      } else {
        if (sb < trend_ref - tol) trend_falling = true;
        trend_ref = trend_falling ? sb : std::max(trend_ref, sb);
      }
      const bool falling = trend_falling;
      slip = positive ? (falling ? SlipState::positive_deceleration : SlipState::positive_acceleration)
                      : (falling ? SlipState::reverse_deceleration : SlipState::reverse_acceleration);
    }
    if (res.stages.empty() || res.stages.back().phase != phase || res.stages.back().slip != slip) {
      Stage st;
      st.phase = phase;
      st.slip = slip;
      st.first_sample = i0 + k - 1;
      st.start_time = t(k - 1);
      res.stages.push_back(st);
    }
    Stage& st = res.stages.back();
    st.last_sample = i0 + k;
    st.end_time = t(k);
    st.work_normal += trapezoid(t(k - 1), a.fz * a.vcz, t(k), b.fz * b.vcz);
    st.work_tangential += trapezoid(t(k - 1), a.ft.dot(a.vs), t(k), b.ft.dot(b.vs));
    const Sample& sa_ = samples[i0 + k - 1];
    const Sample& sb_ = samples[i0 + k];
    for (std::size_t i = 0; i < 2; ++i) {
      StageBodyEnergy& e = st.body[i];
      e.work_normal_force += trapezoid(t(k - 1), a.normal_force[i].dot(sa_.body[i].velocity), t(k),
                                       b.normal_force[i].dot(sb_.body[i].velocity));
      e.work_tangential_force += trapezoid(t(k - 1), a.tangential_force[i].dot(sa_.body[i].velocity), t(k),
                                           b.tangential_force[i].dot(sb_.body[i].velocity));
      e.work_torque += trapezoid(t(k - 1), a.torque[i].dot(sa_.body[i].angular_velocity), t(k),
                                 b.torque[i].dot(sb_.body[i].angular_velocity));
    }
  }
  // Sampling makes a slip stop or reversal pass through |v_s| < tol for an interval or two, and the interval
  // that straddles separation has its own trend: such blips (shorter than min_stage_fraction of the contact)
  // join their neighbour of the same phase, the longer state winning.
  const double min_len = options.min_stage_fraction * res.contact.duration;
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t k = 0; k < res.stages.size() && !merged; ++k) {
      Stage& st = res.stages[k];
      if (st.end_time - st.start_time >= min_len) continue;
      const bool prev_ok = k > 0 && res.stages[k - 1].phase == st.phase;
      const bool next_ok = k + 1 < res.stages.size() && res.stages[k + 1].phase == st.phase;
      if (!prev_ok && !next_ok) continue;
      const std::size_t into = prev_ok ? k - 1 : k + 1;
      absorb_stage(res.stages[into], st);
      res.stages.erase(res.stages.begin() + static_cast<std::ptrdiff_t>(k));
      merged = true;
    }
    // Neighbours that now share phase and slip state become one stage.
    for (std::size_t k = 1; k < res.stages.size() && !merged; ++k) {
      Stage& a = res.stages[k - 1];
      const Stage& b = res.stages[k];
      if (a.phase != b.phase || a.slip != b.slip) continue;
      absorb_stage(a, b);
      res.stages.erase(res.stages.begin() + static_cast<std::ptrdiff_t>(k));
      merged = true;
    }
  }
  for (Stage& st : res.stages)
    for (int i = 0; i < 2; ++i) {
      const Sample& s0 = samples[st.first_sample];
      const Sample& s1 = samples[st.last_sample];
      auto& e = st.body[static_cast<std::size_t>(i)];
      e.delta_translational = translational_energy(record, s1, i) - translational_energy(record, s0, i);
      e.delta_rotational = rotational_energy(record, s1, i) - rotational_energy(record, s0, i);
    }
  return res;
}

namespace {

// The contact episodes of a valid record; a record without any is an input error.
std::vector<Episode> episodes_of(const CollisionRecord& record, const AnalysisOptions& options) {
  validate(record);
  auto episodes = find_episodes(record, options);
  if (episodes.empty())
    throw InputError(record.contact_source, 0, "",
                     fmt::format("no contact between bodies {} and {} in {} samples", record.body[0].id,
                                 record.body[1].id, record.samples.size()));
  return episodes;
}

}  // namespace

std::vector<CollisionResult> analyze_collisions(const CollisionRecord& record, const AnalysisOptions& options) {
  const auto episodes = episodes_of(record, options);
  std::vector<CollisionResult> out;
  out.reserve(episodes.size());
  for (const Episode& e : episodes) out.push_back(analyze_episode(record, e, options));
  return out;
}

CollisionResult analyze_collision(const CollisionRecord& record, const AnalysisOptions& options) {
  return analyze_episode(record, episodes_of(record, options).front(), options);
}

}  // namespace cordem::analysis
