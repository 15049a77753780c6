// Impassable cells. Agents never enter or sample them; kriging still estimates them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"

namespace bionic::fields {

struct ObstacleMask {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> blocked;  // row-major from row 0; 1 = impassable

  static ObstacleMask None(int width, int height);
  bool Blocked(int col, int row) const {
    return blocked[static_cast<size_t>(row) * width + col] != 0;
  }
  bool Free(int col, int row) const {
    return col >= 0 && row >= 0 && col < width && row < height && !Blocked(col, row);
  }
  size_t BlockedCount() const;
};

// The named arrangements of the study, in the spirit of the paper's obstacle figure, scaled to
// the grid (coordinates below are for 100 × 100):
//   none         no obstacles
//   edge_block   one large block reaching the south edge (cols 20–59, rows 0–44)
//   blocks       six scattered 12 × 12 blocks
//   corridor     two long walls that leave a corridor through the middle of the field
// The centre cell, where agents start, is free in every arrangement.
StatusOr<ObstacleMask> NamedObstacles(const std::string& name, int width, int height);
const std::vector<std::string>& ObstacleSetNames();

// A mask from a text file: `height` lines of `width` characters, '#' or '1' blocked, '.' or '0'
// free, the first line being the northern row (as the file reads on screen).
StatusOr<ObstacleMask> LoadObstacleMask(const std::string& path, int width, int height);

// "none", a named arrangement, or "file:PATH".
StatusOr<ObstacleMask> ObstaclesFromSpec(const std::string& spec, int width, int height);

}  // namespace bionic::fields
