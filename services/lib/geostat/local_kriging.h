// Moving-neighbourhood Ordinary Kriging: each cell is kriged from its nmax nearest data
// locations, optionally only those within maxdist, as R's gstat does with
// krige(..., nmax = , maxdist = ): the same selection and the same system, so that results
// compare number for number. A cell with no location within maxdist has no estimate (NaN, as
// gstat's NA).
//
// Cost and memory: a cell costs the system of its neighbourhood, not of every reading; along a
// grid row the system is updated as locations leave and join (NeighbourhoodSystem). The engine
// keeps the locations, a k-d tree of them and three numbers per cell: O(cells + readings).
//
// A new reading re-krigs only the cells whose neighbourhood it enters: a cell records how far
// its farthest neighbour is, and a location nearer than that (and within maxdist) changes it.
#pragma once

#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/grid.h"
#include "core/status.h"
#include "geostat/kriging_locations.h"
#include "geostat/neighbour_search.h"
#include "geostat/neighbourhood_options.h"
#include "geostat/neighbourhood_system.h"
#include "geostat/ordinary_kriging.h"
#include "geostat/variogram_model.h"

namespace bionic::geostat {

// How a map was kriged, for people: "global Ordinary Kriging (every reading)" for nmax 0,
// "moving neighbourhood (each cell from its 64 nearest locations)" otherwise.
std::string KrigingMethodText(size_t nmax);

struct LocalUpdate {
  bool merged = false;  // the reading joined an existing location
  size_t cells = 0;     // cells kriged again
};

class LocalKriging {
 public:
  // Krigs every cell from `readings` (at least one). The duplicate policy, the jitter ladder
  // and the threads of `options` apply as in OrdinaryKriging; its block and reserve settings
  // do not.
  static StatusOr<std::unique_ptr<LocalKriging>> Create(const GridSpec& grid,
                                                        const VariogramModel& model,
                                                        const std::vector<Reading>& readings,
                                                        const KrigingOptions& options,
                                                        const NeighbourhoodOptions& neighbourhood);
  ~LocalKriging();

  // Adds one reading and re-krigs the cells whose neighbourhood it changes. Rejects non-finite
  // input.
  StatusOr<LocalUpdate> Add(const Reading& reading);
  // Add of each reading in turn, with the cells they change kriged once; past half the grid,
  // every cell is. A non-finite reading: none is added.
  StatusOr<LocalUpdate> AddAll(const std::vector<Reading>& readings);
  // Adds the readings and replaces the variogram, kriging every cell once. The readings are
  // added even when the model is refused (the maps are then the previous model's).
  Status AddAllWithModel(const std::vector<Reading>& readings, const VariogramModel& model);
  // Replaces the variogram and re-krigs every cell. A model that only rescales the one in use
  // (same shape and range, same nugget-to-sill ratio, no measurement error) leaves the weights
  // as they are: the estimate stays and the variance scales.
  Status SetModel(const VariogramModel& model);

  // Row-major from row 0 (south), one value per cell centre; NaN where no location is within
  // maxdist.
  const std::vector<double>& estimate() const { return estimate_; }
  const std::vector<double>& variance() const { return variance_; }
  // Estimate and variance at arbitrary points (NaN where no location is within maxdist).
  StatusOr<std::vector<Prediction>> Predict(const std::vector<TargetPoint>& targets) const;

  const GridSpec& grid() const { return grid_; }
  const VariogramModel& model() const { return model_; }
  const NeighbourhoodOptions& neighbourhood() const { return neighbourhood_; }
  size_t locations() const { return locs_.size(); }
  size_t readings() const { return readings_; }
  // Cells without any location within maxdist.
  size_t cells_without_estimate() const;
  // Bytes held by the locations, the index and the per-cell arrays.
  size_t MemoryBytes() const;

 private:
  LocalKriging(const GridSpec& grid, const VariogramModel& model, const KrigingOptions& options,
               const NeighbourhoodOptions& neighbourhood);

  // The index of the location a reading at (x, y) merges into, or -1.
  int FindLocation(double x, double y) const;
  // Merges the reading into its location or appends one; returns the location's index.
  size_t StoreReading(const Reading& reading, bool* merged);
  // Krigs cells [col_begin, col_end) of each row in `spans` (row → [begin, end)), walking each
  // row's neighbourhood from cell to cell. Status fails when a system cannot be factorised.
  struct RowSpan {
    int row = 0, col_begin = 0, col_end = 0;
  };
  Status KrigeSpans(const std::vector<RowSpan>& spans);
  Status KrigeAll();
  // Krigs every cell with `model`; when that fails, with the model in use again (and returns
  // the failure).
  Status KrigeAllWith(const VariogramModel& model);
  // What a neighbourhood system reads of this engine.
  LocationCovariances Covariances() const;
  // The squared radius within which a location changes some cell's neighbourhood.
  double ReachOfAnyCell2() const;
  // Appends to `marks` a span per row around the cells whose neighbourhood a location at (x, y)
  // enters, or, `merged`, already holds.
  void MarkChangedCells(double x, double y, bool merged, double reach2,
                        std::vector<RowSpan>* marks) const;
  // The marks by row and column, overlapping or nearly touching ones joined.
  static std::vector<RowSpan> JoinSpans(std::vector<RowSpan> marks);

  GridSpec grid_;
  VariogramModel model_;
  KrigingOptions options_;
  NeighbourhoodOptions neighbourhood_;
  int threads_;

  KrigingLocations locs_;
  size_t readings_ = 0;
  std::unique_ptr<NeighbourSearch> search_;
  // Merge buckets of merge_distance_m: (bucket x, bucket y) → locations in it.
  std::unordered_map<int64_t, std::vector<uint32_t>> buckets_;

  std::vector<double> estimate_, variance_;
  // Per cell: the squared distance of its farthest neighbour when it has nmax of them,
  // infinity when fewer were within maxdist (any location within maxdist then joins).
  std::vector<double> reach2_;
};

}  // namespace bionic::geostat
