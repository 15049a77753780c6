#include "metrics/map_metrics.h"

#include <algorithm>
#include <cmath>

namespace bionic::metrics {
namespace {

// Percentiles at every study level from one copy: nth_element instead of a full sort, since the
// own-percentile threshold is taken of every reconstruction.
std::array<double, kCaLevels.size()> Percentiles(std::vector<double> values) {
  std::array<double, kCaLevels.size()> out{};
  if (values.empty()) return out;
  const size_t n = values.size();
  // The levels rise, so each selection needs only what lies above the previous one.
  size_t from = 0;
  for (size_t k = 0; k < kCaLevels.size(); ++k) {
    const double rank = kCaLevels[k] / 100.0 * static_cast<double>(n - 1);
    const size_t lo = static_cast<size_t>(std::floor(rank));
    std::nth_element(values.begin() + static_cast<long>(std::min(from, lo)),
                     values.begin() + static_cast<long>(lo), values.end());
    from = lo + 1;
    const double low = values[lo];
    const double high =
        lo + 1 < n ? *std::min_element(values.begin() + static_cast<long>(lo) + 1, values.end())
                   : low;
    out[k] = low + (rank - static_cast<double>(lo)) * (high - low);
  }
  return out;
}

}  // namespace

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = p / 100.0 * static_cast<double>(values.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(rank));
  const size_t hi = std::min(lo + 1, values.size() - 1);
  const double frac = rank - static_cast<double>(lo);
  return values[lo] + frac * (values[hi] - values[lo]);
}

const char* CaThresholdName(CaThreshold t) { return t == CaThreshold::kOwn ? "own" : "truth"; }

StatusOr<CaThreshold> ParseCaThreshold(const std::string& name) {
  if (name == "truth") return CaThreshold::kTruth;
  if (name == "own") return CaThreshold::kOwn;
  return Status::InvalidArgument("CA threshold must be truth or own, not '" + name + "'");
}

MapScorer::MapScorer(std::vector<double> truth, CaThreshold mode)
    : truth_(std::move(truth)), mode_(mode) {
  thresholds_ = Percentiles(truth_);
  if (!truth_.empty()) truth_max_ = *std::max_element(truth_.begin(), truth_.end());
}

double MapScorer::CriticalSuccessIndex(const std::vector<double>& estimate,
                                       double threshold) const {
  return CriticalSuccessIndex(estimate, threshold, threshold, threshold >= truth_max_);
}

double MapScorer::CriticalSuccessIndex(const std::vector<double>& estimate, double truth_threshold,
                                       double estimate_threshold, bool estimate_inclusive) const {
  // Ties at the top: a threshold at the truth's maximum is applied as "at least".
  const bool truth_inclusive = truth_threshold >= truth_max_;
  size_t tp = 0, fp = 0, fn = 0;
  for (size_t g = 0; g < truth_.size(); ++g) {
    const bool truly = truth_inclusive ? truth_[g] >= truth_threshold : truth_[g] > truth_threshold;
    const bool claimed =
        estimate_inclusive ? estimate[g] >= estimate_threshold : estimate[g] > estimate_threshold;
    tp += truly && claimed;
    fp += claimed && !truly;
    fn += truly && !claimed;
  }
  // The truth's set is never empty (see the tie rule), so neither is the denominator; an empty
  // truth scores 1 by convention.
  const size_t denominator = tp + fp + fn;
  return denominator == 0 ? 1.0 : static_cast<double>(tp) / static_cast<double>(denominator);
}

MapScore MapScorer::Score(const std::vector<double>& estimate) const {
  MapScore score;
  if (mode_ == CaThreshold::kOwn) {
    const std::array<double, kCaLevels.size()> own = Percentiles(estimate);
    double estimate_max = -INFINITY;
    for (double v : estimate) estimate_max = std::max(estimate_max, v);
    for (size_t k = 0; k < kCaLevels.size(); ++k) {
      score.ca[k] = CriticalSuccessIndex(estimate, thresholds_[k], own[k], own[k] >= estimate_max);
    }
  } else {
    for (size_t k = 0; k < kCaLevels.size(); ++k) {
      score.ca[k] = CriticalSuccessIndex(estimate, thresholds_[k]);
    }
  }
  double sse = 0.0;
  for (size_t g = 0; g < truth_.size(); ++g) {
    const double d = estimate[g] - truth_[g];
    sse += d * d;
  }
  score.sse = sse;
  return score;
}

}  // namespace bionic::metrics
