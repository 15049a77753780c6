// The planner benchmark behind `bionic bench planner`: the cost of one agent's plan (score,
// partition, goal choice, A* route, step) on a 100 × 100 field, for several agent counts, as the
// study and the live planner call it. It prints figures; it asserts nothing.
#pragma once

#include <string>

#include <ostream>
#include <vector>

#include "core/status.h"

namespace bionic::bench {

struct PlannerBenchOptions {
  int grid_cells = 100;  // cells on a side
  std::vector<int> agents = {1, 4, 16};
  int steps = 40;     // lockstep time steps timed per agent count
  int sampled = 200;  // readings behind the synthetic uncertainty map
  uint64_t seed = 1;

  // Whether the options can be used; otherwise false, with "PlannerBenchOptions.<field> …" in
  // *error.
  bool IsValid(std::string* error) const;
};

Status RunPlannerBench(const PlannerBenchOptions& options, std::ostream& out);

}  // namespace bionic::bench
