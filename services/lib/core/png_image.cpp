#include "core/png_image.h"

#include <png.h>

#include <algorithm>
#include <cmath>

namespace bionic {
namespace {

// A perceptually ordered ramp (approximating viridis) at five stops.
void Colour(double t, uint8_t* rgb) {
  static const double stops[5][3] = {
      {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  t = std::clamp(t, 0.0, 1.0) * 4.0;
  const int i = std::min(3, static_cast<int>(t));
  const double f = t - i;
  for (int c = 0; c < 3; ++c) {
    rgb[c] = static_cast<uint8_t>(std::lround(stops[i][c] + f * (stops[i + 1][c] - stops[i][c])));
  }
}

void Append(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), length);
}

}  // namespace

StatusOr<std::string> EncodeMapPng(const std::vector<double>& values, int width, int height,
                                   double lo, double hi, int scale) {
  if (width < 1 || height < 1 || values.size() != static_cast<size_t>(width) * height ||
      scale < 1 || scale > 64) {
    return Status::InvalidArgument(
        "map picture needs width × height values and a scale in [1, 64]");
  }
  std::string out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr) {
    png_destroy_write_struct(&png, &info);
    return Status::Internal("libpng could not start");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return Status::Internal("libpng failed while encoding");
  }
  const int pw = width * scale, ph = height * scale;
  png_set_write_fn(png, &out, Append, nullptr);
  png_set_IHDR(png, info, pw, ph, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  std::vector<uint8_t> row(static_cast<size_t>(pw) * 3);
  const double span = hi > lo ? hi - lo : 1.0;
  for (int y = 0; y < ph; ++y) {
    const int r = height - 1 - y / scale;  // north at the top
    for (int x = 0; x < pw; ++x) {
      const double v = values[static_cast<size_t>(r) * width + x / scale];
      uint8_t* px = &row[static_cast<size_t>(x) * 3];
      if (std::isnan(v)) {
        px[0] = px[1] = px[2] = 128;
      } else {
        Colour((v - lo) / span, px);
      }
    }
    png_write_row(png, row.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

}  // namespace bionic
