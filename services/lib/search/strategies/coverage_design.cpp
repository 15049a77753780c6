#include "search/strategies/coverage_design.h"

#include <algorithm>
#include <cassert>
#include <limits>

#include "core/options_check.h"
#include "core/random.h"

namespace bionic::search {
namespace {

// k-means runs on at most this many free cells (an even subsample), which keeps a design on a
// large live grid to about a second of work.
constexpr size_t kMaxDesignCells = 20000;

struct Point {
  double x, y;  // cell units, cell centres at +0.5
};

double Squared(Point a, Point b) { return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y); }

}  // namespace

std::vector<Cell> CoverageDesign(const fields::ObstacleMask& obstacles, int points,
                                 const CoverageDesignOptions& options) {
  assert(options.IsValid(nullptr));
  std::vector<size_t> free;
  for (size_t g = 0; g < obstacles.blocked.size(); ++g) {
    if (!obstacles.blocked[g]) free.push_back(g);
  }
  const size_t stride = std::max<size_t>(1, (free.size() + kMaxDesignCells - 1) / kMaxDesignCells);
  std::vector<Point> cells;
  std::vector<size_t> index;
  for (size_t k = 0; k < free.size(); k += stride) {
    const size_t g = free[k];
    cells.push_back({static_cast<double>(g % obstacles.width) + 0.5,
                     static_cast<double>(g / obstacles.width) + 0.5});
    index.push_back(g);
  }
  const size_t k_count = std::min(static_cast<size_t>(std::max(points, 1)), cells.size());
  // k-means++ start: each next centre drawn with probability ∝ squared distance to the nearest.
  Random random(options.seed);
  std::vector<Point> centres = {cells[random.Below(cells.size())]};
  std::vector<double> nearest(cells.size(), std::numeric_limits<double>::infinity());
  while (centres.size() < k_count) {
    double total = 0.0;
    for (size_t i = 0; i < cells.size(); ++i) {
      nearest[i] = std::min(nearest[i], Squared(cells[i], centres.back()));
      total += nearest[i];
    }
    double u = random.Uniform() * total;
    size_t pick = cells.size() - 1;
    for (size_t i = 0; i < cells.size(); ++i) {
      u -= nearest[i];
      if (u <= 0.0) {
        pick = i;
        break;
      }
    }
    centres.push_back(cells[pick]);
  }
  std::vector<size_t> stratum(cells.size(), 0);
  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    bool changed = iteration == 0;
    for (size_t i = 0; i < cells.size(); ++i) {
      size_t best = 0;
      double best_d = std::numeric_limits<double>::infinity();
      for (size_t c = 0; c < centres.size(); ++c) {
        const double d = Squared(cells[i], centres[c]);
        if (d < best_d) {
          best_d = d;
          best = c;
        }
      }
      changed |= stratum[i] != best;
      stratum[i] = best;
    }
    if (!changed) break;
    std::vector<Point> sum(centres.size(), Point{0.0, 0.0});
    std::vector<size_t> count(centres.size(), 0);
    for (size_t i = 0; i < cells.size(); ++i) {
      sum[stratum[i]].x += cells[i].x;
      sum[stratum[i]].y += cells[i].y;
      ++count[stratum[i]];
    }
    for (size_t c = 0; c < centres.size(); ++c) {
      if (count[c] > 0) centres[c] = {sum[c].x / count[c], sum[c].y / count[c]};
    }
  }
  // The sample point of a stratum: its cell nearest the centroid (free, and inside it even when
  // the stratum wraps around an obstacle).
  std::vector<size_t> chosen(centres.size(), std::numeric_limits<size_t>::max());
  std::vector<double> chosen_d(centres.size(), std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < cells.size(); ++i) {
    const double d = Squared(cells[i], centres[stratum[i]]);
    if (d < chosen_d[stratum[i]]) {
      chosen_d[stratum[i]] = d;
      chosen[stratum[i]] = index[i];
    }
  }
  std::vector<size_t> sorted;
  for (size_t g : chosen) {
    if (g != std::numeric_limits<size_t>::max()) sorted.push_back(g);
  }
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  std::vector<Cell> design;
  for (size_t g : sorted) {
    design.push_back(
        {static_cast<int>(g % obstacles.width), static_cast<int>(g / obstacles.width)});
  }
  return design;
}

int TourSteps(Cell start, const std::vector<Cell>& tour) {
  int steps = 0;
  Cell at = start;
  for (const Cell& c : tour) {
    steps += ChebyshevSteps(at, c);
    at = c;
  }
  return steps;
}

std::vector<Cell> ShortTour(Cell start, std::vector<Cell> points) {
  std::vector<Cell> tour;
  Cell at = start;
  while (!points.empty()) {
    size_t best = 0;
    for (size_t k = 1; k < points.size(); ++k) {
      if (ChebyshevSteps(at, points[k]) < ChebyshevSteps(at, points[best])) best = k;
    }
    at = points[best];
    tour.push_back(at);
    points.erase(points.begin() + static_cast<long>(best));
  }
  const size_t n = tour.size();
  auto node = [&](size_t i) { return i == 0 ? start : tour[i - 1]; };  // 0 is the start
  for (int pass = 0; pass < 50; ++pass) {
    bool improved = false;
    // Reversing tour[i-1 .. j-1] replaces edges (i-1, i) and (j, j+1) by (i-1, j) and (i, j+1).
    for (size_t i = 1; i + 1 <= n; ++i) {
      for (size_t j = i + 1; j <= n; ++j) {
        const Cell a = node(i - 1), b = node(i), c = node(j);
        int before = ChebyshevSteps(a, b), after = ChebyshevSteps(a, c);
        if (j < n) {
          const Cell d = node(j + 1);
          before += ChebyshevSteps(c, d);
          after += ChebyshevSteps(b, d);
        }
        if (after < before) {
          std::reverse(tour.begin() + static_cast<long>(i - 1),
                       tour.begin() + static_cast<long>(j));
          improved = true;
        }
      }
    }
    if (!improved) break;
  }
  return tour;
}

bool CoverageDesignOptions::IsValid(std::string* error) const {
  return OptionsCheck("CoverageDesignOptions", error).AtLeast("iterations", iterations, 1).ok();
}

}  // namespace bionic::search
