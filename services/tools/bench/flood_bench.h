// `bionic bench flood`: whether a session is served in its own time. Starts kriging and the
// planner as processes on a private DDS domain; this process plays an honest session (a few
// agents, each sending a reading, waiting for the goal that answers it and walking there for a
// while before the next), first alone, then, in a session of its own again, beside a flooding
// session: one big grid and readings published as fast as a rate allows, anywhere in their
// cells (GPS positions). Both phases last as long as the flood (unless `alone_s` says how long
// alone), so that both honest sessions grow alike. It prints the honest round trip's p50/p95 in
// each, the flood's reading-to-map latency and the services' memory.
#pragma once

#include <ostream>
#include <string>

#include "core/status.h"

namespace bionic::bench {

struct FloodBenchOptions {
  int honest_agents = 4;
  int honest_grid_cells = 100;  // square grid of 1 m cells
  // Each phase times every honest round trip (after each agent's first) for as long as the
  // flood is sent, and at least this many.
  int samples = 200;
  // An honest agent's walk from its goal's arrival to its next reading (ms), as a person's.
  int honest_pause_ms = 250;
  int flood_readings = 20000;
  int flood_grid_cells = 500;  // square grid, 4 m cells: 250,000 cells
  double flood_rate_per_s = 100.0;
  int flood_agents = 20;  // the flood's readings come from this many agents in turn
  // How long the honest session is timed alone (s); 0: as long as the flood is sent. A slow
  // flood (a live session's pace) is sent for long, and its figure alone needs no more than
  // `samples` round trips.
  double alone_s = 0.0;
  // The kriging service's --map-mb-per-s (how fast a session's maps may go out); negative: its
  // default.
  double map_mb_per_s = -1.0;
  std::string executable;  // the bionic binary; empty: this one
  int domain_id = -1;      // -1: derived from the process id
  uint64_t seed = 1;

  // Whether the options can be used; otherwise false, with "FloodBenchOptions.<field> …" in *error.
  bool IsValid(std::string* error) const;
};

Status RunFloodBench(const FloodBenchOptions& options, std::ostream& out);

}  // namespace bionic::bench
