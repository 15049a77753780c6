// Long file: one class, Ordinary Kriging with its incremental update. The kernel sums, the
// envelope Cholesky, the banded solves and the add/rescale/refresh paths all keep the same
// invariants on the members (locations sorted by y, the envelope `first`, L, u, w, V, q, s1,
// s2); split across files they would have to be read together anyway.
#include "geostat/ordinary_kriging.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "core/parallel.h"
#include "geostat/covariance_kernels.h"

namespace bionic::geostat {
namespace {

// Scratch size for distance buffers.
constexpr size_t kChunk = 512;
// Locations appended together share one pass over the cells (AddAll), at most this many; the
// pass goes over strips of about kSharedPassCells cells, so that its scratch stays small.
constexpr size_t kSharedPassLocations = 16;
constexpr size_t kSharedPassCells = 2048;

// o_q[c] += a[q][0]·t0[c] + … + a[q][3]·t3[c] for c in [lo, hi) and four sums q, each term
// added in turn (as one sum at a time would), with each cell's four table values loaded once.
void FourSumsOfFour(size_t lo, size_t hi, const double* __restrict t0, const double* __restrict t1,
                    const double* __restrict t2, const double* __restrict t3,
                    const double (&a)[4][4], double* __restrict o0, double* __restrict o1,
                    double* __restrict o2, double* __restrict o3) {
  for (size_t c = lo; c < hi; ++c) {
    const double x0 = t0[c], x1 = t1[c], x2 = t2[c], x3 = t3[c];
    double v0 = o0[c], v1 = o1[c], v2 = o2[c], v3 = o3[c];
    v0 += a[0][0] * x0;
    v0 += a[0][1] * x1;
    v0 += a[0][2] * x2;
    v0 += a[0][3] * x3;
    v1 += a[1][0] * x0;
    v1 += a[1][1] * x1;
    v1 += a[1][2] * x2;
    v1 += a[1][3] * x3;
    v2 += a[2][0] * x0;
    v2 += a[2][1] * x1;
    v2 += a[2][2] * x2;
    v2 += a[2][3] * x3;
    v3 += a[3][0] * x0;
    v3 += a[3][1] * x1;
    v3 += a[3][2] * x2;
    v3 += a[3][3] * x3;
    o0[c] = v0;
    o1[c] = v1;
    o2[c] = v2;
    o3[c] = v3;
  }
}

// o[c] += a[0]·t[0][c] + … + a[N−1]·t[N−1][c] for c in [lo, hi), each term added in turn (as
// one location at a time would), with each cell's partial sum loaded and stored once for all N.
template <size_t N>
void OneSumOf(size_t lo, size_t hi, const double* const* t, const double* a, double* __restrict o) {
  const double* __restrict ts[N];
  double as[N];
  for (size_t b = 0; b < N; ++b) {
    ts[b] = t[b];
    as[b] = a[b];
  }
  for (size_t c = lo; c < hi; ++c) {
    double v = o[c];
    for (size_t b = 0; b < N; ++b) v += as[b] * ts[b][c];
    o[c] = v;
  }
}

}  // namespace

bool KrigingOptions::IsValid(std::string* error) const {
  if (!(merge_distance_m >= 0.0) || !std::isfinite(merge_distance_m)) {
    *error = "KrigingOptions.merge_distance_m must be ≥ 0 metres";
    return false;
  }
  if (!(measurement_error_variance >= 0.0) || !std::isfinite(measurement_error_variance)) {
    *error = "KrigingOptions.measurement_error_variance must be ≥ 0";
    return false;
  }
  if (!(initial_jitter > 0.0) || !(max_jitter >= initial_jitter) || max_jitter > 1.0) {
    *error = "KrigingOptions jitter must satisfy 0 < initial_jitter ≤ max_jitter ≤ 1";
    return false;
  }
  if (threads < 0) {
    *error = "KrigingOptions.threads must be ≥ 0 (0: one per hardware thread)";
    return false;
  }
  if (block_cells < 1) {
    *error = "KrigingOptions.block_cells must be ≥ 1";
    return false;
  }
  if (reserve_locations > kMaxReservedLocations) {
    *error =
        "KrigingOptions.reserve_locations must be at most " + std::to_string(kMaxReservedLocations);
    return false;
  }
  return true;
}

OrdinaryKriging::OrdinaryKriging(const GridSpec& grid, const VariogramModel& model,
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

StatusOr<std::unique_ptr<OrdinaryKriging>> OrdinaryKriging::Create(
    const GridSpec& grid, const VariogramModel& model, const std::vector<Reading>& readings,
    const KrigingOptions& options) {
  std::string error;
  if (!grid.IsValid(&error) || !model.IsValid(&error) || !options.IsValid(&error)) {
    return Status::InvalidArgument(error);
  }
  if (readings.empty()) return Status::InvalidArgument("kriging needs at least one reading");
  std::unique_ptr<OrdinaryKriging> engine(new OrdinaryKriging(grid, model, options));
  for (const Reading& r : readings) {
    if (!r.IsFinite()) {
      return Status::InvalidArgument("a reading has a non-finite position or value");
    }
    engine->StoreReading(r);
  }
  engine->n_ = engine->loc_x_.size();
  BIONIC_RETURN_IF_ERROR(engine->Recompute());
  return engine;
}

double OrdinaryKriging::DataVariance() const {
  double v = model_.sill() * (1.0 + jitter_);
  if (options_.duplicates == DuplicatePolicy::kMeasurementError) {
    v += options_.measurement_error_variance;
  }
  return v;
}

double OrdinaryKriging::DataCovariance(size_t i, size_t j) const {
  if (i == j) return DataVariance();
  const double dx = loc_x_[i] - loc_x_[j], dy = loc_y_[i] - loc_y_[j];
  const double h = std::sqrt(dx * dx + dy * dy);
  // Two distinct locations at distance 0 (only possible without merging) share the continuous
  // part of the covariance, not the nugget.
  return h > 0.0 ? model_.Covariance(h) : model_.psill;
}

double OrdinaryKriging::TargetVariance() const {
  return options_.duplicates == DuplicatePolicy::kMeasurementError ? model_.psill : model_.sill();
}

void OrdinaryKriging::TargetCovariances(const double* dx, const double* dy, size_t count,
                                        double* out) const {
  double h[kChunk];
  // Exact interpolation: a target on a data location sees the full sill; with measurement
  // error, only the continuous part.
  const double at_zero =
      options_.duplicates == DuplicatePolicy::kMeasurementError ? model_.psill : model_.sill();
  for (size_t begin = 0; begin < count; begin += kChunk) {
    const size_t len = std::min(kChunk, count - begin);
    for (size_t i = 0; i < len; ++i) {
      h[i] = std::sqrt(dx[begin + i] * dx[begin + i] + dy[begin + i] * dy[begin + i]);
    }
    CovarianceOfDistances(model_, h, len, at_zero, out + begin);
  }
}

int OrdinaryKriging::FindLocation(double x, double y) const {
  if (options_.duplicates != DuplicatePolicy::kMerge) return -1;
  const double r2 = options_.merge_distance_m * options_.merge_distance_m;
  for (size_t i = 0; i < loc_x_.size(); ++i) {
    const double dx = loc_x_[i] - x;
    const double dy = loc_y_[i] - y;
    if (dx * dx + dy * dy <= r2) return static_cast<int>(i);
  }
  return -1;
}

bool OrdinaryKriging::AtCellCentre(double x, double y, int* col, int* row) const {
  // A reading at a cell centre (to a nanometre per metre of cell) uses the offset table.
  const double tolerance = 1e-9 * grid_.cell_size_m;
  return grid_.CellOf(x, y, col, row) && std::abs(x - grid_.CentreX(*col)) <= tolerance &&
         std::abs(y - grid_.CentreY(*row)) <= tolerance;
}

double OrdinaryKriging::Support() const {
  return model_.type == ModelType::kSpherical ? model_.range
                                              : std::numeric_limits<double>::infinity();
}

OrdinaryKriging::Reach OrdinaryKriging::ReachFor(double x, double y) const {
  Reach box;
  box.col_end = grid_.width;
  box.row_end = grid_.height;
  const double support = Support();
  if (!std::isfinite(support)) return box;
  // The cells whose centres are less than `support` away along each axis; every other cell's
  // covariance is exactly 0. Found by stepping, so rounding cannot leave a cell out.
  auto span = [](double centre_of_0, double cell, int count, double at, double reach, int* begin,
                 int* end) {
    auto centre = [&](int i) { return centre_of_0 + i * cell; };
    int b = static_cast<int>(
        std::clamp(std::floor((at - reach - centre_of_0) / cell), 0.0, static_cast<double>(count)));
    while (b > 0 && centre(b - 1) > at - reach) --b;
    while (b < count && centre(b) <= at - reach) ++b;
    int e = static_cast<int>(
        std::clamp(std::ceil((at + reach - centre_of_0) / cell), 0.0, static_cast<double>(count)));
    while (e < count && centre(e) < at + reach) ++e;
    while (e > b && centre(e - 1) >= at + reach) --e;
    *begin = b;
    *end = std::max(b, e);
  };
  span(grid_.CentreX(0), grid_.cell_size_m, grid_.width, x, support, &box.col_begin, &box.col_end);
  span(grid_.CentreY(0), grid_.cell_size_m, grid_.height, y, support, &box.row_begin, &box.row_end);
  return box;
}

OrdinaryKriging::LocationKernel OrdinaryKriging::KernelFor(double x, double y) {
  LocationKernel kernel;
  int col, row;
  if (AtCellCentre(x, y, &col, &row)) {
    kernel.col = col;
    kernel.row = row;
    const Reach reach = ReachFor(x, y);
    kernel.col_begin = reach.col_begin;
    kernel.col_end = reach.col_end;
    kernel.row_begin = reach.row_begin;
    kernel.row_end = reach.row_end;
    return kernel;
  }
  // Otherwise a box of box_values_, filled by the caller.
  kernel.explicit_row = static_cast<int>(boxes_.size());
  boxes_.push_back(AddBox(x, y));
  explicit_location_.push_back(kernels_.size());
  return kernel;
}

OrdinaryKriging::CovarianceBox OrdinaryKriging::AddBox(double x, double y) {
  const Reach reach = ReachFor(x, y);
  CovarianceBox box;
  box.row_begin = reach.row_begin;
  box.row_end = reach.row_end;
  box.first_span = spans_.size();
  box.offset = box_values_end_;
  size_t offset = box.offset;
  const double support = Support();
  for (int row = reach.row_begin; row < reach.row_end; ++row) {
    RowSpan span{reach.col_begin, reach.col_end, offset};
    if (std::isfinite(support)) {
      // The cells of the row nearer than the range, by the very distance TargetCovariances
      // computes, so that every cell left out has a covariance of exactly 0.
      const double dy = y - grid_.CentreY(row);
      auto near = [&](int col) {
        const double dx = x - grid_.CentreX(col);
        return std::sqrt(dx * dx + dy * dy) < support;
      };
      while (span.col_begin < span.col_end && !near(span.col_begin)) ++span.col_begin;
      while (span.col_end > span.col_begin && !near(span.col_end - 1)) --span.col_end;
    }
    offset += span.width();
    spans_.push_back(span);
  }
  box_values_end_ = offset;
  return box;
}

void OrdinaryKriging::KernelRow(size_t i, int row_begin, int row_end, double* out) const {
  const size_t w = static_cast<size_t>(grid_.width);
  const size_t first = static_cast<size_t>(row_begin) * w;
  const size_t count = static_cast<size_t>(row_end - row_begin) * w;
  if (i < kernels_.size() && kernels_[i].col >= 0) {
    const LocationKernel& k = kernels_[i];
    const size_t stride = 2 * w - 1;
    for (int row = row_begin; row < row_end; ++row) {
      const double* t =
          &offset_table_[static_cast<size_t>(row - k.row + grid_.height - 1) * stride +
                         (w - 1 - static_cast<size_t>(k.col))];
      std::copy(t, t + w, out + static_cast<size_t>(row - row_begin) * w);
    }
    return;
  }
  if (i < kernels_.size() && kernels_[i].explicit_row >= 0) {
    const CovarianceBox& box = boxes_[static_cast<size_t>(kernels_[i].explicit_row)];
    std::fill(out, out + count, 0.0);
    for (int row = std::max(row_begin, box.row_begin); row < std::min(row_end, box.row_end);
         ++row) {
      const RowSpan& span = Span(box, row);
      const double* values = &box_values_[span.offset];
      std::copy(
          values, values + span.width(),
          out + static_cast<size_t>(row - row_begin) * w + static_cast<size_t>(span.col_begin));
    }
    return;
  }
  // Not stored yet (a location being added): compute from coordinates.
  double dx[kChunk], dy[kChunk];
  for (size_t begin = 0; begin < count; begin += kChunk) {
    const size_t len = std::min(kChunk, count - begin);
    for (size_t t = 0; t < len; ++t) {
      dx[t] = loc_x_[i] - cell_x_[first + begin + t];
      dy[t] = loc_y_[i] - cell_y_[first + begin + t];
    }
    TargetCovariances(dx, dy, len, out + begin);
  }
}

void OrdinaryKriging::BuildKernels() {
  const int w = grid_.width, h = grid_.height;
  const size_t stride = static_cast<size_t>(2 * w - 1);
  offset_table_.assign(stride * static_cast<size_t>(2 * h - 1), 0.0);
  std::vector<double> dx(stride), dy(stride);
  for (int dr = -(h - 1); dr <= h - 1; ++dr) {
    for (int dc = -(w - 1); dc <= w - 1; ++dc) {
      dx[static_cast<size_t>(dc + w - 1)] = dc * grid_.cell_size_m;
      dy[static_cast<size_t>(dc + w - 1)] = dr * grid_.cell_size_m;
    }
    TargetCovariances(dx.data(), dy.data(), stride,
                      &offset_table_[static_cast<size_t>(dr + h - 1) * stride]);
  }
  kernels_.clear();
  explicit_location_.clear();
  boxes_.clear();
  box_values_.clear();  // keeps its capacity, so a rebuild of the same size does not reallocate
  box_values_end_ = 0;
  spans_.clear();
  for (size_t i = 0; i < n_; ++i) kernels_.push_back(KernelFor(loc_x_[i], loc_y_[i]));
  // Room for a quarter more, so that the next readings do not reallocate at once.
  box_values_.reserve(box_values_end_ + box_values_end_ / 4);
  box_values_.resize(box_values_end_);
  ParallelFor(boxes_.size(), threads_, 16, [&](size_t begin, size_t end) {
    std::vector<double> dx, dy;
    for (size_t j = begin; j < end; ++j) {
      const CovarianceBox& box = boxes_[j];
      const size_t i = explicit_location_[j];
      for (int row = box.row_begin; row < box.row_end; ++row) {
        const RowSpan& span = Span(box, row);
        dx.resize(span.width());
        dy.resize(span.width());
        for (int col = span.col_begin; col < span.col_end; ++col) {
          dx[static_cast<size_t>(col - span.col_begin)] = loc_x_[i] - grid_.CentreX(col);
          dy[static_cast<size_t>(col - span.col_begin)] = loc_y_[i] - grid_.CentreY(row);
        }
        TargetCovariances(dx.data(), dy.data(), span.width(), &box_values_[span.offset]);
      }
    }
  });
}

void OrdinaryKriging::CentreKernelSums(const double* const* coefficients, size_t m, size_t count,
                                       int row_begin, int row_end, double* out,
                                       size_t out_stride) const {
  const size_t w = static_cast<size_t>(grid_.width);
  const size_t stride = 2 * w - 1;
  auto table_row = [&](const LocationKernel& k, int row) {
    return &offset_table_[static_cast<size_t>(row - k.row + grid_.height - 1) * stride +
                          (w - 1 - static_cast<size_t>(k.col))];
  };
  // Four locations share a pass over the cells all four reach; the cells only some of them reach
  // get those one at a time. Every cell still receives each sum's terms one after another in
  // location order, as with one pass per location, so the sums are the same to the last bit. A
  // location whose coefficient in one of the sums is 0 adds ±0 to that sum, which leaves a
  // partial sum unchanged unless it is −0 (sums start at +0; only an underflow far below any
  // covariance here gives −0), so the m sums can share their batches. With fewer than four sums
  // (a reading added alone, a merge's value sums, a step that appends fewer than four
  // locations) the batches hold eight locations, which all reach most rows at the study's
  // ranges: a row they all reach takes the eight in one pass, which loads and stores its partial
  // sums half as often; any other row goes as two batches of four.
  const size_t batch_size = m < 4 ? 8 : 4;
  const LocationKernel* k[8];
  size_t batch[8];
  double a[8];
  auto apply = [&](size_t b, double* o, const double* t, size_t from, size_t to) {
    const double ab = a[b];
    for (size_t c = from; c < to; ++c) o[c] += ab * t[c];
  };
  // One row for the batch's locations [f, f + count), count ≤ 4.
  auto row_of_four = [&](size_t f, size_t count_in_batch, int row) {
    const double* t[4];
    size_t lo = 0, hi = w;
    bool all = count_in_batch == 4;
    for (size_t b = 0; b < count_in_batch; ++b) {
      t[b] = table_row(*k[f + b], row);
      all = all && row >= k[f + b]->row_begin && row < k[f + b]->row_end;
      lo = std::max(lo, static_cast<size_t>(k[f + b]->col_begin));
      hi = std::min(hi, static_cast<size_t>(k[f + b]->col_end));
    }
    const size_t row_offset = static_cast<size_t>(row - row_begin) * w;
    size_t j = 0;
    if (all && lo < hi) {
      // Four sums at a time: the four table values of a cell are loaded once for all four.
      for (; j + 4 <= m; j += 4) {
        double* o[4];
        double a4[4][4];
        for (size_t q = 0; q < 4; ++q) {
          o[q] = out + (j + q) * out_stride + row_offset;
          for (size_t b = 0; b < 4; ++b) a4[q][b] = coefficients[j + q][batch[f + b]];
          for (size_t b = 0; b < 4; ++b) {
            a[b] = a4[q][b];
            apply(b, o[q], t[b], static_cast<size_t>(k[f + b]->col_begin), lo);
          }
        }
        FourSumsOfFour(lo, hi, t[0], t[1], t[2], t[3], a4, o[0], o[1], o[2], o[3]);
        for (size_t q = 0; q < 4; ++q) {
          for (size_t b = 0; b < 4; ++b) {
            a[b] = a4[q][b];
            apply(b, o[q], t[b], hi, static_cast<size_t>(k[f + b]->col_end));
          }
        }
      }
    }
    for (; j < m; ++j) {
      double* o = out + j * out_stride + row_offset;
      for (size_t b = 0; b < count_in_batch; ++b) a[b] = coefficients[j][batch[f + b]];
      if (all && lo < hi) {
        for (size_t b = 0; b < 4; ++b) {
          apply(b, o, t[b], static_cast<size_t>(k[f + b]->col_begin), lo);
        }
        OneSumOf<4>(lo, hi, t, a, o);
        for (size_t b = 0; b < 4; ++b) {
          apply(b, o, t[b], hi, static_cast<size_t>(k[f + b]->col_end));
        }
        continue;
      }
      for (size_t b = 0; b < count_in_batch; ++b) {
        if (row < k[f + b]->row_begin || row >= k[f + b]->row_end) continue;
        apply(b, o, t[b], static_cast<size_t>(k[f + b]->col_begin),
              static_cast<size_t>(k[f + b]->col_end));
      }
    }
  };
  // One row for a batch of eight; false when not all eight reach it.
  auto row_of_eight = [&](int row) {
    const double* t[8];
    size_t lo = 0, hi = w;
    for (size_t b = 0; b < 8; ++b) {
      if (row < k[b]->row_begin || row >= k[b]->row_end) return false;
      t[b] = table_row(*k[b], row);
      lo = std::max(lo, static_cast<size_t>(k[b]->col_begin));
      hi = std::min(hi, static_cast<size_t>(k[b]->col_end));
    }
    if (lo >= hi) return false;
    const size_t row_offset = static_cast<size_t>(row - row_begin) * w;
    for (size_t j = 0; j < m; ++j) {
      double* o = out + j * out_stride + row_offset;
      for (size_t b = 0; b < 8; ++b) a[b] = coefficients[j][batch[b]];
      for (size_t b = 0; b < 8; ++b) {
        apply(b, o, t[b], static_cast<size_t>(k[b]->col_begin), lo);
      }
      OneSumOf<8>(lo, hi, t, a, o);
      for (size_t b = 0; b < 8; ++b) {
        apply(b, o, t[b], hi, static_cast<size_t>(k[b]->col_end));
      }
    }
    return true;
  };
  // The rows a full batch all reach when its locations reach the same columns (once a fitted
  // range exceeds the field, as it soon does on the study's fields, every row and the whole
  // width): the same passes as row_of_eight and row_of_four, in the same order, without what
  // those redo for each row (gathering the coefficients, finding the columns, the edges, which
  // are empty here). On rows of 100 cells that setup cost a large share of the pass itself.
  auto shared_rows = [&](int rows_begin, int rows_end) {
    const size_t lo = static_cast<size_t>(k[0]->col_begin);
    const size_t hi = static_cast<size_t>(k[0]->col_end);
    const double* t[8];
    for (size_t b = 0; b < batch_size; ++b) t[b] = table_row(*k[b], rows_begin);
    double coef[kSharedPassLocations][8];
    for (size_t j = 0; j < m; ++j) {
      for (size_t b = 0; b < batch_size; ++b) coef[j][b] = coefficients[j][batch[b]];
    }
    double quad[kSharedPassLocations / 4][4][4];
    if (batch_size == 4) {
      for (size_t j = 0; j + 4 <= m; j += 4) {
        for (size_t q = 0; q < 4; ++q) {
          for (size_t b = 0; b < 4; ++b) quad[j / 4][q][b] = coef[j + q][b];
        }
      }
    }
    for (int row = rows_begin; row < rows_end; ++row) {
      if (row > rows_begin) {
        for (size_t b = 0; b < batch_size; ++b) t[b] += stride;
      }
      double* o = out + static_cast<size_t>(row - row_begin) * w;
      size_t j = 0;
      if (batch_size == 8) {
        for (; j < m; ++j) OneSumOf<8>(lo, hi, t, coef[j], o + j * out_stride);
      } else {
        for (; j + 4 <= m; j += 4) {
          double* oq = o + j * out_stride;
          FourSumsOfFour(lo, hi, t[0], t[1], t[2], t[3], quad[j / 4], oq, oq + out_stride,
                         oq + 2 * out_stride, oq + 3 * out_stride);
        }
        for (; j < m; ++j) OneSumOf<4>(lo, hi, t, coef[j], o + j * out_stride);
      }
    }
  };
  auto flush = [&](size_t count_in_batch) {
    int r0 = row_end, r1 = row_begin;
    int shared_begin = row_begin, shared_end = row_end;
    bool same_columns = true;
    for (size_t b = 0; b < count_in_batch; ++b) {
      k[b] = &kernels_[batch[b]];
      r0 = std::min(r0, k[b]->row_begin);
      r1 = std::max(r1, k[b]->row_end);
      shared_begin = std::max(shared_begin, k[b]->row_begin);
      shared_end = std::min(shared_end, k[b]->row_end);
      same_columns =
          same_columns && k[b]->col_begin == k[0]->col_begin && k[b]->col_end == k[0]->col_end;
    }
    // shared_rows' coefficient arrays hold kSharedPassLocations sums (AddAll's most).
    if (count_in_batch < batch_size || !same_columns || k[0]->col_begin >= k[0]->col_end ||
        m > kSharedPassLocations) {
      shared_end = shared_begin;
    }
    shared_end = std::max(shared_begin, shared_end);
    if (shared_begin < shared_end) shared_rows(shared_begin, shared_end);
    for (int row = std::max(row_begin, r0); row < std::min(row_end, r1); ++row) {
      if (row >= shared_begin && row < shared_end) continue;
      if (count_in_batch == 8 && row_of_eight(row)) continue;
      row_of_four(0, std::min<size_t>(4, count_in_batch), row);
      if (count_in_batch > 4) row_of_four(4, count_in_batch - 4, row);
    }
  };
  size_t filled = 0;
  for (size_t i = 0; i < count; ++i) {
    if (kernels_[i].col < 0) continue;
    bool needed = false;
    for (size_t j = 0; j < m && !needed; ++j) needed = coefficients[j][i] != 0.0;
    if (!needed) continue;
    batch[filled++] = i;
    if (filled == batch_size) {
      flush(batch_size);
      filled = 0;
    }
  }
  if (filled > 0) flush(filled);
}

void OrdinaryKriging::KernelSum(const double* coefficient, size_t count, int row_begin, int row_end,
                                double* out, const double* append) {
  const size_t w = static_cast<size_t>(grid_.width);
  const size_t stride = 2 * w - 1;
  const size_t cells = static_cast<size_t>(row_end - row_begin) * w;
  std::fill(out, out + cells, 0.0);
  // Cell-centre locations: short vector updates from the cached offset table, four locations
  // per pass over the output so that it is loaded and stored a quarter as often.
  auto table_row = [&](const LocationKernel& k, int row) {
    return &offset_table_[static_cast<size_t>(row - k.row + grid_.height - 1) * stride +
                          (w - 1 - static_cast<size_t>(k.col))];
  };
  size_t batch[4];
  size_t filled = 0;
  auto flush = [&](size_t count_in_batch) {
    for (int row = row_begin; row < row_end; ++row) {
      double* o = out + static_cast<size_t>(row - row_begin) * w;
      if (count_in_batch == 4) {
        const double a0 = coefficient[batch[0]], a1 = coefficient[batch[1]];
        const double a2 = coefficient[batch[2]], a3 = coefficient[batch[3]];
        const double* t0 = table_row(kernels_[batch[0]], row);
        const double* t1 = table_row(kernels_[batch[1]], row);
        const double* t2 = table_row(kernels_[batch[2]], row);
        const double* t3 = table_row(kernels_[batch[3]], row);
        for (size_t c = 0; c < w; ++c) o[c] += a0 * t0[c] + a1 * t1[c] + a2 * t2[c] + a3 * t3[c];
      } else {
        for (size_t b = 0; b < count_in_batch; ++b) {
          const double a = coefficient[batch[b]];
          const double* t = table_row(kernels_[batch[b]], row);
          for (size_t c = 0; c < w; ++c) o[c] += a * t[c];
        }
      }
    }
  };
  // With a finite range each location updates only the cells within it instead: fewer cells
  // than four passes over the whole rows save once the range is under about half the field.
  const bool clip = std::isfinite(Support());
  if (clip) {
    CentreKernelSums(&coefficient, 1, count, row_begin, row_end, out, cells);
  } else {
    for (size_t i = 0; i < count; ++i) {
      if (coefficient[i] == 0.0 || kernels_[i].col < 0) continue;
      batch[filled++] = i;
      if (filled == 4) {
        flush(4);
        filled = 0;
      }
    }
    if (filled > 0) flush(filled);
  }
  // Off-centre locations: each adds its box of stored covariances, row by row. Without a finite
  // range every box is the whole grid, and four share one pass over the output, as above.
  size_t m = 0;
  while (m < boxes_.size() && explicit_location_[m] < count) ++m;
  for (size_t j = 0; j < m;) {
    if (!clip && j + 4 <= m) {
      const double a0 = coefficient[explicit_location_[j]];
      const double a1 = coefficient[explicit_location_[j + 1]];
      const double a2 = coefficient[explicit_location_[j + 2]];
      const double a3 = coefficient[explicit_location_[j + 3]];
      for (int row = row_begin; row < row_end; ++row) {
        const double* v0 = &box_values_[Span(boxes_[j], row).offset];
        const double* v1 = &box_values_[Span(boxes_[j + 1], row).offset];
        const double* v2 = &box_values_[Span(boxes_[j + 2], row).offset];
        const double* v3 = &box_values_[Span(boxes_[j + 3], row).offset];
        double* o = out + static_cast<size_t>(row - row_begin) * w;
        for (size_t c = 0; c < w; ++c) o[c] += a0 * v0[c] + a1 * v1[c] + a2 * v2[c] + a3 * v3[c];
      }
      j += 4;
      continue;
    }
    const CovarianceBox& box = boxes_[j];
    const double a = coefficient[explicit_location_[j]];
    const int r0 = std::max(row_begin, box.row_begin), r1 = std::min(row_end, box.row_end);
    for (int row = r0; row < r1 && a != 0.0; ++row) {
      const RowSpan& span = Span(box, row);
      const double* values = &box_values_[span.offset];
      double* o =
          out + static_cast<size_t>(row - row_begin) * w + static_cast<size_t>(span.col_begin);
      for (size_t c = 0; c < span.width(); ++c) o[c] += a * values[c];
    }
    ++j;
  }
  // The location being added is the newest box; its covariances come from `append`.
  if (append != nullptr) {
    const CovarianceBox& box = boxes_.back();
    for (int row = std::max(row_begin, box.row_begin); row < std::min(row_end, box.row_end);
         ++row) {
      const RowSpan& span = Span(box, row);
      const double* from =
          append + static_cast<size_t>(row - row_begin) * w + static_cast<size_t>(span.col_begin);
      std::copy(from, from + span.width(), &box_values_[span.offset]);
    }
  }
}

void OrdinaryKriging::KernelBlock(int row_begin, int row_end, size_t skip, RowMatrix* block) const {
  const size_t cells = static_cast<size_t>(row_end - row_begin) * static_cast<size_t>(grid_.width);
  block->resize(static_cast<Eigen::Index>(n_ - skip), static_cast<Eigen::Index>(cells));
  for (size_t i = skip; i < n_; ++i) {
    KernelRow(i, row_begin, row_end, block->row(static_cast<Eigen::Index>(i - skip)).data());
  }
}

void OrdinaryKriging::EnsureCapacity(size_t locations) {
  if (locations <= capacity_) return;
  size_t target = std::max<size_t>(
      {locations, 64, capacity_ + capacity_ / 2, capacity_ == 0 ? options_.reserve_locations : 0});
  if (options_.max_grown_locations > 0) {
    target = std::max(locations, std::min(target, options_.max_grown_locations));
  }
  Eigen::MatrixXd factor = Eigen::MatrixXd::Zero(target, target);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(target), w = Eigen::VectorXd::Zero(target);
  if (capacity_ > 0) {
    const size_t keep = std::min(n_, capacity_);
    factor.topLeftCorner(keep, keep) = factor_.topLeftCorner(keep, keep);
    u.head(keep) = u_.head(keep);
    w.head(keep) = w_.head(keep);
  }
  factor_ = std::move(factor);
  u_ = std::move(u);
  w_ = std::move(w);
  capacity_ = target;
}

bool OrdinaryKriging::Factorize(const std::vector<size_t>& first) {
  const size_t n = n_;
  // Rows [j, end[j]) of column j are inside the envelope; below them C is exactly 0.
  std::vector<size_t> end(n);
  for (size_t j = 0, i = 0; j < n; ++j) {
    i = std::max(i, j);
    while (i < n && first[i] <= j) ++i;
    end[j] = i;
  }
  // Fill the lower triangle of C and factor it in place; on failure retry with more jitter.
  for (double jitter = 0.0;;) {
    jitter_ = jitter;
    auto block = factor_.topLeftCorner(n, n);
    ParallelFor(n, threads_, 64, [&](size_t begin, size_t last) {
      for (size_t j = begin; j < last; ++j) {
        for (size_t i = j; i < end[j]; ++i) block(i, j) = DataCovariance(i, j);
        for (size_t i = end[j]; i < n; ++i) block(i, j) = 0.0;
      }
    });
    if (FactorizeEnvelope(first, end)) return true;
    jitter = jitter == 0.0 ? options_.initial_jitter : jitter * 10.0;
    if (jitter > options_.max_jitter * (1.0 + 1e-9)) return false;
  }
}

// Left-looking blocked Cholesky that keeps to the envelope: a block column is updated from the
// columns [first, k0) its rows reach, and only the rows [k0, end) that reach it are computed.
// Outside the envelope L is zero, as C is.
bool OrdinaryKriging::FactorizeEnvelope(const std::vector<size_t>& first,
                                        const std::vector<size_t>& end) {
  const size_t n = n_;
  if (first[n - 1] == 0) {
    // No envelope to keep to: Eigen's dense factorisation.
    Eigen::Ref<Eigen::MatrixXd> c = factor_.topLeftCorner(n, n);
    return Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower>(c).info() == Eigen::Success;
  }
  constexpr size_t kBlock = 64;
  for (size_t k0 = 0; k0 < n; k0 += kBlock) {
    const size_t kb = std::min(kBlock, n - k0);
    const size_t lo = first[k0];
    const size_t rows = std::max(end[k0 + kb - 1], k0 + kb) - k0;
    if (lo < k0) {
      factor_.block(k0, k0, rows, kb).noalias() -=
          factor_.block(k0, lo, rows, k0 - lo) * factor_.block(k0, lo, kb, k0 - lo).transpose();
    }
    Eigen::Ref<Eigen::MatrixXd> diagonal = factor_.block(k0, k0, kb, kb);
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower> llt(diagonal);
    if (llt.info() != Eigen::Success) return false;
    if (rows > kb) {
      factor_.block(k0, k0, kb, kb)
          .transpose()
          .triangularView<Eigen::Upper>()
          .solveInPlace<Eigen::OnTheRight>(factor_.block(k0 + kb, k0, rows - kb, kb));
    }
  }
  return true;
}

void OrdinaryKriging::SolveBlock(Eigen::MatrixXd* v, double* q, double* s1, double* s2) const {
  const size_t n = n_;
  factor_.topLeftCorner(n, n).triangularView<Eigen::Lower>().solveInPlace(*v);
  const auto u = u_.head(n);
  const auto w = w_.head(n);
  for (Eigen::Index t = 0; t < v->cols(); ++t) {
    q[t] = v->col(t).squaredNorm();
    s1[t] = u.dot(v->col(t));
    s2[t] = w.dot(v->col(t));
  }
}

// `v` holds rows [skip, n) of K for the cells of grid rows [row_begin, row_end); rows below
// `skip` of K are zero, so those of V = L⁻¹K are zero too, and row i of L is zero left of
// first[i] (non-decreasing). Row blocks of L are solved in turn, each after subtracting the band
// of solved rows on its left: the work is the band's area, not the triangle's.
void OrdinaryKriging::SolveBandedBlock(size_t skip, const std::vector<size_t>& first, int row_begin,
                                       RowMatrix* v) {
  const size_t n = n_;
  constexpr size_t kRows = 64;
  if (skip == 0 && first[n - 1] == 0) {
    // No envelope to keep to: Eigen's blocked solve of the whole triangle.
    factor_.topLeftCorner(n, n).triangularView<Eigen::Lower>().solveInPlace(*v);
  } else {
    for (size_t i0 = skip; i0 < n; i0 += kRows) {
      const size_t rows = std::min(kRows, n - i0);
      const size_t lo = std::max(skip, first[i0]);
      auto target =
          v->middleRows(static_cast<Eigen::Index>(i0 - skip), static_cast<Eigen::Index>(rows));
      if (lo < i0) {
        target.noalias() -=
            factor_.block(i0, lo, rows, i0 - lo) *
            v->middleRows(static_cast<Eigen::Index>(lo - skip), static_cast<Eigen::Index>(i0 - lo));
      }
      factor_.block(i0, i0, rows, rows).triangularView<Eigen::Lower>().solveInPlace(target);
    }
  }
  // q, s1 and s2 of every cell, a row of V at a time (rows are contiguous).
  const Eigen::Index cells = v->cols();
  Eigen::ArrayXd q = Eigen::ArrayXd::Zero(cells), s1 = q, s2 = q;
  for (Eigen::Index r = 0; r < v->rows(); ++r) {
    const auto row = v->row(r).transpose().array();
    q += row.square();
    s1 += u_[static_cast<Eigen::Index>(skip) + r] * row;
    s2 += w_[static_cast<Eigen::Index>(skip) + r] * row;
  }
  const size_t first_cell = static_cast<size_t>(row_begin) * static_cast<size_t>(grid_.width);
  for (Eigen::Index t = 0; t < cells; ++t) {
    const size_t g = first_cell + static_cast<size_t>(t);
    q_[g] = q[t];
    s1_[g] = s1[t];
    s2_[g] = s2[t];
  }
}

std::vector<size_t> OrdinaryKriging::SortLocationsByY() {
  std::vector<size_t> order(n_);
  for (size_t i = 0; i < n_; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return loc_y_[a] < loc_y_[b]; });
  PermuteLocations(order);
  return order;
}

void OrdinaryKriging::PermuteLocations(const std::vector<size_t>& order) {
  auto permute = [&](auto& values) {
    const auto before = values;
    for (size_t i = 0; i < order.size(); ++i) values[i] = before[order[i]];
  };
  permute(loc_x_);
  permute(loc_y_);
  permute(loc_value_);
  permute(loc_sum_);
  permute(loc_count_);
}

Status OrdinaryKriging::Recompute() {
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
    return static_cast<size_t>(std::upper_bound(loc_y_.begin(),
                                                loc_y_.begin() + static_cast<std::ptrdiff_t>(n),
                                                y - support) -
                               loc_y_.begin());
  };
  // Row i of C and L is zero left of first[i].
  std::vector<size_t> first(n);
  for (size_t i = 0; i < n; ++i) first[i] = reach(loc_y_[i]);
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
  w_.head(n) = lower.solve(Eigen::Map<const Eigen::VectorXd>(loc_value_.data(), n));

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

bool OrdinaryKriging::IsRescaleOf(const VariogramModel& model) const {
  if (model.type != model_.type || model.shape != model_.shape || model.range != model_.range) {
    return false;
  }
  // Same nugget-to-sill ratio, exactly as the covariance matrix sees it.
  return model.nugget * model_.sill() == model_.nugget * model.sill();
}

// C' = kC gives L' = √k L, u' = u/√k, w' = w/√k, V' = √k V: q scales by k, s1 and s2 do not,
// so the estimate is unchanged and the variance scales by k.
void OrdinaryKriging::Rescale(const VariogramModel& model) {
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

Status OrdinaryKriging::SetModel(const VariogramModel& model) {
  std::string error;
  if (!model.IsValid(&error)) return Status::InvalidArgument(error);
  if (IsRescaleOf(model)) {
    Rescale(model);
    return Finalize();
  }
  return RecomputeWith(model);
}

Status OrdinaryKriging::RecomputeWith(const VariogramModel& model) {
  const VariogramModel previous = model_;
  model_ = model;
  const Status status = Recompute();
  if (!status.ok()) {
    // Keep serving the maps of the model that worked.
    model_ = previous;
    BIONIC_RETURN_IF_ERROR(Recompute());
  }
  return status;
}

void OrdinaryKriging::StoreReading(const Reading& r) {
  ++readings_;
  const int existing = FindLocation(r.x_m, r.y_m);
  if (existing >= 0) {
    loc_sum_[existing] += r.value;
    loc_count_[existing] += 1;
    loc_value_[existing] = loc_sum_[existing] / loc_count_[existing];
    return;
  }
  loc_x_.push_back(r.x_m);
  loc_y_.push_back(r.y_m);
  loc_value_.push_back(r.value);
  loc_sum_.push_back(r.value);
  loc_count_.push_back(1);
}

Status OrdinaryKriging::AddAllWithModel(const std::vector<Reading>& readings,
                                        const VariogramModel& model) {
  std::string error;
  if (!model.IsValid(&error)) return Status::InvalidArgument(error);
  for (const Reading& r : readings) {
    if (!r.IsFinite()) {
      return Status::InvalidArgument("a reading has a non-finite position or value");
    }
  }
  // A rescale keeps the factor, so the readings must join it first.
  if (IsRescaleOf(model)) {
    for (const Reading& r : readings) BIONIC_RETURN_IF_ERROR(Add(r).status());
    return SetModel(model);
  }
  // Appended in order and merged as Add would, so the recompute sees the same locations in the
  // same order as after the Adds (it depends on nothing else).
  for (const Reading& r : readings) StoreReading(r);
  n_ = loc_x_.size();
  return RecomputeWith(model);
}

void OrdinaryKriging::RemoveLastLocation() {
  --readings_;
  loc_x_.pop_back();
  loc_y_.pop_back();
  loc_value_.pop_back();
  loc_sum_.pop_back();
  loc_count_.pop_back();
  if (kernels_.size() > loc_x_.size()) {
    if (kernels_.back().explicit_row >= 0) {
      box_values_end_ = boxes_.back().offset;
      box_values_.resize(box_values_end_);
      spans_.resize(boxes_.back().first_span);
      boxes_.pop_back();
      explicit_location_.pop_back();
    }
    kernels_.pop_back();
  }
  n_ = loc_x_.size();
}

StatusOr<OrdinaryKriging::AddResult> OrdinaryKriging::Add(const Reading& reading) {
  if (!reading.IsFinite()) {
    return Status::InvalidArgument("a reading has a non-finite position or value");
  }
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
Status OrdinaryKriging::RefreshValues() {
  const size_t n = n_;
  const auto lower = factor_.topLeftCorner(n, n).triangularView<Eigen::Lower>();
  w_.head(n) = lower.solve(Eigen::Map<const Eigen::VectorXd>(loc_value_.data(), n));
  const Eigen::VectorXd b =
      factor_.topLeftCorner(n, n).transpose().triangularView<Eigen::Upper>().solve(w_.head(n));
  const size_t w = static_cast<size_t>(grid_.width);
  ParallelFor(static_cast<size_t>(grid_.height), threads_, 8, [&](size_t begin, size_t end) {
    KernelSum(b.data(), n, static_cast<int>(begin), static_cast<int>(end), &s2_[begin * w],
              nullptr);
  });
  return Finalize();
}

bool OrdinaryKriging::StartNewLocation(const Reading& reading, NewLocation* location) {
  const size_t n = n_;
  ++readings_;
  loc_x_.push_back(reading.x_m);
  loc_y_.push_back(reading.y_m);
  loc_value_.push_back(reading.value);
  loc_sum_.push_back(reading.value);
  loc_count_.push_back(1);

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

Status OrdinaryKriging::RecomputeWithNewLocation() {
  n_ = loc_x_.size();
  const Status rebuilt = Recompute();
  if (!rebuilt.ok()) {
    // Leave the engine as it was before this reading.
    RemoveLastLocation();
    BIONIC_RETURN_IF_ERROR(Recompute());
  }
  return rebuilt;
}

void OrdinaryKriging::CommitNewLocation(const NewLocation& location) {
  const size_t n = location.index;
  factor_.block(n, 0, 1, n) = location.l.transpose();
  factor_(n, n) = location.d;
  u_[n] = location.u;
  w_[n] = location.w;
  n_ = n + 1;
}

StatusOr<OrdinaryKriging::AddResult> OrdinaryKriging::AppendLocation(const Reading& reading) {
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
void OrdinaryKriging::AccumulateNewLocation(size_t first, size_t count, const double* k,
                                            const double* r, double d, double u_new, double w_new) {
  for (size_t t = 0; t < count; ++t) {
    const double v = (k[t] - r[t]) / d;
    q_[first + t] += v * v;
    s1_[first + t] += u_new * v;
    s2_[first + t] += w_new * v;
  }
}

StatusOr<OrdinaryKriging::AddResult> OrdinaryKriging::AddAll(const std::vector<Reading>& readings,
                                                             size_t* added) {
  *added = 0;
  for (const Reading& r : readings) {
    if (!r.IsFinite()) {
      return Status::InvalidArgument("a reading has a non-finite position or value");
    }
  }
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
void OrdinaryKriging::AddNewLocationsToMaps(const std::vector<NewLocation>& pending) {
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

Status OrdinaryKriging::Finalize() {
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

StatusOr<std::vector<Prediction>> OrdinaryKriging::Predict(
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
        dx[i] = loc_x_[i] - target.x_m;
        dy[i] = loc_y_[i] - target.y_m;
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

std::vector<double> OrdinaryKriging::Weights(const TargetPoint& target) const {
  const size_t n = n_;
  std::vector<double> dx(n), dy(n);
  for (size_t i = 0; i < n; ++i) {
    dx[i] = loc_x_[i] - target.x_m;
    dy[i] = loc_y_[i] - target.y_m;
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

size_t OrdinaryKriging::MemoryBytes() const {
  const size_t cells = grid_.cells();
  return sizeof(RowSpan) * spans_.capacity() +
         sizeof(double) * (capacity_ * capacity_ + box_values_.capacity() + offset_table_.size() +
                           2 * capacity_ + 7 * cells + 4 * loc_x_.size()) +
         sizeof(int) * loc_count_.size() + sizeof(LocationKernel) * kernels_.size();
}

}  // namespace bionic::geostat
