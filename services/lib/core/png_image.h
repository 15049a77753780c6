// A map layer as a PNG picture (libpng): one pixel per cell, scaled up, north at the top,
// coloured from dark blue (low) through green to yellow (high). Used for exports and the
// gateway's /map.png.
#pragma once

#include <string>
#include <vector>

#include "core/status.h"

namespace bionic {

// `values` row-major from row 0 (south). Values are mapped from [lo, hi]; NaN is grey.
// `scale` pixels per cell.
StatusOr<std::string> EncodeMapPng(const std::vector<double>& values, int width, int height,
                                   double lo, double hi, int scale);

}  // namespace bionic
