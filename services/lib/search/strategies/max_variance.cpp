// Uncertainty sampling, the classic baseline of adaptive sampling: the goal is the cell of
// largest kriging variance in the agent's region, walked to by a shortest route and measured on
// the way; once reached, the next goal is chosen on the map of then. Chosen again at every step,
// the goal would jump between far corners as each refit moves the maximum, and the agent would
// walk back and forth. The variance is scaled to [0, 10] over the free cells (10 is the SBS
// uncertainty weight), so the team's separation penalty means what it means for SBS.
#include "search/planning_tools.h"
#include "search/strategy.h"

namespace bionic::search {
namespace {

class MaxVariance : public Strategy {
 public:
  AgentPlan Plan(PlanningTools& tools, AgentMemory* memory) override {
    const fields::ObstacleMask& obstacles = tools.obstacles();
    // The goal is kept until reached, unless another agent has come to hold it or it cannot be
    // walked to (a goal restored after a restart, a changed grid).
    if (tools.CanKeep(memory->goal)) {
      return tools.StepAlong(*memory->goal, tools.WalkingRoute(*memory->goal).path);
    }
    const std::vector<double>* normalised =
        tools.map().normalised != nullptr &&
                tools.map().normalised->uncertainty.size() == obstacles.blocked.size()
            ? &tools.map().normalised->uncertainty
            : nullptr;
    if (normalised == nullptr) {
      NormaliseOverFree(obstacles, *tools.map().uncertainty, &own_);
      normalised = &own_;
    }
    value_.resize(normalised->size());
    for (size_t g = 0; g < value_.size(); ++g) value_[g] = kScale * (*normalised)[g];
    const Cell goal = tools.BestCell(value_, {}).value_or(tools.here());
    memory->goal = goal;
    return tools.StepAlong(goal, tools.WalkingRoute(goal).path);
  }

 private:
  static constexpr double kScale = 10.0;
  std::vector<double> own_, value_;  // reused from plan to plan
};

StatusOr<std::unique_ptr<Strategy>> MakeMaxVariance(const PlannerOptions&) {
  return std::unique_ptr<Strategy>(new MaxVariance());
}

}  // namespace

extern const StrategyInfo kMaxVarianceStrategy;
const StrategyInfo kMaxVarianceStrategy = {
    .name = "max-variance",
    .label = "MaxVar",
    .summary = "uncertainty sampling: to the most uncertain cell of one's region, then the next",
    .uses_map = true,
    .make = MakeMaxVariance,
};

}  // namespace bionic::search
