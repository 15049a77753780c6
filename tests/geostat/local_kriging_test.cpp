// Moving-neighbourhood kriging: agreement with R's gstat krige(nmax =, maxdist =) (golden files
// and the script that made them in tests/data/gstat, make_golden_local.R), with the global
// engine when the neighbourhood holds every location, and of incremental with batch results.
#include "geostat/local_kriging.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "core/csv.h"
#include "geostat/neighbour_search.h"
#include "geostat/neighbourhood_system.h"
#include "geostat/ordinary_kriging.h"
#include "support/variogram_models.h"

namespace bionic::geostat {
namespace {

const std::string kDataDir = BIONIC_TEST_DATA_DIR "/gstat/";
constexpr double kInf = std::numeric_limits<double>::infinity();

using testing::Model;

GridSpec Grid(int width, int height, double cell) {
  GridSpec grid;
  grid.width = width;
  grid.height = height;
  grid.cell_size_m = cell;
  return grid;
}

std::vector<Reading> ReadPoints(const std::string& file) {
  auto points = ReadCsvFile(kDataDir + file);
  EXPECT_TRUE(points.ok()) << points.status().ToString();
  auto xs = points->Numbers("x"), ys = points->Numbers("y"), zs = points->Numbers("value");
  EXPECT_TRUE(xs.ok() && ys.ok() && zs.ok());
  std::vector<Reading> readings;
  for (size_t i = 0; i < xs->size(); ++i) readings.push_back({(*xs)[i], (*ys)[i], (*zs)[i]});
  return readings;
}

std::vector<Reading> RandomReadings(size_t n, double width_m, double height_m, uint32_t seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> ux(0.0, width_m), uy(0.0, height_m), noise(-0.01, 0.01);
  std::vector<Reading> readings;
  for (size_t i = 0; i < n; ++i) {
    const double x = ux(random), y = uy(random);
    readings.push_back({x, y, 0.2 + 0.1 * std::sin(x / 25.0) + noise(random)});
  }
  return readings;
}

double RelativeDifference(double a, double b) {
  return std::abs(a - b) / std::max(std::abs(b), 1e-300);
}

struct Case {
  const char* file;
  VariogramModel model;
  size_t nmax;
  double maxdist_m;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.file; }

class GstatLocalAgreement : public ::testing::TestWithParam<Case> {};

TEST_P(GstatLocalAgreement, MatchesGstatsMovingNeighbourhoodTo1e9) {
  const std::vector<Reading> readings = ReadPoints("local_points.csv");
  const GridSpec grid = Grid(30, 20, 5.0);
  NeighbourhoodOptions neighbourhood;
  neighbourhood.nmax = GetParam().nmax;
  neighbourhood.maxdist_m = GetParam().maxdist_m;
  auto engine = LocalKriging::Create(grid, GetParam().model, readings, {}, neighbourhood);
  ASSERT_TRUE(engine.ok()) << engine.status().ToString();

  auto golden = ReadCsvFile(kDataDir + GetParam().file);
  ASSERT_TRUE(golden.ok()) << golden.status().ToString();
  auto gx = golden->Numbers("x"), gy = golden->Numbers("y");
  auto ge = golden->Column("estimate"), gv = golden->Column("variance");
  ASSERT_TRUE(gx.ok() && gy.ok() && ge.ok() && gv.ok());
  ASSERT_EQ(gx->size(), grid.cells());
  const auto cell = [&](size_t g, size_t column) { return golden->rows[g][column]; };
  double worst_estimate = 0.0, worst_variance = 0.0;
  size_t missing = 0;
  for (size_t g = 0; g < grid.cells(); ++g) {
    ASSERT_DOUBLE_EQ((*gx)[g], grid.CentreX(grid.ColOf(g)));
    ASSERT_DOUBLE_EQ((*gy)[g], grid.CentreY(grid.RowOf(g)));
    if (cell(g, *ge) == "NA") {
      // gstat's NA: no location within maxdist.
      EXPECT_TRUE(std::isnan((*engine)->estimate()[g])) << g;
      EXPECT_TRUE(std::isnan((*engine)->variance()[g])) << g;
      ++missing;
      continue;
    }
    worst_estimate = std::max(
        worst_estimate, RelativeDifference((*engine)->estimate()[g], std::stod(cell(g, *ge))));
    worst_variance = std::max(
        worst_variance, RelativeDifference((*engine)->variance()[g], std::stod(cell(g, *gv))));
  }
  EXPECT_EQ((*engine)->cells_without_estimate(), missing);
  EXPECT_LE(worst_estimate, 1e-9);
  EXPECT_LE(worst_variance, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(
    Models, GstatLocalAgreement,
    ::testing::Values(Case{"golden_local_spherical_nmax16.csv",
                           Model(ModelType::kSpherical, 0.0, 0.006, 60), 16, kInf},
                      Case{"golden_local_spherical_nugget_nmax8_maxdist9.csv",
                           Model(ModelType::kSpherical, 0.0004, 0.005, 45), 8, 9.0},
                      Case{"golden_local_exponential_nmax24_maxdist35.csv",
                           Model(ModelType::kExponential, 0.0002, 0.006, 20), 24, 35.0},
                      Case{"golden_local_gaussian_nmax32.csv",
                           Model(ModelType::kGaussian, 0.0003, 0.006, 25), 32, kInf},
                      Case{"golden_local_matern_nmax12.csv",
                           Model(ModelType::kMatern, 0.0002, 0.006, 15, 1.5), 12, kInf}),
    [](const ::testing::TestParamInfo<Case>& info) {
      std::string name = info.param.file;
      return name.substr(13, name.size() - 17);
    });

TEST(LocalKriging, ANeighbourhoodOfEveryLocationIsTheGlobalEngine) {
  const std::vector<Reading> readings = RandomReadings(150, 100.0, 80.0, 7);
  const GridSpec grid = Grid(20, 16, 5.0);
  const VariogramModel model = Model(ModelType::kSpherical, 0.0001, 0.006, 40);
  NeighbourhoodOptions all;
  all.nmax = readings.size();
  auto local = LocalKriging::Create(grid, model, readings, {}, all);
  auto global = OrdinaryKriging::Create(grid, model, readings, {});
  ASSERT_TRUE(local.ok() && global.ok());
  for (size_t g = 0; g < grid.cells(); ++g) {
    EXPECT_NEAR((*local)->estimate()[g], (*global)->estimate()[g], 1e-9) << g;
    EXPECT_NEAR((*local)->variance()[g], (*global)->variance()[g], 1e-9) << g;
  }
}

TEST(LocalKriging, ReadingsAddedOneByOneGiveTheBatchMaps) {
  const std::vector<Reading> readings = RandomReadings(600, 200.0, 150.0, 11);
  const GridSpec grid = Grid(40, 30, 5.0);
  const VariogramModel model = Model(ModelType::kExponential, 0.0002, 0.006, 20);
  NeighbourhoodOptions neighbourhood;
  neighbourhood.nmax = 20;
  const std::vector<Reading> first(readings.begin(), readings.begin() + 300);
  auto grown = LocalKriging::Create(grid, model, first, {}, neighbourhood);
  ASSERT_TRUE(grown.ok());
  size_t recomputed = 0;
  for (size_t i = 300; i < readings.size(); ++i) {
    auto update = (*grown)->Add(readings[i]);
    ASSERT_TRUE(update.ok()) << update.status().ToString();
    EXPECT_FALSE(update->merged);
    recomputed += update->cells;
  }
  // A reading changes the cells around it, not the field.
  EXPECT_LT(recomputed / 300, grid.cells() / 10);
  auto batch = LocalKriging::Create(grid, model, readings, {}, neighbourhood);
  ASSERT_TRUE(batch.ok());
  for (size_t g = 0; g < grid.cells(); ++g) {
    EXPECT_NEAR((*grown)->estimate()[g], (*batch)->estimate()[g], 1e-10) << g;
    EXPECT_NEAR((*grown)->variance()[g], (*batch)->variance()[g], 1e-10) << g;
  }
}

TEST(LocalKriging, ABatchReKrigsTheCellsAroundItsReadingsNotTheRowsBetween) {
  const std::vector<Reading> readings = RandomReadings(2000, 400.0, 100.0, 13);
  const GridSpec grid = Grid(80, 20, 5.0);
  const VariogramModel model = Model(ModelType::kSpherical, 0.0001, 0.006, 60);
  NeighbourhoodOptions neighbourhood;
  neighbourhood.nmax = 16;
  // Two readings on the same rows at the two ends of the field.
  const Reading west{20.0, 50.0, 0.3}, east{380.0, 50.0, 0.1};
  const auto cells_of = [&](const std::vector<Reading>& added) {
    auto engine = LocalKriging::Create(grid, model, readings, {}, neighbourhood);
    EXPECT_TRUE(engine.ok());
    auto update = (*engine)->AddAll(added);
    EXPECT_TRUE(update.ok());
    return update->cells;
  };
  const size_t alone = cells_of({west}) + cells_of({east});
  const size_t together = cells_of({west, east});
  EXPECT_GT(alone, 0u);
  EXPECT_LE(together, alone);
  EXPECT_LT(together, grid.cells() / 4);
  // And the maps are those of kriging everything at once.
  auto engine = LocalKriging::Create(grid, model, readings, {}, neighbourhood);
  ASSERT_TRUE(engine.ok());
  ASSERT_TRUE((*engine)->AddAll({west, east}).ok());
  std::vector<Reading> all = readings;
  all.push_back(west);
  all.push_back(east);
  auto batch = LocalKriging::Create(grid, model, all, {}, neighbourhood);
  ASSERT_TRUE(batch.ok());
  for (size_t g = 0; g < grid.cells(); ++g) {
    EXPECT_NEAR((*engine)->estimate()[g], (*batch)->estimate()[g], 1e-10) << g;
    EXPECT_NEAR((*engine)->variance()[g], (*batch)->variance()[g], 1e-10) << g;
  }
}

TEST(LocalKriging, AReadingAtALocationMergesAndReKrigsTheCellsThatUseIt) {
  std::vector<Reading> readings = RandomReadings(300, 100.0, 100.0, 5);
  const GridSpec grid = Grid(20, 20, 5.0);
  const VariogramModel model = Model(ModelType::kSpherical, 0.0, 0.006, 30);
  NeighbourhoodOptions neighbourhood;
  neighbourhood.nmax = 12;
  auto engine = LocalKriging::Create(grid, model, readings, {}, neighbourhood);
  ASSERT_TRUE(engine.ok());
  const Reading again{readings[17].x_m, readings[17].y_m, readings[17].value + 0.05};
  auto update = (*engine)->Add(again);
  ASSERT_TRUE(update.ok());
  EXPECT_TRUE(update->merged);
  EXPECT_GT(update->cells, 0u);
  EXPECT_EQ((*engine)->locations(), readings.size());
  EXPECT_EQ((*engine)->readings(), readings.size() + 1);
  // The merged location's value is the mean of its two readings, as in a batch of both.
  readings.push_back(again);
  auto batch = LocalKriging::Create(grid, model, readings, {}, neighbourhood);
  ASSERT_TRUE(batch.ok());
  for (size_t g = 0; g < grid.cells(); ++g) {
    EXPECT_NEAR((*engine)->estimate()[g], (*batch)->estimate()[g], 1e-10) << g;
  }
}

TEST(LocalKriging, ReadingsOnCellCentresTieAndTheIndexDecides) {
  // Simulated agents read exactly at cell centres: many neighbours are equally far.
  const GridSpec grid = Grid(24, 24, 1.0);
  std::vector<Reading> readings;
  for (int row = 0; row < 24; row += 3) {
    for (int col = 0; col < 24; col += 3) {
      readings.push_back({col + 0.5, row + 0.5, 0.1 * col + 0.05 * row});
    }
  }
  const VariogramModel model = Model(ModelType::kSpherical, 0.0, 1.0, 12);
  NeighbourhoodOptions neighbourhood;
  neighbourhood.nmax = 6;
  auto batch = LocalKriging::Create(grid, model, readings, {}, neighbourhood);
  const std::vector<Reading> first(readings.begin(), readings.begin() + 10);
  auto grown = LocalKriging::Create(grid, model, first, {}, neighbourhood);
  ASSERT_TRUE(batch.ok() && grown.ok());
  for (size_t i = 10; i < readings.size(); ++i) ASSERT_TRUE((*grown)->Add(readings[i]).ok());
  for (size_t g = 0; g < grid.cells(); ++g) {
    EXPECT_NEAR((*grown)->estimate()[g], (*batch)->estimate()[g], 1e-10) << g;
  }
}

TEST(LocalKriging, MemoryGrowsWithCellsAndReadingsNotTheirProduct) {
  const GridSpec grid = Grid(100, 100, 2.0);
  const VariogramModel model = Model(ModelType::kSpherical, 0.0, 0.006, 50);
  NeighbourhoodOptions neighbourhood;
  neighbourhood.nmax = 16;
  auto small =
      LocalKriging::Create(grid, model, RandomReadings(1000, 200, 200, 1), {}, neighbourhood);
  auto large =
      LocalKriging::Create(grid, model, RandomReadings(8000, 200, 200, 1), {}, neighbourhood);
  ASSERT_TRUE(small.ok() && large.ok());
  // Three doubles per cell, then a bounded cost per reading (coordinates, value, sum, count,
  // its place in the tree and in a merge bucket).
  const double per_reading =
      static_cast<double>((*large)->MemoryBytes() - (*small)->MemoryBytes()) / 7000.0;
  EXPECT_LT(per_reading, 200.0);
  EXPECT_LT((*small)->MemoryBytes(), grid.cells() * 3 * sizeof(double) + 1000 * 200);
}

TEST(LocalKriging, RefusesBadOptionsAndInput) {
  const GridSpec grid = Grid(10, 10, 1.0);
  const VariogramModel model = Model(ModelType::kSpherical, 0.0, 1.0, 5);
  const std::vector<Reading> readings = RandomReadings(20, 10, 10, 3);
  NeighbourhoodOptions bad;
  bad.nmax = 0;
  EXPECT_FALSE(LocalKriging::Create(grid, model, readings, {}, bad).ok());
  bad.nmax = 8;
  bad.maxdist_m = 0.0;
  EXPECT_FALSE(LocalKriging::Create(grid, model, readings, {}, bad).ok());
  EXPECT_FALSE(LocalKriging::Create(grid, model, {}, {}, NeighbourhoodOptions{}).ok());
  auto engine = LocalKriging::Create(grid, model, readings, {}, NeighbourhoodOptions{});
  ASSERT_TRUE(engine.ok());
  const std::vector<double> before = (*engine)->estimate();
  EXPECT_FALSE((*engine)->Add({std::nan(""), 1.0, 1.0}).ok());
  EXPECT_EQ((*engine)->estimate(), before);
  EXPECT_EQ((*engine)->readings(), readings.size());
}

TEST(NeighbourSearch, FindsTheNearestInDistanceThenIndexOrderOrWithABoundAsASet) {
  std::mt19937 random(3);
  std::uniform_int_distribution<int> coordinate(0, 20);
  std::vector<double> x, y;
  NeighbourSearch search(x, y);
  for (int i = 0; i < 400; ++i) {
    // Integer coordinates: many exact ties.
    x.push_back(coordinate(random));
    y.push_back(coordinate(random));
    if (i % 37 == 0) search.Grow(x.size());
  }
  search.Grow(x.size());
  std::vector<Neighbour> found;
  for (double qx : {0.0, 7.0, 10.5, 20.0}) {
    for (double qy : {3.0, 10.0, 19.5}) {
      for (size_t k : {1u, 5u, 30u}) {
        for (double maxdist : {kInf, 4.0}) {
          search.Nearest(qx, qy, k, maxdist, &found);
          std::vector<Neighbour> all;
          for (uint32_t i = 0; i < x.size(); ++i) {
            const double d2 = (x[i] - qx) * (x[i] - qx) + (y[i] - qy) * (y[i] - qy);
            if (d2 <= maxdist * maxdist) all.push_back({i, d2});
          }
          std::sort(all.begin(), all.end(), [](const Neighbour& a, const Neighbour& b) {
            return a.distance2 < b.distance2 || (a.distance2 == b.distance2 && a.index < b.index);
          });
          if (all.size() > k) all.resize(k);
          ASSERT_EQ(found.size(), all.size());
          for (size_t i = 0; i < all.size(); ++i) {
            EXPECT_EQ(found[i].index, all[i].index) << qx << "," << qy << " k=" << k;
          }
          // A bound too tight, just enough, loose, beyond maxdist, or none: the same locations,
          // the farthest last.
          for (double bound : {0.5, 2.0, 3.0, 4.0, 6.0, 100.0, kInf}) {
            search.NearestWithin(qx, qy, k, maxdist, bound, &found);
            ASSERT_EQ(found.size(), all.size()) << bound;
            if (all.empty()) continue;
            EXPECT_EQ(found.back().index, all.back().index) << bound;
            std::sort(found.begin(), found.end(), [](const Neighbour& a, const Neighbour& b) {
              return a.distance2 < b.distance2 || (a.distance2 == b.distance2 && a.index < b.index);
            });
            for (size_t i = 0; i < all.size(); ++i) {
              EXPECT_EQ(found[i].index, all[i].index)
                  << qx << "," << qy << " k=" << k << " bound " << bound;
              EXPECT_EQ(found[i].distance2, all[i].distance2);
            }
          }
        }
      }
    }
  }
}

TEST(NeighbourhoodSystem, UpdatesGiveWhatAFreshFactorisationGives) {
  std::vector<double> x, y, value;
  std::mt19937 random(9);
  std::uniform_real_distribution<double> u(0.0, 50.0);
  for (int i = 0; i < 200; ++i) {
    x.push_back(u(random));
    y.push_back(u(random));
    value.push_back(std::sin(x.back() / 7.0));
  }
  LocationCovariances covariances;
  covariances.x = &x;
  covariances.y = &y;
  covariances.value = &value;
  covariances.model = Model(ModelType::kSpherical, 0.001, 1.0, 20);
  NeighbourSearch search(x, y);
  search.Grow(x.size());
  NeighbourhoodSystem walking(covariances, 24), fresh(covariances, 24);
  std::vector<Neighbour> neighbours;
  for (double px = 0.0; px <= 50.0; px += 1.0) {
    search.Nearest(px, 25.0, 24, kInf, &neighbours);
    ASSERT_TRUE(walking.MoveTo(neighbours));
    fresh.Clear();
    ASSERT_TRUE(fresh.MoveTo(neighbours));
    const Prediction a = walking.At(px, 25.0), b = fresh.At(px, 25.0);
    EXPECT_NEAR(a.estimate, b.estimate, 1e-11) << px;
    EXPECT_NEAR(a.variance, b.variance, 1e-11) << px;
  }
  // The walk mostly updated; each fresh system factorised once.
  EXPECT_GT(walking.updates(), 0u);
  EXPECT_LT(walking.factorisations(), fresh.factorisations() / 2);
}

}  // namespace
}  // namespace bionic::geostat
