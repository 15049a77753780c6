// How well a reconstructed map matches the truth: the paper's characterization accuracy CAX
// and the sum of squared errors.
//
// CAX is the critical success index TP / (TP + FP + FN) for the event "value above the X-th
// percentile": a cell is a true positive when it is above in both maps, a false positive when
// only in the reconstruction, a false negative when only in the truth. Where the threshold comes
// from is a reading of the paper (CaThreshold): the truth's X-th percentile applied to both
// maps, or each map cut at its own X-th percentile. The paper's random baseline
// (1 − x)/(1 + x), x = X/100 — 1/3 for CA50, 1/19 for CA90 — holds for a reconstruction
// unrelated to the truth when both maps flag the same share 1 − x of the cells: always with
// each map's own percentile, but with the truth's only if the reconstruction has the truth's
// distribution (a smooth kriged map rarely exceeds the truth's 99th percentile, and then
// CA99 ≈ 0 whatever the map's shape).
//
// Ties: "above" means strictly greater than the threshold, except that a threshold equal to
// the maximum of the map it was taken from (ties at the top: an S-curve map saturating at 1.0,
// a constant map) is applied as "at least": then the cells at that maximum are above. With the
// truth's threshold this holds for both maps (a perfect reconstruction of a saturated truth
// still scores 1); with each map's own, for each map by its own maximum. So the truth's set is
// never empty and CAX is always defined and in [0, 1].
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/status.h"

namespace bionic::metrics {

// The percentile levels of the study, in percent.
inline constexpr std::array<double, 5> kCaLevels = {50.0, 75.0, 90.0, 95.0, 99.0};

// The p-th percentile (0 ≤ p ≤ 100) with linear interpolation between order statistics
// (numpy.percentile's default).
double Percentile(std::vector<double> values, double p);

enum class CaThreshold {
  kTruth,  // both maps thresholded at the truth's percentile
  kOwn,    // each map thresholded at its own percentile
};
const char* CaThresholdName(CaThreshold t);
StatusOr<CaThreshold> ParseCaThreshold(const std::string& name);

struct MapScore {
  std::array<double, kCaLevels.size()> ca{};  // CA50, CA75, CA90, CA95, CA99
  double sse = 0.0;
};

// Scores reconstructions against one ground truth; the truth's thresholds are computed once.
class MapScorer {
 public:
  explicit MapScorer(std::vector<double> truth, CaThreshold mode = CaThreshold::kTruth);
  MapScore Score(const std::vector<double>& estimate) const;
  // CSI at an explicit threshold applied to both maps.
  double CriticalSuccessIndex(const std::vector<double>& estimate, double threshold) const;
  // CSI with the truth cut at `truth_threshold` and the estimate at `estimate_threshold`;
  // `estimate_inclusive`: the estimate's threshold is applied as "at least".
  double CriticalSuccessIndex(const std::vector<double>& estimate, double truth_threshold,
                              double estimate_threshold, bool estimate_inclusive) const;
  const std::array<double, kCaLevels.size()>& thresholds() const { return thresholds_; }
  CaThreshold mode() const { return mode_; }

 private:
  std::vector<double> truth_;
  CaThreshold mode_;
  std::array<double, kCaLevels.size()> thresholds_{};
  double truth_max_ = 0.0;
};

}  // namespace bionic::metrics
