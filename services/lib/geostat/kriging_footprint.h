// Upper bounds of the memory a session's live kriging holds, from its grid and its readings
// alone: what a gateway can check before it admits a session, so that the kriging service is
// never asked for more than its budget. Each bound covers its engine's MemoryBytes at every
// count up to the one given, the transient of the global factor's regrowth included
// (tests/geostat/kriging_footprint_test.cpp checks them against the engines).
#pragma once

#include <cstddef>

#include "core/grid.h"
#include "geostat/neighbourhood_options.h"

namespace bionic::geostat {

// The global engine (OrdinaryKriging) with `locations` locations whose factor grows by half
// but not beyond `max_grown_locations` (0: no ceiling), bytes.
size_t GlobalEngineBytesAtMost(size_t locations, const GridSpec& grid, size_t max_grown_locations);

// The moving-neighbourhood engine (LocalKriging) with `readings` readings and neighbourhoods
// of `nmax`, bytes.
size_t LocalEngineBytesAtMost(size_t readings, const GridSpec& grid, size_t nmax);

// LiveKriging (its readings, the empirical variogram and whichever engine the switch gives it)
// at any count up to `readings`, bytes: the larger of the global phase, up to the most readings
// the switch leaves the global engine, and the moving neighbourhood at `readings`.
size_t LiveKrigingBytesAtMost(size_t readings, const GridSpec& grid,
                              const LocalKrigingSwitch& local);

}  // namespace bionic::geostat
