// The memory bounds a gateway admits sessions by: each covers what the engines report at every
// count, without being so loose that it refuses what the service can hold.
#include "geostat/kriging_footprint.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>

#include "geostat/live_kriging.h"
#include "geostat/ordinary_kriging.h"
#include "support/variogram_models.h"

namespace bionic::geostat {
namespace {

GridSpec Grid(int width, int height) {
  GridSpec g;
  g.width = width;
  g.height = height;
  g.cell_size_m = 2.0;
  return g;
}

std::vector<Reading> Scattered(const GridSpec& grid, int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(0.0, grid.width * grid.cell_size_m),
      y(0.0, grid.height * grid.cell_size_m);
  std::vector<Reading> out;
  for (int i = 0; i < n; ++i) {
    const double px = x(rng), py = y(rng);
    out.push_back({px, py, 0.3 + 0.1 * std::sin(px / 9.0) * std::cos(py / 7.0)});
  }
  return out;
}

TEST(LocalKrigingSwitch, MostGlobalReadingsIsWhereTheSwitchTurns) {
  for (const size_t cells : {size_t{100}, size_t{2500}, size_t{250000}}) {
    for (const size_t budget : {size_t{1} << 20, size_t{64} << 20, size_t{256} << 20}) {
      LocalKrigingSwitch s;
      s.from_readings = 0;
      s.max_global_bytes = budget;
      const size_t most = s.MostGlobalReadings(cells);
      EXPECT_FALSE(s.Local(most, cells)) << cells << " cells, " << budget << " bytes";
      EXPECT_TRUE(s.Local(most + 1, cells)) << cells << " cells, " << budget << " bytes";
    }
  }
  LocalKrigingSwitch by_count;
  by_count.from_readings = 2000;
  by_count.max_global_bytes = 0;
  EXPECT_EQ(by_count.MostGlobalReadings(250000), 1999u);
  LocalKrigingSwitch both;  // the defaults: 2,000 readings or 256 MiB
  EXPECT_EQ(both.MostGlobalReadings(2500), 1999u);
  EXPECT_LT(both.MostGlobalReadings(250000), 200u);
  LocalKrigingSwitch off;
  off.from_readings = 0;
  off.max_global_bytes = 0;
  EXPECT_EQ(off.MostGlobalReadings(2500), SIZE_MAX);
}

// An engine kriged from the first three readings and then given the others one at a time, with
// its growth ceiling at `ceiling` locations (0: none); null after a failure, which is reported.
std::unique_ptr<OrdinaryKriging> GrownOneByOne(const GridSpec& grid, const VariogramModel& model,
                                               const std::vector<Reading>& readings,
                                               size_t ceiling) {
  KrigingOptions options;
  options.max_grown_locations = ceiling;
  auto engine = OrdinaryKriging::Create(
      grid, model, std::vector<Reading>(readings.begin(), readings.begin() + 3), options);
  EXPECT_TRUE(engine.ok()) << engine.status().ToString();
  if (!engine.ok()) return nullptr;
  for (size_t i = 3; i < readings.size(); ++i) {
    const auto added = (*engine)->Add(readings[i]);
    EXPECT_TRUE(added.ok()) << i << ": " << added.status().ToString();
    if (!added.ok()) return nullptr;
  }
  return std::move(engine).value();
}

// The factor stops growing by half at the ceiling, and the maps do not change with it.
TEST(KrigingFootprint, AGrowthCeilingHoldsLessAndKrigsTheSame) {
  const GridSpec grid = Grid(30, 20);
  const std::vector<Reading> readings = Scattered(grid, 150, 7);
  const VariogramModel model = testing::Model(ModelType::kSpherical, 0.001, 0.01, 30.0);
  const auto free_engine = GrownOneByOne(grid, model, readings, 0);
  const auto capped_engine = GrownOneByOne(grid, model, readings, 150);
  ASSERT_TRUE(free_engine != nullptr && capped_engine != nullptr);
  EXPECT_LT(capped_engine->MemoryBytes(), free_engine->MemoryBytes());
  EXPECT_EQ(capped_engine->estimate(), free_engine->estimate());
  EXPECT_EQ(capped_engine->variance(), free_engine->variance());
}

// LiveKriging's own figure stays under the bound for its count, before and after the switch.
void ExpectBounded(const GridSpec& grid, const LocalKrigingSwitch& local, int readings) {
  LiveKrigingOptions options;
  options.grid = grid;
  options.local = local;
  auto live = LiveKriging::Create(options);
  ASSERT_TRUE(live.ok()) << live.status().ToString();
  const std::vector<Reading> all = Scattered(grid, readings, 11);
  size_t most = 0;
  bool switched = false;
  for (size_t i = 0; i < all.size(); i += 5) {
    std::vector<Reading> step(all.begin() + i, all.begin() + std::min(all.size(), i + 5));
    ASSERT_TRUE((*live)->AddAll(step).ok());
    const size_t held = (*live)->MemoryBytes();
    EXPECT_LE(held, LiveKrigingBytesAtMost((*live)->readings(), grid, local))
        << (*live)->readings() << " readings";
    most = std::max(most, held);
    switched = switched || (*live)->local();
  }
  EXPECT_TRUE(switched) << "the session never reached the moving neighbourhood";
  // The fitted range is short here, so the covariance boxes are a fraction of the grid that
  // the bound takes whole: how close it comes is the next test's.
  EXPECT_GT(most, 0u);
}

// With a range beyond the field every location's box is the whole grid: the bound is then
// close to what the engine holds.
TEST(KrigingFootprint, TheGlobalBoundIsTightWhenTheRangeCoversTheField) {
  const GridSpec grid = Grid(60, 40);
  const std::vector<Reading> readings = Scattered(grid, 400, 5);
  const VariogramModel model = testing::Model(ModelType::kSpherical, 0.0, 0.01, 500.0);
  const auto engine = GrownOneByOne(grid, model, readings, 400);
  ASSERT_NE(engine, nullptr);
  const size_t held = engine->MemoryBytes();
  const size_t bound = GlobalEngineBytesAtMost(readings.size(), grid, 400);
  EXPECT_LE(held, bound);
  EXPECT_LE(bound, 2 * held);
}

TEST(KrigingFootprint, TheLiveBoundCoversTheEnginesAtEveryCountBySwitchOfCount) {
  LocalKrigingSwitch local;
  local.from_readings = 400;
  ExpectBounded(Grid(40, 30), local, 700);
}

TEST(KrigingFootprint, TheLiveBoundCoversTheEnginesAtEveryCountBySwitchOfMemory) {
  LocalKrigingSwitch local;
  local.from_readings = 0;
  local.max_global_bytes = size_t{4} << 20;  // about 170 readings on 80 × 60 cells
  ExpectBounded(Grid(80, 60), local, 400);
}

// A session that never switches is bounded by the global engine alone.
TEST(KrigingFootprint, WithoutASwitchTheGlobalEngineIsTheBound) {
  const GridSpec grid = Grid(10, 10);
  LocalKrigingSwitch off;
  off.from_readings = 0;
  off.max_global_bytes = 0;
  EXPECT_GE(LiveKrigingBytesAtMost(1000, grid, off), GlobalEngineBytesAtMost(1000, grid, 0));
  // Globally the factor makes readings cost their square; locally they cost what they hold.
  EXPECT_GT(LiveKrigingBytesAtMost(4000, grid, off), 10 * LiveKrigingBytesAtMost(1000, grid, off));
  EXPECT_LT(LocalEngineBytesAtMost(40000, grid, 64), 5 * LocalEngineBytesAtMost(10000, grid, 64));
  // Wider neighbourhoods hold larger systems.
  EXPECT_GT(LocalEngineBytesAtMost(10000, grid, 1024),
            LocalEngineBytesAtMost(10000, grid, 64) + (size_t{8} << 20));
}

}  // namespace
}  // namespace bionic::geostat
