// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "contact/options.hpp"

namespace cordem::contact {

ContactOptions ContactOptions::liggghts() {
  ContactOptions o;
  o.coulomb_limit = CoulombLimit::total;
  o.history_update = HistoryUpdate::add_then_project;
  o.rolling = RollingModel::liggghts_cdt;
  o.rolling_force = RollingForce::elastic;
  o.rolling_tangent_projection = true;
  return o;
}

std::optional<CoulombLimit> parse_coulomb_limit(std::string_view s) {
  if (s == "elastic") return CoulombLimit::elastic;
  if (s == "total") return CoulombLimit::total;
  return std::nullopt;
}
std::optional<HistoryUpdate> parse_history_update(std::string_view s) {
  if (s == "project_then_add") return HistoryUpdate::project_then_add;
  if (s == "add_then_project") return HistoryUpdate::add_then_project;
  if (s == "rotate_then_add") return HistoryUpdate::rotate_then_add;
  return std::nullopt;
}
std::optional<RollingModel> parse_rolling_model(std::string_view s) {
  if (s == "none") return RollingModel::none;
  if (s == "edem_cdt") return RollingModel::edem_cdt;
  if (s == "liggghts_cdt") return RollingModel::liggghts_cdt;
  return std::nullopt;
}
std::optional<RollingLever> parse_rolling_lever(std::string_view s) {
  if (s == "com_distance") return RollingLever::com_distance;
  if (s == "sphere_radius") return RollingLever::sphere_radius;
  return std::nullopt;
}
std::optional<RollingForce> parse_rolling_force(std::string_view s) {
  if (s == "total") return RollingForce::total;
  if (s == "elastic") return RollingForce::elastic;
  return std::nullopt;
}
std::optional<ClumpIntegrator> parse_clump_integrator(std::string_view s) {
  if (s == "no_squish") return ClumpIntegrator::no_squish;
  if (s == "richardson") return ClumpIntegrator::richardson;
  return std::nullopt;
}

std::optional<DampingMass> parse_damping_mass(std::string_view s) {
  for (DampingMass m : {DampingMass::edem, DampingMass::contact_point, DampingMass::contact_point_shared,
                        DampingMass::element, DampingMass::sphere_share})
    if (s == to_string(m)) return m;
  return std::nullopt;
}
const char* to_string(DampingMass m) {
  switch (m) {
    case DampingMass::edem: return "edem";
    case DampingMass::contact_point: return "contact-point";
    case DampingMass::contact_point_shared: return "contact-point-shared";
    case DampingMass::element: return "element";
    case DampingMass::sphere_share: return "sphere-share";
  }
  return "?";
}

}  // namespace cordem::contact
