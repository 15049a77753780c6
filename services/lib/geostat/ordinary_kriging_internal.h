// What the halves of OrdinaryKriging share besides the class: the sizes of the passes over
// the cells (ordinary_kriging.cpp, ordinary_kriging_covariances.cpp). Not for other code.
#pragma once

#include <cstddef>

namespace bionic::geostat::ordinary_kriging_internal {

// Scratch size for distance buffers.
constexpr size_t kChunk = 512;
// Locations appended together share one pass over the cells (AddAll), at most this many; the
// pass goes over strips of about kSharedPassCells cells, so that its scratch stays small.
constexpr size_t kSharedPassLocations = 16;
constexpr size_t kSharedPassCells = 2048;

}  // namespace bionic::geostat::ordinary_kriging_internal
