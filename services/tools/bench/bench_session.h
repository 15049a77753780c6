// The session the service benchmarks drive: a square grid without obstacles near the paper's
// field, SBS with the paper's weights for the team, values on [0, 1].
#pragma once

#include <string>

#include "fields/obstacles.h"
#include "search/score.h"
#include "session/session_spec.h"

namespace bionic::bench {

// Session `id` on `cells` × `cells` cells of `cell_m` metres for a team of `agents`.
inline session::SessionSpec BenchSession(const std::string& id, int cells, double cell_m,
                                         int agents) {
  session::SessionSpec spec;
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
  spec.value_max = 1.0;
  return spec;
}

}  // namespace bionic::bench
