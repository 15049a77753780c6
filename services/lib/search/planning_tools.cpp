#include "search/planning_tools.h"

#include <algorithm>
#include <limits>

#include "search/partition.h"

namespace bionic::search {
namespace {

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

PlanningGrid::PlanningGrid(const PlannerOptions& planner_options)
    : options(planner_options),
      geometry(planner_options.obstacles),
      uniform_cost(planner_options.obstacles.blocked.size(), 1.0),
      component(Components(planner_options.obstacles)) {}

PlanningTools::PlanningTools(const PlanningGrid& grid, size_t self, const Team& team,
                             const MapView& map)
    : grid_(&grid), self_(self), team_(&team), map_(&map), here_(team[self].seed.cell) {
  const fields::ObstacleMask& mask = obstacles();
  const int w = mask.width, h = mask.height;
  here_index_ = Index(here_);
  if (team.size() < 2) return;
  const size_t cells = mask.blocked.size();
  occupied_.assign(cells, 0);
  others_goal_.assign(cells, 0);
  const TeamRules& rules = options().team;
  const int reach = rules.separation_penalty > 0.0 ? rules.separation_cells : 0;
  if (reach > 0) claim_distance_.assign(cells, reach);
  auto inside = [&](const Cell& x) { return x.col >= 0 && x.row >= 0 && x.col < w && x.row < h; };
  auto claim = [&](const Cell& x) {
    if (reach == 0 || !inside(x)) return;
    for (int r = std::max(0, x.row - reach + 1); r <= std::min(h - 1, x.row + reach - 1); ++r) {
      for (int col = std::max(0, x.col - reach + 1); col <= std::min(w - 1, x.col + reach - 1);
           ++col) {
        int& d = claim_distance_[static_cast<size_t>(r) * w + col];
        d = std::min(d, ChebyshevSteps(x, Cell{col, r}));
      }
    }
  };
  for (size_t k = 0; k < team.size(); ++k) {
    if (k == self) continue;
    const TeamMember& m = team[k];
    occupied_[Index(m.seed.cell)] = 1;
    if (m.next && inside(*m.next)) {
      occupied_[Index(*m.next)] = 1;
      claim(*m.next);
    }
    if (m.goal && inside(*m.goal)) {
      others_goal_[Index(*m.goal)] = 1;
      claim(*m.goal);
    }
    for (const Cell& x : m.route) claim(x);
  }
}

size_t PlanningTools::Index(Cell c) const {
  return static_cast<size_t>(c.row) * obstacles().width + c.col;
}

Cell PlanningTools::CellAt(size_t index) const {
  const int w = obstacles().width;
  return Cell{static_cast<int>(index % w), static_cast<int>(index / w)};
}

bool PlanningTools::Taken(Cell c) const { return !occupied_.empty() && occupied_[Index(c)] != 0; }

bool PlanningTools::OthersGoal(size_t index) const {
  return !others_goal_.empty() && others_goal_[index] != 0;
}

bool PlanningTools::Reachable(size_t index) const {
  return grid_->component[index] >= 0 && grid_->component[index] == grid_->component[here_index_];
}

bool PlanningTools::CanKeep(const std::optional<Cell>& goal) const {
  return goal && *goal != here_ && obstacles().Free(goal->col, goal->row) &&
         Reachable(Index(*goal)) && !OthersGoal(Index(*goal));
}

double PlanningTools::SeparationPenalty(size_t index) const {
  const int reach = options().team.separation_cells;
  if (claim_distance_.empty() || claim_distance_[index] >= reach) return 0.0;
  return options().team.separation_penalty *
         (1.0 - static_cast<double>(claim_distance_[index]) / reach);
}

const std::vector<int>& PlanningTools::Regions() {
  if (team_->size() < 2 || !owner_.empty()) return owner_;
  std::vector<PartitionSeed> seeds;
  seeds.reserve(team_->size());
  for (const TeamMember& m : *team_) seeds.push_back(m.seed);
  owner_ = PartitionCells(obstacles(), seeds, options().team.partition_metric);
  return owner_;
}

bool PlanningTools::InOwnRegion(size_t index) {
  const std::vector<int>& owner = Regions();
  return owner.empty() || owner[index] == static_cast<int>(self_);
}

std::optional<size_t> PlanningTools::Best(const std::vector<double>& value,
                                          const std::vector<uint8_t>& excluded, bool own_region) {
  const fields::ObstacleMask& mask = obstacles();
  const std::vector<int>& owner = Regions();
  const std::vector<int>& component = grid_->component;
  const int here_component = component[here_index_];
  const int self = static_cast<int>(self_);
  const int reach = options().team.separation_cells;
  const double penalty = options().team.separation_penalty;
  // The agent has just measured where it stands, so that cell is never its goal: choosing it
  // would make the agent step off and straight back. Nor is a cell another agent holds, or one
  // it cannot walk to. (The loop runs over every cell at every plan: it stays plain.)
  std::optional<size_t> best;
  double best_value = -std::numeric_limits<double>::infinity();
  for (size_t g = 0; g < value.size(); ++g) {
    if (mask.blocked[g] || g == here_index_ || component[g] != here_component) continue;
    if (!others_goal_.empty() && others_goal_[g]) continue;
    if (!excluded.empty() && excluded[g]) continue;
    if (own_region && !owner.empty() && owner[g] != self) continue;
    double v = value[g];
    if (!claim_distance_.empty() && claim_distance_[g] < reach) {
      v -= penalty * (1.0 - static_cast<double>(claim_distance_[g]) / reach);
    }
    if (v > best_value) {
      best_value = v;
      best = g;
    }
  }
  return best;
}

std::optional<Cell> PlanningTools::BestCell(const std::vector<double>& value,
                                            const std::vector<uint8_t>& excluded) {
  std::optional<size_t> best = Best(value, excluded, true);
  // A region with nothing else to offer (it is this one cell, or walled off): the whole field.
  if (!best) best = Best(value, excluded, false);
  if (!best) return std::nullopt;
  return CellAt(*best);
}

Cell PlanningTools::ChooseGoal(const std::optional<Cell>& current_goal,
                               const std::vector<uint8_t>& excluded) {
  Regions();
  ComputeScore(geometry(), *map_, here_, current_goal, options().weights, &score_);
  return BestCell(score_, excluded).value_or(here_);
}

PathResult PlanningTools::WalkingRoute(Cell goal) const {
  return ShortestPath(obstacles(), grid_->uniform_cost, 1.0, here_, goal);
}

AgentPlan PlanningTools::StepAlong(Cell goal, const std::vector<Cell>& path) const {
  Cell neighbours[8];
  const int count = Neighbours(obstacles(), here_, neighbours);
  AgentPlan plan;
  plan.goal = goal;
  plan.next = here_;
  if (path.size() >= 2) {
    if (!Taken(path[1])) {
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
      if (Taken(neighbours[k])) continue;
      const double s = score_.empty() ? 0.0 : score_[Index(neighbours[k])];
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
      if (!allow_taken && Taken(neighbours[k])) continue;
      const double s = score_.empty() ? -static_cast<double>(k) : score_[Index(neighbours[k])];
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

}  // namespace bionic::search
