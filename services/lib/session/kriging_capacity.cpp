#include "session/kriging_capacity.h"

#include <bionic/msg/MapEstimate.h>
#include <bionic/msg/Measurement.h>

#include "geostat/kriging_footprint.h"

namespace bionic::session {
namespace {

// The accepted samples grow by doubling; each holds its ids on the heap (up to
// kMaxMeasurementIdLength, with the agent's and the session's) and an entry in the index by id.
constexpr size_t kSampleHeapBytes = 3 * 64;
constexpr size_t kIndexEntryBytes = 96;
// The map's two layers (estimate and variance, one double each per cell), in five copies: the
// one being built, the newest one the session holds, the newest one published (the next patch
// is made against it), the serialized sample and the writer's history.
constexpr size_t kMapCopies = 5;

}  // namespace

bool KrigingBudget::IsValid(std::string* error) const {
  if (memory_mib == 0) {
    *error = "KrigingBudget.memory_mib must be positive";
    return false;
  }
  return local.IsValid(error);
}

size_t SessionKrigingBytesAtMost(const GridSpec& grid, size_t max_readings,
                                 const geostat::LocalKrigingSwitch& local) {
  const size_t samples =
      max_readings * (2 * sizeof(msg::Measurement) + kSampleHeapBytes + kIndexEntryBytes);
  const size_t maps = kMapCopies * 2 * sizeof(double) * grid.cells() + sizeof(msg::MapEstimate);
  return geostat::LiveKrigingBytesAtMost(max_readings, grid, local) + samples + maps;
}

}  // namespace bionic::session
