#include "planning/score.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bionic::planning {
namespace {

// Normalised-distance term 1 − d / d_max from a point (in cell coordinates) over free cells.
void DistanceTerm(const fields::ObstacleMask& obstacles, double x, double y,
                  std::vector<double>* out) {
  const int w = obstacles.width, h = obstacles.height;
  out->assign(static_cast<size_t>(w) * h, 0.0);
  double d_max = 0.0;
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const double dx = c - x, dy = r - y;
      const double d = std::sqrt(dx * dx + dy * dy);
      (*out)[static_cast<size_t>(r) * w + c] = d;
      if (!obstacles.Blocked(c, r)) d_max = std::max(d_max, d);
    }
  }
  for (size_t g = 0; g < out->size(); ++g) {
    (*out)[g] = d_max > 0.0 ? 1.0 - (*out)[g] / d_max : 1.0;
  }
}

}  // namespace

SbsWeights SbsWeights::PaperDefaults(int agents) {
  SbsWeights w;
  w.prefer_current_goal = agents >= 4 ? 1.0 : 10.0;
  return w;
}

bool SbsWeights::IsValid(std::string* error) const {
  for (double v : {expected_value, uncertainty, prefer_center, prefer_closeness,
                   prefer_current_goal, step_cost}) {
    if (!std::isfinite(v) || v < 0.0) {
      *error = "SBS weights must be finite and ≥ 0";
      return false;
    }
  }
  return true;
}

std::vector<double> NormaliseOverFree(const fields::ObstacleMask& obstacles,
                                      const std::vector<double>& values) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (size_t g = 0; g < values.size(); ++g) {
    if (obstacles.blocked[g]) continue;
    lo = std::min(lo, values[g]);
    hi = std::max(hi, values[g]);
  }
  std::vector<double> out(values.size(), 0.0);
  const double span = hi - lo;
  if (!(span > 0.0)) return out;
  for (size_t g = 0; g < values.size(); ++g) {
    if (!obstacles.blocked[g]) out[g] = (values[g] - lo) / span;
  }
  return out;
}

ScoreGeometry::ScoreGeometry(const fields::ObstacleMask& obstacles) : obstacles_(obstacles) {
  DistanceTerm(obstacles_, (obstacles_.width - 1) / 2.0, (obstacles_.height - 1) / 2.0,
               &centre_term_);
}

void ScoreGeometry::ClosenessTerm(Cell from, std::vector<double>* out) const {
  DistanceTerm(obstacles_, from.col, from.row, out);
}

void ComputeScore(const ScoreGeometry& geometry, const MapView& map, Cell agent,
                  const std::optional<Cell>& current_goal, const SbsWeights& weights,
                  std::vector<double>* score) {
  const fields::ObstacleMask& obstacles = geometry.obstacles();
  const size_t cells = obstacles.blocked.size();
  score->assign(cells, 0.0);
  const std::vector<double> ev = NormaliseOverFree(obstacles, *map.estimate);
  const std::vector<double> unc = NormaliseOverFree(obstacles, *map.uncertainty);
  std::vector<double> closeness, goal;
  geometry.ClosenessTerm(agent, &closeness);
  if (current_goal) geometry.ClosenessTerm(*current_goal, &goal);
  const std::vector<double>& centre = geometry.centre_term();
  for (size_t g = 0; g < cells; ++g) {
    if (obstacles.blocked[g]) {
      (*score)[g] = -std::numeric_limits<double>::infinity();
      continue;
    }
    double s = weights.expected_value * ev[g] + weights.uncertainty * unc[g] +
               weights.prefer_center * centre[g] + weights.prefer_closeness * closeness[g];
    if (current_goal) s += weights.prefer_current_goal * goal[g];
    (*score)[g] = s;
  }
}

void ProxyMaps(const fields::ObstacleMask& obstacles, const std::vector<Cell>& sampled,
               std::vector<double>* estimate, std::vector<double>* uncertainty) {
  const int w = obstacles.width, h = obstacles.height;
  estimate->assign(static_cast<size_t>(w) * h, 0.0);
  uncertainty->assign(static_cast<size_t>(w) * h, 1.0);
  if (sampled.empty()) return;
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      double d = std::numeric_limits<double>::infinity();
      for (const Cell& s : sampled) d = std::min(d, std::hypot(c - s.col, r - s.row));
      (*uncertainty)[static_cast<size_t>(r) * w + c] = d;
    }
  }
}

}  // namespace bionic::planning
