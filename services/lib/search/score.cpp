#include "search/score.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bionic::search {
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
      *error = "SbsWeights: every weight must be finite and ≥ 0";
      return false;
    }
  }
  return true;
}

std::vector<double> NormaliseOverFree(const fields::ObstacleMask& obstacles,
                                      const std::vector<double>& values) {
  std::vector<double> out;
  NormaliseOverFree(obstacles, values, &out);
  return out;
}

void NormaliseOverFree(const fields::ObstacleMask& obstacles, const std::vector<double>& values,
                       std::vector<double>* out) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (size_t g = 0; g < values.size(); ++g) {
    if (obstacles.blocked[g]) continue;
    lo = std::min(lo, values[g]);
    hi = std::max(hi, values[g]);
  }
  out->assign(values.size(), 0.0);
  const double span = hi - lo;
  if (!(span > 0.0)) return;
  for (size_t g = 0; g < values.size(); ++g) {
    if (!obstacles.blocked[g]) (*out)[g] = (values[g] - lo) / span;
  }
}

void NormalisedMap::Assign(const fields::ObstacleMask& obstacles, const MapView& map) {
  NormaliseOverFree(obstacles, *map.estimate, &estimate);
  NormaliseOverFree(obstacles, *map.uncertainty, &uncertainty);
}

ScoreGeometry::ScoreGeometry(const fields::ObstacleMask& obstacles)
    : obstacles_(obstacles), open_field_(obstacles.BlockedCount() == 0) {
  DistanceTerm(obstacles_, (obstacles_.width - 1) / 2.0, (obstacles_.height - 1) / 2.0,
               &centre_term_);
  const int w = obstacles_.width, h = obstacles_.height;
  offset_distance_.resize(static_cast<size_t>(2 * w - 1) * static_cast<size_t>(2 * h - 1));
  for (int dr = -(h - 1); dr <= h - 1; ++dr) {
    for (int dc = -(w - 1); dc <= w - 1; ++dc) {
      // As DistanceTerm computes it, so the terms are the same to the last bit.
      const double dx = dc, dy = dr;
      offset_distance_[static_cast<size_t>(dr + h - 1) * (2 * w - 1) + (dc + w - 1)] =
          std::sqrt(dx * dx + dy * dy);
    }
  }
}

void ScoreGeometry::ClosenessTerm(Cell from, std::vector<double>* out) const {
  const int w = obstacles_.width, h = obstacles_.height;
  if (from.col < 0 || from.row < 0 || from.col >= w || from.row >= h) {
    DistanceTerm(obstacles_, from.col, from.row, out);
    return;
  }
  const size_t stride = static_cast<size_t>(2 * w - 1);
  auto row_of = [&](int r) {
    return &offset_distance_[static_cast<size_t>(r - from.row + h - 1) * stride +
                             static_cast<size_t>(w - 1 - from.col)];
  };
  double d_max = 0.0;
  if (open_field_) {
    // The distance is convex, so its largest value over the grid is at a corner.
    for (int r : {0, h - 1}) {
      for (int c : {0, w - 1}) d_max = std::max(d_max, row_of(r)[c]);
    }
  } else {
    for (int r = 0; r < h; ++r) {
      const double* d = row_of(r);
      const uint8_t* blocked = &obstacles_.blocked[static_cast<size_t>(r) * w];
      for (int c = 0; c < w; ++c) {
        if (!blocked[c]) d_max = std::max(d_max, d[c]);
      }
    }
  }
  out->resize(static_cast<size_t>(w) * h);
  for (int r = 0; r < h; ++r) {
    const double* d = row_of(r);
    double* o = &(*out)[static_cast<size_t>(r) * w];
    for (int c = 0; c < w; ++c) o[c] = d_max > 0.0 ? 1.0 - d[c] / d_max : 1.0;
  }
}

void ComputeScore(const ScoreGeometry& geometry, const MapView& map, Cell agent,
                  const std::optional<Cell>& current_goal, const SbsWeights& weights,
                  std::vector<double>* score) {
  const fields::ObstacleMask& obstacles = geometry.obstacles();
  const size_t cells = obstacles.blocked.size();
  score->assign(cells, 0.0);
  // Per thread, so that a plan allocates nothing (study runs plan on several threads).
  thread_local NormalisedMap own;
  thread_local std::vector<double> closeness, goal;
  const NormalisedMap* normalised = map.normalised;
  if (normalised == nullptr || normalised->estimate.size() != cells ||
      normalised->uncertainty.size() != cells) {
    own.Assign(obstacles, map);
    normalised = &own;
  }
  const std::vector<double>& ev = normalised->estimate;
  const std::vector<double>& unc = normalised->uncertainty;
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

}  // namespace bionic::search
