#include "geostat/empirical_variogram.h"

#include <cmath>

namespace bionic::geostat {

EmpiricalVariogramOptions EmpiricalVariogramOptions::ForDomain(double diagonal_m) {
  EmpiricalVariogramOptions options;
  options.cutoff_m = diagonal_m / 3.0;
  options.bins = 15;
  return options;
}

bool EmpiricalVariogramOptions::IsValid(std::string* error) const {
  if (!(cutoff_m > 0.0) || !std::isfinite(cutoff_m)) {
    *error = "EmpiricalVariogramOptions.cutoff_m must be a positive number of metres";
    return false;
  }
  if (bins < 1 || bins > 1000) {
    *error = "EmpiricalVariogramOptions.bins must be in [1, 1000]";
    return false;
  }
  return true;
}

EmpiricalVariogram::EmpiricalVariogram(const EmpiricalVariogramOptions& options)
    : options_(options), bin_width_m_(options.cutoff_m / options.bins), bins_(options.bins) {}

void EmpiricalVariogram::Add(double x_m, double y_m, double value) {
  const double cutoff = options_.cutoff_m;
  for (size_t i = 0; i < xs_.size(); ++i) {
    const double dx = xs_[i] - x_m, dy = ys_[i] - y_m;
    const double h = std::sqrt(dx * dx + dy * dy);
    if (h > cutoff) continue;
    size_t bin = static_cast<size_t>(h / bin_width_m_);
    if (bin >= bins_.size()) bin = bins_.size() - 1;  // h == cutoff
    const double d = zs_[i] - value;
    VariogramBin& b = bins_[bin];
    b.sum_distance_m += h;
    b.sum_half_sq_diff += 0.5 * d * d;
    b.pairs += 1;
  }
  xs_.push_back(x_m);
  ys_.push_back(y_m);
  zs_.push_back(value);
  sum_z_ += value;
}

double EmpiricalVariogram::SampleVariance() const {
  const size_t n = zs_.size();
  if (n < 2) return 0.0;
  const double mean = sum_z_ / static_cast<double>(n);
  double ss = 0.0;
  for (double z : zs_) ss += (z - mean) * (z - mean);
  return ss / static_cast<double>(n - 1);
}

}  // namespace bionic::geostat
