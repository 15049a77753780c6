#include "gateway/progress.h"

#include <algorithm>
#include <cmath>

namespace bionic::gateway {

double UnmappedShare(const session::SessionSpec& spec,
                     const std::vector<msg::Measurement>& readings, double reach_m) {
  const GridSpec& g = spec.grid;
  std::vector<char> covered(g.cells(), 0);
  // Only the cells within reach of each reading are visited: readings × (2k+1)² work.
  const int k = static_cast<int>(std::ceil(reach_m / g.cell_size_m)) + 1;
  for (const msg::Measurement& m : readings) {
    const double x = m.position().east_m(), y = m.position().north_m();
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    const int c0 = static_cast<int>(std::floor(x / g.cell_size_m));
    const int r0 = static_cast<int>(std::floor(y / g.cell_size_m));
    for (int r = std::max(0, r0 - k); r <= std::min(g.height - 1, r0 + k); ++r) {
      for (int c = std::max(0, c0 - k); c <= std::min(g.width - 1, c0 + k); ++c) {
        if (std::hypot(g.CentreX(c) - x, g.CentreY(r) - y) <= reach_m) covered[g.Index(c, r)] = 1;
      }
    }
  }
  size_t free = 0, far = 0;
  for (size_t i = 0; i < g.cells(); ++i) {
    if (spec.obstacles.blocked.size() == g.cells() && spec.obstacles.blocked[i]) continue;
    ++free;
    if (!covered[i]) ++far;
  }
  return free ? static_cast<double>(far) / free : 0.0;
}

}  // namespace bionic::gateway
