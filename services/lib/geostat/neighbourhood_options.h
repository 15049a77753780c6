// The options of a moving neighbourhood and of a live session's switch to one, apart from the
// engines, so that code that only reasons about them (the gateway's admission of sessions)
// does not take in the linear algebra.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>

namespace bionic::geostat {

struct NeighbourhoodOptions {
  // The nearest locations each cell is kriged from (gstat's nmax), 1 to kMaxNeighbours.
  size_t nmax = 64;
  // Only locations within this distance of the cell, metres (gstat's maxdist, inclusive);
  // infinity: no limit.
  double maxdist_m = std::numeric_limits<double>::infinity();
  static constexpr size_t kMaxNeighbours = 1024;

  bool IsValid(std::string* error) const;
};

// When a live session's maps are kriged in a moving neighbourhood instead of from every reading.
struct LocalKrigingSwitch {
  // From this many readings on; 0: not by count. Below it (and the memory budget) the study's
  // sessions, up to 800 readings, stay global.
  size_t from_readings = 2000;
  // Or as soon as the global engine would hold more than this many bytes after the next step
  // (OrdinaryKriging::MemoryBytesAfterAdding: its factor, and covariances with every cell for
  // each new reading); 0: not by memory. Readings at free positions keep covariances only with
  // the cells within the model's range, so a short range keeps a big grid global for longer.
  size_t max_global_bytes = size_t{256} << 20;
  // The neighbourhood once local (nmax 64, no distance limit by default).
  NeighbourhoodOptions neighbourhood;

  bool IsValid(std::string* error) const;
  // True when `readings` readings reach the switch by count.
  bool ByCount(size_t readings) const { return from_readings > 0 && readings >= from_readings; }
  // True when a global engine of `global_bytes` is beyond the budget.
  bool Outgrows(size_t global_bytes) const {
    return max_global_bytes > 0 && global_bytes > max_global_bytes;
  }
  // True when `readings` readings on `cells` cells reach the switch by count, or by the
  // estimate 8 bytes × n × (n + cells) of a global engine whose range covers the field (its
  // factor and its covariances with every cell): how a session starts, before any engine.
  bool Local(size_t readings, size_t cells) const;
  // The most readings on `cells` cells that Local leaves global: Local is false up to it and
  // true beyond it. SIZE_MAX when the switch is off. Where a session actually switches depends
  // on its engine's bytes: sooner with a range that covers the field, later with a short one.
  size_t MostGlobalReadings(size_t cells) const;
  // The most readings the global engine can hold: from_readings − 1, SIZE_MAX when not by count.
  size_t MostGlobalReadingsByCount() const {
    return from_readings > 0 ? from_readings - 1 : SIZE_MAX;
  }
};

}  // namespace bionic::geostat
