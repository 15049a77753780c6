// Agreement with R's gstat on fixed variogram models. The golden files and the script that
// made them are in tests/data/gstat (make_golden.R).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/csv.h"
#include "geostat/ordinary_kriging.h"
#include "support/variogram_models.h"

namespace bionic::geostat {
namespace {

const std::string kDataDir = BIONIC_TEST_DATA_DIR "/gstat/";

struct Case {
  const char* file;
  VariogramModel model;
};

// Names the case in test output by its golden file.
void PrintTo(const Case& c, std::ostream* os) { *os << c.file; }

class GstatAgreement : public ::testing::TestWithParam<Case> {};

TEST_P(GstatAgreement, MatchesGlobalOrdinaryKrigingTo1e9) {
  auto points = ReadCsvFile(kDataDir + "points.csv");
  ASSERT_TRUE(points.ok()) << points.status().ToString();
  auto xs = points->Numbers("x"), ys = points->Numbers("y"), zs = points->Numbers("value");
  ASSERT_TRUE(xs.ok() && ys.ok() && zs.ok());
  std::vector<Reading> readings;
  for (size_t i = 0; i < xs->size(); ++i) readings.push_back({(*xs)[i], (*ys)[i], (*zs)[i]});

  GridSpec grid;
  grid.width = 30;
  grid.height = 20;
  grid.cell_size_m = 5.0;
  auto engine = OrdinaryKriging::Create(grid, GetParam().model, readings, {});
  ASSERT_TRUE(engine.ok()) << engine.status().ToString();

  auto golden = ReadCsvFile(kDataDir + GetParam().file);
  ASSERT_TRUE(golden.ok()) << golden.status().ToString();
  auto gx = golden->Numbers("x"), gy = golden->Numbers("y");
  auto ge = golden->Numbers("estimate"), gv = golden->Numbers("variance");
  ASSERT_TRUE(gx.ok() && gy.ok() && ge.ok() && gv.ok());
  ASSERT_EQ(gx->size(), grid.cells());
  double worst_estimate = 0.0, worst_variance = 0.0;
  for (size_t g = 0; g < grid.cells(); ++g) {
    // gstat's rows are ordered by y then x, like the engine's cells.
    ASSERT_DOUBLE_EQ((*gx)[g], grid.CentreX(grid.ColOf(g)));
    ASSERT_DOUBLE_EQ((*gy)[g], grid.CentreY(grid.RowOf(g)));
    worst_estimate = std::max(worst_estimate,
                              std::abs((*engine)->estimate()[g] - (*ge)[g]) / std::abs((*ge)[g]));
    worst_variance = std::max(worst_variance,
                              std::abs((*engine)->variance()[g] - (*gv)[g]) / std::abs((*gv)[g]));
  }
  EXPECT_LE(worst_estimate, 1e-9);
  EXPECT_LE(worst_variance, 1e-9);
}

using testing::Model;

INSTANTIATE_TEST_SUITE_P(
    Models, GstatAgreement,
    ::testing::Values(
        Case{"golden_spherical.csv", Model(ModelType::kSpherical, 0.0, 0.006, 60)},
        Case{"golden_spherical_nugget.csv", Model(ModelType::kSpherical, 0.0004, 0.005, 45)},
        Case{"golden_spherical_short.csv", Model(ModelType::kSpherical, 0.0001, 0.006, 18)},
        Case{"golden_exponential.csv", Model(ModelType::kExponential, 0.0002, 0.006, 20)},
        Case{"golden_gaussian.csv", Model(ModelType::kGaussian, 0.0003, 0.006, 25)},
        Case{"golden_matern.csv", Model(ModelType::kMatern, 0.0002, 0.006, 15, 1.5)},
        Case{"golden_stable.csv", Model(ModelType::kStable, 0.0002, 0.006, 20, 1.3)}),
    [](const ::testing::TestParamInfo<Case>& info) {
      std::string name = info.param.file;
      name = name.substr(7, name.size() - 11);
      return name;
    });

}  // namespace
}  // namespace bionic::geostat
