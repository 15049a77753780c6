#include "metrics/hypothesis.h"

#include <boost/math/distributions/students_t.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/random.h"

namespace bionic::metrics {

SampleSummary Summarise(const std::vector<double>& values) {
  SampleSummary s;
  s.n = values.size();
  if (s.n == 0) return s;
  s.mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(s.n);
  if (s.n > 1) {
    double ss = 0.0;
    for (double v : values) ss += (v - s.mean) * (v - s.mean);
    s.sd = std::sqrt(ss / static_cast<double>(s.n - 1));
  }
  return s;
}

const char* TTestName(TTest t) { return t == TTest::kStudent ? "student" : "welch"; }

double MarginTestPValue(const SampleSummary& a, const SampleSummary& b, double margin,
                        bool higher_is_better, TTest test) {
  if (a.n < 2 || b.n < 2) return 1.0;
  const double factor = higher_is_better ? 1.0 + margin : 1.0 - margin;
  const double mb = factor * b.mean, sb = factor * b.sd;
  const double na = static_cast<double>(a.n), nb = static_cast<double>(b.n);
  const double va = a.sd * a.sd / na;
  const double vb = sb * sb / nb;
  double se = 0.0, df = 0.0;
  if (test == TTest::kStudent) {
    const double pooled = ((na - 1) * a.sd * a.sd + (nb - 1) * sb * sb) / (na + nb - 2);
    se = std::sqrt(pooled * (1.0 / na + 1.0 / nb));
    df = na + nb - 2;
  } else {
    se = std::sqrt(va + vb);
    // Welch–Satterthwaite degrees of freedom.
    df = (va + vb) * (va + vb) / (va * va / (na - 1) + vb * vb / (nb - 1));
  }
  const double diff = higher_is_better ? a.mean - mb : mb - a.mean;
  if (!(se > 0.0)) return diff > 0.0 ? 0.0 : 1.0;
  const boost::math::students_t dist(df);
  return boost::math::cdf(boost::math::complement(dist, diff / se));
}

double PairedMarginTestPValue(const std::vector<double>& a, const std::vector<double>& b,
                              double margin, bool higher_is_better) {
  if (a.size() != b.size() || a.size() < 2) return 1.0;
  std::vector<double> d(a.size());
  for (size_t i = 0; i < a.size(); ++i) {
    d[i] = higher_is_better ? a[i] - (1.0 + margin) * b[i] : (1.0 - margin) * b[i] - a[i];
  }
  const SampleSummary s = Summarise(d);
  const double se = s.sd / std::sqrt(static_cast<double>(s.n));
  if (!(se > 0.0)) return s.mean > 0.0 ? 0.0 : 1.0;
  const boost::math::students_t dist(static_cast<double>(s.n - 1));
  return boost::math::cdf(boost::math::complement(dist, s.mean / se));
}

Interval BootstrapMeanInterval(const std::vector<double>& values, double level, int resamples,
                               uint64_t seed) {
  Interval interval;
  if (values.empty() || resamples < 1) return interval;
  Random random(seed);
  std::vector<double> means(static_cast<size_t>(resamples));
  const size_t n = values.size();
  for (double& m : means) {
    double sum = 0.0;
    for (size_t i = 0; i < n; ++i) sum += values[random.Below(n)];
    m = sum / static_cast<double>(n);
  }
  std::sort(means.begin(), means.end());
  auto at = [&](double q) {
    const double rank = q * static_cast<double>(means.size() - 1);
    const size_t lo = static_cast<size_t>(std::floor(rank));
    const size_t hi = std::min(lo + 1, means.size() - 1);
    return means[lo] + (rank - static_cast<double>(lo)) * (means[hi] - means[lo]);
  };
  interval.low = at((1.0 - level) / 2.0);
  interval.high = at(1.0 - (1.0 - level) / 2.0);
  return interval;
}

std::vector<bool> BenjaminiHochberg(const std::vector<double>& p_values, double alpha) {
  const size_t m = p_values.size();
  std::vector<size_t> order(m);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](size_t i, size_t j) { return p_values[i] < p_values[j]; });
  // The largest k with p_(k) ≤ k/m · α; reject the k smallest.
  size_t k = 0;
  for (size_t r = 0; r < m; ++r) {
    if (p_values[order[r]] <= static_cast<double>(r + 1) / static_cast<double>(m) * alpha)
      k = r + 1;
  }
  std::vector<bool> rejected(m, false);
  for (size_t r = 0; r < k; ++r) rejected[order[r]] = true;
  return rejected;
}

}  // namespace bionic::metrics
