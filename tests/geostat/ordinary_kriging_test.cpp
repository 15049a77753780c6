// Analytic properties of the kriging engine, and incremental updates against batch results.
#include "geostat/ordinary_kriging.h"
#include "support/variogram_models.h"

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <random>

namespace bionic::geostat {
namespace {

GridSpec Grid(int w, int h, double cell = 1.0, double x0 = 0.0, double y0 = 0.0) {
  return {.origin_x_m = x0, .origin_y_m = y0, .cell_size_m = cell, .width = w, .height = h};
}

VariogramModel Spherical(double nugget, double psill, double range) {
  return testing::Model(ModelType::kSpherical, nugget, psill, range);
}

std::vector<Reading> RandomReadings(int n, double w, double h, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0.0, w), uy(0.0, h);
  std::vector<Reading> out;
  for (int i = 0; i < n; ++i) {
    const double x = ux(rng), y = uy(rng);
    out.push_back({x, y, std::sin(x / 7.0) + 0.5 * std::cos(y / 5.0)});
  }
  return out;
}

// |a − b| ≤ tol · (|b| + scale): relative, with a floor for values near 0 (variances vanish
// at data points, where a relative error alone means nothing).
void ExpectClose(const std::vector<double>& a, const std::vector<double>& b, double tol,
                 double scale, const char* what) {
  ASSERT_EQ(a.size(), b.size());
  double worst = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    worst = std::max(worst, std::abs(a[i] - b[i]) / (std::abs(b[i]) + scale));
  }
  EXPECT_LE(worst, tol) << what;
}

TEST(OrdinaryKriging, ExactAtDataPointsWithoutNugget) {
  const GridSpec grid = Grid(20, 20);
  std::vector<Reading> readings;
  for (int k = 0; k < 15; ++k) {
    const int col = (k * 7) % 20, row = (k * 11) % 20;
    readings.push_back({grid.CentreX(col), grid.CentreY(row), 0.1 * k - 0.3});
  }
  auto engine = OrdinaryKriging::Create(grid, Spherical(0.0, 2.0, 12.0), readings, {});
  ASSERT_TRUE(engine.ok()) << engine.status().ToString();
  for (const Reading& r : readings) {
    int col, row;
    ASSERT_TRUE(grid.CellOf(r.x_m, r.y_m, &col, &row));
    const size_t g = grid.Index(col, row);
    EXPECT_NEAR((*engine)->estimate()[g], r.value, 1e-10);
    EXPECT_NEAR((*engine)->variance()[g], 0.0, 1e-10);
  }
}

TEST(OrdinaryKriging, FarFromDataVarianceIsSillPlusInverseOfOnesQuadraticForm) {
  // Range 3: cells more than 3 m from every reading have zero covariance with the data, so
  // σ² = C(0) + 1 / (1ᵀC⁻¹1) exactly.
  const GridSpec grid = Grid(40, 40);
  std::vector<Reading> readings = {
      {2.5, 2.5, 1.0}, {4.0, 3.0, 2.0}, {3.0, 5.5, 0.5}, {6.0, 6.0, 1.5}};
  const VariogramModel model = Spherical(0.1, 1.0, 3.0);
  auto engine = OrdinaryKriging::Create(grid, model, readings, {});
  ASSERT_TRUE(engine.ok());
  Eigen::MatrixXd c(4, 4);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      const double h =
          std::hypot(readings[i].x_m - readings[j].x_m, readings[i].y_m - readings[j].y_m);
      c(i, j) = i == j ? model.sill() : model.Covariance(h);
    }
  }
  const double ones_form = Eigen::VectorXd::Ones(4).dot(c.ldlt().solve(Eigen::VectorXd::Ones(4)));
  const double expected = model.sill() + 1.0 / ones_form;
  const size_t far = grid.Index(35, 35);
  EXPECT_NEAR((*engine)->variance()[far], expected, 1e-12);
  // …and the estimate there is the generalised least-squares mean.
  const Eigen::VectorXd z(Eigen::Vector4d(1.0, 2.0, 0.5, 1.5));
  const double gls = Eigen::VectorXd::Ones(4).dot(c.ldlt().solve(z)) / ones_form;
  EXPECT_NEAR((*engine)->estimate()[far], gls, 1e-12);
}

