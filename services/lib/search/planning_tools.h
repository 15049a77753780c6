// What a strategy plans with: one agent, its team and the map, plus the rules every strategy of
// this project shares (no two agents on one goal, the separation penalty, the partition of the
// field among the team, steps that never land on a cell another agent holds). A Planner makes
// one for each plan; strategies (strategy.h) take what they need from it.
#pragma once

#include <optional>
#include <vector>

#include "fields/obstacles.h"
#include "search/astar.h"
#include "search/cell.h"
#include "search/planner.h"
#include "search/score.h"

namespace bionic::search {

// What the planner computes once for its grid and shares with every plan.
struct PlanningGrid {
  explicit PlanningGrid(const PlannerOptions& options);

  PlannerOptions options;
  ScoreGeometry geometry;
  std::vector<double> uniform_cost;  // 1 per cell: A* by walking distance
  std::vector<int> component;        // connected component of every free cell (−1: blocked)
};

class PlanningTools {
 public:
  // `self` indexes `team`, which holds every live agent; `map` is the latest kriging map (or
  // geostat::ProxyMaps), checked against the grid by the planner for strategies that use it.
  PlanningTools(const PlanningGrid& grid, size_t self, const Team& team, const MapView& map);

  const PlannerOptions& options() const { return grid_->options; }
  const fields::ObstacleMask& obstacles() const { return grid_->options.obstacles; }
  const ScoreGeometry& geometry() const { return grid_->geometry; }
  size_t self() const { return self_; }
  const Team& team() const { return *team_; }
  const MapView& map() const { return *map_; }
  Cell here() const { return here_; }
  size_t here_index() const { return here_index_; }
  size_t Index(Cell c) const;
  Cell CellAt(size_t index) const;

  // Another agent stands on the cell or was sent to measure it next.
  bool Taken(Cell c) const;
  // Another agent holds the cell as its goal (a cell that is nobody else's goal may be chosen).
  bool OthersGoal(size_t index) const;
  // The agent can walk from where it stands to the free cell.
  bool Reachable(size_t index) const;
  // A goal the agent may keep walking to: set, not where it stands, a free cell of the grid it
  // can walk to, and nobody else's (a goal restored after a restart or from a malformed sample
  // may be none of these).
  bool CanKeep(const std::optional<Cell>& goal) const;
  // The score lost by a cell near another agent's goal, next cell or route (TeamRules).
  double SeparationPenalty(size_t index) const;
  // The agent index that owns each cell under the team's partition (TeamRules), computed on
  // first use; empty for a single agent.
  const std::vector<int>& Regions();
  bool InOwnRegion(size_t index);

  // The SBS score of every cell for this agent (score.h), computed by ChooseGoal; empty before.
  const std::vector<double>& score() const { return score_; }
  // The best cell for a goal by the SBS score with `current_goal`'s term: reachable, not where
  // the agent stands, nobody else's goal, not in `excluded` (a mask, may be empty), in the
  // agent's own region while that has one, with the separation penalty applied.
  Cell ChooseGoal(const std::optional<Cell>& current_goal, const std::vector<uint8_t>& excluded);
  // The best cell by `value` (larger is better, −∞ never) under the same rules as ChooseGoal.
  // Null when no cell qualifies, even outside the agent's region.
  std::optional<Cell> BestCell(const std::vector<double>& value,
                               const std::vector<uint8_t>& excluded);
  // A shortest walking route to `goal` (uniform cost A*), `here` first.
  PathResult WalkingRoute(Cell goal) const;
  // A step that always moves: toward the path's next cell, or to the best-scoring neighbour
  // when the agent already stands on its goal, and never onto a cell another agent holds
  // while another neighbour is free. `path` starts at `here` (as ShortestPath returns it).
  AgentPlan StepAlong(Cell goal, const std::vector<Cell>& path) const;

 private:
  std::optional<size_t> Best(const std::vector<double>& value, const std::vector<uint8_t>& excluded,
                             bool own_region);

  const PlanningGrid* grid_;
  size_t self_;
  const Team* team_;
  const MapView* map_;
  Cell here_;
  size_t here_index_ = 0;
  std::vector<double> score_;         // SBS score (−∞ on blocked cells); empty until computed
  std::vector<int> owner_;            // the partition; empty for a single agent
  std::vector<uint8_t> occupied_;     // cells another agent stands on or was sent to next
  std::vector<uint8_t> others_goal_;  // cells another agent holds as its goal
  std::vector<int> claim_distance_;   // Chebyshev cells to another's goal/next/route (capped)
};

}  // namespace bionic::search
