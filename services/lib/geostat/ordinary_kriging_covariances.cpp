// OrdinaryKriging's covariances of the locations with the cells: how far a location reaches,
// the offset table of locations at cell centres, the boxes of the others, and the kernel sum
// of a location set over the cells (its cell-centre part in ordinary_kriging_kernel_sums.cpp),
// in the order one location at a time would (so that incremental maps equal a fresh
// computation to the last bit).
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/parallel.h"
#include "geostat/covariance_kernels.h"
#include "geostat/ordinary_kriging_internal.h"

namespace bionic::geostat {

using namespace ordinary_kriging_internal;  // NOLINT: the engine's own pass sizes

double OrdinaryKriging::Engine::TargetVariance() const {
  return options_.duplicates == DuplicatePolicy::kMeasurementError ? model_.psill : model_.sill();
}

void OrdinaryKriging::Engine::TargetCovariances(const double* dx, const double* dy, size_t count,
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

double OrdinaryKriging::Engine::Support() const {
  return model_.type == ModelType::kSpherical ? model_.range
                                              : std::numeric_limits<double>::infinity();
}

OrdinaryKriging::Engine::Reach OrdinaryKriging::Engine::ReachFor(double x, double y) const {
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

OrdinaryKriging::Engine::LocationKernel OrdinaryKriging::Engine::KernelFor(double x, double y) {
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

OrdinaryKriging::Engine::CovarianceBox OrdinaryKriging::Engine::AddBox(double x, double y) {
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

void OrdinaryKriging::Engine::KernelRow(size_t i, int row_begin, int row_end, double* out) const {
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
      dx[t] = locs_.x[i] - cell_x_[first + begin + t];
      dy[t] = locs_.y[i] - cell_y_[first + begin + t];
    }
    TargetCovariances(dx, dy, len, out + begin);
  }
}

void OrdinaryKriging::Engine::BuildKernels() {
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
  for (size_t i = 0; i < n_; ++i) kernels_.push_back(KernelFor(locs_.x[i], locs_.y[i]));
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
          dx[static_cast<size_t>(col - span.col_begin)] = locs_.x[i] - grid_.CentreX(col);
          dy[static_cast<size_t>(col - span.col_begin)] = locs_.y[i] - grid_.CentreY(row);
        }
        TargetCovariances(dx.data(), dy.data(), span.width(), &box_values_[span.offset]);
      }
    }
  });
}

void OrdinaryKriging::Engine::KernelSum(const double* coefficient, size_t count, int row_begin,
                                        int row_end, double* out, const double* append) {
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

void OrdinaryKriging::Engine::KernelBlock(int row_begin, int row_end, size_t skip,
                                          RowMatrix* block) const {
  const size_t cells = static_cast<size_t>(row_end - row_begin) * static_cast<size_t>(grid_.width);
  block->resize(static_cast<Eigen::Index>(n_ - skip), static_cast<Eigen::Index>(cells));
  for (size_t i = skip; i < n_; ++i) {
    KernelRow(i, row_begin, row_end, block->row(static_cast<Eigen::Index>(i - skip)).data());
  }
}

}  // namespace bionic::geostat
