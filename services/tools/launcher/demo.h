// `bionic demo`: the whole system on this machine with simulated agents. Every service runs as
// its own process on a private DDS domain (loopback only); this process creates the session,
// watches the topics, scores each map against the simulated truth, and prints progress.
#pragma once

#include <ostream>
#include <string>

#include "core/status.h"
#include "search/strategy.h"

namespace bionic::launcher {

struct DemoOptions {
  int agents = 4;
  uint64_t seed = 1;
  double duration_s = 60.0;  // wall seconds; 0 runs until Ctrl-C
  double time_scale = 8.0;   // simulated seconds per wall second
  std::string store_path;    // empty: DefaultStorePath()
  int domain_id = -1;        // -1: BIONIC_DOMAIN_ID, else one derived from the process id
  std::string strategy = search::kDefaultStrategy;
  // Where the simulated people start (SimSwarmOptions::start): centre, spread, edges, random.
  std::string start = "centre";
  // The field: 30 × 30 cells of 5 m (a 150 m square, the paper's field size), at the paper's
  // site in Branch Brook Park, Newark.
  int grid_cells = 30;
  double cell_size_m = 5.0;
  double origin_lat_deg = 40.7643;
  double origin_lon_deg = -74.1712;
  std::string log_dir;     // empty: DefaultDataDir()/logs/<session>
  std::string executable;  // the bionic binary for the children; empty: this one

  bool IsValid(std::string* error) const;
};

Status RunDemo(const DemoOptions& options, std::ostream& out);

}  // namespace bionic::launcher
