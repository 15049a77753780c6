// Ordinary Kriging on a grid, in covariance form with a Cholesky factor, updated incrementally
// as readings arrive.
//
// With C the covariance matrix of the n data locations, L its Cholesky factor, c_g the
// covariances between cell g and the locations, u = L⁻¹1, w = L⁻¹z and V_g = L⁻¹c_g, the
// engine keeps three numbers per cell,
//     q_g = ‖V_g‖²,   s1_g = uᵀV_g,   s2_g = wᵀV_g,
// from which the estimate and the kriging variance follow in O(1):
//     m̂  = uᵀw / uᵀu                          (generalised least-squares mean)
//     ẑ_g = s2_g + (1 − s1_g) m̂
//     σ²_g = C(0) − q_g + (1 − s1_g)² / uᵀu    (clamped at 0)
// Adding a location appends one row to L and one entry to each V_g: that entry is
// v_g = (c_new,g − yᵀc_g) / d with y = C⁻¹c_new, so the update costs O(n²) for the factor plus
// one kernel sum Σᵢ yᵢ c_g,i over all cells (O(n·cells)) instead of the O(n²·cells) recompute.
//
// The covariances c_g are not stored as an n × cells matrix where that can be avoided: a
// location at a cell centre (every simulated agent's reading) sees the cells through one table
// of covariances by cell offset, (2W−1) × (2H−1) values that stay in cache, so its part of a
// kernel sum is a few short vector updates. Other locations (GPS positions) keep their
// covariances with the cells of a box around them, outside which the covariance is exactly 0
// (8 bytes per cell; the whole grid, 80 kB on 100 × 100, for a model without finite support).
//
// The spherical model is exactly 0 beyond its range, and a full recompute uses that: with the
// locations in y order, C and L are zero left of an envelope (L keeps C's), the factorisation
// stays inside it, and the solve for a strip of grid rows starts at the first location within
// reach and subtracts only the band of L that is not zero. With a range of a third of the
// field that is about half the work; with a range beyond the field it is the dense computation.
//
// A change of the variogram that only rescales it (same range and shape, same nugget-to-sill
// ratio) rescales the factor and the maps in O(n² + cells); any other change recomputes.
#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/grid.h"
#include "core/status.h"
#include "geostat/variogram_model.h"

namespace bionic::geostat {

enum class DuplicatePolicy {
  // A reading closer than merge_distance_m to an earlier location is merged into it: the
  // location's value becomes the mean of its readings. Kriging stays an exact interpolator.
  kMerge,
  // Every reading is its own location and the nugget is read as measurement error: the
  // prediction is of the noise-free signal, so it smooths the data instead of honouring it.
  kMeasurementError,
};

struct KrigingOptions {
  DuplicatePolicy duplicates = DuplicatePolicy::kMerge;
  // kMerge: readings this close to an earlier location are the same place, metres. GPS cannot
  // tell 1 cm apart; simulated agents measure exactly at cell centres.
  double merge_distance_m = 0.01;
  // kMeasurementError: variance added to the diagonal on top of the nugget, value units².
  // Keeps repeated locations solvable when the model has no nugget.
  double measurement_error_variance = 0.0;
  // When the covariance matrix is not numerically positive definite, jitter × sill is added to
  // its diagonal, starting here and growing tenfold per failure up to max_jitter (relative).
  double initial_jitter = 1e-12;
  double max_jitter = 1e-6;
  // Worker threads for the passes over cells; 0 = one per hardware thread.
  int threads = 0;
  // Cells per strip of whole grid rows in the full recompute (at least one row); a strip's
  // n × cells slice should stay in cache.
  int block_cells = 256;
  // Locations the factor is sized for when it is first made, at most kMaxReservedLocations;
  // 0: it starts small and grows by half as readings come. A caller that knows how many
  // readings are coming (a study's step budget) saves regrowing and zeroing the n × n factor
  // about ten times over.
  size_t reserve_locations = 0;
  static constexpr size_t kMaxReservedLocations = 16384;
  // Growing by half stops here (0: no ceiling): beyond it the factor is sized to what is held.
  // A caller that hands the readings to another engine at a known count (the live switch to a
  // moving neighbourhood) keeps the factor from growing to room it will never use.
  size_t max_grown_locations = 0;

