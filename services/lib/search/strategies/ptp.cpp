// Point-to-point, the paper's comparison: SBS's goal choice, kept until the goal is reached, on a
// shortest walking route.
#include "search/planning_tools.h"
#include "search/strategy.h"

namespace bionic::search {
namespace {

class Ptp : public Strategy {
 public:
  AgentPlan Plan(PlanningTools& tools, AgentMemory* memory) override {
    const PlannerOptions& options = tools.options();
    const fields::ObstacleMask& obstacles = options.obstacles;
    const std::optional<Cell> previous =
        options.team.ptp_current_goal_term ? memory->goal : std::optional<Cell>();
    // The goal is kept until reached, unless another agent has come to hold it (goals restored
    // after a restart), it lies where this agent cannot walk, or it is off the free cells (a
    // goal restored from a malformed sample).
    if (!tools.CanKeep(memory->goal)) memory->goal = tools.ChooseGoal(previous, {});
    const auto route = [&](Cell goal) {
      if (options.ptp_route == PtpRoute::kLine) {
        PathResult line = StraightPath(obstacles, tools.here(), goal);
        if (line.found) return line;
      }
      return tools.WalkingRoute(goal);
    };
    PathResult path = route(*memory->goal);
    if (!path.found) {
      // Not reachable after all: choose again without it.
      std::vector<uint8_t> excluded(obstacles.blocked.size(), 0);
      excluded[tools.Index(*memory->goal)] = 1;
      memory->goal = tools.ChooseGoal(previous, excluded);
      path = route(*memory->goal);
    }
    return tools.StepAlong(*memory->goal, path.path);
  }
};

StatusOr<std::unique_ptr<Strategy>> MakePtp(const PlannerOptions&) {
  return std::unique_ptr<Strategy>(new Ptp());
}

}  // namespace

extern const StrategyInfo kPtpStrategy;
const StrategyInfo kPtpStrategy = {
    .name = "ptp",
    .label = "PtP",
    .summary = "point to point: SBS's goal, kept until reached, on a shortest route",
    .uses_map = true,
    .uses_weights = true,
    .make = MakePtp,
};

}  // namespace bionic::search
