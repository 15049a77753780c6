// The Ordinary Kriging system of one moving neighbourhood: the Cholesky factor of the
// covariances among its locations, kept up to date as locations leave and join. From one grid
// cell to the next along a row a neighbourhood of tens of locations changes by a few, so a cell
// costs a few rank-one updates and one triangular solve instead of a factorisation.
//
// With L the factor of the members' covariance matrix, u = L⁻¹1, w = L⁻¹z and v = L⁻¹c for a
// target's covariances c, the estimate and kriging variance are those of the global engine:
//     m̂ = uᵀw / uᵀu,   ẑ = vᵀw + (1 − uᵀv) m̂,   σ² = C(0) − vᵀv + (1 − uᵀv)² / uᵀu.
#pragma once

#include <Eigen/Dense>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "geostat/neighbour_search.h"
#include "geostat/ordinary_kriging.h"
#include "geostat/variogram_model.h"

namespace bionic::geostat {

// What a neighbourhood system reads: the data locations (the caller's arrays) and the
// covariance conventions of the global engine, so that both krige the same way.
struct LocationCovariances {
  const std::vector<double>* x = nullptr;
  const std::vector<double>* y = nullptr;
  const std::vector<double>* value = nullptr;
  VariogramModel model;
  KrigingOptions options;

  // The diagonal: the sill, with measurement error when that is the policy, times 1 + jitter.
  double Diagonal(double jitter) const;
  // C(0) of a target, which is also its covariance with a location it stands on (exact
  // interpolation; with measurement error, only the continuous part).
  double TargetVariance() const;
};

class NeighbourhoodSystem {
 public:
  // `max_members`: the largest neighbourhood it will hold. The locations are those of
  // `covariances` when it is made (more may not be added while it lives).
  NeighbourhoodSystem(const LocationCovariances& covariances, size_t max_members);

  // Makes `members` (as NeighbourSearch finds them, in any order) the system, by updates from
  // the current members when few differ, by a new factorisation otherwise. False when the
  // covariances are not positive definite even with the largest jitter; the system is then
  // empty.
  bool MoveTo(const std::vector<Neighbour>& members);
  // Forgets the members: the next MoveTo factorises.
  void Clear();
  size_t size() const { return members_.size(); }

  // Estimate and kriging variance at (x, y) from the members; requires size() > 0.
  Prediction At(double x, double y);

  // Factorisations and rank-one updates so far (for benchmarks).
  size_t factorisations() const { return factorisations_; }
  size_t updates() const { return updates_; }

 private:
  bool Factorise(const std::vector<Neighbour>& members);
  // Removes the member at `position`: the factor of the remaining members is the old one with
  // that row and column cut out and the block below it updated by the cut-out column.
  void Remove(size_t position);
  // Appends a location as the last member; false when it is (numerically) a combination of
  // the members.
  bool Append(uint32_t location);
  // out[i] = C between `location` and the member at i, for i in [begin, end), by the kernel of
  // a target's covariances (CovarianceOfDistances); h == 0 (unmerged duplicates) shares only
  // psill.
  void CovariancesWith(uint32_t location, size_t begin, size_t end, double* out);
  void Solve(size_t m, Eigen::VectorXd* rhs) const;

  LocationCovariances cov_;
  size_t capacity_;
  Eigen::MatrixXd l_;  // capacity × capacity; the lower triangle of the top m × m is L
  std::vector<uint32_t> members_;
  double jitter_ = 0.0;
  bool solves_valid_ = false;  // the columns u and w of rhs_ are the members'
  Eigen::MatrixXd rhs_;        // u = L⁻¹1, w = L⁻¹z, v = L⁻¹c of the last target
  Eigen::VectorXd column_;
  double uu_ = 0.0, uw_ = 0.0;
  std::vector<double> dx_, dy_, h_, c_;
  // Per location: whether it is a member, and the epoch of the MoveTo that lists it.
  std::vector<uint8_t> member_;
  std::vector<uint32_t> next_mark_;
  uint32_t epoch_ = 0;
  std::vector<uint32_t> removed_, added_;
  size_t factorisations_ = 0, updates_ = 0;
};

}  // namespace bionic::geostat
