// Score-Biased-Search: the score map of the paper's Search Algorithm section (the partition is
// in partition.h, the goal choice in planner.h). All quantities are in cells and normalised
// over the free cells.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "fields/obstacles.h"
#include "search/cell.h"

namespace bionic::search {

// The paper's weights (its parameter selection found these best).
struct SbsWeights {
  double expected_value = 1.0;        // × normalised kriging estimate
  double uncertainty = 10.0;          // × normalised kriging variance
  double prefer_center = 0.1;         // × (1 − normalised distance to the domain centre)
  double prefer_closeness = 0.1;      // × (1 − normalised distance to the agent)
  double prefer_current_goal = 10.0;  // × (1 − normalised distance to the agent's current goal)
  double step_cost = 0.01;            // added to 1/score for every cell an A* route enters

  // The paper: prefer_current_goal = 10 for 1–2 agents, 1 for 4 and more.
  static SbsWeights PaperDefaults(int agents);
  bool IsValid(std::string* error) const;
};

// What the score is computed from: a map of the whole grid, row-major from row 0.
struct NormalisedMap;
struct MapView {
  const std::vector<double>* estimate = nullptr;
  const std::vector<double>* uncertainty = nullptr;  // kriging variance (≥ 0)
  // Optional: both maps normalised over the free cells, made once when one map serves the plans
  // of a whole team (a study's time step). Null: every plan normalises them itself.
  const NormalisedMap* normalised = nullptr;
};

// Values in [0, 1] over the free cells: (v − min) / (max − min); 0 where all are equal.
// Blocked cells get 0.
std::vector<double> NormaliseOverFree(const fields::ObstacleMask& obstacles,
                                      const std::vector<double>& values);
// The same into `out`, reusing its storage (plans run every step: no allocation per plan).
void NormaliseOverFree(const fields::ObstacleMask& obstacles, const std::vector<double>& values,
                       std::vector<double>* out);

// A map's estimate and uncertainty, each normalised over the free cells (NormaliseOverFree).
struct NormalisedMap {
  std::vector<double> estimate, uncertainty;
  // Normalises `map`'s two maps, reusing this object's storage.
  void Assign(const fields::ObstacleMask& obstacles, const MapView& map);
};

// Precomputed geometry of a grid: the centre term.
class ScoreGeometry {
 public:
  explicit ScoreGeometry(const fields::ObstacleMask& obstacles);
  const fields::ObstacleMask& obstacles() const { return obstacles_; }
  // 1 − d(cell, centre) / max over free cells of that distance.
  const std::vector<double>& centre_term() const { return centre_term_; }
  // 1 − d(cell, from) / max over free cells, into `out`.
  void ClosenessTerm(Cell from, std::vector<double>* out) const;

 private:
  fields::ObstacleMask obstacles_;
  std::vector<double> centre_term_;
  // The distance between two cells by their offset (dc, dr), at
  // (dr + height − 1) × (2 width − 1) + dc + width − 1: the closeness terms without a square
  // root per cell and plan.
  std::vector<double> offset_distance_;
  bool open_field_ = false;  // no blocked cell: the farthest free cell is a corner
};

// score = Σ weight × term, for every cell (blocked cells: −∞).
void ComputeScore(const ScoreGeometry& geometry, const MapView& map, Cell agent,
                  const std::optional<Cell>& current_goal, const SbsWeights& weights,
                  std::vector<double>* score);

}  // namespace bionic::search
