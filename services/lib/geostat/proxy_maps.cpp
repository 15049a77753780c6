#include "geostat/proxy_maps.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bionic::geostat {

void ProxyMaps(int width, int height, const std::vector<Cell>& sampled,
               std::vector<double>* estimate, std::vector<double>* uncertainty) {
  const size_t cells = static_cast<size_t>(width) * static_cast<size_t>(height);
  estimate->assign(cells, 0.0);
  uncertainty->assign(cells, 1.0);
  if (sampled.empty()) return;
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) {
      double d = std::numeric_limits<double>::infinity();
      for (const Cell& s : sampled) d = std::min(d, std::hypot(c - s.col, r - s.row));
      (*uncertainty)[static_cast<size_t>(r) * width + c] = d;
    }
  }
}

}  // namespace bionic::geostat
