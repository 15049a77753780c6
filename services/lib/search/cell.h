// Cells and step counts as the search library (planning, A*, strategies) sees the grid. Agents
// move to one of their 8 neighbours per time step, so the number of steps between two cells on
// an open grid is their Chebyshev distance:
//
//   ChebyshevSteps({2, 3}, {5, 4}) == 3   // three diagonal-or-straight moves
//
// It ignores obstacles, so with walls it is a lower bound of a route's length in steps (A*'s
// heuristic scales it by the cheapest cell cost, search/astar.h).
#pragma once

#include <cstdlib>

#include "core/grid.h"

namespace bionic::search {

// The grid's cell (core/grid.h), which the search names as its own.
using ::bionic::Cell;

// Moves between 8-neighbours each take one time step, so the step distance is Chebyshev:
// max(|Δcol|, |Δrow|), in steps (cells).
inline int ChebyshevSteps(const Cell& a, const Cell& b) {
  const int dc = std::abs(a.col - b.col), dr = std::abs(a.row - b.row);
  return dc > dr ? dc : dr;
}

}  // namespace bionic::search
