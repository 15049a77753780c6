// OrdinaryKriging's engine with its incremental update: the readings and their locations, a
// full recompute, adding readings one at a time or a time step together, a model change that
// rescales or recomputes, and predictions at points. The covariances with the cells are in
// ordinary_kriging_covariances.cpp, the factor and its solves in ordinary_kriging_factor.cpp;
// all three keep the same invariants on the members (locations sorted by y, the envelope
// `first`, L, u, w, V, q, s1, s2), which ordinary_kriging_internal.h lists.
#include "geostat/ordinary_kriging_internal.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "core/parallel.h"
#include "geostat/covariance_kernels.h"
#include "geostat/model_fallback.h"

namespace bionic::geostat {

using namespace ordinary_kriging_internal;  // NOLINT: the engine's own pass sizes

OrdinaryKriging::Engine::Engine(const GridSpec& grid, const VariogramModel& model,
                                const KrigingOptions& options)
    : grid_(grid), model_(model), options_(options), threads_(ResolveThreads(options.threads)) {
  const size_t cells = grid_.cells();
  cell_x_.resize(cells);
  cell_y_.resize(cells);
  for (size_t g = 0; g < cells; ++g) {
    cell_x_[g] = grid_.CentreX(grid_.ColOf(g));
    cell_y_[g] = grid_.CentreY(grid_.RowOf(g));
  }
  q_.assign(cells, 0.0);
  s1_.assign(cells, 0.0);
  s2_.assign(cells, 0.0);
  estimate_.assign(cells, 0.0);
  variance_.assign(cells, 0.0);
}

StatusOr<std::unique_ptr<OrdinaryKriging::Engine>> OrdinaryKriging::Engine::Create(
    const GridSpec& grid, const VariogramModel& model, const std::vector<Reading>& readings,
    const KrigingOptions& options) {
  std::string error;
  if (!grid.IsValid(&error) || !model.IsValid(&error) || !options.IsValid(&error)) {
    return Status::InvalidArgument(error);
  }
  if (readings.empty()) return Status::InvalidArgument("kriging needs at least one reading");
  auto engine = std::make_unique<Engine>(grid, model, options);
  for (const Reading& r : readings) {
    BIONIC_RETURN_IF_ERROR(CheckFinite(r));
    engine->StoreReading(r);
  }
  engine->n_ = engine->locs_.size();
  BIONIC_RETURN_IF_ERROR(engine->Recompute());
  return engine;
}

double OrdinaryKriging::Engine::DataVariance() const {
  double v = model_.sill() * (1.0 + jitter_);
  if (options_.duplicates == DuplicatePolicy::kMeasurementError) {
    v += options_.measurement_error_variance;
  }
  return v;
}

double OrdinaryKriging::Engine::DataCovariance(size_t i, size_t j) const {
  if (i == j) return DataVariance();
  const double dx = locs_.x[i] - locs_.x[j], dy = locs_.y[i] - locs_.y[j];
  const double h = std::sqrt(dx * dx + dy * dy);
  // Two distinct locations at distance 0 (only possible without merging) share the continuous
  // part of the covariance, not the nugget.
  return h > 0.0 ? model_.Covariance(h) : model_.psill;
}

int OrdinaryKriging::Engine::FindLocation(double x, double y) const {
  if (options_.duplicates != DuplicatePolicy::kMerge) return -1;
  const double r2 = options_.merge_distance_m * options_.merge_distance_m;
  for (size_t i = 0; i < locs_.size(); ++i) {
    const double dx = locs_.x[i] - x;
    const double dy = locs_.y[i] - y;
    if (dx * dx + dy * dy <= r2) return static_cast<int>(i);
  }
  return -1;
}

bool OrdinaryKriging::Engine::AtCellCentre(double x, double y, int* col, int* row) const {
  // A reading at a cell centre (to a nanometre per metre of cell) uses the offset table.
  const double tolerance = 1e-9 * grid_.cell_size_m;
  return grid_.CellOf(x, y, col, row) && std::abs(x - grid_.CentreX(*col)) <= tolerance &&
         std::abs(y - grid_.CentreY(*row)) <= tolerance;
}

Status OrdinaryKriging::Engine::Recompute() {
  if (n_ == 0) return Status::FailedPrecondition("kriging has no readings");
  ++recomputes_;
  EnsureCapacity(n_);
  // A covariance that is exactly 0 beyond a distance (spherical: the range) is zero between
  // locations that far apart in y. With the locations in y order, L keeps C's envelope, and the
  // solve for a strip of grid rows skips the locations below its reach: the same result, with a
  // fraction of the work when the range is short against the field.
  const double support = Support();
  const std::vector<size_t> sorted = SortLocationsByY();
  const size_t n = n_;
  // The number of locations at least `support` below y.
  auto reach = [&](double y) {
    if (!std::isfinite(support)) return size_t{0};
    return static_cast<size_t>(std::upper_bound(locs_.y.begin(),
                                                locs_.y.begin() + static_cast<std::ptrdiff_t>(n),
                                                y - support) -
                               locs_.y.begin());
  };
  // Row i of C and L is zero left of first[i].
  std::vector<size_t> first(n);
  for (size_t i = 0; i < n; ++i) first[i] = reach(locs_.y[i]);
  BuildKernels();
  if (!Factorize(first)) {
    std::vector<size_t> inverse(n);
    for (size_t i = 0; i < n; ++i) inverse[sorted[i]] = i;
    PermuteLocations(inverse);
    return Status::FailedPrecondition(
        "the covariance matrix is singular even with the maximum jitter (" +
        std::to_string(options_.max_jitter) + " × sill); the variogram " + model_.ToString() +
        " does not fit these locations");
  }
  const auto lower = factor_.topLeftCorner(n, n).triangularView<Eigen::Lower>();
  u_.head(n) = lower.solve(Eigen::VectorXd::Ones(n));
  w_.head(n) = lower.solve(Eigen::Map<const Eigen::VectorXd>(locs_.value.data(), n));

  // Strips of whole grid rows, about block_cells cells each.
  const int height = grid_.height;
  const int strip = std::max(1, options_.block_cells / grid_.width);
  const size_t strips = static_cast<size_t>((height + strip - 1) / strip);
  // The southern strips cost the most: each worker takes the next strip, so none is left with
  // the expensive half.
  std::atomic<size_t> next_strip{0};
  const size_t workers = std::min<size_t>(static_cast<size_t>(threads_), strips);
  ParallelFor(workers, static_cast<int>(workers), 1, [&](size_t, size_t) {
    RowMatrix v;
    for (size_t b; (b = next_strip.fetch_add(1)) < strips;) {
      const int row_begin = static_cast<int>(b) * strip;
      const int row_end = std::min(height, row_begin + strip);
      const size_t skip = reach(grid_.CentreY(row_begin));
      KernelBlock(row_begin, row_end, skip, &v);
      SolveBandedBlock(skip, first, row_begin, &v);
    }
  });
  return Finalize();
}

bool OrdinaryKriging::Engine::IsRescaleOf(const VariogramModel& model) const {
  if (model.type != model_.type || model.shape != model_.shape || model.range != model_.range) {
    return false;
  }
  // Same nugget-to-sill ratio, exactly as the covariance matrix sees it.
  return model.nugget * model_.sill() == model_.nugget * model.sill();
}

// C' = kC gives L' = √k L, u' = u/√k, w' = w/√k, V' = √k V: q scales by k, s1 and s2 do not,
// so the estimate is unchanged and the variance scales by k.
void OrdinaryKriging::Engine::Rescale(const VariogramModel& model) {
  const double k = model.sill() / model_.sill();
  const double root = std::sqrt(k);
  const size_t n = n_;
  factor_.topLeftCorner(n, n).triangularView<Eigen::Lower>() *= root;
  u_.head(n) /= root;
  w_.head(n) /= root;
  for (double& q : q_) q *= k;
  for (double& t : offset_table_) t *= k;
  for (double& v : box_values_) v *= k;
  model_ = model;
}

Status OrdinaryKriging::Engine::SetModel(const VariogramModel& model) {
  std::string error;
  if (!model.IsValid(&error)) return Status::InvalidArgument(error);
  if (IsRescaleOf(model)) {
    Rescale(model);
    return Finalize();
  }
  return RecomputeWith(model);
}

Status OrdinaryKriging::Engine::RecomputeWith(const VariogramModel& model) {
  return RebuildWithOrRestore(&model_, model, [this] { return Recompute(); });
}

void OrdinaryKriging::Engine::StoreReading(const Reading& r) {
  ++readings_;
  const int existing = FindLocation(r.x_m, r.y_m);
  if (existing >= 0) {
    locs_.Merge(static_cast<size_t>(existing), r.value);
    return;
  }
  locs_.Append(r);
}

Status OrdinaryKriging::Engine::AddAllWithModel(const std::vector<Reading>& readings,
                                                const VariogramModel& model) {
  std::string error;
  if (!model.IsValid(&error)) return Status::InvalidArgument(error);
  BIONIC_RETURN_IF_ERROR(CheckFinite(readings));
  // A rescale keeps the factor, so the readings must join it first.
  if (IsRescaleOf(model)) {
    for (const Reading& r : readings) BIONIC_RETURN_IF_ERROR(Add(r).status());
    return SetModel(model);
  }
  // Appended in order and merged as Add would, so the recompute sees the same locations in the
  // same order as after the Adds (it depends on nothing else).
  for (const Reading& r : readings) StoreReading(r);
  n_ = locs_.size();
  return RecomputeWith(model);
}

void OrdinaryKriging::Engine::RemoveLastLocation() {
  --readings_;
  locs_.PopBack();
  if (kernels_.size() > locs_.size()) {
    if (kernels_.back().explicit_row >= 0) {
      box_values_end_ = boxes_.back().offset;
      box_values_.resize(box_values_end_);
      spans_.resize(boxes_.back().first_span);
      boxes_.pop_back();
      explicit_location_.pop_back();
    }
    kernels_.pop_back();
  }
  n_ = locs_.size();
}

StatusOr<OrdinaryKriging::AddResult> OrdinaryKriging::Engine::Add(const Reading& reading) {
  BIONIC_RETURN_IF_ERROR(CheckFinite(reading));
  if (FindLocation(reading.x_m, reading.y_m) >= 0) {
    StoreReading(reading);
    BIONIC_RETURN_IF_ERROR(RefreshValues());
    AddResult result;
    result.merged = true;
    return result;
  }
  return AppendLocation(reading);
}

// A merged reading changed a location's value: w = L⁻¹z changes, so s2_g = wᵀV_g = bᵀc_g with
// b = L⁻ᵀw is recomputed with one kernel sum. The factor is unchanged.
Status OrdinaryKriging::Engine::RefreshValues() {
  const size_t n = n_;
  const auto lower = factor_.topLeftCorner(n, n).triangularView<Eigen::Lower>();
  w_.head(n) = lower.solve(Eigen::Map<const Eigen::VectorXd>(locs_.value.data(), n));
  const Eigen::VectorXd b =
      factor_.topLeftCorner(n, n).transpose().triangularView<Eigen::Upper>().solve(w_.head(n));
  const size_t w = static_cast<size_t>(grid_.width);
  ParallelFor(static_cast<size_t>(grid_.height), threads_, 8, [&](size_t begin, size_t end) {
    KernelSum(b.data(), n, static_cast<int>(begin), static_cast<int>(end), &s2_[begin * w],
              nullptr);
  });
  return Finalize();
}

bool OrdinaryKriging::Engine::StartNewLocation(const Reading& reading, NewLocation* location) {
  const size_t n = n_;
  ++readings_;
  locs_.Append(reading);

  Eigen::VectorXd c(n);
  for (size_t i = 0; i < n; ++i) c[i] = DataCovariance(i, n);
  const auto lower = factor_.topLeftCorner(n, n).triangularView<Eigen::Lower>();
  location->l = lower.solve(c);
  const double cpp = DataVariance();
  const double d2 = cpp - location->l.squaredNorm();
  // A new location that is (numerically) a combination of the old ones cannot be appended.
  if (!(d2 > cpp * 1e-12)) return false;
  location->index = n;
  location->d = std::sqrt(d2);
  location->u = (1.0 - location->l.dot(u_.head(n))) / location->d;
  location->w = (reading.value - location->l.dot(w_.head(n))) / location->d;
  // y = C⁻¹c: the weights that predict the new location's covariances from the old ones.
  location->y =
      factor_.topLeftCorner(n, n).transpose().triangularView<Eigen::Upper>().solve(location->l);
  return true;
}

Status OrdinaryKriging::Engine::RecomputeWithNewLocation() {
  n_ = locs_.size();
  const Status rebuilt = Recompute();
  if (!rebuilt.ok()) {
    // Leave the engine as it was before this reading.
    RemoveLastLocation();
    BIONIC_RETURN_IF_ERROR(Recompute());
  }
  return rebuilt;
}

void OrdinaryKriging::Engine::CommitNewLocation(const NewLocation& location) {
  const size_t n = location.index;
  factor_.block(n, 0, 1, n) = location.l.transpose();
  factor_(n, n) = location.d;
  u_[n] = location.u;
  w_[n] = location.w;
  n_ = n + 1;
}

StatusOr<OrdinaryKriging::AddResult> OrdinaryKriging::Engine::AppendLocation(
    const Reading& reading) {
  AddResult result;
  NewLocation added;
  if (!StartNewLocation(reading, &added)) {
    // Rebuild the factor, which escalates the jitter as needed.
    BIONIC_RETURN_IF_ERROR(RecomputeWithNewLocation());
    result.recomputed = true;
    return result;
  }
  const size_t n = added.index;
  EnsureCapacity(n + 1);
  const LocationKernel kernel = KernelFor(reading.x_m, reading.y_m);
  const bool store = kernel.explicit_row >= 0;
  // Grown by a quarter, as a rebuild sizes it, not doubled: the boxes are most of the engine.
  if (box_values_end_ > box_values_.capacity()) {
    box_values_.reserve(box_values_end_ + box_values_end_ / 4);
  }
  box_values_.resize(box_values_end_);
  if (!store) kernels_.push_back(kernel);  // the table serves its row at once
  const size_t w = static_cast<size_t>(grid_.width);
  ParallelFor(static_cast<size_t>(grid_.height), threads_, 8, [&](size_t begin, size_t end) {
    const size_t count = (end - begin) * w;
    // Per thread and reused: both are overwritten whole below.
    thread_local std::vector<double> r, k;
    r.resize(count);
    k.resize(count);
    KernelRow(n, static_cast<int>(begin), static_cast<int>(end), k.data());
    KernelSum(added.y.data(), n, static_cast<int>(begin), static_cast<int>(end), r.data(),
              store ? k.data() : nullptr);
    AccumulateNewLocation(begin * w, count, k.data(), r.data(), added.d, added.u, added.w);
  });
  if (store) kernels_.push_back(kernel);
  CommitNewLocation(added);
  BIONIC_RETURN_IF_ERROR(Finalize());
  return result;
}

// The new location's row of V = L⁻¹K is v = (k − Kᵀy) / d; q, s1 and s2 take its terms.
void OrdinaryKriging::Engine::AccumulateNewLocation(size_t first, size_t count, const double* k,
                                                    const double* r, double d, double u_new,
                                                    double w_new) {
  for (size_t t = 0; t < count; ++t) {
    const double v = (k[t] - r[t]) / d;
    q_[first + t] += v * v;
    s1_[first + t] += u_new * v;
    s2_[first + t] += w_new * v;
  }
}

StatusOr<OrdinaryKriging::AddResult> OrdinaryKriging::Engine::AddAll(
    const std::vector<Reading>& readings, size_t* added) {
  *added = 0;
  BIONIC_RETURN_IF_ERROR(CheckFinite(readings));
  AddResult total;
  std::vector<NewLocation> pending;
  auto flush = [&]() -> Status {
    if (pending.empty()) return Status::Ok();
    AddNewLocationsToMaps(pending);
    pending.clear();
    return Finalize();
  };
  for (const Reading& reading : readings) {
    int col, row;
    const bool shares = std::isfinite(Support()) && boxes_.empty() &&
                        AtCellCentre(reading.x_m, reading.y_m, &col, &row) &&
                        FindLocation(reading.x_m, reading.y_m) < 0;
    if (!shares) {
      // Merged, off-centre or without a finite range: the reading is added on its own.
      BIONIC_RETURN_IF_ERROR(flush());
      auto one = Add(reading);
      if (!one.ok()) return one.status();
      total.merged = total.merged || one->merged;
      total.recomputed = total.recomputed || one->recomputed;
      ++*added;
      continue;
    }
    // AppendLocation up to its pass over the cells, which waits for the others'.
    NewLocation added_location;
    if (!StartNewLocation(reading, &added_location)) {
      // As AppendLocation: the factor is rebuilt, and the maps of every location with it, so
      // the waiting passes are not needed.
      pending.clear();
      BIONIC_RETURN_IF_ERROR(RecomputeWithNewLocation());
      total.recomputed = true;
      ++*added;
      continue;
    }
    EnsureCapacity(added_location.index + 1);
    kernels_.push_back(KernelFor(reading.x_m, reading.y_m));
    CommitNewLocation(added_location);
    pending.push_back(std::move(added_location));
    ++*added;
    if (pending.size() == kSharedPassLocations) BIONIC_RETURN_IF_ERROR(flush());
  }
  BIONIC_RETURN_IF_ERROR(flush());
  return total;
}

// What AppendLocation's pass over the cells does for each location, in their order, with the
// kernel sums of all of them computed together: each table row is read once for all of them.
void OrdinaryKriging::Engine::AddNewLocationsToMaps(const std::vector<NewLocation>& pending) {
  const size_t m = pending.size();
  const size_t count = n_;
  // Location j's sum runs over the locations before it; the later ones take coefficient 0.
  std::vector<std::vector<double>> coefficients(m, std::vector<double>(count, 0.0));
  std::vector<const double*> rows(m);
  for (size_t j = 0; j < m; ++j) {
    std::copy(pending[j].y.data(), pending[j].y.data() + pending[j].y.size(),
              coefficients[j].begin());
    rows[j] = coefficients[j].data();
  }
  const size_t w = static_cast<size_t>(grid_.width);
  const size_t strip = std::max<size_t>(1, kSharedPassCells / w);
  ParallelFor(static_cast<size_t>(grid_.height), threads_, 8, [&](size_t begin, size_t end) {
    // Per thread and reused; a strip of rows at a time keeps them small.
    thread_local std::vector<double> r, k;
    for (size_t row = begin; row < end; row += strip) {
      const size_t last = std::min(end, row + strip);
      const size_t cells = (last - row) * w;
      r.assign(m * cells, 0.0);
      k.resize(m * cells);
      for (size_t j = 0; j < m; ++j) {
        KernelRow(pending[j].index, static_cast<int>(row), static_cast<int>(last), &k[j * cells]);
      }
      CentreKernelSums(rows.data(), m, count, static_cast<int>(row), static_cast<int>(last),
                       r.data(), cells);
      for (size_t j = 0; j < m; ++j) {
        AccumulateNewLocation(row * w, cells, &k[j * cells], &r[j * cells], pending[j].d,
                              pending[j].u, pending[j].w);
      }
    }
  });
}

Status OrdinaryKriging::Engine::Finalize() {
  const size_t n = n_;
  const double uu = u_.head(n).squaredNorm();
  const double mean = u_.head(n).dot(w_.head(n)) / uu;
  const double c0 = TargetVariance();
  const size_t cells = grid_.cells();
  bool finite = std::isfinite(mean) && std::isfinite(uu) && uu > 0.0;
  for (size_t g = 0; g < cells && finite; ++g) {
    const double r = 1.0 - s1_[g];
    const double e = s2_[g] + r * mean;
    const double var = c0 - q_[g] + r * r / uu;
    if (!std::isfinite(e) || !std::isfinite(var)) {
      finite = false;
      break;
    }
    estimate_[g] = e;
    variance_[g] = var > 0.0 ? var : 0.0;
  }
  if (!finite) {
    return Status::Internal("kriging produced a non-finite value with " + model_.ToString() +
                            " on " + std::to_string(n) + " locations");
  }
  return Status::Ok();
}

StatusOr<std::vector<Prediction>> OrdinaryKriging::Engine::Predict(
    const std::vector<TargetPoint>& targets) const {
  const size_t n = n_;
  std::vector<double> q(targets.size()), s1(targets.size()), s2(targets.size());
  const size_t block = static_cast<size_t>(options_.block_cells);
  std::vector<double> dx(n), dy(n);
  for (size_t begin = 0; begin < targets.size(); begin += block) {
    const size_t count = std::min(block, targets.size() - begin);
    Eigen::MatrixXd v(n, count);
    for (size_t t = 0; t < count; ++t) {
      const TargetPoint& target = targets[begin + t];
      if (!std::isfinite(target.x_m) || !std::isfinite(target.y_m)) {
        return Status::InvalidArgument("a prediction target has a non-finite position");
      }
      for (size_t i = 0; i < n; ++i) {
        dx[i] = locs_.x[i] - target.x_m;
        dy[i] = locs_.y[i] - target.y_m;
      }
      TargetCovariances(dx.data(), dy.data(), n, v.col(t).data());
    }
    SolveBlock(&v, q.data() + begin, s1.data() + begin, s2.data() + begin);
  }
  const double uu = u_.head(n).squaredNorm();
  const double mean = u_.head(n).dot(w_.head(n)) / uu;
  std::vector<Prediction> out(targets.size());
  for (size_t t = 0; t < targets.size(); ++t) {
    const double r = 1.0 - s1[t];
    const double var = TargetVariance() - q[t] + r * r / uu;
    out[t] = {s2[t] + r * mean, var > 0.0 ? var : 0.0};
    if (!std::isfinite(out[t].estimate) || !std::isfinite(out[t].variance)) {
      return Status::Internal("kriging produced a non-finite prediction");
    }
  }
  return out;
}

std::vector<double> OrdinaryKriging::Engine::Weights(const TargetPoint& target) const {
  const size_t n = n_;
  std::vector<double> dx(n), dy(n);
  for (size_t i = 0; i < n; ++i) {
    dx[i] = locs_.x[i] - target.x_m;
    dy[i] = locs_.y[i] - target.y_m;
  }
  Eigen::VectorXd c0(n);
  TargetCovariances(dx.data(), dy.data(), n, c0.data());
  const auto lower = factor_.topLeftCorner(n, n).triangularView<Eigen::Lower>();
  const auto upper = factor_.topLeftCorner(n, n).transpose().triangularView<Eigen::Upper>();
  const Eigen::VectorXd x = upper.solve(lower.solve(c0));                        // C⁻¹c0
  const Eigen::VectorXd a = upper.solve(lower.solve(Eigen::VectorXd::Ones(n)));  // C⁻¹1
  const Eigen::VectorXd lambda = x + a * ((1.0 - x.sum()) / a.sum());
  return std::vector<double>(lambda.data(), lambda.data() + n);
}

size_t OrdinaryKriging::Engine::MemoryBytes() const {
  const size_t cells = grid_.cells();
  return sizeof(RowSpan) * spans_.capacity() +
         sizeof(double) * (capacity_ * capacity_ + box_values_.capacity() + offset_table_.size() +
                           2 * capacity_ + 7 * cells + 4 * locs_.size()) +
         sizeof(int) * locs_.count.size() + sizeof(LocationKernel) * kernels_.size();
}

}  // namespace bionic::geostat
