// The live-session policy: kriging starts at the third reading, the variogram is refitted
// after each reading, and incremental maps equal a fresh computation with the model in use.
#include "geostat/live_kriging.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace bionic::geostat {
namespace {

LiveKrigingOptions Options() {
  LiveKrigingOptions o;
  o.grid.width = 40;
  o.grid.height = 30;
  o.grid.cell_size_m = 2.0;
  return o;
}

// A walk through the field sampling a smooth surface, like an agent would.
std::vector<Reading> Walk(int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> step(-3.0, 3.0);
  std::vector<Reading> out;
  double x = 40.0, y = 30.0;
  for (int i = 0; i < n; ++i) {
    x = std::clamp(x + step(rng), 0.5, 79.5);
    y = std::clamp(y + step(rng), 0.5, 59.5);
    out.push_back({x, y, 0.3 + 0.1 * std::sin(x / 9.0) * std::cos(y / 7.0)});
  }
  return out;
}

double WorstRelative(const std::vector<double>& a, const std::vector<double>& b, double scale) {
  double worst = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    worst = std::max(worst, std::abs(a[i] - b[i]) / (std::abs(b[i]) + scale));
  }
  return worst;
}

// The live maps against a fresh computation of all the readings with the model in use.
void ExpectFreshMaps(const LiveKriging& live, const std::vector<Reading>& readings) {
  auto fresh =
      OrdinaryKriging::Create(Options().grid, live.model_in_use(), readings, Options().kriging);
  ASSERT_TRUE(fresh.ok());
  EXPECT_LE(WorstRelative(live.estimate(), (*fresh)->estimate(), 0.4), 1e-9);
  EXPECT_LE(WorstRelative(live.variance(), (*fresh)->variance(), live.model_in_use().sill()), 1e-9);
}

TEST(LiveKriging, StartsAtTheThirdReadingWithAReportedPrior) {
  auto live = LiveKriging::Create(Options());
  ASSERT_TRUE(live.ok()) << live.status().ToString();
  const std::vector<Reading> walk = Walk(3, 1);
  auto u1 = (*live)->Add(walk[0]);
  auto u2 = (*live)->Add(walk[1]);
  ASSERT_TRUE(u1.ok() && u2.ok());
  EXPECT_FALSE(u1->ready);
  EXPECT_FALSE(u2->ready);
  EXPECT_FALSE((*live)->ready());
  auto u3 = (*live)->Add(walk[2]);
  ASSERT_TRUE(u3.ok());
  EXPECT_TRUE(u3->ready);
  EXPECT_FALSE(u3->fit.fitted);
  EXPECT_NE(u3->fit.message.find("prior"), std::string::npos);
  EXPECT_EQ((*live)->estimate().size(), 40u * 30u);
}

TEST(LiveKriging, IncrementalSessionEqualsFreshComputationWithTheModelInUse) {
  auto live = LiveKriging::Create(Options());
  ASSERT_TRUE(live.ok());
  const std::vector<Reading> walk = Walk(400, 2);
  int fitted = 0;
  for (const Reading& r : walk) {
    auto update = (*live)->Add(r);
    ASSERT_TRUE(update.ok()) << update.status().ToString();
    fitted += update->fit.fitted;
  }
  EXPECT_GT(fitted, 300);
  // The incremental path carried most readings: far fewer rebuilds than readings.
  EXPECT_LT((*live)->rebuilds(), 200u);
  ExpectFreshMaps(**live, walk);
}

TEST(LiveKriging, ZeroToleranceRebuildsOnEveryModelChange) {
  LiveKrigingOptions options = Options();
  options.rebuild_tolerance = 0.0;
  auto live = LiveKriging::Create(options);
  ASSERT_TRUE(live.ok());
  const std::vector<Reading> walk = Walk(60, 3);
  for (const Reading& r : walk) ASSERT_TRUE((*live)->Add(r).ok());
  // With tolerance 0 the model in use is always the latest fit.
  EXPECT_EQ((*live)->model_in_use().range, (*live)->last_fit().model.range);
  EXPECT_EQ((*live)->model_in_use().psill, (*live)->last_fit().model.psill);
}

