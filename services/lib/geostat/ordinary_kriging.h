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

#include <Eigen/Dense>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/grid.h"
#include "core/status.h"
#include "geostat/ordinary_kriging_internal.h"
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
  const std::vector<double>& estimate() const { return estimate_; }
  const std::vector<double>& variance() const { return variance_; }
  // Estimate and variance at arbitrary points, with the current factor.
  StatusOr<std::vector<Prediction>> Predict(const std::vector<TargetPoint>& targets) const;
  // The kriging weights of each location for a target, in the engine's location order (a full
  // recompute sorts the locations south to north); they sum to 1.
  std::vector<double> Weights(const TargetPoint& target) const;

  const GridSpec& grid() const { return grid_; }
  const VariogramModel& model() const { return model_; }
  const KrigingOptions& options() const { return options_; }
  size_t locations() const { return n_; }
  size_t readings() const { return readings_; }
  // The diagonal jitter in use, relative to the sill (0 when none was needed).
  double jitter() const { return jitter_; }
  // Full recomputations so far (creation, model changes, jitter escalation); rescales and
  // incremental updates do not count.
  size_t recomputes() const { return recomputes_; }
  // Locations whose covariances are stored in a box (not at a cell centre).
  size_t explicit_locations() const { return boxes_.size(); }
  // Bytes held by the factor, the stored covariances and the per-cell arrays.
  size_t MemoryBytes() const;

 private:
  OrdinaryKriging(const GridSpec& grid, const VariogramModel& model, const KrigingOptions& options);

  using LocationKernel = ordinary_kriging_internal::LocationKernel;
  // The cells [col_begin, col_end) × [row_begin, row_end) nearer to a location than the range
  // along each axis (the whole grid for a model without finite support).
  struct Reach {
    int col_begin = 0, col_end = 0, row_begin = 0, row_end = 0;
  };
  // In one grid row, the cells [col_begin, col_end) of a box; their covariances start at
  // box_values_[offset].
  struct RowSpan {
    int col_begin = 0, col_end = 0;
    size_t offset = 0;
    size_t width() const { return static_cast<size_t>(col_end - col_begin); }
  };
  // The covariances of an off-centre location with the cells nearer than the range (every
  // other cell's is exactly 0): for each grid row in [row_begin, row_end), a span in spans_.
  struct CovarianceBox {
    int row_begin = 0, row_end = 0;
    size_t first_span = 0;  // spans_[first_span + row − row_begin]
    size_t offset = 0;      // where its values start in box_values_
  };
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  // Covariance between two data locations i and j (i == j includes nugget and jitter).
  double DataCovariance(size_t i, size_t j) const;
  double DataVariance() const;
  // Covariances between a target and data locations, in the engine's duplicate policy.
  void TargetCovariances(const double* dx, const double* dy, size_t count, double* out) const;
  double TargetVariance() const;
  int FindLocation(double x, double y) const;
  bool AtCellCentre(double x, double y, int* col, int* row) const;
  // Distance beyond which the covariance is exactly 0, metres (infinite but for spherical).
  double Support() const;
  Reach ReachFor(double x, double y) const;
  // Appends the box of an off-centre location at (x, y) to spans_ and moves box_values_end_;
  // the caller sizes box_values_ and fills it.
  CovarianceBox AddBox(double x, double y);
  const RowSpan& Span(const CovarianceBox& box, int row) const {
    return spans_[box.first_span + static_cast<size_t>(row - box.row_begin)];
  }
  // Classifies a new location; an off-centre one gets a box (not yet filled).
  LocationKernel KernelFor(double x, double y);
  // Classifies the locations, fills the offset table and the boxes.
  void BuildKernels();
  // out[g − first] = Σ_{i < count} coefficient[i] · c_g,i for the cells of grid rows
  // [row_begin, row_end). With `append`, also stores those cells' covariances with a new
  // off-centre location (the newest box) during the same pass.
  void KernelSum(const double* coefficient, size_t count, int row_begin, int row_end, double* out,
                 const double* append);
  // The cell-centre part of m kernel sums with a finite range: out[j · out_stride + g − first]
  // += Σ_{i < count} coefficients[j][i] · c_g,i for the cells of grid rows [row_begin, row_end).
  void CentreKernelSums(const double* const* coefficients, size_t m, size_t count, int row_begin,
                        int row_end, double* out, size_t out_stride) const;
  // The covariances of the cells of grid rows [row_begin, row_end) (columns) with locations
  // [skip, n) (rows).
  void KernelBlock(int row_begin, int row_end, size_t skip, RowMatrix* block) const;
  // The covariances of location `i` with the cells of grid rows [row_begin, row_end).
  void KernelRow(size_t i, int row_begin, int row_end, double* out) const;
  void EnsureCapacity(size_t locations);
  // Factors C, whose row i is zero left of first[i], with the jitter ladder.
  bool Factorize(const std::vector<size_t>& first);
  bool FactorizeEnvelope(const std::vector<size_t>& first, const std::vector<size_t>& end);
  void SolveBlock(Eigen::MatrixXd* v, double* q, double* s1, double* s2) const;
  void SolveBandedBlock(size_t skip, const std::vector<size_t>& first, int row_begin, RowMatrix* v);
  // Puts the locations in y order; returns the permutation (new position → old).
  std::vector<size_t> SortLocationsByY();
  // Location i becomes the one at order[i].
  void PermuteLocations(const std::vector<size_t>& order);
  Status Finalize();
  StatusOr<AddResult> AppendLocation(const Reading& reading);
  // A location being appended: its index, its factor diagonal d, its entries of u and w, its
  // row of L and y (AppendLocation). AddAll's wait for the shared pass over the cells.
  struct NewLocation {
    size_t index = 0;
    double d = 0.0, u = 0.0, w = 0.0;
    Eigen::VectorXd l, y;  // its row of L left of d, and C⁻¹c
  };
  // Stores `reading` as a new location and computes its row of the factor (not yet written).
  // False when the location is (numerically) a combination of the others and cannot be
  // appended.
  bool StartNewLocation(const Reading& reading, NewLocation* location);
  // The location StartNewLocation could not append joins a rebuilt factor (with more jitter as
  // needed); if even that fails, the engine is left as it was before the reading.
  Status RecomputeWithNewLocation();
  // Writes a started location's row into the factor (after EnsureCapacity).
  void CommitNewLocation(const NewLocation& location);
  void AddNewLocationsToMaps(const std::vector<NewLocation>& pending);
  // q, s1 and s2 of cells [first, first + count) take a new location's terms, from its
  // covariances k with them and the kernel sum r = Kᵀy.
  void AccumulateNewLocation(size_t first, size_t count, const double* k, const double* r, double d,
                             double u_new, double w_new);
  // Merges a reading into its location or appends one, leaving the maps to a recompute.
  void StoreReading(const Reading& reading);
  // Recomputes with `model`; when that fails, with the model in use again.
  Status RecomputeWith(const VariogramModel& model);
  void RemoveLastLocation();
  Status RefreshValues();
  bool IsRescaleOf(const VariogramModel& model) const;
  void Rescale(const VariogramModel& model);

  GridSpec grid_;
  VariogramModel model_;
  KrigingOptions options_;
  int threads_;

  std::vector<double> cell_x_, cell_y_;  // cell centres
  std::vector<double> loc_x_, loc_y_, loc_value_, loc_sum_;
  std::vector<int> loc_count_;
  std::vector<LocationKernel> kernels_;
  size_t n_ = 0;
  size_t readings_ = 0;
  size_t capacity_ = 0;
  double jitter_ = 0.0;
  size_t recomputes_ = 0;

  // Target covariance at cell offset (dc, dr), at [(dr + H − 1)(2W − 1) + dc + W − 1].
  std::vector<double> offset_table_;
  // Covariances of off-centre locations, one box each.
  std::vector<CovarianceBox> boxes_;
  std::vector<RowSpan> spans_;
  std::vector<double> box_values_;
  size_t box_values_end_ = 0;  // what the boxes take; box_values_ is resized to it by the caller
  std::vector<size_t> explicit_location_;  // location index of each box

  Eigen::MatrixXd factor_;  // capacity × capacity; lower triangle of the top n × n is L
  Eigen::VectorXd u_, w_;   // L⁻¹1 and L⁻¹z
  std::vector<double> q_, s1_, s2_;
  std::vector<double> estimate_, variance_;
};

}  // namespace bionic::geostat
