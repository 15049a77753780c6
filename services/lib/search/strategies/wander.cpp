// The uninformed baseline: a correlated random walk that keeps its heading with probability
// PlannerOptions::wander_keep_heading and otherwise turns 45° left or right.
#include "core/random.h"
#include "search/planning_tools.h"
#include "search/strategy.h"

namespace bionic::search {
namespace {

const int kDc[8] = {1, 1, 0, -1, -1, -1, 0, 1};  // headings, 45° apart, counter-clockwise
const int kDr[8] = {0, 1, 1, 1, 0, -1, -1, -1};

class Wander : public Strategy {
 public:
  AgentPlan Plan(PlanningTools& tools, AgentMemory* memory) override {
    const Cell here = tools.here();
    const double keep = tools.options().wander_keep_heading;
    if (!memory->random) {
      memory->random = std::make_unique<Random>(memory->seed);
      memory->heading = static_cast<int>(memory->random->Below(8));
    }
    Random& random = *memory->random;
    const double u = random.Uniform();
    const double turn = (1.0 - keep) / 2.0;
    if (u >= keep) memory->heading += u < keep + turn ? 1 : 7;
    memory->heading %= 8;
    Cell neighbours[8];
    const int count = Neighbours(tools.obstacles(), here, neighbours);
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
};

StatusOr<std::unique_ptr<Strategy>> MakeWander(const PlannerOptions&) {
  return std::unique_ptr<Strategy>(new Wander());
}

}  // namespace

extern const StrategyInfo kWanderStrategy;
const StrategyInfo kWanderStrategy = {
    .name = "wander",
    .label = "Wander",
    .summary = "an uninformed correlated random walk",
    .make = MakeWander,
};

}  // namespace bionic::search
