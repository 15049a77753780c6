// OrdinaryKriging's kernel sums over cell centres: the terms of a set of locations at cell
// centres added to every cell they reach, through the offset table, in batches of four or
// eight locations per pass over the cells. Every cell still receives each sum's terms one
// after another in location order, as one pass per location would, so that incremental maps
// equal a fresh computation to the last bit.
#include <algorithm>
#include <vector>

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

// One call of CentreKernelSums. Four locations share a pass over the cells all four reach; the
// cells only some of them reach get those one at a time. A location whose coefficient in one
// of the sums is 0 adds ±0 to that sum, which leaves a partial sum unchanged unless it is −0
// (sums start at +0; only an underflow far below any covariance here gives −0), so the m sums
// can share their batches. With fewer than four sums (a reading added alone, a merge's value
// sums, a step that appends fewer than four locations) the batches hold eight locations, which
// all reach most rows at the study's ranges: a row they all reach takes the eight in one pass,
// which loads and stores its partial sums half as often; any other row goes as two batches of
// four.
class CentreKernelSumPass {
 public:
  // The sums go to out[j · out_stride + g − first] for the cells g of grid rows
  // [row_begin, row_end); `table` is the offset table of a width × height grid.
  CentreKernelSumPass(const std::vector<LocationKernel>& kernels, const double* table, int width,
                      int height, const double* const* coefficients, size_t m, int row_begin,
                      int row_end, double* out, size_t out_stride)
      : kernels_(kernels),
        table_(table),
        w_(static_cast<size_t>(width)),
        height_(height),
        stride_(2 * static_cast<size_t>(width) - 1),
        coefficients_(coefficients),
        m_(m),
        row_begin_(row_begin),
        row_end_(row_end),
        out_(out),
        out_stride_(out_stride),
        batch_size_(m < 4 ? 8 : 4) {}

  // Adds the terms of locations [0, count), batch by batch, skipping those off cell centres and
  // those whose coefficient is 0 in every sum.
  void Run(size_t count) {
    size_t filled = 0;
    for (size_t i = 0; i < count; ++i) {
      if (kernels_[i].col < 0) continue;
      bool needed = false;
      for (size_t j = 0; j < m_ && !needed; ++j) needed = coefficients_[j][i] != 0.0;
      if (!needed) continue;
      batch_[filled++] = i;
      if (filled == batch_size_) {
        Flush(batch_size_);
        filled = 0;
      }
    }
    if (filled > 0) Flush(filled);
  }

 private:
  const double* TableRow(const LocationKernel& k, int row) const {
    return &table_[static_cast<size_t>(row - k.row + height_ - 1) * stride_ +
                   (w_ - 1 - static_cast<size_t>(k.col))];
  }
  void Apply(size_t b, double* o, const double* t, size_t from, size_t to) const {
    const double ab = a_[b];
    for (size_t c = from; c < to; ++c) o[c] += ab * t[c];
  }
  size_t ColBegin(size_t b) const { return static_cast<size_t>(k_[b]->col_begin); }
  size_t ColEnd(size_t b) const { return static_cast<size_t>(k_[b]->col_end); }
  bool Reaches(size_t b, int row) const { return row >= k_[b]->row_begin && row < k_[b]->row_end; }

