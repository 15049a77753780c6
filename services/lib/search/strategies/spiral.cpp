// The spiral baseline of the paper: one agent walks an outward spiral from the centre, sized so
// that it covers the grid in PlannerOptions::spiral_steps steps.
#include <algorithm>

#include "search/planning_tools.h"
#include "search/spiral.h"
#include "search/strategy.h"

namespace bionic::search {
namespace {

class Spiral : public Strategy {
 public:
  explicit Spiral(const PlannerOptions& options)
      : route_(SpiralRoute(options.obstacles.width, options.obstacles.height, options.spiral_steps,
                           options.spiral_whole_square)) {}

  AgentPlan Plan(PlanningTools& tools, AgentMemory* memory) override {
    const Cell here = tools.here();
    AgentPlan plan;
    const size_t next = std::min(static_cast<size_t>(memory->steps) + 1, route_.size() - 1);
    plan.next = route_[next];
    if (!tools.obstacles().Free(plan.next.col, plan.next.row) ||
        ChebyshevSteps(plan.next, here) > 1) {
      // The spiral is a baseline for open fields; off its curve the agent stays put.
      plan.next = here;
    }
    plan.goal = route_.back();
    plan.route.assign(route_.begin() + static_cast<long>(next), route_.end());
    return plan;
  }

 private:
  std::vector<Cell> route_;
};

StatusOr<std::unique_ptr<Strategy>> MakeSpiral(const PlannerOptions& options) {
  return std::unique_ptr<Strategy>(new Spiral(options));
}

}  // namespace

extern const StrategyInfo kSpiralStrategy;
const StrategyInfo kSpiralStrategy = {
    .name = "spiral",
    .label = "Spiral",
    .summary = "one person, an outward spiral from the centre",
    .single_agent = true,
    .starts_at_centre = true,
    .make = MakeSpiral,
};

}  // namespace bionic::search
