// The options of a moving neighbourhood and of a live session's switch to one, apart from the
// engines, so that code that only reasons about them (the gateway's admission of sessions)
// does not take in the linear algebra.
#pragma once

#include <cstddef>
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
  // Or as soon as the global engine would hold more than this many bytes: its factor (n² doubles)
  // and its covariances with the cells (up to n × cells doubles); 0: not by memory.
  size_t max_global_bytes = size_t{256} << 20;
  // The neighbourhood once local (nmax 64, no distance limit by default).
  NeighbourhoodOptions neighbourhood;

  bool IsValid(std::string* error) const;
  // True when `readings` readings on `cells` cells are kriged locally.
  bool Local(size_t readings, size_t cells) const;
  // The most readings on `cells` cells still kriged by the global engine: Local is false up to
  // it and true beyond it. SIZE_MAX when the switch is off.
  size_t MostGlobalReadings(size_t cells) const;
};

}  // namespace bionic::geostat
