#include "geostat/kriging_footprint.h"

#include <algorithm>
#include <cstdint>
#include <thread>

namespace bionic::geostat {
namespace {

// A vector that grows by doubling holds at most twice what it keeps.
constexpr size_t kGrowth = 2;

// The moving neighbourhood's systems: one per worker thread (at most one per hardware thread),
// each a factor of nmax² doubles and a few vectors of nmax, 32 KiB at the live nmax of 64.
size_t LocalSystemsBytes(size_t nmax) {
  const size_t threads = std::max(1u, std::thread::hardware_concurrency());
  return threads * sizeof(double) * (nmax * nmax + 8 * nmax) + 64 * 1024;
}

}  // namespace

size_t GlobalEngineBytesAtMost(size_t locations, const GridSpec& grid, size_t max_grown_locations) {
  const size_t n = locations;
  const size_t cells = grid.cells();
  const size_t height = static_cast<size_t>(std::max(grid.height, 1));
  // The factor is sized to at least 64 locations and grows by half when full, up to the
  // ceiling: its capacity stays below 1.5 n (or the ceiling when n is below it).
  size_t capacity = std::max<size_t>(64, n + n / 2);
  if (max_grown_locations > 0)
    capacity = std::max({n, size_t{64}, std::min(capacity, max_grown_locations)});
  // While it regrows, the old factor (two thirds of the new one a side) is still held.
  const size_t old_capacity = capacity * 2 / 3;
  const size_t factor = capacity * capacity + old_capacity * old_capacity;
  // Each location's covariances with the cells nearer than the range: at most every cell,
  // with a quarter's room, and while they regrow the old ones too; the offset table
  // (2w−1)·(2h−1); seven doubles per cell for the maps and their sums; the right-hand sides
  // and each location's coordinates.
  const size_t boxes = n * cells;
  const size_t doubles =
      factor + boxes + (boxes + boxes / 4) + 4 * cells + 7 * cells + 2 * capacity + kGrowth * 4 * n;
  // A row span (two ints and an offset) per location and grid row of its box, a kernel
  // (seven ints) and a count per location.
  const size_t spans = kGrowth * n * height * (2 * sizeof(int) + sizeof(size_t));
  const size_t kernels = kGrowth * n * (7 * sizeof(int) + sizeof(int));
  return sizeof(double) * doubles + spans + kernels;
}

size_t LocalEngineBytesAtMost(size_t readings, const GridSpec& grid, size_t nmax) {
  // Per cell: the estimate, the variance and the farthest neighbour's distance. Per location
  // (at most one per reading): four doubles and a count, its place in the k-d tree (an index
  // and its share of the nodes) and in a bucket of the merge rule.
  const size_t per_location = kGrowth * (4 * sizeof(double) + sizeof(int)) + 4 * sizeof(size_t) +
                              kGrowth * 2 * sizeof(uint32_t) + 48;
  return 3 * sizeof(double) * grid.cells() + per_location * readings + LocalSystemsBytes(nmax);
}

size_t LiveKrigingBytesAtMost(size_t readings, const GridSpec& grid,
                              const LocalKrigingSwitch& local) {
  // The readings (three doubles) and the empirical variogram's copy of them.
  const size_t own = kGrowth * 6 * sizeof(double) * readings + 64 * 1024;
  // LiveKriging caps the global factor's growth at the switch.
  const size_t switch_at = local.MostGlobalReadings(grid.cells());
  const size_t ceiling = switch_at == SIZE_MAX ? 0 : switch_at;
  size_t engine = GlobalEngineBytesAtMost(std::min(readings, switch_at), grid, ceiling);
  // At the switch the moving neighbourhood is made before the global engine goes.
  if (switch_at < readings) {
    engine += LocalEngineBytesAtMost(readings, grid, local.neighbourhood.nmax);
  }
  return own + engine;
}

}  // namespace bionic::geostat
