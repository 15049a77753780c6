// The season benchmark behind `bionic bench season`: how long the gateway's registry takes to
// come back after a restart with a season of ended sessions in its store, against a store with
// none, and what it republishes. It prints figures; it asserts nothing.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "core/status.h"

namespace bionic::bench {

struct SeasonBenchOptions {
  // Ended sessions in the store, one run each, after a first run with none.
  std::vector<int> ended = {1000};
  int readings = 50;  // readings per session (one person)
  int repeats = 5;    // restarts timed per run (the median is shown)
  // Where the stores are built; a tmpfs by default, so that building a season of journaled
  // readings does not wait on a disk sync per reading (the restart reads what was written).
  std::string dir = "/dev/shm";

  // Whether the options can be used; otherwise false, with "SeasonBenchOptions.<field> …" in
  // *error.
  bool IsValid(std::string* error) const;
};

Status RunSeasonBench(const SeasonBenchOptions& options, std::ostream& out);

}  // namespace bionic::bench
