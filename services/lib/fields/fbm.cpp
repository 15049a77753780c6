#include "fields/fbm.h"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <mutex>

#include "core/random.h"

namespace bionic::fields {
namespace {

// Stein's intrinsic embedding of r^α on a disc of radius R (here R = 2), Kroese & Botev's
// rho(): for α ≤ 1.5 the function is c0 − r^α + c2 r² on r ≤ 1 and 0 beyond.
struct Embedding {
  double alpha, beta, c0, c2, radius;
  explicit Embedding(double alpha_in, double radius_in = 2.0) : alpha(alpha_in), radius(radius_in) {
    if (alpha <= 1.5) {
      beta = 0.0;
      c2 = alpha / 2.0;
      c0 = 1.0 - alpha / 2.0;
    } else {
      beta = alpha * (2.0 - alpha) / (3.0 * radius * (radius * radius - 1.0));
      c2 = (alpha - beta * (radius - 1.0) * (radius - 1.0) * (radius + 2.0)) / 2.0;
      c0 = beta * std::pow(radius - 1.0, 3.0) + 1.0 - c2;
    }
  }
  double operator()(double r) const {
    if (r <= 1.0) return c0 - std::pow(r, alpha) + c2 * r * r;
    if (r <= radius) return beta * std::pow(radius - r, 3.0) / r;
    return 0.0;
  }
};

// FFTW's planner is not thread-safe; the study generates fields on several threads.
std::mutex& PlannerMutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace

const char* FbmCorrectionName(FbmCorrection c) {
  return c == FbmCorrection::kProduct ? "product" : "linear";
}

bool FbmOptions::IsValid(std::string* error) const {
  if (width < 2 || height < 2 || width > 4096 || height > 4096) {
    *error = "FbmOptions.width and height must be in [2, 4096] cells";
    return false;
  }
  if (window_factor < 1 || static_cast<long>(window_factor) * std::max(width, height) > 4096) {
    *error = "FbmOptions.window_factor must be ≥ 1 and the generated field at most 4096 cells";
    return false;
  }
  if (!(hurst > 0.0 && hurst < 1.0)) {
    *error = "FbmOptions.hurst must be in (0, 1)";
    return false;
  }
  return true;
}

StatusOr<Field> FractionalBrownianField(const FbmOptions& options, uint64_t seed) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument(error);
  const Embedding rho(2.0 * options.hurst);
  const int out_width = options.width, out_height = options.height;
  const int full_width = out_width * options.window_factor;
  const int full_height = out_height * options.window_factor;

  // Grid points t_k = k·h, k = 0 … M−1, spanning [0, R]. The output field uses the first
  // width × height points; its longest lag, h·√((W−1)² + (H−1)²), must stay ≤ 1 where the
  // embedding is exact, hence h.
  const int longest = std::max(full_width, full_height);
  const double h = 1.0 / (std::sqrt(2.0) * (longest - 1));
  const int m = static_cast<int>(std::ceil(rho.radius / h)) + 1;  // points per axis on [0, R]
  const int n = 2 * (m - 1);                                      // circulant size per axis

  // First row of the block-circulant covariance, mirrored.
  std::vector<double> row(static_cast<size_t>(n) * n);
  for (int j = 0; j < n; ++j) {
    const int jj = j < m ? j : n - j;
    for (int i = 0; i < n; ++i) {
      const int ii = i < m ? i : n - i;
      row[static_cast<size_t>(j) * n + i] = rho(h * std::hypot(ii, jj));
    }
  }

