// Synthetic fields: fractional Brownian surfaces, the S-curve, obstacle sets.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "fields/fbm.h"
#include "fields/obstacles.h"

namespace bionic::fields {
namespace {

// Mean of (z(p) − z(p + lag))² / 2 over horizontal and vertical pairs.
double Semivariance(const Field& f, int lag) {
  double sum = 0.0;
  size_t n = 0;
  for (int r = 0; r < f.height; ++r) {
    for (int c = 0; c < f.width; ++c) {
      if (c + lag < f.width) {
        const double d = f.at(c, r) - f.at(c + lag, r);
        sum += 0.5 * d * d;
        ++n;
      }
      if (r + lag < f.height) {
        const double d = f.at(c, r) - f.at(c, r + lag);
        sum += 0.5 * d * d;
        ++n;
      }
    }
  }
  return sum / n;
}

TEST(FractionalBrownianField, IsNormalisedAndDeterministic) {
  auto a = FractionalBrownianField({}, 11);
  auto b = FractionalBrownianField({}, 11);
  auto c = FractionalBrownianField({}, 12);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok()) << a.status().ToString();
  ASSERT_EQ(a->values.size(), 100u * 100u);
  EXPECT_EQ(a->values, b->values);
  EXPECT_NE(a->values, c->values);
  const auto [lo, hi] = std::minmax_element(a->values.begin(), a->values.end());
  EXPECT_DOUBLE_EQ(*lo, 0.0);
  EXPECT_DOUBLE_EQ(*hi, 1.0);
}

TEST(FractionalBrownianField, VariogramFollowsPowerLawOfTwiceTheHurstExponent) {
  // γ(h) ∝ h^(2H): the log-log slope over short lags, averaged over fields, is 2H.
  for (double hurst : {0.7, 0.4}) {
    FbmOptions options;
    options.hurst = hurst;
    const int lags[] = {1, 2, 4, 8};
    double mean_log[4] = {0, 0, 0, 0};
    const int kFields = 12;
    for (int s = 0; s < kFields; ++s) {
      auto f = FractionalBrownianField(options, 100 + s);
      ASSERT_TRUE(f.ok());
      for (int k = 0; k < 4; ++k) mean_log[k] += std::log(Semivariance(*f, lags[k])) / kFields;
    }
    // Least-squares slope of log γ against log h.
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int k = 0; k < 4; ++k) {
      const double x = std::log(lags[k]);
      sx += x;
      sy += mean_log[k];
      sxx += x * x;
      sxy += x * mean_log[k];
    }
    const double slope = (4 * sxy - sx * sy) / (4 * sxx - sx * sx);
    EXPECT_NEAR(slope, 2.0 * hurst, 0.1) << "H = " << hurst;
  }
}

// Log-log slope of the mean semivariance over lags 1, 2, 4, 8 across `fields` fields.
double ShortLagSlope(const FbmOptions& options, int fields, uint64_t first_seed) {
  const int lags[] = {1, 2, 4, 8};
  double mean_log[4] = {0, 0, 0, 0};
  for (int s = 0; s < fields; ++s) {
    auto f = FractionalBrownianField(options, first_seed + s);
    EXPECT_TRUE(f.ok());
    if (!f.ok()) return NAN;
    for (int k = 0; k < 4; ++k) mean_log[k] += std::log(Semivariance(*f, lags[k])) / fields;
  }
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int k = 0; k < 4; ++k) {
    const double x = std::log(lags[k]);
    sx += x, sy += mean_log[k], sxx += x * x, sxy += x * mean_log[k];
  }
  return (4 * sxy - sx * sy) / (4 * sxx - sx * sx);
}

TEST(FractionalBrownianField, EveryGeneratorKeepsTheShortLagSlopeOfTwiceHurst) {
  // The correction term (linear or product) and cutting a window from a larger field must not
  // change the local roughness: γ(h) ∝ h^(2H) at short lags, 2H ± 0.1.
  // The study's three generators: linear, product, and linear windows of a 4× field.
  for (FbmCorrection correction : {FbmCorrection::kLinear, FbmCorrection::kProduct}) {
    FbmOptions options;
    options.correction = correction;
    EXPECT_NEAR(ShortLagSlope(options, 12, 300), 1.4, 0.1) << FbmCorrectionName(correction);
  }
  FbmOptions window;
  window.window_factor = 4;
  EXPECT_NEAR(ShortLagSlope(window, 6, 300), 1.4, 0.1) << "window 4";
}

