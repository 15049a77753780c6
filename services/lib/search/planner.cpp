#include "search/planner.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "search/planning_tools.h"

namespace bionic::search {

const char* PtpRouteName(PtpRoute r) { return r == PtpRoute::kLine ? "line" : "astar"; }

StatusOr<PtpRoute> ParsePtpRoute(const std::string& name) {
  if (name == "astar") return PtpRoute::kAStar;
  if (name == "line") return PtpRoute::kLine;
  return Status::InvalidArgument("unknown PtP route '" + name + "' (astar, line)");
}

const char* PartitionScopeName(PartitionScope s) {
  return s == PartitionScope::kScores ? "scores" : "goal";
}

StatusOr<PartitionScope> ParsePartitionScope(const std::string& name) {
  if (name == "scores") return PartitionScope::kScores;
  if (name == "goal") return PartitionScope::kGoal;
  return Status::InvalidArgument("unknown partition scope '" + name + "' (scores, goal)");
}

StatusOr<PartitionMetric> ParsePartitionMetric(const std::string& name) {
  if (name == "walking") return PartitionMetric::kWalking;
  if (name == "euclidean") return PartitionMetric::kEuclidean;
  return Status::InvalidArgument("unknown partition metric '" + name + "' (walking, euclidean)");
}

Team TeamAt(const std::vector<Cell>& cells) {
  Team team(cells.size());
  for (size_t k = 0; k < cells.size(); ++k) {
    team[k].seed = PartitionSeed::AtCentre(cells[k], std::to_string(k));
  }
  return team;
}

void TeamMember::Follow(const AgentPlan& plan) {
  seed = PartitionSeed::AtCentre(plan.next, seed.id);
  goal = plan.goal;
  next.reset();
  route.assign(plan.route.begin() + (plan.route.empty() ? 0 : 1), plan.route.end());
}

bool TeamRules::IsValid(std::string* error) const {
  if (separation_cells < 0 || separation_cells > 1000) {
    *error = "TeamRules.separation_cells must be in [0, 1000]";
    return false;
  }
  if (!(std::isfinite(separation_penalty) && separation_penalty >= 0.0)) {
    *error = "TeamRules.separation_penalty must be finite and ≥ 0";
    return false;
  }
  return true;
}

nlohmann::json TeamRules::ToJson() const {
  return {{"partition_metric", PartitionMetricName(partition_metric)},
          {"partition_scope", PartitionScopeName(partition_scope)},
          {"separation_cells", separation_cells},
          {"separation_penalty", separation_penalty},
          {"ptp_current_goal_term", ptp_current_goal_term}};
}

StatusOr<TeamRules> TeamRules::FromJson(const nlohmann::json& json) {
  TeamRules rules;
  if (!json.is_object()) return Status::InvalidArgument("team rules must be a JSON object");
  try {
    if (json.contains("partition_metric")) {
      StatusOr<PartitionMetric> m = ParsePartitionMetric(json.at("partition_metric"));
      if (!m.ok()) return m.status();
      rules.partition_metric = *m;
    }
    if (json.contains("partition_scope")) {
      StatusOr<PartitionScope> s = ParsePartitionScope(json.at("partition_scope"));
      if (!s.ok()) return s.status();
      rules.partition_scope = *s;
    }
    rules.separation_cells = json.value("separation_cells", rules.separation_cells);
    rules.separation_penalty = json.value("separation_penalty", rules.separation_penalty);
    rules.ptp_current_goal_term = json.value("ptp_current_goal_term", rules.ptp_current_goal_term);
  } catch (const nlohmann::json::exception& e) {
    return Status::InvalidArgument(std::string("team rules: ") + e.what());
  }
  std::string error;
  if (!rules.IsValid(&error)) return Status::InvalidArgument(error);
  return rules;
}

bool PlannerOptions::IsValid(std::string* error) const {
  const StrategyInfo* info = FindStrategy(strategy);
  if (info == nullptr) {
    *error = "PlannerOptions.strategy '" + strategy + "' is none of " + StrategyNameList();
    return false;
  }
  if (info->external) {
    *error = "PlannerOptions.strategy '" + strategy + "' is planned outside this planner";
    return false;
  }
  if (!strategy_options.is_object()) {
    *error = "PlannerOptions.strategy_options must be a JSON object";
    return false;
  }
  if (steps_per_agent < 0) {
    *error = "PlannerOptions.steps_per_agent must be ≥ 0";
    return false;
  }
  if (obstacles.width < 1 || obstacles.height < 1 ||
      obstacles.blocked.size() != static_cast<size_t>(obstacles.width) * obstacles.height) {
    *error = "PlannerOptions.obstacles must describe a grid of at least 1 × 1 cells";
    return false;
  }
  if (obstacles.BlockedCount() == obstacles.blocked.size()) {
    *error = "PlannerOptions.obstacles block every cell";
    return false;
  }
  if (!weights.IsValid(error)) return false;
  if (!(min_normalised_score > 0.0 && min_normalised_score <= 1.0)) {
    *error = "PlannerOptions.min_normalised_score must be in (0, 1]";
    return false;
  }
  if (spiral_steps < 1) {
    *error = "PlannerOptions.spiral_steps must be at least 1";
    return false;
  }
  if (!(wander_keep_heading >= 0.0 && wander_keep_heading <= 1.0)) {
    *error = "PlannerOptions.wander_keep_heading must be in [0, 1]";
    return false;
  }
  return team.IsValid(error);
}

Planner::Planner(std::unique_ptr<PlanningGrid> grid, const StrategyInfo* info,
                 std::unique_ptr<Strategy> strategy)
    : grid_(std::move(grid)), info_(info), strategy_(std::move(strategy)) {}

Planner::~Planner() = default;

const PlannerOptions& Planner::options() const { return grid_->options; }

StatusOr<std::unique_ptr<Planner>> Planner::Create(const PlannerOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument(error);
  const StrategyInfo* info = FindStrategy(options.strategy);
  StatusOr<std::unique_ptr<Strategy>> strategy = info->make(options);
  if (!strategy.ok()) return strategy.status().WithContext(std::string("strategy ") + info->name);
  return std::unique_ptr<Planner>(
      new Planner(std::make_unique<PlanningGrid>(options), info, std::move(strategy).value()));
}

StatusOr<AgentPlan> Planner::Plan(size_t self, const std::vector<Cell>& positions,
                                  const MapView& map, AgentMemory* memory) {
  return Plan(self, TeamAt(positions), map, memory);
}

StatusOr<AgentPlan> Planner::Plan(size_t self, const Team& team, const MapView& map,
                                  AgentMemory* memory) {
  if (self >= team.size()) return Status::InvalidArgument("agent index out of range");
  const fields::ObstacleMask& obstacles = grid_->options.obstacles;
  const Cell here = team[self].seed.cell;
  if (!obstacles.Free(here.col, here.row)) {
    return Status::InvalidArgument("agent stands on a blocked or outside cell (" +
                                   std::to_string(here.col) + ", " + std::to_string(here.row) +
                                   ")");
  }
  for (const TeamMember& m : team) {
    if (m.seed.cell.col < 0 || m.seed.cell.row < 0 || m.seed.cell.col >= obstacles.width ||
        m.seed.cell.row >= obstacles.height) {
      return Status::InvalidArgument("an agent of the team stands outside the grid");
    }
  }
  const size_t cells = obstacles.blocked.size();
  if (info_->uses_map) {
    if (map.estimate == nullptr || map.uncertainty == nullptr || map.estimate->size() != cells ||
        map.uncertainty->size() != cells) {
      return Status::InvalidArgument("the map does not match the planner's grid");
    }
  }
  PlanningTools tools(*grid_, self, team, map);
  AgentPlan plan = strategy_->Plan(tools, memory);
  ++memory->steps;
  return plan;
}

}  // namespace bionic::search