  bool IsValid(std::string* error) const;
};

struct Reading {
  double x_m;  // local frame, metres east
  double y_m;  // local frame, metres north
  double value;

  bool IsFinite() const { return std::isfinite(x_m) && std::isfinite(y_m) && std::isfinite(value); }
};

// InvalidArgument, saying so, when a reading has a non-finite position or value: what every
// engine answers before it changes anything.
Status CheckFinite(const Reading& reading);
Status CheckFinite(const std::vector<Reading>& readings);

struct TargetPoint {
  double x_m;
  double y_m;
};

struct Prediction {
  double estimate;
  double variance;  // kriging variance, ≥ 0
};

class OrdinaryKriging {
 public:
  // Computes the maps from `readings` (at least one) in one batch.
  static StatusOr<std::unique_ptr<OrdinaryKriging>> Create(const GridSpec& grid,
                                                           const VariogramModel& model,
                                                           const std::vector<Reading>& readings,
                                                           const KrigingOptions& options);
  ~OrdinaryKriging();
  OrdinaryKriging(const OrdinaryKriging&) = delete;
  OrdinaryKriging& operator=(const OrdinaryKriging&) = delete;

  struct AddResult {
    bool merged = false;      // the reading joined an existing location
    bool recomputed = false;  // the factor had to be rebuilt (with more jitter)
  };
  // Adds one reading and updates the maps incrementally. Rejects non-finite input.
  StatusOr<AddResult> Add(const Reading& reading);
  // Add of each reading in turn, with the same maps to the last bit; the readings that append
  // cell-centre locations under a model with a finite range (spherical) share one pass over
  // the cells, which reads the offset table once for all of them instead of once each. A
  // non-finite reading: none is added. `added`: how many of the readings are in the engine
  // (all on success; on an error, the ones before the failing reading).
  StatusOr<AddResult> AddAll(const std::vector<Reading>& readings, size_t* added);
  // Replaces the variogram and recomputes everything.
  Status SetModel(const VariogramModel& model);
  // Add of each reading then SetModel, with the maps computed once: the same maps, to the last
  // bit, without the incremental updates that the recompute would discard. The readings are
  // added even when the model is refused (the maps are then the previous model's).
  Status AddAllWithModel(const std::vector<Reading>& readings, const VariogramModel& model);
  // Recomputes everything from the stored locations (what a fresh engine would compute).
  Status Recompute();

  // Row-major from row 0 (south), one value per cell centre.
  const std::vector<double>& estimate() const;
  const std::vector<double>& variance() const;
  // Estimate and variance at arbitrary points, with the current factor.
  StatusOr<std::vector<Prediction>> Predict(const std::vector<TargetPoint>& targets) const;
  // The kriging weights of each location for a target, in the engine's location order (a full
  // recompute sorts the locations south to north); they sum to 1.
  std::vector<double> Weights(const TargetPoint& target) const;

  const GridSpec& grid() const;
  const VariogramModel& model() const;
  const KrigingOptions& options() const;
  size_t locations() const;
  size_t readings() const;
  // The diagonal jitter in use, relative to the sill (0 when none was needed).
  double jitter() const;
  // Full recomputations so far (creation, model changes, jitter escalation); rescales and
  // incremental updates do not count.
  size_t recomputes() const;
  // Locations whose covariances are stored in a box (not at a cell centre).
  size_t explicit_locations() const;
  // Bytes held by the factor, the stored covariances and the per-cell arrays.
  size_t MemoryBytes() const;

 private:
  // The engine's state and machinery: the locations, the covariances with the cells, the
  // factor and the per-cell sums (ordinary_kriging_internal.h).
  class Engine;
  explicit OrdinaryKriging(std::unique_ptr<Engine> engine);

  std::unique_ptr<Engine> engine_;
};

}  // namespace bionic::geostat
