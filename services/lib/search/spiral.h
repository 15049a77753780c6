// The naive baseline: one agent spirals out from the centre along an Archimedean spiral whose
// arm spacing is chosen so that the walk reaches the edge of the inscribed circle of the grid
// in the given number of steps (the corners, about 21 % of a square, are never visited), or,
// with `whole_square`, the grid's corners (where the curve leaves the grid the walker follows
// the border, the curve clamped onto it), so that it "completes a search of the domain".
// Consecutive cells are 8-neighbours (one step each).
#pragma once

#include <vector>

#include "search/cell.h"

namespace bionic::search {

// Exactly `steps` cells (the first is the centre cell).
std::vector<Cell> SpiralRoute(int width, int height, int steps, bool whole_square = false);

}  // namespace bionic::search
