// OrdinaryKriging's machinery, behind its public header: the engine that holds the state and
// does the work (ordinary_kriging.h forwards to it), the sizes of its passes over the cells, and
// how a location's covariances with the cells are found. Its members are defined in
// ordinary_kriging_engine.cpp (readings, recompute, updates, predictions),
// ordinary_kriging_covariances.cpp (covariances with the cells), ordinary_kriging_kernel_sums.cpp
// (the cell-centre kernel sums) and ordinary_kriging_factor.cpp (the factor and its solves).
// Not for other code.
#pragma once

#include <Eigen/Dense>
#include <cstddef>
#include <memory>
#include <vector>

#include "core/grid.h"
#include "core/status.h"
#include "geostat/kriging_locations.h"
#include "geostat/ordinary_kriging.h"
#include "geostat/variogram_model.h"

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
  int explicit_row = -1;  // otherwise: its box in the engine's boxes
  // At a cell centre: the cells where its covariance is not 0 (Engine::Reach).
  int col_begin = 0, col_end = 0, row_begin = 0, row_end = 0;
};

}  // namespace bionic::geostat::ordinary_kriging_internal

namespace bionic::geostat {

// OrdinaryKriging's state and the machinery behind its members: the maths of the file comment
// of ordinary_kriging.h, over the members below.
class OrdinaryKriging::Engine {
 public:
  Engine(const GridSpec& grid, const VariogramModel& model, const KrigingOptions& options);
  // What OrdinaryKriging's members of the same names promise.
  static StatusOr<std::unique_ptr<Engine>> Create(const GridSpec& grid, const VariogramModel& model,
                                                  const std::vector<Reading>& readings,
                                                  const KrigingOptions& options);
  StatusOr<AddResult> Add(const Reading& reading);
  StatusOr<AddResult> AddAll(const std::vector<Reading>& readings, size_t* added);
  Status SetModel(const VariogramModel& model);
  Status AddAllWithModel(const std::vector<Reading>& readings, const VariogramModel& model);
  Status Recompute();
  StatusOr<std::vector<Prediction>> Predict(const std::vector<TargetPoint>& targets) const;
  std::vector<double> Weights(const TargetPoint& target) const;
  size_t MemoryBytes() const;
  const std::vector<double>& estimate() const { return estimate_; }
  const std::vector<double>& variance() const { return variance_; }
  const GridSpec& grid() const { return grid_; }
  const VariogramModel& model() const { return model_; }
  const KrigingOptions& options() const { return options_; }
  size_t locations() const { return n_; }
  size_t readings() const { return readings_; }
  double jitter() const { return jitter_; }
  size_t recomputes() const { return recomputes_; }
  size_t explicit_locations() const { return boxes_.size(); }

 private:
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
  KrigingLocations locs_;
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
