#include "search/spiral.h"

#include <algorithm>
#include <cmath>

namespace bionic::search {
namespace {

// Cells visited along r = b·θ from the centre out to `radius`, sampled finely enough that
// consecutive cells touch; a cell is recorded each time the walk enters a new one.
std::vector<Cell> Trace(int width, int height, double spacing, double radius, size_t limit,
                        bool clamp) {
  const double cx = (width - 1) / 2.0, cy = (height - 1) / 2.0;
  const double b = spacing / (2.0 * M_PI);
  std::vector<Cell> cells;
  Cell last{static_cast<int>(std::lround(cx)), static_cast<int>(std::lround(cy))};
  cells.push_back(last);
  double theta = 0.0;
  while (cells.size() < limit) {
    const double r = b * theta;
    if (r > radius) break;
    // Arc-length step of a tenth of a cell.
    theta += 0.1 / std::max(std::hypot(b, r), 1e-9);
    const double rr = b * theta;
    Cell c{static_cast<int>(std::lround(cx + rr * std::cos(theta))),
           static_cast<int>(std::lround(cy + rr * std::sin(theta)))};
    if (clamp) {
      c.col = std::clamp(c.col, 0, width - 1);
      c.row = std::clamp(c.row, 0, height - 1);
    }
    if (c == last) continue;
    if (c.col < 0 || c.row < 0 || c.col >= width || c.row >= height) break;
    // The fine sampling can skip a diagonal; insert the orthogonal corner cell so every move
    // is to an 8-neighbour.
    if (ChebyshevSteps(c, last) > 1) {
      const Cell mid{last.col + (c.col > last.col) - (c.col < last.col),
                     last.row + (c.row > last.row) - (c.row < last.row)};
      cells.push_back(mid);
      last = mid;
      if (c == last) continue;
    }
    cells.push_back(c);
    last = c;
  }
  return cells;
}

}  // namespace

std::vector<Cell> SpiralRoute(int width, int height, int steps, bool whole_square) {
  const double radius =
      whole_square ? std::hypot(width - 1, height - 1) / 2.0 : std::min(width, height) / 2.0 - 0.5;
  const size_t wanted = static_cast<size_t>(std::max(1, steps));
  // Wider spacing → shorter walk. Find the widest spacing whose walk still has `steps` cells.
  double lo = 0.5, hi = std::max(width, height) * 2.0;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (Trace(width, height, mid, radius, wanted + 1, whole_square).size() >= wanted) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  std::vector<Cell> route = Trace(width, height, lo, radius, wanted, whole_square);
  // With very many steps even the tightest spiral ends early: stay on the last cell.
  while (route.size() < wanted) route.push_back(route.back());
  route.resize(wanted);
  return route;
}

}  // namespace bionic::search
