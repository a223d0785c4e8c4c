// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "scene/collision_options.hpp"

#include "contact/options.hpp"
#include "core/error.hpp"
#include "io/csv.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <limits>

namespace cordem::scene {

namespace {

struct OptionRule {
  CollisionOption option;
  // Applies the text or throws std::invalid_argument with the reason.
  std::function<void(CollisionTestConfig&, const std::string&)> set;
  std::function<std::string(const CollisionTestConfig&)> get;
};

double parse_number(const std::string& text) {
  double v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v))
    throw std::invalid_argument(fmt::format("expected a finite number, got '{}'", text));
  return v;
}

double angle(const std::string& text) {
  const double v = parse_number(text);
  if (std::abs(v) > 360.0) throw std::invalid_argument(fmt::format("{} deg is outside [-360, 360]", v));
  return v;
}

double scatter(const std::string& text) {
  const double v = parse_number(text);
  if (v < 0) throw std::invalid_argument(fmt::format("{} is negative: a standard deviation", v));
  return v;
}

// Millimetres to metres, bounded by a grain's size: a larger offset misses the other grain.
double offset_m(const std::string& text) {
  const double v = parse_number(text);
  if (std::abs(v) > 20.0) throw std::invalid_argument(fmt::format("{} mm is more than a grain's length (20 mm)", v));
  return v * 1e-3;
}

bool lead(const std::string& text) {
  if (text == "narrow") return true;
  if (text == "broad") return false;
  throw std::invalid_argument(fmt::format("expected narrow or broad, got '{}'", text));
}

std::string number_text(double v) { return io::format_double(v); }

// A direct-mode pitch: degrees below the horizontal, or "plate" for the plate angle.
double pitch(const std::string& text) {
  if (text == "plate") return std::numeric_limits<double>::quiet_NaN();
  const double v = parse_number(text);
  if (!(v > -90.0 && v < 90.0)) throw std::invalid_argument(fmt::format("{} deg is outside (-90, 90)", v));
  return v;
}
std::string pitch_text(double v) { return std::isfinite(v) ? io::format_double(v) : "plate"; }

