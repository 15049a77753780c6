#pragma once

#include <cstdlib>

#include "core/grid.h"

namespace bionic::search {

// The grid's cell (core/grid.h), which the search names as its own.
using ::bionic::Cell;

// Moves between 8-neighbours each take one time step, so the step distance is Chebyshev.
inline int ChebyshevSteps(const Cell& a, const Cell& b) {
  const int dc = std::abs(a.col - b.col), dr = std::abs(a.row - b.row);
  return dc > dr ? dc : dr;
}

}  // namespace bionic::search