TEST(FractionalBrownianField, PlanarTrendShareAndWindows) {
  // A plane is all trend; a checkerboard none.
  Field plane{20, 10, std::vector<double>(200)}, checker{20, 10, std::vector<double>(200)};
  for (int r = 0; r < 10; ++r) {
    for (int c = 0; c < 20; ++c) {
      plane.values[static_cast<size_t>(r) * 20 + c] = 0.3 * c - 0.7 * r;
      checker.values[static_cast<size_t>(r) * 20 + c] = (r + c) % 2;
    }
  }
  EXPECT_NEAR(PlanarTrendShare(plane), 1.0, 1e-12);
  EXPECT_NEAR(PlanarTrendShare(checker), 0.0, 0.01);
  // The windowed field is a window: deterministic, normalised, of the asked size.
  FbmOptions options;
  options.window_factor = 2;
  auto a = FractionalBrownianField(options, 1), b = FractionalBrownianField(options, 1);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->values, b->values);
  EXPECT_EQ(a->values.size(), 100u * 100u);
  EXPECT_DOUBLE_EQ(*std::max_element(a->values.begin(), a->values.end()), 1.0);
}

TEST(FractionalBrownianField, RejectsBadOptions) {
  FbmOptions bad;
  bad.hurst = 1.0;
  EXPECT_FALSE(FractionalBrownianField(bad, 1).ok());
  bad.hurst = 0.5;
  bad.width = 1;
  EXPECT_FALSE(FractionalBrownianField(bad, 1).ok());
}

TEST(SCurve, HalfAtTheThresholdAndSharperWithPower) {
  Field f;
  f.width = 101;
  f.height = 1;
  for (int i = 0; i <= 100; ++i) f.values.push_back(i / 100.0);
  Field soft = f, hard = f;
  ASSERT_TRUE(ApplySCurve(0.3, 1.0, &soft).ok());
  ASSERT_TRUE(ApplySCurve(0.3, 8.0, &hard).ok());
  EXPECT_NEAR(soft.values[30], 0.5, 1e-12);
  EXPECT_NEAR(hard.values[30], 0.5, 1e-12);
  EXPECT_EQ(soft.values[0], 0.0);
  EXPECT_EQ(soft.values[100], 1.0);
  for (int i = 1; i <= 100; ++i) EXPECT_GE(soft.values[i], soft.values[i - 1]);
  // More bimodal: fewer values away from 0 and 1.
  int soft_middle = 0, hard_middle = 0;
  for (int i = 0; i <= 100; ++i) {
    soft_middle += soft.values[i] > 0.1 && soft.values[i] < 0.9;
    hard_middle += hard.values[i] > 0.1 && hard.values[i] < 0.9;
  }
  EXPECT_LT(hard_middle, soft_middle);
  // A high threshold makes the field poorer: most values below 0.5.
  Field poor = f;
  ASSERT_TRUE(ApplySCurve(0.8, 2.0, &poor).ok());
  int below = 0;
  for (double v : poor.values) below += v < 0.5;
  EXPECT_GT(below, 70);
  EXPECT_FALSE(ApplySCurve(1.0, 2.0, &poor).ok());
  EXPECT_FALSE(ApplySCurve(0.5, 0.0, &poor).ok());
}

TEST(Obstacles, NamedSetsKeepTheCentreFreeAndBlockSomething) {
  for (const std::string& name : ObstacleSetNames()) {
    auto mask = NamedObstacles(name, 100, 100);
    ASSERT_TRUE(mask.ok()) << name;
    EXPECT_TRUE(mask->Free(50, 50)) << name;
    if (name == "none") {
      EXPECT_EQ(mask->BlockedCount(), 0u);
    } else {
      EXPECT_GT(mask->BlockedCount(), 300u) << name;
    }
  }
  // The edge block reaches the south edge.
  auto edge = NamedObstacles("edge_block", 100, 100);
  EXPECT_TRUE(edge->Blocked(30, 0));
  EXPECT_FALSE(NamedObstacles("lava", 100, 100).ok());
}

TEST(Obstacles, LoadsAMaskFileWithTheNorthernRowFirst) {
  const std::string path = ::testing::TempDir() + "/mask.txt";
  {
    std::ofstream out(path);
    out << "#...\n....\n..1.\n";
  }
  auto mask = LoadObstacleMask(path, 4, 3);
  ASSERT_TRUE(mask.ok()) << mask.status().ToString();
  EXPECT_TRUE(mask->Blocked(0, 2));  // first line is the northern row
  EXPECT_TRUE(mask->Blocked(2, 0));
  EXPECT_EQ(mask->BlockedCount(), 2u);
  auto spec = ObstaclesFromSpec("file:" + path, 4, 3);
  EXPECT_TRUE(spec.ok());
  EXPECT_FALSE(LoadObstacleMask(path, 5, 3).ok());  // wrong width
  EXPECT_FALSE(LoadObstacleMask(path, 4, 4).ok());  // wrong height
  {
    std::ofstream out(path);
    out << "#x..\n....\n....\n";
  }
  EXPECT_FALSE(LoadObstacleMask(path, 4, 3).ok());
  EXPECT_FALSE(LoadObstacleMask(path + ".missing", 4, 3).ok());
}

}  // namespace
}  // namespace bionic::fields
