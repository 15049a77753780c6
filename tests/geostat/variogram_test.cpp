// Variogram models (gstat conventions), the empirical variogram, and the Ceres fit.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "geostat/empirical_variogram.h"
#include "geostat/variogram_fit.h"
#include "geostat/variogram_model.h"
#include "support/variogram_models.h"

namespace bionic::geostat {
namespace {

using testing::Model;

TEST(VariogramModel, RangeConventionsFollowGstat) {
  const VariogramModel sph = Model(ModelType::kSpherical, 0.1, 1.0, 30.0);
  EXPECT_DOUBLE_EQ(sph.Gamma(0.0), 0.0);
  EXPECT_DOUBLE_EQ(sph.Gamma(30.0), 1.1);  // the sill at exactly the range
  EXPECT_DOUBLE_EQ(sph.Gamma(45.0), 1.1);
  EXPECT_NEAR(sph.Gamma(15.0), 0.1 + (1.5 * 0.5 - 0.5 * 0.125), 1e-15);
  const VariogramModel exp = Model(ModelType::kExponential, 0.0, 1.0, 10.0);
  EXPECT_NEAR(exp.Gamma(10.0), 1.0 - std::exp(-1.0), 1e-15);  // a scale, not a practical range
  EXPECT_NEAR(exp.Gamma(30.0), 0.950213, 1e-6);
  const VariogramModel gau = Model(ModelType::kGaussian, 0.0, 1.0, 10.0);
  EXPECT_NEAR(gau.Gamma(10.0), 1.0 - std::exp(-1.0), 1e-15);
  // Matérn with κ = 0.5 is the exponential model.
  const VariogramModel mat = Model(ModelType::kMatern, 0.0, 1.0, 10.0, 0.5);
  for (double h : {0.5, 3.0, 10.0, 40.0}) EXPECT_NEAR(mat.Gamma(h), exp.Gamma(h), 1e-12);
  // Stable with α = 2 is the gaussian model, α = 1 the exponential.
  EXPECT_NEAR(Model(ModelType::kStable, 0, 1, 10, 2.0).Gamma(7.0), gau.Gamma(7.0), 1e-15);
  EXPECT_NEAR(Model(ModelType::kStable, 0, 1, 10, 1.0).Gamma(7.0), exp.Gamma(7.0), 1e-15);
  // Covariance form.
  EXPECT_DOUBLE_EQ(sph.Covariance(0.0), 1.1);
  EXPECT_NEAR(sph.Covariance(15.0), 1.1 - sph.Gamma(15.0), 1e-15);
}

TEST(VariogramModel, ParsesTheCommandLineForm) {
  auto m = ParseVariogramModel("exponential:nugget=0.01,psill=0.2,range=35");
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_EQ(m->type, ModelType::kExponential);
  EXPECT_DOUBLE_EQ(m->nugget, 0.01);
  EXPECT_DOUBLE_EQ(m->psill, 0.2);
  EXPECT_DOUBLE_EQ(m->range, 35.0);
  EXPECT_TRUE(ParseVariogramModel("matern:nugget=0,psill=1,range=3,shape=1.5").ok());
  EXPECT_FALSE(ParseVariogramModel("cubic:nugget=0,psill=1,range=3").ok());
  EXPECT_FALSE(ParseVariogramModel("spherical:nugget=0,psill=1").ok());
  EXPECT_FALSE(ParseVariogramModel("spherical:nugget=0,psill=-1,range=3").ok());
  EXPECT_FALSE(ParseVariogramModel("spherical:nugget=0,psill=nan,range=3").ok());
  EXPECT_FALSE(ParseVariogramModel("spherical").ok());
}

TEST(EmpiricalVariogram, BinsPairsByDistance) {
  EmpiricalVariogramOptions options;
  options.cutoff_m = 10.0;
  options.bins = 5;  // width 2 m
  EmpiricalVariogram v(options);
  v.Add(0, 0, 1.0);
  v.Add(1, 0, 3.0);   // h = 1 → bin 0, (1−3)²/2 = 2
  v.Add(0, 3, 2.0);   // h = 3 → bin 1 (with the first), h = √10 → bin 1 (with the second)
  v.Add(20, 0, 5.0);  // beyond the cutoff from everything
  ASSERT_EQ(v.bins().size(), 5u);
  EXPECT_EQ(v.bins()[0].pairs, 1);
  EXPECT_DOUBLE_EQ(v.bins()[0].gamma(), 2.0);
  EXPECT_DOUBLE_EQ(v.bins()[0].mean_distance_m(), 1.0);
  EXPECT_EQ(v.bins()[1].pairs, 2);
  EXPECT_DOUBLE_EQ(v.bins()[1].gamma(), (0.5 * 1.0 + 0.5 * 1.0) / 2.0);
  EXPECT_NEAR(v.bins()[1].mean_distance_m(), (3.0 + std::sqrt(10.0)) / 2.0, 1e-15);
  for (int b = 2; b < 5; ++b) EXPECT_EQ(v.bins()[b].pairs, 0);
  EXPECT_EQ(v.points(), 4u);
}

TEST(EmpiricalVariogram, CutoffComesFromTheDomain) {
  const EmpiricalVariogramOptions o = EmpiricalVariogramOptions::ForDomain(150.0);
  EXPECT_DOUBLE_EQ(o.cutoff_m, 50.0);
  EXPECT_EQ(o.bins, 15);
}

// A Gaussian random field with a known spherical covariance, sampled at random points.
EmpiricalVariogram SampleField(const VariogramModel& truth, int n, double size, uint32_t seed,
                               double cutoff) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, size);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> xs(n), ys(n);
  for (int i = 0; i < n; ++i) {
    xs[i] = u(rng);
    ys[i] = u(rng);
  }
  Eigen::MatrixXd c(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      c(i, j) = i == j ? truth.sill() : truth.Covariance(std::hypot(xs[i] - xs[j], ys[i] - ys[j]));
    }
  }
  Eigen::LLT<Eigen::MatrixXd> llt(c);
  Eigen::VectorXd e(n);
  for (int i = 0; i < n; ++i) e[i] = normal(rng);
  const Eigen::VectorXd z = llt.matrixL() * e;
  EmpiricalVariogramOptions options;
  options.cutoff_m = cutoff;
  options.bins = 15;
  EmpiricalVariogram v(options);
  for (int i = 0; i < n; ++i) v.Add(xs[i], ys[i], 5.0 + z[i]);
  return v;
}

