// Fitting a variogram model to an empirical variogram by weighted least squares with Ceres.
#pragma once

#include <string>

#include "geostat/empirical_variogram.h"
#include "geostat/variogram_model.h"

namespace bionic::geostat {

enum class FitWeights {
  kGstatDefault,  // N_j / h_j², gstat's fit.method = 7 (the default)
  kCressie,       // N_j / γ(h_j)², computed from the model inside the residual (fit.method = 2)
  kPairs,         // N_j (fit.method = 1)
  kOrdinary,      // unweighted (fit.method = 6)
};

struct VariogramFitOptions {
  ModelType model = ModelType::kSpherical;
  FitWeights weights = FitWeights::kGstatDefault;
  // Matérn κ or stable α; held fixed during the fit.
  double shape = 0.5;
  // With fewer readings, or fewer non-empty bins, the prior is returned instead of a fit: a
  // free fit on 3–20 points is singular or does not converge (gstat behaves the same way).
  int min_points = 20;
  int min_bins = 4;
  // Upper bound on the range, as a multiple of the cutoff. Fields with no sill (fractional
  // Brownian surfaces) push the range to this bound; the bound keeps the model finite.
  double max_range_factor = 3.0;
  bool fit_nugget = true;
  int max_iterations = 100;
  // Try several starting ranges and keep the best fit (see FitVariogram). Off: only the warm
  // start, when one is given.
  bool multi_start = true;
  // The prior while too few points: nugget 0, psill = the sample variance (1 when that is 0),
  // range = prior_range_factor × cutoff.
  double prior_range_factor = 1.0;

  bool IsValid(std::string* error) const;
};

// The outcome of a fit, in the manner of ceres::Solver::Summary.
struct VariogramFitSummary {
  VariogramModel model;
  bool fitted = false;     // false: `model` is the prior (see message)
  bool converged = false;  // Ceres reported convergence
  int iterations = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  std::string message;  // why the prior was used, or Ceres's termination message

  std::string BriefReport() const;
};

// Fits `options.model` to `empirical`. `warm_start`, when given (for example the previous fit
// in a live session), is one starting point; with options.multi_start (or without a warm
// start) a few more starting ranges are tried and the lowest cost wins, because a spherical
// fit can otherwise collapse onto a pure nugget from an unlucky start and stay there.
VariogramFitSummary FitVariogram(const EmpiricalVariogram& empirical,
                                 const VariogramFitOptions& options,
                                 const VariogramModel* warm_start = nullptr);

// The model used while there are too few points to fit.
VariogramModel PriorModel(const EmpiricalVariogram& empirical, const VariogramFitOptions& options);

}  // namespace bionic::geostat
