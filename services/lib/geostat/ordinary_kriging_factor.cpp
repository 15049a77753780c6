// OrdinaryKriging's factor: its storage as readings come, the envelope Cholesky of the
// covariance matrix (locations sorted by y, so that with a finite range each column is zero
// below its envelope), and the banded solves of the cells' right-hand sides against it.
#include <algorithm>
#include <cmath>

#include "core/parallel.h"
#include "geostat/ordinary_kriging_internal.h"

namespace bionic::geostat {

void OrdinaryKriging::Engine::EnsureCapacity(size_t locations) {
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

bool OrdinaryKriging::Engine::Factorize(const std::vector<size_t>& first) {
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
bool OrdinaryKriging::Engine::FactorizeEnvelope(const std::vector<size_t>& first,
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

void OrdinaryKriging::Engine::SolveBlock(Eigen::MatrixXd* v, double* q, double* s1,
                                         double* s2) const {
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
void OrdinaryKriging::Engine::SolveBandedBlock(size_t skip, const std::vector<size_t>& first,
                                               int row_begin, RowMatrix* v) {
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

std::vector<size_t> OrdinaryKriging::Engine::SortLocationsByY() {
  std::vector<size_t> order(n_);
  for (size_t i = 0; i < n_; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return locs_.y[a] < locs_.y[b]; });
  PermuteLocations(order);
  return order;
}

void OrdinaryKriging::Engine::PermuteLocations(const std::vector<size_t>& order) {
  auto permute = [&](auto& values) {
    const auto before = values;
    for (size_t i = 0; i < order.size(); ++i) values[i] = before[order[i]];
  };
  permute(locs_.x);
  permute(locs_.y);
  permute(locs_.value);
  permute(locs_.sum);
  permute(locs_.count);
}

}  // namespace bionic::geostat
