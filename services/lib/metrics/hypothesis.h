// The statistics of the paper's Tables 2 and 3: one-sided two-sample t-tests of "A is better
// than B by at least a margin", with the Benjamini–Hochberg procedure over a table of them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace bionic::metrics {

struct SampleSummary {
  double mean = 0.0;
  double sd = 0.0;  // sample standard deviation (n − 1)
  size_t n = 0;
};

SampleSummary Summarise(const std::vector<double>& values);

// Which two-sample t-test: Welch's (unequal variances, Welch–Satterthwaite df) or Student's
// (pooled variance, n_A + n_B − 2 df; what the paper most likely used).
enum class TTest { kWelch, kStudent };
const char* TTestName(TTest t);

// One-sided two-sample test of H1 "A beats B by at least `margin`" (e.g. 0.10), against H0 that
// it does not. When higher is better (CA): H1 μ_A > (1 + margin) μ_B. When lower is better
// (SSE): H1 μ_A < (1 − margin) μ_B. B's sample is scaled by the margin factor, which scales its
// standard deviation the same way. Returns the p-value.
double MarginTestPValue(const SampleSummary& a, const SampleSummary& b, double margin,
                        bool higher_is_better, TTest test = TTest::kWelch);

// The paired form, for samples taken on the same maps (a[i] and b[i] on map i): a one-sample
// t-test (n − 1 df) of d_i = a_i − (1 + margin) b_i > 0 (higher is better) or
// d_i = (1 − margin) b_i − a_i > 0 (lower is better). Requires a.size() == b.size().
double PairedMarginTestPValue(const std::vector<double>& a, const std::vector<double>& b,
                              double margin, bool higher_is_better);

struct Interval {
  double low = 0.0;
  double high = 0.0;
};

// Percentile bootstrap interval of the mean at `level` (e.g. 0.95) from `resamples`
// resamples drawn with `seed`: deterministic for a seed.
Interval BootstrapMeanInterval(const std::vector<double>& values, double level, int resamples,
                               uint64_t seed);

// Benjamini–Hochberg at level `alpha`: which hypotheses are rejected.
std::vector<bool> BenjaminiHochberg(const std::vector<double>& p_values, double alpha);

}  // namespace bionic::metrics
