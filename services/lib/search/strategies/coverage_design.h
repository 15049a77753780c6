// The coverage strategy's survey design (strategies/coverage.cpp): compact strata of the free
// cells by k-means, a sample point at each, and a short tour through a set of points.
#pragma once

#include <string>

#include <cstdint>
#include <vector>

#include "fields/obstacles.h"
#include "search/cell.h"

namespace bionic::search {

struct CoverageDesignOptions {
  int iterations = 30;  // Lloyd iterations at most (they stop earlier when nothing moves)
  uint64_t seed = 1;    // the k-means++ start

  // Whether the options can be used; otherwise false, with "CoverageDesignOptions.<field> …" in
  // *error.
  bool IsValid(std::string* error) const;
};

// `points` compact strata of the free cells by k-means on the cells' centres (Euclidean, in
// cells), and each stratum's free cell nearest its centroid (inside the stratum even where it
// wraps around an obstacle): at most `points` distinct free cells, by grid index.
std::vector<Cell> CoverageDesign(const fields::ObstacleMask& obstacles, int points,
                                 const CoverageDesignOptions& options);

// Steps of a walk from `start` through `tour` in order, by 8-neighbour moves (Chebyshev).
int TourSteps(Cell start, const std::vector<Cell>& tour);

// A short open tour from `start` through every one of `points`: nearest neighbour, then 2-opt
// moves (reversing a stretch) while one shortens it.
std::vector<Cell> ShortTour(Cell start, std::vector<Cell> points);

}  // namespace bionic::search
