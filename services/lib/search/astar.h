// Exact A* over the free cells of a grid.
//
// Agents move to one of their 8 neighbours per time step; a diagonal move is allowed only when
// both orthogonal cells beside it are free (nobody walks through the corner of a wall). The
// cost of a path is the sum of the costs of the cells it enters (the start cell is free).
#pragma once

#include <vector>

#include "fields/obstacles.h"
#include "search/cell.h"

namespace bionic::search {

struct PathResult {
  bool found = false;
  std::vector<Cell> path;  // start first, goal last; empty when not found
  double cost = 0.0;       // Σ enter_cost over path[1..]
  size_t expanded = 0;     // nodes expanded, for benchmarks
};

// `enter_cost[row * width + col]` > 0 is the cost of entering a cell; `min_enter_cost` must be
// a lower bound of it over free cells. The heuristic min_enter_cost × Chebyshev distance is
// then admissible (and consistent), and nodes are reopened if a cheaper way is found anyway.
// Ties are broken deterministically.
PathResult ShortestPath(const fields::ObstacleMask& obstacles,
                        const std::vector<double>& enter_cost, double min_enter_cost, Cell start,
                        Cell goal);

// The digital straight line from `start` to `goal`: Chebyshev-distance steps, cell i at
// start + round(i × offset / steps), so it never turns back (a uniform-cost A* has many
// shortest paths, and replanned every step it can walk a diagonal back down after a corner).
// Not found when a cell on it is blocked or a diagonal step cuts a wall's corner; costs are
// counted as one per cell entered.
PathResult StraightPath(const fields::ObstacleMask& obstacles, Cell start, Cell goal);

// The 8-neighbours an agent can move to from `c`, in a fixed order.
int Neighbours(const fields::ObstacleMask& obstacles, Cell c, Cell out[8]);

}  // namespace bionic::search
