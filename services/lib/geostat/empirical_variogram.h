// The isotropic empirical (experimental) semivariogram, binned by lag distance.
//
// The cutoff is fixed by the domain, not by the points seen so far: a cutoff tied to the
// points' bounding box moves as readings arrive and makes successive fits jump.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace bionic::geostat {

struct EmpiricalVariogramOptions {
  // Pairs farther apart than this are ignored, metres. gstat's default is a third of the
  // data's bounding-box diagonal; the project applies that rule to the domain (see
  // ForDomain), so the bins stay put while a session grows.
  double cutoff_m = 1.0;
  // Number of equal-width bins over [0, cutoff] (gstat: width = cutoff / 15).
  int bins = 15;

  // gstat's rule applied to a domain of the given diagonal: cutoff = diagonal / 3, 15 bins.
  static EmpiricalVariogramOptions ForDomain(double diagonal_m);
  bool IsValid(std::string* error) const;
};

struct VariogramBin {
  double sum_distance_m = 0.0;    // Σ h over the pairs in the bin
  double sum_half_sq_diff = 0.0;  // Σ (z_i − z_j)² / 2
  int64_t pairs = 0;

  double mean_distance_m() const { return pairs > 0 ? sum_distance_m / pairs : 0.0; }
  // γ̂ = Σ (z_i − z_j)² / (2 N)
  double gamma() const { return pairs > 0 ? sum_half_sq_diff / pairs : 0.0; }
};

class EmpiricalVariogram {
 public:
  explicit EmpiricalVariogram(const EmpiricalVariogramOptions& options);

  // Adds one reading and pairs it with every earlier reading: O(n). Readings at the same
  // place pair at distance 0 and inform the nugget.
  void Add(double x_m, double y_m, double value);

  const std::vector<VariogramBin>& bins() const { return bins_; }
  const EmpiricalVariogramOptions& options() const { return options_; }
  size_t points() const { return xs_.size(); }
  // Sample variance of the values (n − 1 in the denominator); 0 with fewer than 2 points.
  double SampleVariance() const;
  // Bytes of the points and bins it holds.
  size_t MemoryBytes() const {
    return (xs_.capacity() + ys_.capacity() + zs_.capacity()) * sizeof(double) +
           bins_.capacity() * sizeof(VariogramBin);
  }

 private:
  EmpiricalVariogramOptions options_;
  double bin_width_m_;
  std::vector<VariogramBin> bins_;
  std::vector<double> xs_, ys_, zs_;
  double sum_z_ = 0.0;
};

}  // namespace bionic::geostat