TEST(OrdinaryKriging, WeightsSumToOne) {
  const GridSpec grid = Grid(30, 30);
  auto engine =
      OrdinaryKriging::Create(grid, Spherical(0.05, 1.0, 15.0), RandomReadings(40, 30, 30, 3), {});
  ASSERT_TRUE(engine.ok());
  for (const TargetPoint t : {TargetPoint{0.0, 0.0}, TargetPoint{15.2, 7.7}, TargetPoint{29, 29}}) {
    const std::vector<double> w = (*engine)->Weights(t);
    double sum = 0.0;
    for (double x : w) sum += x;
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
}

TEST(OrdinaryKriging, SymmetricLayoutGivesSymmetricMap) {
  // Readings mirrored about x = 10 with mirrored values: the map is mirror-symmetric.
  const GridSpec grid = Grid(20, 16);
  std::vector<Reading> readings;
  const Reading half[] = {{2.5, 3.5, 1.0}, {6.5, 9.5, 0.2}, {8.5, 1.5, -0.4}, {4.5, 13.5, 0.7}};
  for (const Reading& r : half) {
    readings.push_back(r);
    readings.push_back({20.0 - r.x_m, r.y_m, r.value});
  }
  auto engine = OrdinaryKriging::Create(grid, Spherical(0.0, 1.0, 10.0), readings, {});
  ASSERT_TRUE(engine.ok());
  for (int row = 0; row < grid.height; ++row) {
    for (int col = 0; col < grid.width / 2; ++col) {
      const size_t a = grid.Index(col, row), b = grid.Index(grid.width - 1 - col, row);
      EXPECT_NEAR((*engine)->estimate()[a], (*engine)->estimate()[b], 1e-12);
      EXPECT_NEAR((*engine)->variance()[a], (*engine)->variance()[b], 1e-12);
    }
  }
}

TEST(OrdinaryKriging, IncrementalEqualsBatch) {
  const GridSpec grid = Grid(50, 40);
  const std::vector<Reading> readings = RandomReadings(300, 50, 40, 11);
  for (const VariogramModel& model :
       {Spherical(0.0, 1.0, 25.0), Spherical(0.02, 0.8, 60.0),
        VariogramModel{ModelType::kExponential, 0.01, 1.0, 8.0, 0.5}}) {
    auto incremental = OrdinaryKriging::Create(grid, model, {readings[0]}, {});
    ASSERT_TRUE(incremental.ok());
    for (size_t i = 1; i < readings.size(); ++i) {
      auto added = (*incremental)->Add(readings[i]);
      ASSERT_TRUE(added.ok()) << added.status().ToString();
      EXPECT_FALSE(added->recomputed);
    }
    auto batch = OrdinaryKriging::Create(grid, model, readings, {});
    ASSERT_TRUE(batch.ok());
    const double value_scale = 1.5, var_scale = model.sill();
    ExpectClose((*incremental)->estimate(), (*batch)->estimate(), 1e-9, value_scale, "estimate");
    ExpectClose((*incremental)->variance(), (*batch)->variance(), 1e-9, var_scale, "variance");
  }
}

// Readings at cell centres (as simulated agents take them) use the cell-offset table; GPS
// readings keep explicit rows. A mix of both must still equal the batch result.
TEST(OrdinaryKriging, IncrementalEqualsBatchForCellCentresAndFreePositions) {
  const GridSpec grid = Grid(40, 30, 2.0, 10.0, -5.0);
  std::mt19937 rng(17);
  std::uniform_int_distribution<int> col(0, 39), row(0, 29);
  std::vector<Reading> readings;
  for (int k = 0; k < 200; ++k) {
    const int c = col(rng), r = row(rng);
    double x = grid.CentreX(c), y = grid.CentreY(r);
    if (k % 3 == 0) {
      x += 0.37;  // off the centre
      y -= 0.61;
    }
    readings.push_back({x, y, std::sin(x / 9.0) + std::cos(y / 4.0)});
  }
  const VariogramModel model = Spherical(0.01, 1.0, 30.0);
  auto incremental = OrdinaryKriging::Create(grid, model, {readings[0]}, {});
  ASSERT_TRUE(incremental.ok());
  for (size_t i = 1; i < readings.size(); ++i) ASSERT_TRUE((*incremental)->Add(readings[i]).ok());
  auto batch = OrdinaryKriging::Create(grid, model, readings, {});
  ASSERT_TRUE(batch.ok());
  EXPECT_GT((*batch)->explicit_locations(), 50u);
  EXPECT_LT((*batch)->explicit_locations(), (*batch)->locations());
  ExpectClose((*incremental)->estimate(), (*batch)->estimate(), 1e-9, 2.0, "estimate");
  ExpectClose((*incremental)->variance(), (*batch)->variance(), 1e-9, model.sill(), "variance");
  // The same map as when every location is treated as a free position.
  auto p =
      (*batch)->Predict({{grid.CentreX(7), grid.CentreY(21)}, {grid.CentreX(33), grid.CentreY(2)}});
  ASSERT_TRUE(p.ok());
  EXPECT_NEAR((*p)[0].estimate, (*batch)->estimate()[grid.Index(7, 21)], 1e-10);
  EXPECT_NEAR((*p)[1].variance, (*batch)->variance()[grid.Index(33, 2)], 1e-10);
}

// With a short range most readings reach only part of the grid, and one far outside it reaches
// none of it: the cells it cannot reach are left out of its stored covariances, and the result
// is still what the dense computation gives (Predict works from coordinates, cell by cell).
TEST(OrdinaryKriging, ShortRangeAndReadingsBeyondTheGridMatchTheDenseComputation) {
  const GridSpec grid = Grid(50, 40, 1.0);
  std::vector<Reading> readings = RandomReadings(120, 50, 40, 23);
  readings.push_back({-300.0, 20.0, 0.4});  // beyond the grid by more than the range
  readings.push_back({25.5, 65.0, -0.2});   // beyond it by less
  const VariogramModel model = Spherical(0.0, 1.0, 9.0);
  auto incremental = OrdinaryKriging::Create(grid, model, {readings[0], readings[1]}, {});
  ASSERT_TRUE(incremental.ok());
  for (size_t i = 2; i < readings.size(); ++i) ASSERT_TRUE((*incremental)->Add(readings[i]).ok());
  auto batch = OrdinaryKriging::Create(grid, model, readings, {});
  ASSERT_TRUE(batch.ok());
  ExpectClose((*incremental)->estimate(), (*batch)->estimate(), 1e-9, 2.0, "estimate");
  ExpectClose((*incremental)->variance(), (*batch)->variance(), 1e-9, model.sill(), "variance");
  std::vector<TargetPoint> cells;
  for (size_t g = 0; g < grid.cells(); ++g) {
    cells.push_back({grid.CentreX(grid.ColOf(g)), grid.CentreY(grid.RowOf(g))});
  }
  auto dense = (*batch)->Predict(cells);
  ASSERT_TRUE(dense.ok());
  std::vector<double> estimate, variance;
  for (const Prediction& p : *dense) {
    estimate.push_back(p.estimate);
    variance.push_back(p.variance);
  }
  ExpectClose((*batch)->estimate(), estimate, 1e-9, 2.0, "estimate against Predict");
  ExpectClose((*batch)->variance(), variance, 1e-9, model.sill(), "variance against Predict");
}

TEST(OrdinaryKriging, RescaledModelEqualsFreshComputation) {
  const GridSpec grid = Grid(30, 30);
  const std::vector<Reading> readings = RandomReadings(90, 30, 30, 4);
  for (const VariogramModel& from : {Spherical(0.0, 1.0, 20.0), Spherical(0.1, 1.0, 20.0)}) {
    auto engine = OrdinaryKriging::Create(grid, from, readings, {});
    ASSERT_TRUE(engine.ok());
    VariogramModel to = from;
    to.nugget *= 3.5;
    to.psill *= 3.5;
    ASSERT_TRUE((*engine)->SetModel(to).ok());
    auto fresh = OrdinaryKriging::Create(grid, to, readings, {});
    ASSERT_TRUE(fresh.ok());
    ExpectClose((*engine)->estimate(), (*fresh)->estimate(), 1e-9, 1.5, "estimate");
    ExpectClose((*engine)->variance(), (*fresh)->variance(), 1e-9, to.sill(), "variance");
    // Incremental updates continue correctly after a rescale.
    ASSERT_TRUE((*engine)->Add({3.3, 4.4, 0.5}).ok());
    std::vector<Reading> more = readings;
    more.push_back({3.3, 4.4, 0.5});
    auto fresh_more = OrdinaryKriging::Create(grid, to, more, {});
    ASSERT_TRUE(fresh_more.ok());
    ExpectClose((*engine)->variance(), (*fresh_more)->variance(), 1e-9, to.sill(), "after add");
  }
}

TEST(OrdinaryKriging, MergedDuplicatesMatchBatchAndStayFinite) {
  const GridSpec grid = Grid(25, 25);
  std::vector<Reading> readings = RandomReadings(60, 25, 25, 5);
  // Repeat some places exactly and some within the merge distance.
  for (int k = 0; k < 20; ++k) {
    Reading r = readings[k * 2];
    r.value += 0.3;
    if (k % 2) r.x_m += 0.004;
    readings.push_back(r);
  }
  auto incremental = OrdinaryKriging::Create(grid, Spherical(0.0, 1.0, 12.0), {readings[0]}, {});
  ASSERT_TRUE(incremental.ok());
  int merged = 0;
  for (size_t i = 1; i < readings.size(); ++i) {
    auto added = (*incremental)->Add(readings[i]);
    ASSERT_TRUE(added.ok());
    merged += added->merged;
  }
  EXPECT_EQ(merged, 20);
  EXPECT_EQ((*incremental)->locations(), 60u);
  EXPECT_EQ((*incremental)->readings(), 80u);
  auto batch = OrdinaryKriging::Create(grid, Spherical(0.0, 1.0, 12.0), readings, {});
  ASSERT_TRUE(batch.ok());
  ExpectClose((*incremental)->estimate(), (*batch)->estimate(), 1e-9, 1.5, "estimate");
  ExpectClose((*incremental)->variance(), (*batch)->variance(), 1e-9, 1.0, "variance");
  for (double v : (*incremental)->variance()) {
    ASSERT_TRUE(std::isfinite(v));
    ASSERT_GE(v, 0.0);
  }
  // The merged location carries the mean of its readings.
  int col, row;
  ASSERT_TRUE(grid.CellOf(readings[0].x_m, readings[0].y_m, &col, &row));
  const TargetPoint at{readings[0].x_m, readings[0].y_m};
  auto p = (*batch)->Predict({at});
  ASSERT_TRUE(p.ok());
  EXPECT_NEAR((*p)[0].estimate, readings[0].value + 0.15, 1e-9);
}

TEST(OrdinaryKriging, DuplicatesAsMeasurementErrorGiveFiniteNonNegativeVariance) {
  const GridSpec grid = Grid(20, 20);
  std::vector<Reading> readings = RandomReadings(30, 20, 20, 9);
  for (int k = 0; k < 10; ++k) readings.push_back({readings[k].x_m, readings[k].y_m, 0.0});
  KrigingOptions options;
  options.duplicates = DuplicatePolicy::kMeasurementError;
  for (double nugget : {0.0, 0.05}) {
    options.measurement_error_variance = nugget == 0.0 ? 1e-4 : 0.0;
    auto engine = OrdinaryKriging::Create(grid, Spherical(nugget, 1.0, 10.0), readings, options);
    ASSERT_TRUE(engine.ok()) << engine.status().ToString();
    EXPECT_EQ((*engine)->locations(), 40u);
    for (size_t g = 0; g < grid.cells(); ++g) {
      ASSERT_TRUE(std::isfinite((*engine)->estimate()[g]));
      ASSERT_TRUE(std::isfinite((*engine)->variance()[g]));
      ASSERT_GE((*engine)->variance()[g], 0.0);
    }
    // Smoothing, not interpolation: the estimate at a doubled place lies between its readings.
    auto p = (*engine)->Predict({{readings[0].x_m, readings[0].y_m}});
    ASSERT_TRUE(p.ok());
    EXPECT_LT(std::abs((*p)[0].estimate - readings[0].value), std::abs(readings[0].value) + 1e-12);
  }
}

TEST(OrdinaryKriging, SingularDuplicatesAreSolvedWithJitterNotNaN) {
  const GridSpec grid = Grid(10, 10);
  // Without merging, without nugget and without measurement error, two readings at one place
  // make C singular: the jitter ladder must make it solvable.
  KrigingOptions options;
  options.duplicates = DuplicatePolicy::kMeasurementError;
  auto engine = OrdinaryKriging::Create(
      grid, Spherical(0.0, 1.0, 8.0), {{1.5, 1.5, 1.0}, {1.5, 1.5, 1.2}, {5.5, 4.5, 0.3}}, options);
  ASSERT_TRUE(engine.ok()) << engine.status().ToString();
  EXPECT_GT((*engine)->jitter(), 0.0);
  for (size_t g = 0; g < grid.cells(); ++g) {
    ASSERT_TRUE(std::isfinite((*engine)->estimate()[g]));
    ASSERT_GE((*engine)->variance()[g], 0.0);
  }
  // Two locations a nanometre apart (beyond a zero merge distance) stay finite too.
  KrigingOptions no_merge;
  no_merge.merge_distance_m = 0.0;
  auto near =
      OrdinaryKriging::Create(grid, Spherical(0.0, 1.0, 8.0),
                              {{1.5, 1.5, 1.0}, {1.5 + 1e-9, 1.5, 1.2}, {5.5, 4.5, 0.3}}, no_merge);
  ASSERT_TRUE(near.ok()) << near.status().ToString();
  EXPECT_EQ((*near)->locations(), 3u);
  for (size_t g = 0; g < grid.cells(); ++g) {
    ASSERT_TRUE(std::isfinite((*near)->estimate()[g]));
    ASSERT_GE((*near)->variance()[g], 0.0);
  }
}

TEST(OrdinaryKriging, ShiftedCoordinatesGiveTheSameMap) {
  const std::vector<Reading> readings = RandomReadings(120, 100, 100, 21);
  std::vector<Reading> shifted = readings;
  for (Reading& r : shifted) {
    r.x_m += 500000.0;
    r.y_m += 4500000.0;
  }
  const VariogramModel model = Spherical(0.01, 1.0, 40.0);
  auto a = OrdinaryKriging::Create(Grid(100, 100), model, readings, {});
  auto b = OrdinaryKriging::Create(Grid(100, 100, 1.0, 500000.0, 4500000.0), model, shifted, {});
  ASSERT_TRUE(a.ok() && b.ok());
  ExpectClose((*b)->estimate(), (*a)->estimate(), 1e-9, 1.5, "estimate");
  ExpectClose((*b)->variance(), (*a)->variance(), 1e-9, model.sill(), "variance");
}

TEST(OrdinaryKriging, ModelChangeRecomputesToTheFreshResult) {
  const GridSpec grid = Grid(30, 30);
  const std::vector<Reading> readings = RandomReadings(80, 30, 30, 2);
  auto engine = OrdinaryKriging::Create(grid, Spherical(0.0, 1.0, 10.0), readings, {});
  ASSERT_TRUE(engine.ok());
  const VariogramModel other = Spherical(0.05, 2.0, 20.0);
  ASSERT_TRUE((*engine)->SetModel(other).ok());
  auto fresh = OrdinaryKriging::Create(grid, other, readings, {});
  ASSERT_TRUE(fresh.ok());
  EXPECT_EQ((*engine)->estimate(), (*fresh)->estimate());
  EXPECT_EQ((*engine)->variance(), (*fresh)->variance());
}

TEST(OrdinaryKriging, AddingReadingsWithAModelEqualsAddsThenSetModelToTheLastBit) {
  const GridSpec grid = Grid(30, 30);
  const std::vector<Reading> first = RandomReadings(60, 30, 30, 3);
  std::vector<Reading> step = RandomReadings(5, 30, 30, 4);
  step.push_back({grid.CentreX(4), grid.CentreY(7), 0.25});  // at a cell centre
  step.push_back(first[10]);                                 // merged into a location
  step.push_back(step[0]);                                   // merged into one of the step's
  for (const VariogramModel& model :
       {Spherical(0.05, 2.0, 20.0), Spherical(0.0, 3.0, 10.0) /* a rescale */}) {
    auto stepwise = OrdinaryKriging::Create(grid, Spherical(0.0, 1.0, 10.0), first, {});
    auto at_once = OrdinaryKriging::Create(grid, Spherical(0.0, 1.0, 10.0), first, {});
    ASSERT_TRUE(stepwise.ok() && at_once.ok());
    for (const Reading& r : step) ASSERT_TRUE((*stepwise)->Add(r).ok());
    ASSERT_TRUE((*stepwise)->SetModel(model).ok());
    ASSERT_TRUE((*at_once)->AddAllWithModel(step, model).ok());
    EXPECT_EQ((*at_once)->estimate(), (*stepwise)->estimate());
    EXPECT_EQ((*at_once)->variance(), (*stepwise)->variance());
    EXPECT_EQ((*at_once)->locations(), 60u + 6u);
    EXPECT_EQ((*at_once)->readings(), 60u + 8u);
    EXPECT_EQ((*at_once)->model().range, model.range);
  }
  // Nothing is taken from a step with a non-finite reading or with an invalid model.
  auto engine = OrdinaryKriging::Create(grid, Spherical(0.0, 1.0, 10.0), first, {});
  ASSERT_TRUE(engine.ok());
  EXPECT_FALSE(
      (*engine)->AddAllWithModel({step[0], {1, 1, std::nan("")}}, Spherical(0, 2, 9)).ok());
  EXPECT_FALSE((*engine)->AddAllWithModel(step, Spherical(0, -1, 9)).ok());
  EXPECT_EQ((*engine)->readings(), 60u);
}

// Readings at the centres of distinct random cells, as the simulated agents take them.
std::vector<Reading> CentreReadings(const GridSpec& grid, int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<int> cells(static_cast<size_t>(grid.width) * grid.height);
  for (size_t g = 0; g < cells.size(); ++g) cells[g] = static_cast<int>(g);
  std::shuffle(cells.begin(), cells.end(), rng);
  std::vector<Reading> out;
  for (int i = 0; i < n; ++i) {
    const double x = grid.CentreX(cells[i] % grid.width), y = grid.CentreY(cells[i] / grid.width);
    out.push_back({x, y, std::sin(x / 7.0) + 0.5 * std::cos(y / 5.0)});
  }
  return out;
}

TEST(OrdinaryKriging, AReservedFactorGivesTheSameMapsAsOneThatGrows) {
  const GridSpec grid = Grid(30, 30);
  const std::vector<Reading> centres = CentreReadings(grid, 300, 8);
  const std::vector<Reading> first(centres.begin(), centres.begin() + 10);
  KrigingOptions reserved;
  reserved.reserve_locations = 300;
  auto growing = OrdinaryKriging::Create(grid, Spherical(0.05, 2.0, 9.0), first, {});
  auto sized = OrdinaryKriging::Create(grid, Spherical(0.05, 2.0, 9.0), first, reserved);
  ASSERT_TRUE(growing.ok() && sized.ok());
  // Past the growing factor's first capacities (64, 96, 144, 216).
  for (size_t i = 10; i < centres.size(); ++i) {
    ASSERT_TRUE((*growing)->Add(centres[i]).ok());
    ASSERT_TRUE((*sized)->Add(centres[i]).ok());
  }
  EXPECT_EQ((*sized)->estimate(), (*growing)->estimate());
  EXPECT_EQ((*sized)->variance(), (*growing)->variance());
  KrigingOptions too_many;
  too_many.reserve_locations = KrigingOptions::kMaxReservedLocations + 1;
  std::string error;
  EXPECT_FALSE(too_many.IsValid(&error));
  EXPECT_NE(error.find("reserve_locations"), std::string::npos);
}

TEST(OrdinaryKriging, AddAllEqualsAddsOneAfterAnotherToTheLastBit) {
  const GridSpec grid = Grid(30, 30);
  const std::vector<Reading> centres = CentreReadings(grid, 70, 8);
  const std::vector<Reading> first(centres.begin(), centres.begin() + 40);
  // 21 new cell centres (more than one shared pass holds), then a reading merged into an old
  // location and one merged into a reading of the step itself.
  std::vector<Reading> step(centres.begin() + 40, centres.begin() + 61);
  step.push_back(first[3]);
  step.push_back(step[2]);
  // An off-centre reading: after it every reading goes on its own (its box joins the sums).
  std::vector<Reading> with_box = step;
  with_box.insert(with_box.begin() + 5, {7.3, 11.9, 0.4});
  VariogramModel exponential = Spherical(0.02, 1.0, 8.0);
  exponential.type = ModelType::kExponential;  // no finite range: one at a time throughout
  struct Case {
    const char* name;
    VariogramModel model;
    std::vector<Reading> step;
  };
  for (const Case& c :
       {Case{"short range", Spherical(0.05, 2.0, 9.0), step},
        Case{"range beyond the field", Spherical(0.0, 1.0, 60.0), step},
        Case{"an off-centre reading", Spherical(0.05, 2.0, 9.0), with_box},
        Case{"exponential", exponential, step},
        Case{"one reading (the live service)", Spherical(0.05, 2.0, 9.0), {centres[65]}}}) {
    auto stepwise = OrdinaryKriging::Create(grid, c.model, first, {});
    auto at_once = OrdinaryKriging::Create(grid, c.model, first, {});
    ASSERT_TRUE(stepwise.ok() && at_once.ok()) << c.name;
    for (const Reading& r : c.step) ASSERT_TRUE((*stepwise)->Add(r).ok()) << c.name;
    size_t added = 0;
    auto result = (*at_once)->AddAll(c.step, &added);
    ASSERT_TRUE(result.ok()) << c.name << ": " << result.status().ToString();
    EXPECT_EQ(added, c.step.size()) << c.name;
    EXPECT_EQ(result->merged, c.step.size() > 1) << c.name;
    EXPECT_EQ((*at_once)->estimate(), (*stepwise)->estimate()) << c.name;
    EXPECT_EQ((*at_once)->variance(), (*stepwise)->variance()) << c.name;
    EXPECT_EQ((*at_once)->locations(), (*stepwise)->locations()) << c.name;
    EXPECT_EQ((*at_once)->readings(), (*stepwise)->readings()) << c.name;
  }
  // A repeated location without a nugget makes the factor singular: both rebuild it with
  // jitter at that reading, and the readings after it go on from the rebuilt factor.
  KrigingOptions keep;
  keep.duplicates = DuplicatePolicy::kMeasurementError;
  std::vector<Reading> repeated(centres.begin() + 40, centres.begin() + 46);
  repeated.insert(repeated.begin() + 3, centres[42]);
  auto stepwise = OrdinaryKriging::Create(grid, Spherical(0.0, 1.0, 9.0), first, keep);
  auto at_once = OrdinaryKriging::Create(grid, Spherical(0.0, 1.0, 9.0), first, keep);
  ASSERT_TRUE(stepwise.ok() && at_once.ok());
  bool recomputed = false;
  for (const Reading& r : repeated) {
    auto one = (*stepwise)->Add(r);
    ASSERT_TRUE(one.ok());
    recomputed = recomputed || one->recomputed;
  }
  ASSERT_TRUE(recomputed);
  size_t added = 0;
  auto result = (*at_once)->AddAll(repeated, &added);
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  EXPECT_TRUE(result->recomputed);
  EXPECT_EQ(added, repeated.size());
  EXPECT_EQ((*at_once)->estimate(), (*stepwise)->estimate());
  EXPECT_EQ((*at_once)->variance(), (*stepwise)->variance());
  EXPECT_EQ((*at_once)->jitter(), (*stepwise)->jitter());
  // A non-finite reading: none of the step is added.
  const std::vector<double> before = (*at_once)->estimate();
  EXPECT_FALSE((*at_once)->AddAll({centres[62], {1.5, 1.5, std::nan("")}}, &added).ok());
  EXPECT_EQ(added, 0u);
  EXPECT_EQ((*at_once)->estimate(), before);
}

// A batch of locations that reach the same columns takes the rows they all reach in one loop
// and its other rows one at a time. With a 20 m range on a 30 m field, cells in columns 10–19
// reach every column, and one in row r < 10 reaches rows [0, r + 20): six such locations a row
// make batches (of eight for one sum, of four for sixteen) that straddle two rows, so each shares
// its rows but the last one or two.
TEST(OrdinaryKriging, ABatchThatSharesSomeRowsAndNotOthersSumsAsAddsOneAfterAnother) {
  const GridSpec grid = Grid(30, 30);
  auto at = [&](int col, int row) {
    const double x = grid.CentreX(col), y = grid.CentreY(row);
    return Reading{x, y, std::sin(x / 7.0) + 0.5 * std::cos(y / 5.0)};
  };
  std::vector<Reading> first;
  for (int row = 0; row < 6; ++row) {
    for (int col = 11; col < 17; ++col) first.push_back(at(col, row));
  }
  // The step mirrors them at the top, where a location reaches rows [r − 19, 30).
  std::vector<Reading> step;
  for (int row = 29; row > 26; --row) {
    for (int col = 11; col < 17; ++col) step.push_back(at(col, row));
  }
  const VariogramModel model = Spherical(0.0, 1.0, 20.0);
  auto stepwise = OrdinaryKriging::Create(grid, model, first, {});
  auto at_once = OrdinaryKriging::Create(grid, model, first, {});
  ASSERT_TRUE(stepwise.ok() && at_once.ok());
  for (const Reading& r : step) ASSERT_TRUE((*stepwise)->Add(r).ok());
  size_t added = 0;
  ASSERT_TRUE((*at_once)->AddAll(step, &added).ok());
  EXPECT_EQ(added, step.size());
  EXPECT_EQ((*at_once)->estimate(), (*stepwise)->estimate());
  EXPECT_EQ((*at_once)->variance(), (*stepwise)->variance());
  // And both are the maps a fresh computation gives (the banded recompute, not a kernel sum).
  std::vector<Reading> all = first;
  all.insert(all.end(), step.begin(), step.end());
  auto fresh = OrdinaryKriging::Create(grid, model, all, {});
  ASSERT_TRUE(fresh.ok());
  for (size_t g = 0; g < grid.cells(); ++g) {
    ASSERT_NEAR((*stepwise)->estimate()[g], (*fresh)->estimate()[g], 1e-9) << g;
    ASSERT_NEAR((*stepwise)->variance()[g], (*fresh)->variance()[g], 1e-9) << g;
  }
}

TEST(OrdinaryKriging, RejectsNonFiniteInput) {
  const GridSpec grid = Grid(10, 10);
  auto bad = OrdinaryKriging::Create(grid, Spherical(0, 1, 5), {{1, 1, std::nan("")}}, {});
  EXPECT_FALSE(bad.ok());
  auto engine = OrdinaryKriging::Create(grid, Spherical(0, 1, 5), {{1, 1, 1}, {4, 4, 2}}, {});
  ASSERT_TRUE(engine.ok());
  const std::vector<double> before = (*engine)->estimate();
  EXPECT_FALSE((*engine)->Add({std::nan(""), 1, 1}).ok());
  EXPECT_FALSE((*engine)->Add({1, 1, INFINITY}).ok());
  EXPECT_EQ((*engine)->estimate(), before);
  EXPECT_EQ((*engine)->readings(), 2u);
}

TEST(OrdinaryKriging, PredictAtPointsMatchesGridCells) {
  const GridSpec grid = Grid(20, 20);
  auto engine =
      OrdinaryKriging::Create(grid, Spherical(0.02, 1.0, 9.0), RandomReadings(50, 20, 20, 8), {});
  ASSERT_TRUE(engine.ok());
  auto p = (*engine)->Predict({{grid.CentreX(3), grid.CentreY(17)}});
  ASSERT_TRUE(p.ok());
  EXPECT_NEAR((*p)[0].estimate, (*engine)->estimate()[grid.Index(3, 17)], 1e-12);
  EXPECT_NEAR((*p)[0].variance, (*engine)->variance()[grid.Index(3, 17)], 1e-12);
}

}  // namespace
}  // namespace bionic::geostat
