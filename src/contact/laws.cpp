// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "contact/laws.hpp"

namespace cordem::contact {

namespace {
template <class History>
ContactLaw with_rolling(const ContactOptions& o, const HertzMindlinRules& rules) {
  switch (o.rolling) {
    case RollingModel::none: return HertzMindlinLaw<History, NoRolling>{rules, {}};
    case RollingModel::edem_cdt:
      return HertzMindlinLaw<History, EdemRolling>{rules, {o.rolling_lever, o.rolling_force, o.rolling_tangent_projection}};
    case RollingModel::liggghts_cdt:
      return HertzMindlinLaw<History, LiggghtsRolling>{rules, {o.rolling_force, o.rolling_tangent_projection}};
  }
  return HertzMindlinLaw<History, NoRolling>{rules, {}};
}
}  // namespace

ContactLaw make_law(const ContactOptions& o) {
  const HertzMindlinRules rules{o.coulomb_limit, o.clip_attractive, o.tangential_damping};
  switch (o.history_update) {
    case HistoryUpdate::project_then_add: return with_rolling<ProjectThenAdd>(o, rules);
    case HistoryUpdate::add_then_project: return with_rolling<AddThenProject>(o, rules);
    case HistoryUpdate::rotate_then_add: return with_rolling<RotateThenAdd>(o, rules);
  }
  return with_rolling<ProjectThenAdd>(o, rules);
}

}  // namespace cordem::contact
