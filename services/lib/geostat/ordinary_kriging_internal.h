// What the files of OrdinaryKriging share besides the class: the sizes of the passes over the
// cells, and how a location's covariances with the cells are found (ordinary_kriging.cpp,
// ordinary_kriging_covariances.cpp, ordinary_kriging_kernel_sums.cpp). Not for other code.
#pragma once

#include <cstddef>

namespace bionic::geostat::ordinary_kriging_internal {

// Scratch size for distance buffers.
constexpr size_t kChunk = 512;
// Locations appended together share one pass over the cells (AddAll), at most this many; the
// pass goes over strips of about kSharedPassCells cells, so that its scratch stays small.
constexpr size_t kSharedPassLocations = 16;
constexpr size_t kSharedPassCells = 2048;

// Where a location's covariances with the cells come from.
struct LocationKernel {
  int col = -1;  // ≥ 0: the location is this cell's centre; the offset table applies
  int row = -1;
  int explicit_row = -1;  // otherwise: its box in OrdinaryKriging's boxes
  // At a cell centre: the cells where its covariance is not 0 (OrdinaryKriging::Reach).
  int col_begin = 0, col_end = 0, row_begin = 0, row_end = 0;
};

}  // namespace bionic::geostat::ordinary_kriging_internal