std::vector<OptionRule> make_rules() {
  using C = CollisionTestConfig;
  std::vector<OptionRule> rules;
  const char* first_help[] = {
      "Grain 1 (and grain 2 unless --yaw2): rotation about the plate normal, deg (0: long axis along the slope, 90: across it)",
      "Grain 1 (and grain 2 unless --roll2): rotation about its long axis from lying on its broad face, deg",
      "Grain 1 (and grain 2 unless --pitch2), direct mode: angle of the long axis below the horizontal in the front view, "
      "deg, or plate (the plate angle)",
      "Grain 1 (and grain 2 unless --lead2): the end that leads and meets the other grain: narrow or broad",
      "Grain 1 (and grain 2 unless --offset2): start offset across the plate (along Y), mm"};
  rules.push_back({{"yaw", first_help[0]}, [](C& c, const std::string& v) { c.pose.grain1.yaw_deg = angle(v); },
                   [](const C& c) { return number_text(c.pose.grain1.yaw_deg); }});
  rules.push_back({{"roll", first_help[1]}, [](C& c, const std::string& v) { c.pose.grain1.roll_deg = angle(v); },
                   [](const C& c) { return number_text(c.pose.grain1.roll_deg); }});
  rules.push_back({{"pitch", first_help[2]}, [](C& c, const std::string& v) { c.pose.grain1.pitch_deg = pitch(v); },
                   [](const C& c) { return pitch_text(c.pose.grain1.pitch_deg); }});
  rules.push_back({{"lead", first_help[3]}, [](C& c, const std::string& v) { c.pose.grain1.narrow_end_first = lead(v); },
                   [](const C& c) { return std::string(c.pose.grain1.narrow_end_first ? "narrow" : "broad"); }});
  rules.push_back({{"offset", first_help[4]}, [](C& c, const std::string& v) { c.pose.grain1.lateral_offset = offset_m(v); },
                   [](const C& c) { return number_text(c.pose.grain1.lateral_offset * 1e3); }});
  // Grain 2's own values (pose independent); "-" in the identity when grain 1's are used.
  const auto own = [](const auto& o, auto text) { return o ? text(*o) : std::string("-"); };
  rules.push_back({{"yaw2", "Grain 2 with --pose independent: rotation about its plate normal, deg (default: --yaw)"},
                   [](C& c, const std::string& v) { c.pose.grain2.yaw_deg = angle(v); },
                   [own](const C& c) { return own(c.pose.grain2.yaw_deg, number_text); }});
  rules.push_back({{"roll2", "Grain 2 with --pose independent: rotation about its long axis, deg (default: --roll)"},
                   [](C& c, const std::string& v) { c.pose.grain2.roll_deg = angle(v); },
                   [own](const C& c) { return own(c.pose.grain2.roll_deg, number_text); }});
  rules.push_back({{"pitch2", "Grain 2 with --pose independent, direct mode: long-axis angle below the horizontal, deg, or plate (default: --pitch)"},
                   [](C& c, const std::string& v) { c.pose.grain2.pitch_deg = pitch(v); },
                   [own](const C& c) { return own(c.pose.grain2.pitch_deg, pitch_text); }});
  rules.push_back({{"lead2", "Grain 2 with --pose independent: narrow or broad end leading (default: --lead)"},
                   [](C& c, const std::string& v) { c.pose.grain2.narrow_end_first = lead(v); },
                   [own](const C& c) {
                     return own(c.pose.grain2.narrow_end_first, [](bool n) { return std::string(n ? "narrow" : "broad"); });
                   }});
  rules.push_back({{"offset2", "Grain 2 with --pose independent: start offset along Y, mm (default: --offset)"},
                   [](C& c, const std::string& v) { c.pose.grain2.lateral_offset = offset_m(v); },
                   [own](const C& c) { return own(c.pose.grain2.lateral_offset, [](double m) { return number_text(m * 1e3); }); }});
  rules.push_back({{"pose", "mirror (grain 2 is grain 1's mirror image: a frictionless contact) or independent"},
                   [](C& c, const std::string& v) {
                     if (v != "mirror" && v != "independent")
                       throw std::invalid_argument(fmt::format("expected mirror or independent, got '{}'", v));
                     c.pose.mirror = v == "mirror";
                   },
                   [](const C& c) { return std::string(c.pose.mirror ? "mirror" : "independent"); }});
  rules.push_back({{"scatter-position", "Repeats: sd of each grain's start position along and across its plate, mm"},
                   [](C& c, const std::string& v) { c.perturbation.position_sd = scatter(v) * 1e-3; },
                   [](const C& c) { return number_text(c.perturbation.position_sd * 1e3); }});
  rules.push_back({{"scatter-yaw", "Repeats: sd of the rotation about the plate normal, deg"},
                   [](C& c, const std::string& v) { c.perturbation.yaw_sd_deg = scatter(v); },
                   [](const C& c) { return number_text(c.perturbation.yaw_sd_deg); }});
  rules.push_back({{"scatter-roll", "Repeats: sd of the rotation about the long axis, deg"},
                   [](C& c, const std::string& v) { c.perturbation.tilt_sd_deg = scatter(v); },
                   [](const C& c) { return number_text(c.perturbation.tilt_sd_deg); }});
  rules.push_back({{"scatter-pitch", "Repeats, direct mode: sd of the long axis' turn about Y, deg"},
                   [](C& c, const std::string& v) { c.perturbation.pitch_sd_deg = scatter(v); },
                   [](const C& c) { return number_text(c.perturbation.pitch_sd_deg); }});
  rules.push_back({{"damping", "Mass in the contact dashpots: edem (clump masses, default), contact-point, contact-point-shared, "
                               "element, sphere-share (docs/collision-test.md, \"Damping of clump contacts\")"},
                   [](C& c, const std::string& v) {
                     const auto rule = contact::parse_damping_mass(v);
                     if (!rule)
                       throw std::invalid_argument(fmt::format("unknown rule '{}' (known: {})", v, contact::kDampingMassNames));
                     c.damping = *rule;
                   },
                   [](const C& c) { return std::string(contact::to_string(c.damping)); }});
  rules.push_back({{"camera-centre", "Centre of the camera window after separation, ms (Eq. 37-40; the window is --post-window long)"},
                   [](C& c, const std::string& v) {
                     const double ms = parse_number(v);
                     if (!(ms > 0 && ms <= 100)) throw std::invalid_argument(fmt::format("{} ms is outside (0, 100]", ms));
                     c.camera_centre = ms * 1e-3;
                   },
                   [](const C& c) { return number_text(c.camera_centre * 1e3); }});
  return rules;
}

const std::vector<OptionRule>& rules() {
  static const std::vector<OptionRule> r = make_rules();
  return r;
}

}  // namespace

const std::vector<CollisionOption>& collision_options() {
  static const std::vector<CollisionOption> options = [] {
    std::vector<CollisionOption> out;
    for (const auto& r : rules()) out.push_back(r.option);
    return out;
  }();
  return options;
}

bool is_collision_option(const std::string& name) {
  return std::any_of(rules().begin(), rules().end(), [&](const OptionRule& r) { return name == r.option.name; });
}

void set_collision_option(CollisionTestConfig& config, const std::string& name, const std::string& value,
                          const std::string& source, long line) {
  const auto it = std::find_if(rules().begin(), rules().end(), [&](const OptionRule& r) { return name == r.option.name; });
  if (it == rules().end()) {
    std::string known;
    for (const auto& r : rules()) known += (known.empty() ? "" : ", ") + std::string(r.option.name);
    throw InputError(source, line, name, "unknown collision-test option (known: " + known + ")");
  }
  try {
    it->set(config, value);
  } catch (const std::invalid_argument& e) {
    throw InputError(source, line, name, e.what());
  }
}

std::vector<std::pair<std::string, std::string>> collision_option_values(const CollisionTestConfig& config) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& r : rules()) out.emplace_back(r.option.name, r.get(config));
  return out;
}

std::string collision_options_identity(const CollisionTestConfig& config) {
  std::string out;
  for (const auto& [name, value] : collision_option_values(config)) out += fmt::format("{}{}={}", out.empty() ? "" : ";", name, value);
  return out;
}

}  // namespace cordem::scene
