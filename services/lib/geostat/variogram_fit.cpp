#include "geostat/variogram_fit.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace bionic::geostat {
namespace {

// The fit works in scaled units, h / cutoff and γ / γ_scale, so that the three parameters are
// of order one whatever the units of the variable and the size of the domain.
struct BinData {
  double h;      // mean lag, in cutoffs
  double gamma;  // γ̂, in γ_scale units
  double pairs;
};

template <typename T>
T ShapeOf(ModelType type, const T& t, double shape) {
  using std::exp;
  using std::pow;
  switch (type) {
    case ModelType::kSpherical:
      if (t >= T(1.0)) return T(1.0);
      return t * (T(1.5) - T(0.5) * t * t);
    case ModelType::kExponential:
      return T(1.0) - exp(-t);
    case ModelType::kGaussian:
      return T(1.0) - exp(-t * t);
    case ModelType::kStable:
      return T(1.0) - exp(-pow(t, shape));
    case ModelType::kMatern:
      break;  // not differentiable by Jets (Bessel K); see MaternResidual
  }
  return T(1.0);
}

template <typename T>
T WeightedResidual(FitWeights weights, const BinData& bin, const T& model_gamma) {
  const T diff = model_gamma - T(bin.gamma);
  switch (weights) {
    case FitWeights::kGstatDefault:
      return diff * (std::sqrt(bin.pairs) / bin.h);
    case FitWeights::kCressie:
      return diff * T(std::sqrt(bin.pairs)) / model_gamma;
    case FitWeights::kPairs:
      return diff * T(std::sqrt(bin.pairs));
    case FitWeights::kOrdinary:
      return diff;
  }
  return diff;
}

struct BinResidual {
  BinResidual(ModelType type, FitWeights weights, double shape, BinData bin)
      : type(type), weights(weights), shape(shape), bin(bin) {}
  template <typename T>
  bool operator()(const T* nugget, const T* psill, const T* range, T* residual) const {
    const T t = T(bin.h) / range[0];
    const T gamma = nugget[0] + psill[0] * ShapeOf(type, t, shape);
    residual[0] = WeightedResidual(weights, bin, gamma);
    return true;
  }
  ModelType type;
  FitWeights weights;
  double shape;
  BinData bin;
};

struct MaternResidual {
  MaternResidual(FitWeights weights, double shape, BinData bin)
      : weights(weights), shape(shape), bin(bin) {}
  bool operator()(const double* nugget, const double* psill, const double* range,
                  double* residual) const {
    VariogramModel m;
    m.type = ModelType::kMatern;
    m.nugget = nugget[0];
    m.psill = psill[0];
    m.range = range[0];
    m.shape = shape;
    residual[0] = WeightedResidual(weights, bin, m.Gamma(bin.h));
    return true;
  }
  FitWeights weights;
  double shape;
  BinData bin;
};

// Where the fit starts, in the fit's scaled units (gamma / gamma_scale, distance / cutoff).
struct FitStart {
  double nugget, psill, range;
};

// Least squares on a variogram has local minima: a spherical model can collapse onto a pure
// nugget (range at its lower bound) from an unlucky start, and a warm start would keep it
// there. So several starting ranges are tried (the warm start first, when there is one of the
// same model) and the lowest cost wins. `bins` are scaled already and not empty.
std::vector<FitStart> FitStarts(const std::vector<BinData>& bins, double gamma_scale, double cutoff,
                                const VariogramFitOptions& options,
                                const VariogramModel* warm_start) {
  const size_t tail = std::max<size_t>(1, bins.size() / 3);
  double tail_gamma = 0.0;
  for (size_t i = bins.size() - tail; i < bins.size(); ++i) tail_gamma += bins[i].gamma;
  tail_gamma /= static_cast<double>(tail);
  std::vector<FitStart> starts;
  if (warm_start != nullptr && warm_start->type == options.model && warm_start->psill > 0 &&
      warm_start->range > 0) {
    starts.push_back({warm_start->nugget / gamma_scale, warm_start->psill / gamma_scale,
                      std::min(warm_start->range / cutoff, options.max_range_factor)});
  }
  const double nugget0 = options.fit_nugget ? 0.1 * bins.front().gamma : 0.0;
  const std::vector<double> start_ranges =
      options.multi_start || starts.empty()
          ? std::vector<double>{0.1, 0.33, 1.0, options.max_range_factor}
          : std::vector<double>{};
  for (double range : start_ranges) {
    starts.push_back(
        {nugget0, std::max(tail_gamma - nugget0, 0.1), std::min(range, options.max_range_factor)});
  }
  return starts;
}

}  // namespace

bool VariogramFitOptions::IsValid(std::string* error) const {
  if (min_points < 3) {
    *error = "VariogramFitOptions.min_points must be at least 3";
    return false;
  }
  if (min_bins < 2) {
    *error = "VariogramFitOptions.min_bins must be at least 2";
    return false;
  }
  if (!(max_range_factor > 0.0)) {
    *error = "VariogramFitOptions.max_range_factor must be > 0";
    return false;
  }
  if (!(prior_range_factor > 0.0)) {
    *error = "VariogramFitOptions.prior_range_factor must be > 0";
    return false;
  }
  if (max_iterations < 1) {
    *error = "VariogramFitOptions.max_iterations must be at least 1";
    return false;
  }
  return true;
}

