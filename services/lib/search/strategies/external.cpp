// A session planned outside this project: whichever DDS participant publishes its
// GoalAssignments plans it, and this project's planner stays silent for it. The contract (the
// topics, keys, QoS, and that every reading is answered by a goal naming it) and a worked
// example against CycloneDDS are in docs/extending.md.
#include "search/strategy.h"

namespace bionic::search {

extern const StrategyInfo kExternalStrategy;
const StrategyInfo kExternalStrategy = {
    .name = "external",
    .label = "External",
    .summary = "planned by a program outside the project (docs/extending.md)",
    .external = true,
};

}  // namespace bionic::search
