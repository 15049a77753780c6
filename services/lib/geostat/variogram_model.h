// Isotropic variogram models with a nugget, in the conventions of R's gstat so that results
// can be compared with it number for number. With h the lag distance in metres, c0 the nugget,
// c the partial sill and a the range parameter (metres), γ(0) = 0 and for h > 0:
//
//   spherical    γ = c0 + c (1.5 h/a − 0.5 (h/a)³) for h < a, c0 + c beyond: the sill is
//                reached exactly at h = a (gstat "Sph").
//   exponential  γ = c0 + c (1 − exp(−h/a)): a is a scale, the sill is approached, and 95 % of
//                it is reached at h ≈ 3a (gstat "Exp"; PyKrige's range is 3a).
//   gaussian     γ = c0 + c (1 − exp(−(h/a)²)): 95 % of the sill at h ≈ 1.73a (gstat "Gau").
//   matern       γ = c0 + c (1 − 2^(1−κ)/Γ(κ) (h/a)^κ K_κ(h/a)), κ = shape > 0 (gstat "Mat";
//                κ = 0.5 is the exponential model).
//   stable       γ = c0 + c (1 − exp(−(h/a)^α)), 0 < α = shape ≤ 2 (gstat "Exc").
//
// The covariance used by kriging is C(h) = c0 + c − γ(h): C(0) = c0 + c, and C(h) = c (1 − f(h))
// for h > 0, where f is the model's normalised shape above.
#pragma once

#include <string>

#include "core/status.h"

namespace bionic::geostat {

enum class ModelType { kSpherical, kExponential, kGaussian, kMatern, kStable };

struct VariogramModel {
  ModelType type = ModelType::kSpherical;
  double nugget = 0.0;  // c0, value units squared, ≥ 0
  double psill = 1.0;   // c, value units squared, > 0
  double range = 1.0;   // a, metres, > 0
  double shape = 0.5;   // κ for matern, α for stable; ignored otherwise

  double sill() const { return nugget + psill; }
  // The normalised shape f(h) ∈ [0, 1], f(0) = 0 (no nugget).
  double Shape(double h) const;
  // γ(h), with γ(0) = 0 and the nugget jump for h > 0.
  double Gamma(double h) const;
  // C(h) = sill − γ(h) for h > 0, C(0) = sill.
  double Covariance(double h) const;
  // psill · (1 − f(h)): the covariance without the nugget's jump at 0.
  double ContinuousCovariance(double h) const { return psill * (1.0 - Shape(h)); }

  bool IsValid(std::string* error) const;
  // "spherical(nugget=0.01, psill=0.2, range=35)"
  std::string ToString() const;
};

const char* ModelName(ModelType type);
StatusOr<ModelType> ParseModelType(const std::string& name);
// Parses "spherical:nugget=0.01,psill=0.2,range=35[,shape=1.5]"; every parameter but shape
// is required.
StatusOr<VariogramModel> ParseVariogramModel(const std::string& text);

}  // namespace bionic::geostat