  std::vector<std::complex<double>> spectrum(static_cast<size_t>(n) * n);
  std::vector<std::complex<double>> noise(static_cast<size_t>(n) * n);
  fftw_plan forward, inverse;
  {
    std::lock_guard<std::mutex> lock(PlannerMutex());
    forward = fftw_plan_dft_r2c_2d(n, n, row.data(),
                                   reinterpret_cast<fftw_complex*>(spectrum.data()), FFTW_ESTIMATE);
    inverse = fftw_plan_dft_2d(n, n, reinterpret_cast<fftw_complex*>(noise.data()),
                               reinterpret_cast<fftw_complex*>(noise.data()), FFTW_FORWARD,
                               FFTW_ESTIMATE);
  }
  fftw_execute(forward);
  // r2c fills n × (n/2 + 1); expand with the symmetry of a real even input.
  std::vector<double> lambda(static_cast<size_t>(n) * n);
  const int half = n / 2 + 1;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const bool direct = i < half;
      const int jj = direct ? j : (n - j) % n;
      const int ii = direct ? i : n - i;
      const double eigen = spectrum[static_cast<size_t>(jj) * half + ii].real();
      // Tiny negative eigenvalues are rounding; the embedding is non-negative definite.
      lambda[static_cast<size_t>(j) * n + i] =
          std::sqrt(std::max(eigen, 0.0) / (static_cast<double>(n) * n));
    }
  }
  Random random(seed);
  for (size_t k = 0; k < noise.size(); ++k) {
    const double re = random.Normal();
    const double im = random.Normal();
    noise[k] = lambda[k] * std::complex<double>(re, im);
  }
  fftw_execute(inverse);
  {
    std::lock_guard<std::mutex> lock(PlannerMutex());
    fftw_destroy_plan(forward);
    fftw_destroy_plan(inverse);
  }

  // The stationary field with covariance ρ has variogram r^α − c2 r²; an independent random
  // linear field √(2 c2)·(ξ₁x + ξ₂y) adds the missing c2 r², giving increments of an fBm field.
  // (Kroese & Botev's listing adds a product term ξ₁ξ₂·x·y instead; the linear form is the one
  // their derivation calls for.)
  const double xi1 = random.Normal();
  const double xi2 = random.Normal();
  const double scale = std::sqrt(2.0 * rho.c2);
  const bool product = options.correction == FbmCorrection::kProduct;
  // The window's offset in the larger field (0, 0 without a window).
  const int off_c =
      full_width > out_width
          ? static_cast<int>(random.Below(static_cast<uint64_t>(full_width - out_width + 1)))
          : 0;
  const int off_r =
      full_height > out_height
          ? static_cast<int>(random.Below(static_cast<uint64_t>(full_height - out_height + 1)))
          : 0;
  Field field;
  field.width = out_width;
  field.height = out_height;
  field.values.resize(static_cast<size_t>(out_width) * out_height);
  const double origin = noise[0].real();
  for (int r = 0; r < out_height; ++r) {
    for (int c = 0; c < out_width; ++c) {
      const double x = (c + off_c) * h, y = (r + off_r) * h;
      const double correction = product ? scale * xi1 * xi2 * x * y : scale * (xi1 * x + xi2 * y);
      field.values[static_cast<size_t>(r) * out_width + c] =
          noise[static_cast<size_t>(r + off_r) * n + c + off_c].real() - origin + correction;
    }
  }
  const auto [lo, hi] = std::minmax_element(field.values.begin(), field.values.end());
  const double low = *lo, span = *hi - *lo;
  if (!(span > 0.0)) return Status::Internal("generated field is constant");
  for (double& v : field.values) v = (v - low) / span;
  return field;
}

double PlanarTrendShare(const Field& field) {
  // Least squares on centred coordinates: on a full grid the columns are orthogonal, so the
  // plane's slopes are separate regressions.
  const int w = field.width, hh = field.height;
  const size_t n = field.values.size();
  if (n == 0) return 0.0;
  double mean = 0.0;
  for (double v : field.values) mean += v;
  mean /= static_cast<double>(n);
  const double cx = (w - 1) / 2.0, cy = (hh - 1) / 2.0;
  double sxx = 0, syy = 0, sxv = 0, syv = 0, total = 0;
  for (int r = 0; r < hh; ++r) {
    for (int c = 0; c < w; ++c) {
      const double v = field.values[static_cast<size_t>(r) * w + c] - mean;
      const double x = c - cx, y = r - cy;
      sxx += x * x, syy += y * y, sxv += x * v, syv += y * v, total += v * v;
    }
  }
  if (!(total > 0.0)) return 0.0;
  const double explained = (sxx > 0 ? sxv * sxv / sxx : 0.0) + (syy > 0 ? syv * syv / syy : 0.0);
  return std::clamp(explained / total, 0.0, 1.0);
}

Status ApplySCurve(double threshold_value, double curve_power, Field* field) {
  if (!(threshold_value > 0.0 && threshold_value < 1.0)) {
    return Status::InvalidArgument("S-curve threshold_value must be in (0, 1)");
  }
  if (!(curve_power > 0.0) || !std::isfinite(curve_power)) {
    return Status::InvalidArgument("S-curve curve_power must be > 0");
  }
  const double k = threshold_value / (1.0 - threshold_value);
  for (double& v : field->values) {
    if (v <= 0.0) {
      v = 0.0;
    } else if (v >= 1.0) {
      v = 1.0;
    } else {
      v = 1.0 / (1.0 + std::pow((1.0 - v) / v * k, curve_power));
    }
  }
  return Status::Ok();
}

}  // namespace bionic::fields