  // One row for the batch's locations [f, f + count_in_batch), count_in_batch ≤ 4.
  void RowOfFour(size_t f, size_t count_in_batch, int row) {
    const double* t[4];
    size_t lo = 0, hi = w_;
    bool all = count_in_batch == 4;
    for (size_t b = 0; b < count_in_batch; ++b) {
      t[b] = TableRow(*k_[f + b], row);
      all = all && Reaches(f + b, row);
      lo = std::max(lo, ColBegin(f + b));
      hi = std::min(hi, ColEnd(f + b));
    }
    const size_t row_offset = static_cast<size_t>(row - row_begin_) * w_;
    size_t j = 0;
    if (all && lo < hi) {
      // Four sums at a time: the four table values of a cell are loaded once for all four.
      for (; j + 4 <= m_; j += 4) FourSumsOfFourRow(f, j, t, lo, hi, row_offset);
    }
    for (; j < m_; ++j) {
      double* o = out_ + j * out_stride_ + row_offset;
      for (size_t b = 0; b < count_in_batch; ++b) a_[b] = coefficients_[j][batch_[f + b]];
      if (all && lo < hi) {
        for (size_t b = 0; b < 4; ++b) Apply(b, o, t[b], ColBegin(f + b), lo);
        OneSumOf<4>(lo, hi, t, a_, o);
        for (size_t b = 0; b < 4; ++b) Apply(b, o, t[b], hi, ColEnd(f + b));
        continue;
      }
      for (size_t b = 0; b < count_in_batch; ++b) {
        if (!Reaches(f + b, row)) continue;
        Apply(b, o, t[b], ColBegin(f + b), ColEnd(f + b));
      }
    }
  }
  // Sums [j, j + 4) of a row that all four locations [f, f + 4) reach over [lo, hi).
  void FourSumsOfFourRow(size_t f, size_t j, const double* const* t, size_t lo, size_t hi,
                         size_t row_offset) {
    double* o[4];
    double a4[4][4];
    for (size_t q = 0; q < 4; ++q) {
      o[q] = out_ + (j + q) * out_stride_ + row_offset;
      for (size_t b = 0; b < 4; ++b) a4[q][b] = coefficients_[j + q][batch_[f + b]];
      for (size_t b = 0; b < 4; ++b) {
        a_[b] = a4[q][b];
        Apply(b, o[q], t[b], ColBegin(f + b), lo);
      }
    }
    FourSumsOfFour(lo, hi, t[0], t[1], t[2], t[3], a4, o[0], o[1], o[2], o[3]);
    for (size_t q = 0; q < 4; ++q) {
      for (size_t b = 0; b < 4; ++b) {
        a_[b] = a4[q][b];
        Apply(b, o[q], t[b], hi, ColEnd(f + b));
      }
    }
  }
  // One row for a batch of eight; false when not all eight reach it.
  bool RowOfEight(int row) {
    const double* t[8];
    size_t lo = 0, hi = w_;
    for (size_t b = 0; b < 8; ++b) {
      if (!Reaches(b, row)) return false;
      t[b] = TableRow(*k_[b], row);
      lo = std::max(lo, ColBegin(b));
      hi = std::min(hi, ColEnd(b));
    }
    if (lo >= hi) return false;
    const size_t row_offset = static_cast<size_t>(row - row_begin_) * w_;
    for (size_t j = 0; j < m_; ++j) {
      double* o = out_ + j * out_stride_ + row_offset;
      for (size_t b = 0; b < 8; ++b) a_[b] = coefficients_[j][batch_[b]];
      for (size_t b = 0; b < 8; ++b) Apply(b, o, t[b], ColBegin(b), lo);
      OneSumOf<8>(lo, hi, t, a_, o);
      for (size_t b = 0; b < 8; ++b) Apply(b, o, t[b], hi, ColEnd(b));
    }
    return true;
  }
  // The rows a full batch all reach when its locations reach the same columns (once a fitted
  // range exceeds the field, as it soon does on the study's fields, every row and the whole
  // width): the same passes as RowOfEight and RowOfFour, in the same order, without what those
  // redo for each row (gathering the coefficients, finding the columns, the edges, which are
  // empty here). On rows of 100 cells that setup cost a large share of the pass itself.
  void SharedRows(int rows_begin, int rows_end) {
    const size_t lo = ColBegin(0);
    const size_t hi = ColEnd(0);
    const double* t[8];
    for (size_t b = 0; b < batch_size_; ++b) t[b] = TableRow(*k_[b], rows_begin);
    double coef[kSharedPassLocations][8];
    for (size_t j = 0; j < m_; ++j) {
      for (size_t b = 0; b < batch_size_; ++b) coef[j][b] = coefficients_[j][batch_[b]];
    }
    double quad[kSharedPassLocations / 4][4][4];
    if (batch_size_ == 4) {
      for (size_t j = 0; j + 4 <= m_; j += 4) {
        for (size_t q = 0; q < 4; ++q) {
          for (size_t b = 0; b < 4; ++b) quad[j / 4][q][b] = coef[j + q][b];
        }
      }
    }
    for (int row = rows_begin; row < rows_end; ++row) {
      if (row > rows_begin) {
        for (size_t b = 0; b < batch_size_; ++b) t[b] += stride_;
      }
      double* o = out_ + static_cast<size_t>(row - row_begin_) * w_;
      size_t j = 0;
      if (batch_size_ == 8) {
        for (; j < m_; ++j) OneSumOf<8>(lo, hi, t, coef[j], o + j * out_stride_);
      } else {
        for (; j + 4 <= m_; j += 4) {
          double* oq = o + j * out_stride_;
          FourSumsOfFour(lo, hi, t[0], t[1], t[2], t[3], quad[j / 4], oq, oq + out_stride_,
                         oq + 2 * out_stride_, oq + 3 * out_stride_);
        }
        for (; j < m_; ++j) OneSumOf<4>(lo, hi, t, coef[j], o + j * out_stride_);
      }
    }
  }
  // Adds the terms of the batch's first count_in_batch locations.
  void Flush(size_t count_in_batch) {
    int r0 = row_end_, r1 = row_begin_;
    int shared_begin = row_begin_, shared_end = row_end_;
    bool same_columns = true;
    for (size_t b = 0; b < count_in_batch; ++b) {
      k_[b] = &kernels_[batch_[b]];
      r0 = std::min(r0, k_[b]->row_begin);
      r1 = std::max(r1, k_[b]->row_end);
      shared_begin = std::max(shared_begin, k_[b]->row_begin);
      shared_end = std::min(shared_end, k_[b]->row_end);
      same_columns =
          same_columns && k_[b]->col_begin == k_[0]->col_begin && k_[b]->col_end == k_[0]->col_end;
    }
    // SharedRows' coefficient arrays hold kSharedPassLocations sums (AddAll's most).
    if (count_in_batch < batch_size_ || !same_columns || k_[0]->col_begin >= k_[0]->col_end ||
        m_ > kSharedPassLocations) {
      shared_end = shared_begin;
    }
    shared_end = std::max(shared_begin, shared_end);
    if (shared_begin < shared_end) SharedRows(shared_begin, shared_end);
    for (int row = std::max(row_begin_, r0); row < std::min(row_end_, r1); ++row) {
      if (row >= shared_begin && row < shared_end) continue;
      if (count_in_batch == 8 && RowOfEight(row)) continue;
      RowOfFour(0, std::min<size_t>(4, count_in_batch), row);
      if (count_in_batch > 4) RowOfFour(4, count_in_batch - 4, row);
    }
  }

  const std::vector<LocationKernel>& kernels_;
  const double* table_;
  const size_t w_;
  const int height_;
  const size_t stride_;  // of the offset table's rows
  const double* const* coefficients_;
  const size_t m_;
  const int row_begin_, row_end_;
  double* out_;
  const size_t out_stride_;
  const size_t batch_size_;
  const LocationKernel* k_[8];  // the batch's kernels, set by Flush
  size_t batch_[8];             // the batch's location indices
  double a_[8];                 // the coefficients Apply multiplies by
};

}  // namespace

void OrdinaryKriging::Engine::CentreKernelSums(const double* const* coefficients, size_t m,
                                               size_t count, int row_begin, int row_end,
                                               double* out, size_t out_stride) const {
  CentreKernelSumPass pass(kernels_, offset_table_.data(), grid_.width, grid_.height, coefficients,
                           m, row_begin, row_end, out, out_stride);
  pass.Run(count);
}

}  // namespace bionic::geostat
