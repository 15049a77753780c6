// What a session can make the kriging service hold, and the budget that bounds it: the gateway
// admits a session only while the sessions it already serves leave room for this one at its
// bounds (docs/geostatistics.md, "Capacity"), and the kriging service reports what it holds
// against the same budget.
#pragma once

#include <cstddef>
#include <string>

#include "core/grid.h"
#include "geostat/neighbourhood_options.h"

namespace bionic::session {

struct KrigingBudget {
  // Memory the kriging service may hold for the sessions it keeps, MiB. Its own code, DDS and
  // the operating system's share come on top (about 60 MB).
  size_t memory_mib = 4096;
  // The kriging service's switch to the moving neighbourhood: the same as its own
  // (KrigingSessionsOptions::local), so that the bounds here are the service's.
  geostat::LocalKrigingSwitch local;

  size_t memory_bytes() const { return memory_mib << 20; }
  bool IsValid(std::string* error) const;
};

// The most the kriging service holds for a session on `grid` at any count up to
// `max_readings` readings, bytes: its live kriging (geostat/kriging_footprint.h), the accepted
// samples with their index, and the map as it is built, handed to DDS and held in the writer's
// history.
size_t SessionKrigingBytesAtMost(const GridSpec& grid, size_t max_readings,
                                 const geostat::LocalKrigingSwitch& local);

// Bytes shown as MiB, rounded up: what a refusal and the health limit say.
inline size_t MibOf(size_t bytes) { return (bytes + (size_t{1} << 20) - 1) >> 20; }

}  // namespace bionic::session
