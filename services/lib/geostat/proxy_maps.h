// The map before the first kriging map exists (too few readings for a variogram): every
// estimate equal, and an uncertainty that grows with the distance to the nearest reading, as
// a kriging variance does. The study and the live services plan on it until kriging starts.
#pragma once

#include <vector>

#include "core/grid.h"

namespace bionic::geostat {

// `uncertainty` is the distance in cells from each cell to the nearest of `sampled` (1
// everywhere when there is none); `estimate` is 0 (the caller puts the readings' mean there).
// Both are width × height, row-major as core/grid.h indexes cells.
void ProxyMaps(int width, int height, const std::vector<Cell>& sampled,
               std::vector<double>* estimate, std::vector<double>* uncertainty);

}  // namespace bionic::geostat
