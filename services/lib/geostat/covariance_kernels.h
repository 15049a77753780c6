// The covariance of a variogram model over arrays of distances, shared by the global and the
// local kriging engines so that both evaluate C(h) with the same operations.
#pragma once

#include <cmath>
#include <cstddef>

#include "geostat/variogram_model.h"

namespace bionic::geostat {

// Covariances psill·(1 − f(h)) for an array of distances, with `at_zero` where h == 0. The
// switch is outside the loops so that each loop vectorises.
inline void CovarianceOfDistances(const VariogramModel& m, const double* h, size_t count,
                                  double at_zero, double* out) {
  const double inv_a = 1.0 / m.range;
  const double c = m.psill;
  switch (m.type) {
    case ModelType::kSpherical:
      for (size_t i = 0; i < count; ++i) {
        const double t = h[i] * inv_a;
        // h < range rather than t < 1: exactly 0 wherever the engine takes it to be (Support).
        const double v = h[i] < m.range ? c * (1.0 - t * (1.5 - 0.5 * t * t)) : 0.0;
        out[i] = h[i] > 0.0 ? v : at_zero;
      }
      return;
    case ModelType::kExponential:
      for (size_t i = 0; i < count; ++i) {
        out[i] = h[i] > 0.0 ? c * std::exp(-h[i] * inv_a) : at_zero;
      }
      return;
    case ModelType::kGaussian:
      for (size_t i = 0; i < count; ++i) {
        const double t = h[i] * inv_a;
        out[i] = h[i] > 0.0 ? c * std::exp(-t * t) : at_zero;
      }
      return;
    case ModelType::kMatern:
    case ModelType::kStable:
      for (size_t i = 0; i < count; ++i) {
        out[i] = h[i] > 0.0 ? m.ContinuousCovariance(h[i]) : at_zero;
      }
      return;
  }
}

}  // namespace bionic::geostat
