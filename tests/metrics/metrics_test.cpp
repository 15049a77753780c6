// The study's metrics and statistics: CAX, SSE, percentiles, margin t-tests, BH.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/random.h"
#include "metrics/hypothesis.h"
#include "metrics/map_metrics.h"

namespace bionic::metrics {
namespace {

TEST(Percentile, InterpolatesLinearlyLikeNumpy) {
  // numpy.percentile([1, 2, 3, 4], [0, 50, 90, 100]) = 1, 2.5, 3.7, 4
  EXPECT_DOUBLE_EQ(Percentile({4, 1, 3, 2}, 0), 1.0);
  EXPECT_DOUBLE_EQ(Percentile({4, 1, 3, 2}, 50), 2.5);
  EXPECT_NEAR(Percentile({4, 1, 3, 2}, 90), 3.7, 1e-12);
  EXPECT_DOUBLE_EQ(Percentile({4, 1, 3, 2}, 100), 4.0);
}

TEST(MapScorer, PerfectReconstructionScoresOneAndZeroError) {
  std::vector<double> truth(10000);
  Random random(1);
  for (double& v : truth) v = random.Uniform();
  const MapScorer scorer(truth);
  const MapScore s = scorer.Score(truth);
  for (double ca : s.ca) EXPECT_DOUBLE_EQ(ca, 1.0);
  EXPECT_DOUBLE_EQ(s.sse, 0.0);
}

TEST(MapScorer, RandomReconstructionMatchesThePapersSanityValues) {
  // A reconstruction unrelated to the truth (a random permutation of it): CA50 ≈ 1/3,
  // CA90 ≈ 1/19, in general (1 − X)/(1 + X). Averaged over permutations.
  std::vector<double> truth(10000);
  Random random(2);
  for (double& v : truth) v = random.Uniform();
  const MapScorer scorer(truth);
  std::array<double, 5> mean{};
  const int kTrials = 40;
  std::vector<double> shuffled = truth;
  for (int t = 0; t < kTrials; ++t) {
    for (size_t i = shuffled.size() - 1; i > 0; --i) {
      std::swap(shuffled[i], shuffled[random.Below(i + 1)]);
    }
    const MapScore s = scorer.Score(shuffled);
    for (size_t k = 0; k < 5; ++k) mean[k] += s.ca[k] / kTrials;
  }
  EXPECT_NEAR(mean[0], 1.0 / 3.0, 0.01);
  EXPECT_NEAR(mean[2], 1.0 / 19.0, 0.01);
  for (size_t k = 0; k < 5; ++k) {
    const double x = kCaLevels[k] / 100.0;
    EXPECT_NEAR(mean[k], (1 - x) / (1 + x), 0.015) << kCaLevels[k];
  }
}

TEST(MapScorer, CountsTruePositivesFalsePositivesAndFalseNegatives) {
  // Truth 0..9: the 50th percentile is 4.5, so cells 5..9 are "high".
  std::vector<double> truth(10);
  std::iota(truth.begin(), truth.end(), 0.0);
  const MapScorer scorer(truth);
  std::vector<double> estimate = truth;
  estimate[9] = 0.0;  // a false negative
  estimate[0] = 9.0;  // a false positive
  // TP = 4 (5..8), FP = 1, FN = 1: CSI = 4/6.
  EXPECT_NEAR(scorer.CriticalSuccessIndex(estimate, scorer.thresholds()[0]), 4.0 / 6.0, 1e-12);
  EXPECT_DOUBLE_EQ(scorer.Score(estimate).sse, 81.0 + 81.0);
}

TEST(Hypothesis, MarginTestsMatchR) {
  // R: a <- c(0.61,0.72,0.55,0.80,0.67,0.74,0.59,0.70); b <- c(0.50,0.58,0.47,0.62,0.55,0.49,
  //    0.60,0.53); t.test(a, 1.1 * b, alternative = "greater")$p.value = 0.0295148295929282
  const SampleSummary a = Summarise({0.61, 0.72, 0.55, 0.80, 0.67, 0.74, 0.59, 0.70});
  const SampleSummary b = Summarise({0.50, 0.58, 0.47, 0.62, 0.55, 0.49, 0.60, 0.53});
  EXPECT_NEAR(MarginTestPValue(a, b, 0.10, /*higher_is_better=*/true), 0.0295148295929282, 1e-10);
  // R: s1 <- c(120,95,140,110,130,105); s2 <- c(150,170,160,145,180,155);
  //    t.test(s1, 0.9 * s2, alternative = "less")$p.value = 0.00470376787653287
  const SampleSummary s1 = Summarise({120, 95, 140, 110, 130, 105});
  const SampleSummary s2 = Summarise({150, 170, 160, 145, 180, 155});
  EXPECT_NEAR(MarginTestPValue(s1, s2, 0.10, /*higher_is_better=*/false), 0.00470376787653287,
              1e-10);
  // Reversed roles give a large p.
  EXPECT_GT(MarginTestPValue(b, a, 0.10, true), 0.99);
}

TEST(MapScorer, ItsPercentilesAreNumpysAtEveryLevelWithTiesAndTinyMaps) {
  Random random(11);
  for (size_t n : {1u, 2u, 3u, 5u, 7u, 100u, 1001u}) {
    std::vector<double> truth(n), estimate(n);
    // Two decimals: many ties, including at the levels.
    for (double& v : truth) v = std::round(random.Uniform() * 100.0) / 100.0;
    for (double& v : estimate) v = std::round(random.Uniform() * 100.0) / 100.0;
    const MapScorer scorer(truth, CaThreshold::kOwn);
    const MapScore score = scorer.Score(estimate);
    const double top = *std::max_element(estimate.begin(), estimate.end());
    for (size_t k = 0; k < kCaLevels.size(); ++k) {
      EXPECT_EQ(scorer.thresholds()[k], Percentile(truth, kCaLevels[k])) << n << " " << k;
      const double own = Percentile(estimate, kCaLevels[k]);
      EXPECT_EQ(score.ca[k],
                scorer.CriticalSuccessIndex(estimate, scorer.thresholds()[k], own, own >= top))
          << n << " " << k;
    }
  }
}

TEST(MapScorer, OwnPercentileRandomMapsScoreThePapersBaselines) {
  // Each map cut at its own percentile: a random reconstruction of a random truth flags the
  // same share 1 − x of cells in both, so CA_X = (1 − x)/(1 + x): 1/3 and 1/19. 1000 draws.
  Random random(7);
  const int kDraws = 1000;
  std::array<double, 5> mean{};
  std::vector<double> truth(2500), estimate(2500);
  for (int d = 0; d < kDraws; ++d) {
    for (double& v : truth) v = random.Uniform();
    for (double& v : estimate) v = random.Uniform();
    const MapScore s = MapScorer(truth, CaThreshold::kOwn).Score(estimate);
    for (size_t k = 0; k < 5; ++k) mean[k] += s.ca[k] / kDraws;
  }
  EXPECT_NEAR(mean[0], 1.0 / 3.0, 0.01);
  EXPECT_NEAR(mean[2], 1.0 / 19.0, 0.01);
}

TEST(MapScorer, OwnPercentileIgnoresTheReconstructionsScaleTheTruthsDoesNot) {
  std::vector<double> truth(1000);
  Random random(3);
  for (double& v : truth) v = random.Uniform();
  // A smooth, shrunken map with the truth's ranking (what kriging from few readings looks like).
  std::vector<double> shrunk = truth;
  for (double& v : shrunk) v = 0.4 + 0.2 * v;
  const MapScore own = MapScorer(truth, CaThreshold::kOwn).Score(shrunk);
  const MapScore against_truth = MapScorer(truth, CaThreshold::kTruth).Score(shrunk);
  for (size_t k = 0; k < 5; ++k) EXPECT_DOUBLE_EQ(own.ca[k], 1.0) << kCaLevels[k];
  // Against the truth's 90th percentile (≈ 0.9) a map below 0.6 flags nothing.
  EXPECT_DOUBLE_EQ(against_truth.ca[2], 0.0);
  EXPECT_DOUBLE_EQ(own.sse, against_truth.sse);
}

TEST(MapScorer, TiesAtTheTopLeaveNoEmptyTruthSet) {
  // An S-curve map saturating at 1.0 on 30 % of the cells: the 75th–99th percentiles are 1.0,
  // so nothing is strictly above them; the cells at the maximum count instead.
  std::vector<double> truth(100);
  for (size_t g = 0; g < truth.size(); ++g) truth[g] = g < 30 ? 1.0 : g / 100.0;
  for (CaThreshold mode : {CaThreshold::kTruth, CaThreshold::kOwn}) {
    const MapScorer scorer(truth, mode);
    EXPECT_DOUBLE_EQ(scorer.thresholds()[4], 1.0);
    const MapScore perfect = scorer.Score(truth);
    for (double ca : perfect.ca) EXPECT_DOUBLE_EQ(ca, 1.0);
    // Half the saturated cells found (set to 1.0), the rest missed (0.5): TP 15, FN 15.
    std::vector<double> half = truth;
    for (size_t g = 15; g < 30; ++g) half[g] = 0.5;
    const MapScore s = scorer.Score(half);
    EXPECT_NEAR(s.ca[4], 15.0 / 30.0, 1e-12) << CaThresholdName(mode);
    for (double ca : s.ca) {
      EXPECT_GE(ca, 0.0);
      EXPECT_LE(ca, 1.0);
    }
  }
  // Cut at its own percentile, a constant reconstruction (before the first map) is all at its
  // maximum and flags every cell; against the truth's threshold it flags none.
  const MapScore constant =
      MapScorer(truth, CaThreshold::kOwn).Score(std::vector<double>(100, 0.3));
  EXPECT_NEAR(constant.ca[4], 30.0 / 100.0, 1e-12);
  const MapScore flat = MapScorer(truth, CaThreshold::kTruth).Score(std::vector<double>(100, 0.3));
  EXPECT_DOUBLE_EQ(flat.ca[4], 0.0);
  // Below the top, "above" stays strict: the 50th percentile of 0..9 is 4.5.
  std::vector<double> ramp(10);
  std::iota(ramp.begin(), ramp.end(), 0.0);
  EXPECT_DOUBLE_EQ(MapScorer(ramp).CriticalSuccessIndex(ramp, 4.5), 1.0);
  EXPECT_DOUBLE_EQ(MapScorer(ramp).CriticalSuccessIndex(std::vector<double>(10, 4.5), 4.5), 0.0);
}

TEST(Hypothesis, StudentAndPairedTestsMatchReferenceValues) {
  // References by numerical integration of Student's t density (which reproduces R's Welch
  // value above to 1e-14): pooled variance, n_A + n_B − 2 df; paired, n − 1 df.
  const std::vector<double> a = {0.61, 0.72, 0.55, 0.80, 0.67, 0.74, 0.59, 0.70};
  const std::vector<double> b = {0.50, 0.58, 0.47, 0.62, 0.55, 0.49, 0.60, 0.53};
  EXPECT_NEAR(MarginTestPValue(Summarise(a), Summarise(b), 0.10, true, TTest::kStudent),
              0.02846985768930632, 1e-10);
  EXPECT_NEAR(PairedMarginTestPValue(a, b, 0.10, true), 0.01435678138886648, 1e-10);
  const SampleSummary s1 = Summarise({120, 95, 140, 110, 130, 105, 99});
  const SampleSummary s2 = Summarise({150, 170, 160, 145, 180, 155});
  EXPECT_NEAR(MarginTestPValue(s1, s2, 0.10, false, TTest::kStudent), 0.0018128718538696909, 1e-10);
  // Equal sizes and spreads: Welch's df is Student's, so the two agree.
  std::vector<double> shifted = a;
  for (double& v : shifted) v -= 0.1;
  EXPECT_NEAR(MarginTestPValue(Summarise(a), Summarise(shifted), 0.0, true, TTest::kStudent),
              MarginTestPValue(Summarise(a), Summarise(shifted), 0.0, true, TTest::kWelch), 1e-12);
  // The paired test sees a constant shift that the two-sample tests drown in map noise.
  std::vector<double> noisy(40), better(40);
  Random random(5);
  for (size_t i = 0; i < noisy.size(); ++i) {
    noisy[i] = 100 + 50 * random.Normal();
    better[i] = 0.85 * noisy[i] + random.Normal();
  }
  EXPECT_LT(PairedMarginTestPValue(better, noisy, 0.10, false), 1e-6);
  EXPECT_GT(MarginTestPValue(Summarise(better), Summarise(noisy), 0.10, false), 0.2);
  EXPECT_GT(PairedMarginTestPValue(noisy, better, 0.10, false), 0.99);  // the reverse
}

TEST(Hypothesis, BootstrapIntervalIsSeededAndCoversTheMean) {
  std::vector<double> v(100);
  Random random(9);
  for (double& x : v) x = 10 + 2 * random.Normal();
  const Interval a = BootstrapMeanInterval(v, 0.95, 2000, 1);
  const Interval b = BootstrapMeanInterval(v, 0.95, 2000, 1);
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
  const SampleSummary s = Summarise(v);
  EXPECT_LT(a.low, s.mean);
  EXPECT_GT(a.high, s.mean);
  // About ± 1.96 sd/√n.
  const double half_width = 1.96 * s.sd / std::sqrt(100.0);
  EXPECT_NEAR(a.high - a.low, 2 * half_width, 0.2 * 2 * half_width);
}

TEST(Hypothesis, BenjaminiHochbergMatchesR) {
  // R: p.adjust(c(0.01, 0.04, 0.03, 0.005, 0.2, 0.045), "BH") =
  //    0.030 0.054 0.054 0.030 0.200 0.054 → at 0.05 only the 1st and 4th are rejected.
  const std::vector<bool> rejected = BenjaminiHochberg({0.01, 0.04, 0.03, 0.005, 0.2, 0.045}, 0.05);
  EXPECT_EQ(rejected, (std::vector<bool>{true, false, false, true, false, false}));
  EXPECT_EQ(BenjaminiHochberg({0.001, 0.002}, 0.05), (std::vector<bool>{true, true}));
  EXPECT_EQ(BenjaminiHochberg({0.5, 0.9}, 0.05), (std::vector<bool>{false, false}));
}

}  // namespace
}  // namespace bionic::metrics
