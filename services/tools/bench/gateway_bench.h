// `bionic bench gateway`: the gateway under a crowd of phones, on loopback. Starts the recorder
// (and by default kriging and planner) and the gateway as processes on a private DDS domain;
// this process plays the phones — each joins, keeps an event stream open and posts its
// readings over one keep-alive connection — and a few dashboards that follow every reading.
// Prints throughput and latencies, then checks that nothing was lost or doubled: every accepted
// reading is listed by the gateway, seen once by every dashboard and stored by the recorder,
// and (with planning) every phone receives the goal that answers its last reading.
#pragma once

#include <ostream>
#include <string>

#include "core/status.h"

namespace bionic::bench {

struct GatewayBenchOptions {
  int phones = 100;
  int readings_per_phone = 20;  // the run is bounded: phones × readings posts
  int dashboards = 4;           // event streams with the join token (plain HTTP on loopback)
  bool https = true;            // phones over HTTPS, as in the field; false: plain HTTP
  bool planning = true;         // also kriging and planner, and check each phone's last goal
  int grid_cells = 50;          // square field of `cell_size_m` cells
  double cell_size_m = 2.0;
  double timeout_s = 180;  // for everything to arrive after the last post
  std::string executable;  // the bionic binary; empty: this one
  int domain_id = -1;      // -1: derived from the process id
  uint64_t seed = 1;

  // Whether the options can be used; otherwise false, with "GatewayBenchOptions.<field> …" in
  // *error.
  bool IsValid(std::string* error) const;
};

// Fails (after printing what it measured) when anything was lost or doubled.
Status RunGatewayBench(const GatewayBenchOptions& options, std::ostream& out);

}  // namespace bionic::bench
