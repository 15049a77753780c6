// Planning one agent's next step, for every strategy of the study and the live planner. A plan
// needs the current map and what is known of the others (where they stand, their goals, where
// they were sent next), never their moves: the study calls it for each agent in turn within a
// lockstep time step (or, with --time async, for one agent after each of its readings), the
// live planner whenever one agent's reading has been kriged.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/random.h"
#include "core/status.h"
#include "fields/obstacles.h"
#include "search/cell.h"
#include "search/partition.h"
#include "search/score.h"
#include "search/strategy.h"

namespace bionic::search {

// Where the partition restricts an agent (SBS; PtP restricts only its goal, as the paper says).
enum class PartitionScope {
  // Each agent's score is the field's score in its own region and floored outside it, and both
  // the goal and the A* route cost use it, so routes stay in the region too (the paper:
  // "partitioning ... by modifying the per-agent scores", and A* costs come from the scores).
  kScores,
  // Only the goal is chosen in the region; routes use the whole field's score.
  kGoal,
};

// How PtP walks to its goal.
enum class PtpRoute {
  kAStar,  // a shortest path by uniform-cost A*, replanned every step
  kLine,   // the straight line (StraightPath), A* where the line is blocked: no revisits
};
const char* PtpRouteName(PtpRoute r);
StatusOr<PtpRoute> ParsePtpRoute(const std::string& name);  // "astar" or "line"

const char* PartitionScopeName(PartitionScope s);
StatusOr<PartitionScope> ParsePartitionScope(const std::string& name);
StatusOr<PartitionMetric> ParsePartitionMetric(const std::string& name);

struct AgentPlan;

// What the planner knows of one live agent when it plans any of them.
struct TeamMember {
  PartitionSeed seed;        // where it stands: cell, position in cell units, id
  std::optional<Cell> goal;  // its current goal, if it has one
  std::optional<Cell> next;  // the cell it has been sent to measure next, if not there yet
  std::vector<Cell> route;   // the rest of its route (may be cut short or empty)

  // The agent took `plan`'s step at once (the study): it stands at the centre of plan.next,
  // holds plan.goal, and the rest of the route lies ahead.
  void Follow(const AgentPlan& plan);
};
using Team = std::vector<TeamMember>;

// Agents at their cells' centres with nothing else known (ids are their indices).
Team TeamAt(const std::vector<Cell>& cells);

// How agents are kept apart: the same rules in the study and in the live planner.
struct TeamRules {
  // How the field is divided among the agents (see partition.h) and where the division binds.
  PartitionMetric partition_metric = PartitionMetric::kWalking;
  PartitionScope partition_scope = PartitionScope::kScores;
  // A goal closer than this (Chebyshev, cells) to another agent's goal, next cell or route
  // loses `separation_penalty` × (1 − d / separation_cells) of its score: at 10 (the uncertainty
  // weight) a cell on another's route is worth no more than a measured one, and 3 cells keep two
  // people's next readings out of each other's way without pushing goals off small regions.
  // 0 turns the penalty off. No two agents ever hold the same goal (a rule, not a penalty).
  int separation_cells = 3;
  double separation_penalty = 10.0;
  // PtP chooses goals "with the same strategy as used in our full algorithm" (the paper),
  // current-goal term included; false leaves the term out (the rule before).
  bool ptp_current_goal_term = true;

  bool IsValid(std::string* error) const;
  nlohmann::json ToJson() const;
  static StatusOr<TeamRules> FromJson(const nlohmann::json& json);
};

struct PlannerOptions {
  fields::ObstacleMask obstacles;
  // A registered strategy's name (strategy.h); not an external one.
  std::string strategy = kDefaultStrategy;
  // The strategy's own options, a JSON object its StrategyInfo::make reads.
  nlohmann::json strategy_options = nlohmann::json::object();
  // Plans one agent makes in all (the study's steps per agent, a session's reading budget);
  // 0: not known. Strategies that lay out a whole survey size it by this.
  int steps_per_agent = 0;
  SbsWeights weights;
  // 1/score is taken with the normalised score floored here, so the worst cell costs 1000.
  double min_normalised_score = 1e-3;
  // Spiral: steps the spiral is sized for (it covers the domain in this many), and whether it
  // reaches the corners of the grid (true) or stops at the inscribed circle (false).
  int spiral_steps = 800;
  bool spiral_whole_square = false;
  PtpRoute ptp_route = PtpRoute::kAStar;
  // Wander: probability of keeping the heading at each step (else turn 45° left or right).
  double wander_keep_heading = 0.7;
  TeamRules team;

  bool IsValid(std::string* error) const;
};

// What the planner remembers about one agent between its plans.
struct AgentMemory {
  std::optional<Cell> goal;  // current goal (SBS, PtP)
  int steps = 0;             // plans made so far (spiral position)
  int heading = 0;           // wander: one of 8 directions
  uint64_t seed = 1;         // wander: per-agent random stream
  std::unique_ptr<Random> random;
  std::unique_ptr<StrategyState> state;  // whatever else the agent's strategy keeps
};

struct AgentPlan {
  Cell next;                // the cell to move to and measure in (one step)
  Cell goal;                // where the route leads
  std::vector<Cell> route;  // remaining route, `next` first
  // The route's next cell was taken (another agent stands there or was sent there), so the
  // agent steps to another free neighbour instead.
  bool detoured = false;
  // Every neighbour was taken: the agent steps where another is anyway.
  bool blocked = false;
};

struct PlanningGrid;

class Planner {
 public:
  static StatusOr<std::unique_ptr<Planner>> Create(const PlannerOptions& options);
  ~Planner();

  // Plans agent `self` (an index into `team`, which holds every live agent). `map` is the latest
  // kriging map, or geostat::ProxyMaps before one exists. The entry of `self` gives only its
  // position; its goal is in `memory`. One planner serves one run or session: calls do not
  // overlap.
  StatusOr<AgentPlan> Plan(size_t self, const Team& team, const MapView& map, AgentMemory* memory);
  // The same for agents at their cells' centres with no goals known (TeamAt).
  StatusOr<AgentPlan> Plan(size_t self, const std::vector<Cell>& positions, const MapView& map,
                           AgentMemory* memory);

  const PlannerOptions& options() const;
  const StrategyInfo& strategy() const { return *info_; }

 private:
  Planner(std::unique_ptr<PlanningGrid> grid, const StrategyInfo* info,
          std::unique_ptr<Strategy> strategy);

  std::unique_ptr<PlanningGrid> grid_;
  const StrategyInfo* info_;
  std::unique_ptr<Strategy> strategy_;
};

}  // namespace bionic::search
