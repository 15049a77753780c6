#include "geostat/variogram_model.h"

#include <boost/math/special_functions/bessel.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

namespace bionic::geostat {

double VariogramModel::Shape(double h) const {
  if (h <= 0.0) return 0.0;
  const double t = h / range;
  switch (type) {
    case ModelType::kSpherical:
      return t >= 1.0 ? 1.0 : t * (1.5 - 0.5 * t * t);
    case ModelType::kExponential:
      return 1.0 - std::exp(-t);
    case ModelType::kGaussian:
      return 1.0 - std::exp(-t * t);
    case ModelType::kMatern: {
      // Far out K_κ underflows; the correlation is 0 to double precision long before.
      if (t > 700.0) return 1.0;
      const double corr = std::pow(2.0, 1.0 - shape) / boost::math::tgamma(shape) *
                          std::pow(t, shape) * boost::math::cyl_bessel_k(shape, t);
      return 1.0 - corr;
    }
    case ModelType::kStable:
      return 1.0 - std::exp(-std::pow(t, shape));
  }
  return 1.0;
}

double VariogramModel::Gamma(double h) const {
  if (h <= 0.0) return 0.0;
  return nugget + psill * Shape(h);
}

double VariogramModel::Covariance(double h) const {
  if (h <= 0.0) return sill();
  return psill * (1.0 - Shape(h));
}

bool VariogramModel::IsValid(std::string* error) const {
  if (!(nugget >= 0.0) || !std::isfinite(nugget)) {
    *error = "variogram nugget must be ≥ 0";
    return false;
  }
  if (!(psill > 0.0) || !std::isfinite(psill)) {
    *error = "variogram psill must be > 0";
    return false;
  }
  if (!(range > 0.0) || !std::isfinite(range)) {
    *error = "variogram range must be > 0 metres";
    return false;
  }
  if (type == ModelType::kMatern && !(shape > 0.0 && shape <= 50.0)) {
    *error = "matern shape (kappa) must be in (0, 50]";
    return false;
  }
  if (type == ModelType::kStable && !(shape > 0.0 && shape <= 2.0)) {
    *error = "stable shape (alpha) must be in (0, 2]";
    return false;
  }
  return true;
}

std::string VariogramModel::ToString() const {
  std::ostringstream out;
  out.precision(6);
  out << ModelName(type) << "(nugget=" << nugget << ", psill=" << psill << ", range=" << range;
  if (type == ModelType::kMatern || type == ModelType::kStable) out << ", shape=" << shape;
  out << ")";
  return out.str();
}

const char* ModelName(ModelType type) {
  switch (type) {
    case ModelType::kSpherical:
      return "spherical";
    case ModelType::kExponential:
      return "exponential";
    case ModelType::kGaussian:
      return "gaussian";
    case ModelType::kMatern:
      return "matern";
    case ModelType::kStable:
      return "stable";
  }
  return "unknown";
}

StatusOr<ModelType> ParseModelType(const std::string& name) {
  static const std::map<std::string, ModelType> kNames = {
      {"spherical", ModelType::kSpherical},     {"sph", ModelType::kSpherical},
      {"exponential", ModelType::kExponential}, {"exp", ModelType::kExponential},
      {"gaussian", ModelType::kGaussian},       {"gau", ModelType::kGaussian},
      {"matern", ModelType::kMatern},           {"mat", ModelType::kMatern},
      {"stable", ModelType::kStable},           {"exc", ModelType::kStable},
  };
  auto found = kNames.find(name);
  if (found == kNames.end()) {
    return Status::InvalidArgument("unknown variogram model '" + name +
                                   "' (spherical, exponential, gaussian, matern, stable)");
  }
  return found->second;
}

StatusOr<VariogramModel> ParseVariogramModel(const std::string& text) {
  const size_t colon = text.find(':');
  if (colon == std::string::npos) {
    return Status::InvalidArgument("variogram '" + text +
                                   "' must look like MODEL:nugget=A,psill=B,range=C");
  }
  StatusOr<ModelType> type = ParseModelType(text.substr(0, colon));
  if (!type.ok()) return type.status();
  VariogramModel model;
  model.type = *type;
  bool have_nugget = false, have_psill = false, have_range = false;
  std::stringstream parts(text.substr(colon + 1));
  std::string part;
  while (std::getline(parts, part, ',')) {
    const size_t eq = part.find('=');
    if (eq == std::string::npos) {
      return Status::InvalidArgument("variogram parameter '" + part + "' must be NAME=VALUE");
    }
    const std::string name = part.substr(0, eq);
    const std::string value_text = part.substr(eq + 1);
    char* end = nullptr;
    const double value = std::strtod(value_text.c_str(), &end);
    if (value_text.empty() || *end != '\0' || !std::isfinite(value)) {
      return Status::InvalidArgument("variogram parameter " + name + "='" + value_text +
                                     "' is not a finite number");
    }
    if (name == "nugget") {
      model.nugget = value;
      have_nugget = true;
    } else if (name == "psill") {
      model.psill = value;
      have_psill = true;
    } else if (name == "range") {
      model.range = value;
      have_range = true;
    } else if (name == "shape" || name == "kappa" || name == "alpha") {
      model.shape = value;
    } else {
      return Status::InvalidArgument("unknown variogram parameter '" + name +
                                     "' (nugget, psill, range, shape)");
    }
  }
  if (!have_nugget || !have_psill || !have_range) {
    return Status::InvalidArgument("variogram '" + text + "' needs nugget, psill and range");
  }
  std::string error;
  if (!model.IsValid(&error)) return Status::InvalidArgument(error);
  return model;
}

}  // namespace bionic::geostat