TEST(LiveKriging, FixedModelIsNeverRefitted) {
  LiveKrigingOptions options = Options();
  VariogramModel fixed;
  fixed.psill = 0.01;
  fixed.range = 30.0;
  options.fixed_model = fixed;
  auto live = LiveKriging::Create(options);
  ASSERT_TRUE(live.ok());
  const std::vector<Reading> walk = Walk(80, 4);
  for (const Reading& r : walk) ASSERT_TRUE((*live)->Add(r).ok());
  EXPECT_EQ((*live)->rebuilds(), 1u);
  EXPECT_EQ((*live)->model_in_use().range, 30.0);
  auto fresh = OrdinaryKriging::Create(options.grid, fixed, walk, options.kriging);
  ASSERT_TRUE(fresh.ok());
  EXPECT_LE(WorstRelative((*live)->estimate(), (*fresh)->estimate(), 0.4), 1e-9);
}

TEST(LiveKriging, RejectsNaNWithoutChangingTheMap) {
  auto live = LiveKriging::Create(Options());
  ASSERT_TRUE(live.ok());
  for (const Reading& r : Walk(10, 5)) ASSERT_TRUE((*live)->Add(r).ok());
  const std::vector<double> before = (*live)->estimate();
  EXPECT_FALSE((*live)->Add({10.0, 10.0, std::nan("")}).ok());
  EXPECT_FALSE((*live)->Add({std::nan(""), 10.0, 0.3}).ok());
  EXPECT_EQ((*live)->readings(), 10u);
  EXPECT_EQ((*live)->estimate(), before);
}

TEST(LiveKriging, AStepOfReadingsIsFittedOnceAndEqualsAFreshComputation) {
  auto live = LiveKriging::Create(Options());
  ASSERT_TRUE(live.ok());
  const std::vector<Reading> walk = Walk(200, 6);
  // Four agents: the first step starts the maps, later steps join them incrementally.
  size_t rebuilt_steps = 0;
  for (size_t i = 0; i < walk.size(); i += 4) {
    const std::vector<Reading> step(walk.begin() + i, walk.begin() + i + 4);
    auto update = (*live)->AddAll(step);
    ASSERT_TRUE(update.ok()) << update.status().ToString();
    EXPECT_TRUE(update->ready);
    rebuilt_steps += update->rebuilt;
    EXPECT_EQ((*live)->fits(), i / 4 + 1);
  }
  EXPECT_EQ((*live)->readings(), 200u);
  // At most one model change per step, however many readings it brought.
  EXPECT_LE((*live)->rebuilds(), rebuilt_steps);
  EXPECT_LE(rebuilt_steps, 50u);
  ExpectFreshMaps(**live, walk);
}

TEST(LiveKriging, OneReadingAtATimeAndInStepsOfOneAreTheSame) {
  auto one = LiveKriging::Create(Options());
  auto steps = LiveKriging::Create(Options());
  ASSERT_TRUE(one.ok() && steps.ok());
  for (const Reading& r : Walk(70, 7)) {
    ASSERT_TRUE((*one)->Add(r).ok());
    ASSERT_TRUE((*steps)->AddAll({r}).ok());
  }
  EXPECT_EQ((*one)->fits(), 70u);
  EXPECT_EQ((*one)->estimate(), (*steps)->estimate());
  EXPECT_EQ((*one)->variance(), (*steps)->variance());
  EXPECT_EQ((*one)->rebuilds(), (*steps)->rebuilds());
}

