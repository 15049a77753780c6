// OrdinaryKriging's covariances of the locations with the cells: how far a location reaches,
// the offset table of locations at cell centres, the boxes of the others, and the kernel sums
// that add a set of locations' terms to every cell they reach, in the order one location at a
// time would (so that incremental maps equal a fresh computation to the last bit).
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/parallel.h"
#include "geostat/covariance_kernels.h"
#include "geostat/ordinary_kriging.h"
#include "geostat/ordinary_kriging_internal.h"

namespace bionic::geostat {

using namespace ordinary_kriging_internal;  // NOLINT: the engine's own pass sizes

namespace {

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

}  // namespace bionic::geostat
