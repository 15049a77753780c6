// Score-Biased-Search, the paper's algorithm: the goal is the best cell by the SBS score, chosen
// again at every step, and the route to it bends through well-scoring cells.
#include <algorithm>

#include "search/planning_tools.h"
#include "search/strategy.h"

namespace bionic::search {
namespace {

class Sbs : public Strategy {
 public:
  AgentPlan Plan(PlanningTools& tools, AgentMemory* memory) override {
    const PlannerOptions& options = tools.options();
    const Cell goal = tools.ChooseGoal(memory->goal, {});
    memory->goal = goal;
    // Entering a cell costs 1/normalised score + step cost: routes bend through good cells.
    // With the partition binding the scores, another agent's region costs as much as the worst
    // cell. Per thread, so that a plan allocates nothing (study runs plan on several threads).
    thread_local std::vector<double> normalised, cost;
    NormaliseOverFree(options.obstacles, tools.score(), &normalised);
    const std::vector<int>& owner = tools.Regions();
    if (options.team.partition_scope == PartitionScope::kScores && !owner.empty()) {
      for (size_t g = 0; g < normalised.size(); ++g) {
        if (owner[g] != static_cast<int>(tools.self())) normalised[g] = 0.0;
      }
    }
    cost.resize(normalised.size());
    for (size_t g = 0; g < cost.size(); ++g) {
      cost[g] =
          1.0 / std::max(normalised[g], options.min_normalised_score) + options.weights.step_cost;
    }
    const PathResult path =
        ShortestPath(options.obstacles, cost, 1.0 + options.weights.step_cost, tools.here(), goal);
    return tools.StepAlong(goal, path.path);
  }
};

StatusOr<std::unique_ptr<Strategy>> MakeSbs(const PlannerOptions&) {
  return std::unique_ptr<Strategy>(new Sbs());
}

}  // namespace

extern const StrategyInfo kSbsStrategy;
const StrategyInfo kSbsStrategy = {
    .name = "sbs",
    .label = "SBS",
    .summary = "Score-Biased Search: the paper's algorithm",
    .uses_map = true,
    .uses_weights = true,
    .make = MakeSbs,
};

}  // namespace bionic::search