std::string VariogramFitSummary::BriefReport() const {
  std::ostringstream out;
  out << model.ToString() << (fitted ? " fitted" : " prior")
      << (converged ? ", converged" : ", not converged") << " after " << iterations
      << " iterations, cost " << initial_cost << " -> " << final_cost << ": " << message;
  return out.str();
}

VariogramModel PriorModel(const EmpiricalVariogram& empirical, const VariogramFitOptions& options) {
  VariogramModel prior;
  prior.type = options.model;
  prior.shape = options.shape;
  prior.nugget = 0.0;
  const double variance = empirical.SampleVariance();
  // With identical values any sill gives the same (flat) estimate; 1 keeps the variance map
  // well scaled.
  prior.psill = variance > 0.0 && std::isfinite(variance) ? variance : 1.0;
  prior.range = options.prior_range_factor * empirical.options().cutoff_m;
  return prior;
}

VariogramFitSummary FitVariogram(const EmpiricalVariogram& empirical,
                                 const VariogramFitOptions& options,
                                 const VariogramModel* warm_start) {
  VariogramFitSummary summary;
  summary.model = PriorModel(empirical, options);

  const double cutoff = empirical.options().cutoff_m;
  std::vector<BinData> bins;
  double gamma_scale = 0.0;
  for (const VariogramBin& b : empirical.bins()) {
    if (b.pairs == 0) continue;
    // gstat's default weights are infinite at h = 0; such a bin (only duplicates) is skipped.
    if (options.weights == FitWeights::kGstatDefault && b.mean_distance_m() <= 0.0) continue;
    bins.push_back({b.mean_distance_m() / cutoff, b.gamma(), static_cast<double>(b.pairs)});
    gamma_scale = std::max(gamma_scale, b.gamma());
  }
  if (static_cast<int>(empirical.points()) < options.min_points) {
    summary.message = "prior: " + std::to_string(empirical.points()) + " readings, fewer than " +
                      std::to_string(options.min_points) + " needed to fit";
    return summary;
  }
  if (static_cast<int>(bins.size()) < options.min_bins) {
    summary.message = "prior: " + std::to_string(bins.size()) + " non-empty lag bins, fewer than " +
                      std::to_string(options.min_bins) + " needed to fit";
    return summary;
  }
  if (!(gamma_scale > 0.0)) {
    summary.message = "prior: every pair of readings has the same value";
    return summary;
  }
  for (BinData& b : bins) b.gamma /= gamma_scale;

  const std::vector<FitStart> starts = FitStarts(bins, gamma_scale, cutoff, options, warm_start);

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = 1e-10;
  solver_options.parameter_tolerance = 1e-10;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  solver_options.num_threads = 1;

  bool have_best = false;
  ceres::Solver::Summary best_summary;
  FitStart best{};
  for (const FitStart& start : starts) {
    double nugget = std::max(start.nugget, 0.0);
    double psill = std::max(start.psill, 1e-6);
    double range = start.range;
    ceres::Problem problem;
    for (const BinData& bin : bins) {
      ceres::CostFunction* cost;
      if (options.model == ModelType::kMatern) {
        cost = new ceres::NumericDiffCostFunction<MaternResidual, ceres::CENTRAL, 1, 1, 1, 1>(
            new MaternResidual(options.weights, options.shape, bin));
      } else {
        cost = new ceres::AutoDiffCostFunction<BinResidual, 1, 1, 1, 1>(
            new BinResidual(options.model, options.weights, options.shape, bin));
      }
      problem.AddResidualBlock(cost, nullptr, &nugget, &psill, &range);
    }
    problem.SetParameterLowerBound(&nugget, 0, 0.0);
    problem.SetParameterLowerBound(&psill, 0, 1e-9);
    problem.SetParameterLowerBound(&range, 0, 1e-4);
    problem.SetParameterUpperBound(&range, 0, options.max_range_factor);
    if (!options.fit_nugget) problem.SetParameterBlockConstant(&nugget);
    ceres::Solver::Summary ceres_summary;
    ceres::Solve(solver_options, &problem, &ceres_summary);
    if (!ceres_summary.IsSolutionUsable()) continue;
    if (!have_best || ceres_summary.final_cost < best_summary.final_cost) {
      have_best = true;
      best_summary = ceres_summary;
      best = {nugget, psill, range};
    }
  }
  if (!have_best) {
    summary.message = "prior: the fit failed from every start";
    return summary;
  }
  summary.iterations = static_cast<int>(best_summary.iterations.size());
  summary.initial_cost = best_summary.initial_cost;
  summary.final_cost = best_summary.final_cost;
  summary.message = best_summary.message;
  summary.converged = best_summary.termination_type == ceres::CONVERGENCE;
  VariogramModel fitted;
  fitted.type = options.model;
  fitted.shape = options.shape;
  fitted.nugget = best.nugget * gamma_scale;
  fitted.psill = best.psill * gamma_scale;
  fitted.range = best.range * cutoff;
  std::string error;
  if (!fitted.IsValid(&error)) {
    summary.converged = false;
    summary.message = "prior: the fit gave an invalid model (" + error + ")";
    return summary;
  }
  summary.model = fitted;
  summary.fitted = true;
  return summary;
}

}  // namespace bionic::geostat
