#include "geostat/neighbourhood_system.h"

#include <algorithm>
#include <cmath>

#include "geostat/covariance_kernels.h"

namespace bionic::geostat {
namespace {

// Beyond this share of changed members a new factorisation is cheaper than the updates.
constexpr double kMaxChangedShare = 0.25;
// A member whose remaining variance is below this share of its own is a combination of the
// others: appending it would make the factor singular.
constexpr double kMinPivotShare = 1e-12;

// Solves L x = b in place for kCount right-hand sides (columns `rhs_stride` apart), with L the
// lower triangle of the top m × m of the column-major `l`. Column by column, so that the inner
// loop is an axpy on contiguous memory: a neighbourhood has tens of rows, too few for the
// panels and packing of Eigen's blocked solve, which are sized for large systems.
template <size_t kCount>
void ForwardSubstitute(const double* __restrict l, Eigen::Index stride, size_t m,
                       double* __restrict rhs, Eigen::Index rhs_stride) {
  for (size_t j = 0; j < m; ++j) {
    const double* __restrict lj = l + static_cast<Eigen::Index>(j) * stride;
    const double inverse = 1.0 / lj[j];
    for (size_t c = 0; c < kCount; ++c) {
      double* __restrict x = rhs + static_cast<Eigen::Index>(c) * rhs_stride;
      const double xj = x[j] *= inverse;
      for (size_t i = j + 1; i < m; ++i) x[i] -= lj[i] * xj;
    }
  }
}

}  // namespace

double LocationCovariances::Diagonal(double jitter) const {
  double v = model.sill() * (1.0 + jitter);
  if (options.duplicates == DuplicatePolicy::kMeasurementError) {
    v += options.measurement_error_variance;
  }
  return v;
}

double LocationCovariances::TargetVariance() const {
  return options.duplicates == DuplicatePolicy::kMeasurementError ? model.psill : model.sill();
}

NeighbourhoodSystem::NeighbourhoodSystem(const LocationCovariances& covariances, size_t max_members)
    : cov_(covariances),
      capacity_(max_members + 1),
      l_(Eigen::MatrixXd::Zero(capacity_, capacity_)),
      rhs_(capacity_, 3),
      column_(capacity_),
      dx_(capacity_),
      dy_(capacity_),
      h_(capacity_),
      c_(capacity_),
      member_(covariances.x->size(), 0),
      next_mark_(covariances.x->size(), 0) {
  members_.reserve(capacity_);
}

void NeighbourhoodSystem::Clear() {
  for (uint32_t location : members_) member_[location] = 0;
  members_.clear();
  solves_valid_ = false;
}

bool NeighbourhoodSystem::MoveTo(const std::vector<Neighbour>& members) {
  // Which members leave and which join, by marks per location rather than sorted sets.
  if (++epoch_ == 0) {
    std::fill(next_mark_.begin(), next_mark_.end(), 0);
    epoch_ = 1;
  }
  for (const Neighbour& n : members) next_mark_[n.index] = epoch_;
  removed_.clear();
  added_.clear();
  for (uint32_t location : members_) {
    if (next_mark_[location] != epoch_) removed_.push_back(location);
  }
  for (const Neighbour& n : members) {
    if (!member_[n.index]) added_.push_back(n.index);
  }
  if (!members_.empty() && removed_.empty() && added_.empty()) return true;
  const double changed = static_cast<double>(removed_.size() + added_.size());
  if (members_.empty() || changed > kMaxChangedShare * static_cast<double>(members.size())) {
    return Factorise(members);
  }
  solves_valid_ = false;
  for (uint32_t location : removed_) {
    const auto at = std::find(members_.begin(), members_.end(), location);
    Remove(static_cast<size_t>(at - members_.begin()));
  }
  for (uint32_t location : added_) {
    if (!Append(location)) return Factorise(members);
  }
  return true;
}

bool NeighbourhoodSystem::Factorise(const std::vector<Neighbour>& members) {
  ++factorisations_;
  const size_t m = members.size();
  Clear();
  for (const Neighbour& n : members) {
    members_.push_back(n.index);
    member_[n.index] = 1;
  }
  for (double jitter = 0.0;; jitter = jitter == 0.0 ? cov_.options.initial_jitter : jitter * 10.0) {
    if (jitter > cov_.options.max_jitter) break;
    auto block = l_.topLeftCorner(m, m);
    const double diagonal = cov_.Diagonal(jitter);
    for (size_t j = 0; j < m; ++j) {
      block(j, j) = diagonal;
      CovariancesWith(members_[j], j + 1, m, &block(0, j));
    }
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd, 0, Eigen::OuterStride<>>> llt(block);
    if (llt.info() == Eigen::Success) {
      jitter_ = jitter;
      return true;
    }
  }
  Clear();
  return false;
}

void NeighbourhoodSystem::Remove(size_t position) {
  ++updates_;
  const size_t m = members_.size();
  const Eigen::Index stride = l_.outerStride();
  double* __restrict x = column_.data();
  // The cut-out column below the diagonal updates the trailing block: L₃₃L₃₃ᵀ + xxᵀ.
  for (size_t i = position + 1; i < m; ++i) x[i] = l_(i, position);
  for (size_t j = position + 1; j < m; ++j) {
    double* __restrict lj = l_.data() + static_cast<Eigen::Index>(j) * stride;
    const double ljj = lj[j];
    // Not std::hypot: both terms are of the order of the covariances, far from overflow, and
    // hypot's care costs a tenth of a local kriging run.
    const double r = std::sqrt(ljj * ljj + x[j] * x[j]);
    const double c = r / ljj, s = x[j] / ljj, inv_c = 1.0 / c;
    lj[j] = r;
    for (size_t i = j + 1; i < m; ++i) {
      const double lij = (lj[i] + s * x[i]) * inv_c;
      x[i] = c * x[i] - s * lij;
      lj[i] = lij;
    }
  }
  // Close the gap: the rows below move up, the columns right of it move left.
  for (size_t j = 0; j < position; ++j) {
    double* lj = l_.data() + static_cast<Eigen::Index>(j) * stride;
    std::copy(lj + position + 1, lj + m, lj + position);
  }
  for (size_t j = position; j + 1 < m; ++j) {
    double* lj = l_.data() + static_cast<Eigen::Index>(j) * stride;
    const double* next = l_.data() + static_cast<Eigen::Index>(j + 1) * stride;
    std::copy(next + j + 1, next + m, lj + j);
  }
  member_[members_[position]] = 0;
  members_.erase(members_.begin() + static_cast<std::ptrdiff_t>(position));
}

bool NeighbourhoodSystem::Append(uint32_t location) {
  ++updates_;
  const size_t m = members_.size();
  CovariancesWith(location, 0, m, column_.data());
  Solve(m, &column_);
  const double diagonal = cov_.Diagonal(jitter_);
  const double d2 = diagonal - column_.head(m).squaredNorm();
  if (!(d2 > kMinPivotShare * diagonal)) return false;
  for (size_t j = 0; j < m; ++j) l_(m, j) = column_[j];
  l_(m, m) = std::sqrt(d2);
  members_.push_back(location);
  member_[location] = 1;
  return true;
}

void NeighbourhoodSystem::CovariancesWith(uint32_t location, size_t begin, size_t end,
                                          double* out) {
  const double x = (*cov_.x)[location], y = (*cov_.y)[location];
  for (size_t i = begin; i < end; ++i) {
    const double dx = (*cov_.x)[members_[i]] - x, dy = (*cov_.y)[members_[i]] - y;
    h_[i] = std::sqrt(dx * dx + dy * dy);
  }
  CovarianceOfDistances(cov_.model, h_.data() + begin, end - begin, cov_.model.psill, out + begin);
}

void NeighbourhoodSystem::Solve(size_t m, Eigen::VectorXd* rhs) const {
  ForwardSubstitute<1>(l_.data(), l_.outerStride(), m, rhs->data(), 0);
}

Prediction NeighbourhoodSystem::At(double x, double y) {
  const size_t m = members_.size();
  for (size_t i = 0; i < m; ++i) {
    const double dx = (*cov_.x)[members_[i]] - x, dy = (*cov_.y)[members_[i]] - y;
    h_[i] = std::sqrt(dx * dx + dy * dy);
  }
  CovarianceOfDistances(cov_.model, h_.data(), m, cov_.TargetVariance(), c_.data());
  auto v = rhs_.col(2).head(m);
  if (solves_valid_) {
    for (size_t i = 0; i < m; ++i) v[i] = c_[i];
    ForwardSubstitute<1>(l_.data(), l_.outerStride(), m, v.data(), 0);
  } else {
    // u = L⁻¹1 and w = L⁻¹z are the neighbourhood's, solved with the target's v at once.
    for (size_t i = 0; i < m; ++i) {
      rhs_(i, 0) = 1.0;
      rhs_(i, 1) = (*cov_.value)[members_[i]];
      rhs_(i, 2) = c_[i];
    }
    ForwardSubstitute<3>(l_.data(), l_.outerStride(), m, rhs_.data(), rhs_.outerStride());
    uu_ = rhs_.col(0).head(m).squaredNorm();
    uw_ = rhs_.col(0).head(m).dot(rhs_.col(1).head(m));
    solves_valid_ = true;
  }
  const auto u = rhs_.col(0).head(m), w = rhs_.col(1).head(m);
  const double uv = u.dot(v);
  const double vw = v.dot(w);
  const double vv = v.squaredNorm();
  const double mean = uw_ / uu_;
  const double r = 1.0 - uv;
  Prediction p;
  p.estimate = vw + r * mean;
  const double variance = cov_.TargetVariance() - vv + r * r / uu_;
  p.variance = variance > 0.0 ? variance : 0.0;
  return p;
}

}  // namespace bionic::geostat
