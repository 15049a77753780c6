// `bionic bench latency`: the live loop's reading-to-next-goal latency. Starts the recorder,
// kriging and planner as processes on a private DDS domain; this process plays N agents that
// each send a reading, wait for the goal answering it, and send the next (asynchronously, each
// at its own pace), and times each round trip at a few numbers of readings.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "core/status.h"

namespace bionic::bench {

struct LatencyBenchOptions {
  std::vector<int> agents = {4, 16};
  std::vector<int> at_readings = {100, 800};  // measure around these session sizes
  int samples = 100;                          // round trips timed at each size
  int grid_cells = 100;                       // square grid of 1 m cells
  std::string executable;                     // the bionic binary; empty: this one
  int domain_id = -1;                         // -1: derived from the process id
  uint64_t seed = 1;
  // Readings anywhere in their cell (as GPS positions are), not at its centre (as simulated
  // agents' are): the kriging service then keeps a row of covariances per reading.
  bool off_centre = false;

  // Whether the options can be used; otherwise false, with "LatencyBenchOptions.<field> …" in
  // *error.
  bool IsValid(std::string* error) const;
};

Status RunLatencyBench(const LatencyBenchOptions& options, std::ostream& out);

}  // namespace bionic::bench
