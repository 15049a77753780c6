#include "search/planner.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "search/astar.h"
#include "search/spiral.h"

namespace bionic::search {
namespace {

const int kDc[8] = {1, 1, 0, -1, -1, -1, 0, 1};  // headings, 45° apart, counter-clockwise
const int kDr[8] = {0, 1, 1, 1, 0, -1, -1, -1};

// Connected components of the free cells under the agents' moves (Neighbours): a goal in
// another component can never be reached. Blocked cells get −1.
std::vector<int> Components(const fields::ObstacleMask& obstacles) {
  std::vector<int> component(obstacles.blocked.size(), -1);
  std::vector<size_t> stack;
  Cell neighbours[8];
  int next = 0;
  for (size_t start = 0; start < component.size(); ++start) {
    if (obstacles.blocked[start] || component[start] >= 0) continue;
    component[start] = next;
    stack.push_back(start);
    while (!stack.empty()) {
      const size_t g = stack.back();
      stack.pop_back();
      const Cell c{static_cast<int>(g % obstacles.width), static_cast<int>(g / obstacles.width)};
      const int count = Neighbours(obstacles, c, neighbours);
      for (int k = 0; k < count; ++k) {
        const size_t n =
            static_cast<size_t>(neighbours[k].row) * obstacles.width + neighbours[k].col;
        if (component[n] < 0) {
          component[n] = next;
          stack.push_back(n);
        }
      }
    }
    ++next;
  }
  return component;
}

}  // namespace

const char* StrategyName(Strategy s) { return StrategyNameAt(static_cast<int>(s)); }

StatusOr<Strategy> ParseStrategy(const std::string& name) {
  std::string known;
  for (int i = 0; i < kStrategyCount; ++i) {
    if (name == kStrategyNames[i]) return static_cast<Strategy>(i);
    known += (i ? ", " : "") + std::string(kStrategyNames[i]);
  }
  return Status::InvalidArgument("unknown strategy '" + name + "' (" + known + ")");
}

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

Planner::Planner(const PlannerOptions& options) : options_(options), geometry_(options.obstacles) {
  if (options_.strategy == Strategy::kSpiral) {
    spiral_ = SpiralRoute(options_.obstacles.width, options_.obstacles.height,
                          options_.spiral_steps, options_.spiral_whole_square);
  }
  uniform_cost_.assign(options_.obstacles.blocked.size(), 1.0);
  component_ = Components(options_.obstacles);
}

StatusOr<std::unique_ptr<Planner>> Planner::Create(const PlannerOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument(error);
  return std::unique_ptr<Planner>(new Planner(options));
}

struct Planner::Context {
  size_t self = 0;
  const Team* team = nullptr;
  const MapView* map = nullptr;
  Cell here;
  size_t here_index = 0;
  std::vector<double> score;         // SBS score (−∞ on blocked cells); empty until computed
  std::vector<int> owner;            // the partition (Partition); empty for a single agent
  std::vector<uint8_t> occupied;     // cells another agent stands on or was sent to next
  std::vector<uint8_t> others_goal;  // cells another agent holds as its goal
  std::vector<int> claim_distance;   // Chebyshev cells to another's goal/next/route (capped)
};

StatusOr<AgentPlan> Planner::Plan(size_t self, const std::vector<Cell>& positions,
                                  const MapView& map, AgentMemory* memory) const {
  return Plan(self, TeamAt(positions), map, memory);
}

StatusOr<AgentPlan> Planner::Plan(size_t self, const Team& team, const MapView& map,
                                  AgentMemory* memory) const {
  if (self >= team.size()) return Status::InvalidArgument("agent index out of range");
  const fields::ObstacleMask& obstacles = options_.obstacles;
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
  if (options_.strategy == Strategy::kSbs || options_.strategy == Strategy::kPtp) {
    if (map.estimate == nullptr || map.uncertainty == nullptr || map.estimate->size() != cells ||
        map.uncertainty->size() != cells) {
      return Status::InvalidArgument("the map does not match the planner's grid");
    }
  }
  AgentPlan plan;
  switch (options_.strategy) {
    case Strategy::kSbs:
    case Strategy::kPtp: {
      Context context = Prepare(self, team, map);
      plan =
          options_.strategy == Strategy::kSbs ? PlanSbs(context, memory) : PlanPtp(context, memory);
      break;
    }
    case Strategy::kSpiral:
      plan = PlanSpiral(here, memory);
      break;
    case Strategy::kWander:
      plan = PlanWander(here, memory);
      break;
  }
  ++memory->steps;
  return plan;
}

Planner::Context Planner::Prepare(size_t self, const Team& team, const MapView& map) const {
  const fields::ObstacleMask& obstacles = options_.obstacles;
  const int w = obstacles.width, h = obstacles.height;
  Context c;
  c.self = self;
  c.team = &team;
  c.map = &map;
  c.here = team[self].seed.cell;
  c.here_index = static_cast<size_t>(c.here.row) * w + c.here.col;
  if (team.size() < 2) return c;
  const size_t cells = obstacles.blocked.size();
  c.occupied.assign(cells, 0);
  c.others_goal.assign(cells, 0);
  const int reach = options_.team.separation_penalty > 0.0 ? options_.team.separation_cells : 0;
  if (reach > 0) c.claim_distance.assign(cells, reach);
  auto inside = [&](const Cell& x) { return x.col >= 0 && x.row >= 0 && x.col < w && x.row < h; };
  auto index = [&](const Cell& x) { return static_cast<size_t>(x.row) * w + x.col; };
  auto claim = [&](const Cell& x) {
    if (reach == 0 || !inside(x)) return;
    for (int r = std::max(0, x.row - reach + 1); r <= std::min(h - 1, x.row + reach - 1); ++r) {
      for (int col = std::max(0, x.col - reach + 1); col <= std::min(w - 1, x.col + reach - 1);
           ++col) {
        int& d = c.claim_distance[static_cast<size_t>(r) * w + col];
        d = std::min(d, ChebyshevSteps(x, Cell{col, r}));
      }
    }
  };
  for (size_t k = 0; k < team.size(); ++k) {
    if (k == self) continue;
    const TeamMember& m = team[k];
    c.occupied[index(m.seed.cell)] = 1;
    if (m.next && inside(*m.next)) {
      c.occupied[index(*m.next)] = 1;
      claim(*m.next);
    }
    if (m.goal && inside(*m.goal)) {
      c.others_goal[index(*m.goal)] = 1;
      claim(*m.goal);
    }
    for (const Cell& x : m.route) claim(x);
  }
  return c;
}

void Planner::Partition(Context& c) const {
  if (c.team->size() < 2 || !c.owner.empty()) return;
  std::vector<PartitionSeed> seeds;
  seeds.reserve(c.team->size());
  for (const TeamMember& m : *c.team) seeds.push_back(m.seed);
  c.owner = PartitionCells(options_.obstacles, seeds, options_.team.partition_metric);
}

Cell Planner::ChooseGoal(Context& c, const std::optional<Cell>& current_goal,
                         const std::vector<uint8_t>& excluded) const {
  const fields::ObstacleMask& obstacles = options_.obstacles;
  Partition(c);
  ComputeScore(geometry_, *c.map, c.here, current_goal, options_.weights, &c.score);
  const int reach = options_.team.separation_cells;
  // The agent has just measured where it stands, so that cell is never its goal: choosing it
  // would make the agent step off and straight back. Nor is a cell another agent holds, or one
  // it cannot walk to.
  auto best_of = [&](bool own_region) -> std::optional<size_t> {
    std::optional<size_t> best;
    double best_score = -std::numeric_limits<double>::infinity();
    for (size_t g = 0; g < c.score.size(); ++g) {
      if (obstacles.blocked[g] || g == c.here_index || component_[g] != component_[c.here_index])
        continue;
      if (!c.others_goal.empty() && c.others_goal[g]) continue;
      if (!excluded.empty() && excluded[g]) continue;
      if (own_region && !c.owner.empty() && c.owner[g] != static_cast<int>(c.self)) continue;
      double s = c.score[g];
      if (!c.claim_distance.empty() && c.claim_distance[g] < reach) {
        s -= options_.team.separation_penalty *
             (1.0 - static_cast<double>(c.claim_distance[g]) / reach);
      }
      if (s > best_score) {
        best_score = s;
        best = g;
      }
    }
    return best;
  };
  std::optional<size_t> best = best_of(true);
  // A region with nothing else to offer (it is this one cell, or walled off): the whole field.
  if (!best) best = best_of(false);
  if (!best) return c.here;
  return Cell{static_cast<int>(*best % obstacles.width), static_cast<int>(*best / obstacles.width)};
}

AgentPlan Planner::StepAlong(const Context& c, Cell goal, const std::vector<Cell>& path) const {
  const fields::ObstacleMask& obstacles = options_.obstacles;
  auto index = [&](const Cell& x) { return static_cast<size_t>(x.row) * obstacles.width + x.col; };
  auto taken = [&](const Cell& x) { return !c.occupied.empty() && c.occupied[index(x)] != 0; };
  Cell neighbours[8];
  const int count = Neighbours(obstacles, c.here, neighbours);
  AgentPlan plan;
  plan.goal = goal;
  plan.next = c.here;
  if (path.size() >= 2) {
    if (!taken(path[1])) {
      plan.route.assign(path.begin() + 1, path.end());
      plan.next = plan.route.front();
      return plan;
    }
    // Someone holds the route's next cell: the free neighbour closest to where the route goes
    // after it (ties: the better score, then the fixed neighbour order).
    const Cell toward = path.size() >= 3 ? path[2] : goal;
    int best = -1;
    std::pair<int, double> best_key{std::numeric_limits<int>::max(), 0.0};
    for (int k = 0; k < count; ++k) {
      if (taken(neighbours[k])) continue;
      const double s = c.score.empty() ? 0.0 : c.score[index(neighbours[k])];
      const std::pair<int, double> key{ChebyshevSteps(neighbours[k], toward), -s};
      if (best < 0 || key < best_key) {
        best = k;
        best_key = key;
      }
    }
    if (best < 0) {
      plan.blocked = true;
      plan.route.assign(path.begin() + 1, path.end());
      plan.next = plan.route.front();
      return plan;
    }
    plan.detoured = true;
    plan.next = neighbours[best];
    plan.route.push_back(plan.next);
    plan.route.insert(plan.route.end(), path.begin() + (path.size() >= 3 ? 2 : 1), path.end());
    if (plan.route.size() >= 2 && plan.route[1] == plan.next) plan.route.erase(plan.route.begin());
    return plan;
  }
  // Standing on the goal: every time step is a move, so take the best neighbour, a free one
  // while there is one.
  for (bool allow_taken : {false, true}) {
    double best = -std::numeric_limits<double>::infinity();
    bool found = false;
    for (int k = 0; k < count; ++k) {
      if (!allow_taken && taken(neighbours[k])) continue;
      const double s = c.score.empty() ? -static_cast<double>(k) : c.score[index(neighbours[k])];
      if (s > best) {
        best = s;
        plan.next = neighbours[k];
        found = true;
      }
    }
    if (found) {
      plan.blocked = allow_taken;
      break;
    }
  }
  plan.route = {plan.next};
  return plan;
}

AgentPlan Planner::PlanSbs(Context& c, AgentMemory* memory) const {
  const Cell goal = ChooseGoal(c, memory->goal, {});
  memory->goal = goal;
  // Entering a cell costs 1/normalised score + step cost: routes bend through good cells. With
  // the partition binding the scores, another agent's region costs as much as the worst cell.
  // Per thread, so that a plan allocates nothing (study runs plan on several threads).
  thread_local std::vector<double> normalised, cost;
  NormaliseOverFree(options_.obstacles, c.score, &normalised);
  if (options_.team.partition_scope == PartitionScope::kScores && !c.owner.empty()) {
    for (size_t g = 0; g < normalised.size(); ++g) {
      if (c.owner[g] != static_cast<int>(c.self)) normalised[g] = 0.0;
    }
  }
  cost.resize(normalised.size());
  for (size_t g = 0; g < cost.size(); ++g) {
    cost[g] =
        1.0 / std::max(normalised[g], options_.min_normalised_score) + options_.weights.step_cost;
  }
  const PathResult path =
      ShortestPath(options_.obstacles, cost, 1.0 + options_.weights.step_cost, c.here, goal);
  return StepAlong(c, goal, path.path);
}

AgentPlan Planner::PlanPtp(Context& c, AgentMemory* memory) const {
  const fields::ObstacleMask& obstacles = options_.obstacles;
  auto index = [&](const Cell& x) { return static_cast<size_t>(x.row) * obstacles.width + x.col; };
  const std::optional<Cell> previous =
      options_.team.ptp_current_goal_term ? memory->goal : std::optional<Cell>();
  // The goal is kept until reached, unless another agent has come to hold it (goals restored
  // after a restart), it lies where this agent cannot walk, or it is off the free cells (a goal
  // restored from a malformed sample).
  const bool keep = memory->goal && *memory->goal != c.here &&
                    obstacles.Free(memory->goal->col, memory->goal->row) &&
                    component_[index(*memory->goal)] == component_[c.here_index] &&
                    (c.others_goal.empty() || !c.others_goal[index(*memory->goal)]);
  if (!keep) memory->goal = ChooseGoal(c, previous, {});
  const auto route = [&](Cell goal) {
    if (options_.ptp_route == PtpRoute::kLine) {
      PathResult line = StraightPath(obstacles, c.here, goal);
      if (line.found) return line;
    }
    return ShortestPath(obstacles, uniform_cost_, 1.0, c.here, goal);
  };
  PathResult path = route(*memory->goal);
  if (!path.found) {
    // Not reachable after all: choose again without it.
    std::vector<uint8_t> excluded(obstacles.blocked.size(), 0);
    excluded[index(*memory->goal)] = 1;
    memory->goal = ChooseGoal(c, previous, excluded);
    path = route(*memory->goal);
  }
  return StepAlong(c, *memory->goal, path.path);
}

AgentPlan Planner::PlanSpiral(Cell here, AgentMemory* memory) const {
  AgentPlan plan;
  const size_t next = std::min(static_cast<size_t>(memory->steps) + 1, spiral_.size() - 1);
  plan.next = spiral_[next];
  if (!options_.obstacles.Free(plan.next.col, plan.next.row) ||
      ChebyshevSteps(plan.next, here) > 1) {
    // The spiral is a baseline for open fields; off its curve the agent stays put.
    plan.next = here;
  }
  plan.goal = spiral_.back();
  plan.route.assign(spiral_.begin() + static_cast<long>(next), spiral_.end());
  return plan;
}

AgentPlan Planner::PlanWander(Cell here, AgentMemory* memory) const {
  if (!memory->random) {
    memory->random = std::make_unique<Random>(memory->seed);
    memory->heading = static_cast<int>(memory->random->Below(8));
  }
  Random& random = *memory->random;
  const double u = random.Uniform();
  const double turn = (1.0 - options_.wander_keep_heading) / 2.0;
  if (u >= options_.wander_keep_heading)
    memory->heading += u < options_.wander_keep_heading + turn ? 1 : 7;
  memory->heading %= 8;
  Cell neighbours[8];
  const int count = Neighbours(options_.obstacles, here, neighbours);
  AgentPlan plan;
  plan.next = here;
  const Cell ahead{here.col + kDc[memory->heading], here.row + kDr[memory->heading]};
  bool ok = false;
  for (int k = 0; k < count; ++k) ok |= neighbours[k] == ahead;
  if (ok) {
    plan.next = ahead;
  } else if (count > 0) {
    // A wall ahead: bounce off in a random open direction.
    plan.next = neighbours[random.Below(static_cast<uint64_t>(count))];
    for (int d = 0; d < 8; ++d) {
      if (here.col + kDc[d] == plan.next.col && here.row + kDr[d] == plan.next.row) {
        memory->heading = d;
      }
    }
  }
  plan.goal = plan.next;
  plan.route = {plan.next};
  return plan;
}

}  // namespace bionic::search
