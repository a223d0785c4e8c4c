// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "contact/hertz_mindlin.hpp"

#include <cmath>

namespace cordem::contact {

double hertz_normal_stiffness(const body::PairParams& pair, double effective_radius, double overlap) {
  return 2.0 * pair.effective_youngs * std::sqrt(effective_radius * overlap);
}

HertzMindlinResult hertz_mindlin(const body::PairParams& pair, const HertzMindlinInput& in, Vec3& tangential_overlap,
                                 double dt, const ContactOptions& options) {
  const HertzMindlinRules rules{options.coulomb_limit, options.clip_attractive, options.tangential_damping};
  switch (options.history_update) {
    case HistoryUpdate::project_then_add:
      return hertz_mindlin_step<ProjectThenAdd>(pair, in, tangential_overlap, dt, rules);
    case HistoryUpdate::add_then_project:
      return hertz_mindlin_step<AddThenProject>(pair, in, tangential_overlap, dt, rules);
    case HistoryUpdate::rotate_then_add:
      return hertz_mindlin_step<RotateThenAdd>(pair, in, tangential_overlap, dt, rules);
  }
  return hertz_mindlin_step<ProjectThenAdd>(pair, in, tangential_overlap, dt, rules);
}

}  // namespace cordem::contact