// One realisation of a field carries sampling error of its own (about ±10 % in sill and range
// here), so recovery is judged on the mean of four realisations (within 10 %) and on each of
// them (within 25 %). 2500 points on a 400 m square: hundreds of independent patches each.
void ExpectRecovers(const VariogramModel& truth, FitWeights weights) {
  double sill = 0.0, range = 0.0, nugget = 0.0;
  const int kRealisations = 4;
  for (uint32_t seed = 1; seed <= kRealisations; ++seed) {
    const EmpiricalVariogram v = SampleField(truth, 2500, 400.0, seed, 45.0);
    VariogramFitOptions options;
    options.model = truth.type;
    options.weights = weights;
    const VariogramFitSummary fit = FitVariogram(v, options);
    ASSERT_TRUE(fit.fitted) << fit.BriefReport();
    EXPECT_TRUE(fit.converged) << fit.BriefReport();
    EXPECT_NEAR(fit.model.sill(), truth.sill(), 0.25 * truth.sill()) << fit.BriefReport();
    EXPECT_NEAR(fit.model.range, truth.range, 0.25 * truth.range) << fit.BriefReport();
    sill += fit.model.sill() / kRealisations;
    range += fit.model.range / kRealisations;
    nugget += fit.model.nugget / kRealisations;
  }
  EXPECT_NEAR(sill, truth.sill(), 0.10 * truth.sill());
  EXPECT_NEAR(range, truth.range, 0.10 * truth.range);
  EXPECT_NEAR(nugget, truth.nugget, 0.05 * truth.sill());
}

TEST(VariogramFit, RecoversSphericalParametersWithGstatWeights) {
  ExpectRecovers(Model(ModelType::kSpherical, 0.1, 1.0, 15.0), FitWeights::kGstatDefault);
}

TEST(VariogramFit, RecoversSphericalParametersWithCressieWeights) {
  ExpectRecovers(Model(ModelType::kSpherical, 0.1, 1.0, 15.0), FitWeights::kCressie);
}

TEST(VariogramFit, RecoversExponentialParameters) {
  ExpectRecovers(Model(ModelType::kExponential, 0.0, 2.0, 5.0), FitWeights::kGstatDefault);
}

TEST(VariogramFit, UsesAndReportsThePriorWithTooFewPoints) {
  EmpiricalVariogramOptions o;
  o.cutoff_m = 50.0;
  EmpiricalVariogram v(o);
  v.Add(0, 0, 1.0);
  v.Add(10, 0, 2.0);
  v.Add(0, 10, 4.0);
  VariogramFitOptions options;
  const VariogramFitSummary fit = FitVariogram(v, options);
  EXPECT_FALSE(fit.fitted);
  EXPECT_NE(fit.message.find("prior"), std::string::npos);
  EXPECT_DOUBLE_EQ(fit.model.nugget, 0.0);
  EXPECT_NEAR(fit.model.psill, v.SampleVariance(), 1e-15);
  EXPECT_DOUBLE_EQ(fit.model.range, 50.0);
  std::string error;
  EXPECT_TRUE(fit.model.IsValid(&error));
}

TEST(VariogramFit, ConstantValuesGiveAValidPrior) {
  EmpiricalVariogramOptions o;
  o.cutoff_m = 30.0;
  EmpiricalVariogram v(o);
  for (int i = 0; i < 40; ++i) v.Add(i % 7, i / 7, 0.25);
  const VariogramFitSummary fit = FitVariogram(v, VariogramFitOptions{});
  EXPECT_FALSE(fit.fitted);
  std::string error;
  EXPECT_TRUE(fit.model.IsValid(&error)) << error;
}

TEST(VariogramFit, RespectsTheRangeBound) {
  // A linear (sill-less) empirical variogram drives the range to its upper bound.
  EmpiricalVariogramOptions o;
  o.cutoff_m = 30.0;
  EmpiricalVariogram v(o);
  std::mt19937 rng(1);
  std::normal_distribution<double> normal(0.0, 1.0);
  double z = 0.0;
  for (int i = 0; i < 400; ++i) {
    z += normal(rng);
    v.Add(i * 0.25, 0.0, z);  // a random walk: γ(h) ∝ h
  }
  VariogramFitOptions options;
  options.max_range_factor = 2.0;
  const VariogramFitSummary fit = FitVariogram(v, options);
  ASSERT_TRUE(fit.fitted) << fit.BriefReport();
  EXPECT_LE(fit.model.range, 2.0 * 30.0 * (1 + 1e-9));
  EXPECT_GE(fit.model.nugget, 0.0);
  EXPECT_GT(fit.model.psill, 0.0);
}

}  // namespace
}  // namespace bionic::geostat