TEST(LiveKriging, AStepWithANaNAddsNoneOfItsReadings) {
  auto live = LiveKriging::Create(Options());
  ASSERT_TRUE(live.ok());
  const std::vector<Reading> walk = Walk(12, 8);
  ASSERT_TRUE((*live)->AddAll({walk.begin(), walk.begin() + 8}).ok());
  const std::vector<double> before = (*live)->estimate();
  const size_t fits = (*live)->fits();
  EXPECT_FALSE((*live)->AddAll({walk[8], {10.0, 10.0, std::nan("")}, walk[9]}).ok());
  EXPECT_EQ((*live)->readings(), 8u);
  EXPECT_EQ((*live)->fits(), fits);
  EXPECT_EQ((*live)->estimate(), before);
  // An empty step changes nothing and fits nothing.
  auto empty = (*live)->AddAll({});
  ASSERT_TRUE(empty.ok());
  EXPECT_TRUE(empty->ready);
  EXPECT_EQ((*live)->fits(), fits);
}

TEST(LiveKriging, BelowTheSwitchTheMapsAreTheGlobalEnginesToTheLastBit) {
  LiveKrigingOptions never = Options();
  never.local.from_readings = 0;
  never.local.max_global_bytes = 0;
  auto a = LiveKriging::Create(Options()), b = LiveKriging::Create(never);
  ASSERT_TRUE(a.ok() && b.ok());
  for (const Reading& r : Walk(120, 4)) {
    ASSERT_TRUE((*a)->Add(r).ok());
    ASSERT_TRUE((*b)->Add(r).ok());
  }
  EXPECT_FALSE((*a)->local());
  EXPECT_EQ((*a)->estimate(), (*b)->estimate());
  EXPECT_EQ((*a)->variance(), (*b)->variance());
}

TEST(LiveKriging, FromTheThresholdTheSessionIsKrigedInAMovingNeighbourhood) {
  LiveKrigingOptions options = Options();
  options.local.from_readings = 60;
  options.local.neighbourhood.nmax = 16;
  auto live = LiveKriging::Create(options);
  ASSERT_TRUE(live.ok());
  const std::vector<Reading> walk = Walk(150, 8);
  std::vector<Reading> seen;
  for (const Reading& r : walk) {
    auto update = (*live)->Add(r);
    ASSERT_TRUE(update.ok()) << update.status().ToString();
    seen.push_back(r);
    EXPECT_EQ((*live)->local(), seen.size() >= 60) << seen.size();
    if (seen.size() == 60) {
      EXPECT_TRUE(update->rebuilt);
    }
  }
  // The maps are those of a moving neighbourhood over every reading with the model in use.
  auto fresh = LocalKriging::Create(options.grid, (*live)->model_in_use(), seen, options.kriging,
                                    options.local.neighbourhood);
  ASSERT_TRUE(fresh.ok());
  EXPECT_LE(WorstRelative((*live)->estimate(), (*fresh)->estimate(), 0.4), 1e-9);
  EXPECT_LE(
      WorstRelative((*live)->variance(), (*fresh)->variance(), (*live)->model_in_use().sill()),
      1e-9);
  EXPECT_EQ((*live)->locations(), (*fresh)->locations());
}

TEST(LiveKriging, ABigGridIsKrigedLocallyBeforeTheGlobalEngineOutgrowsItsBudget) {
  LiveKrigingOptions options = Options();
  options.grid.width = 500;
  options.grid.height = 500;
  options.grid.cell_size_m = 0.2;
  // 8 bytes × n × (n + 250,000 cells) passes 16 MB at n = 8.
  options.local.max_global_bytes = size_t{16} << 20;
  options.local.neighbourhood.nmax = 8;
  auto live = LiveKriging::Create(options);
  ASSERT_TRUE(live.ok());
  for (const Reading& r : Walk(12, 2)) ASSERT_TRUE((*live)->Add(r).ok());
  EXPECT_TRUE((*live)->local());
  EXPECT_LT((*live)->MemoryBytes(), size_t{16} << 20);
}

}  // namespace
}  // namespace bionic::geostat
