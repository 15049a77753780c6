// The synthetic session the benchmarks and the service tests drive: a square grid without
// obstacles near the paper's field (40.7643 N, 74.1712 W), SBS with the paper's weights for the
// team, values on [0, value_max].
#pragma once

#include <string>

#include "fields/obstacles.h"
#include "search/score.h"
#include "session/session_spec.h"

namespace bionic::session {

// Session `id` (revision 1) on `cells` × `cells` cells of `cell_m` metres for a team of
// `agents`.
inline SessionSpec SquareSession(const std::string& id, int cells, double cell_m, int agents,
                                 double value_max = 1.0) {
  SessionSpec spec;
  spec.session_id = id;
  spec.revision = 1;
  spec.origin_lat_deg = 40.7643;
  spec.origin_lon_deg = -74.1712;
  spec.grid.width = spec.grid.height = cells;
  spec.grid.cell_size_m = cell_m;
  spec.obstacles = fields::ObstacleMask::None(cells, cells);
  spec.weights = search::SbsWeights::PaperDefaults(agents);
  spec.auto_goal_weight = true;
  spec.value_min = 0.0;
  spec.value_max = value_max;
  return spec;
}

}  // namespace bionic::session
