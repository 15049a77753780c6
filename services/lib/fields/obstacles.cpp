#include "fields/obstacles.h"

#include <algorithm>
#include <fstream>

namespace bionic::fields {
namespace {

// Blocks a rectangle given in fractions of a 100 × 100 grid: [c0, c1) × [r0, r1).
void BlockRect(ObstacleMask* mask, int c0, int c1, int r0, int r1) {
  const double sx = mask->width / 100.0, sy = mask->height / 100.0;
  const int x0 = static_cast<int>(c0 * sx), x1 = static_cast<int>(c1 * sx);
  const int y0 = static_cast<int>(r0 * sy), y1 = static_cast<int>(r1 * sy);
  for (int r = std::max(0, y0); r < std::min(mask->height, y1); ++r) {
    for (int c = std::max(0, x0); c < std::min(mask->width, x1); ++c) {
      mask->blocked[static_cast<size_t>(r) * mask->width + c] = 1;
    }
  }
}

}  // namespace

ObstacleMask ObstacleMask::None(int width, int height) {
  ObstacleMask mask;
  mask.width = width;
  mask.height = height;
  mask.blocked.assign(static_cast<size_t>(width) * height, 0);
  return mask;
}

size_t ObstacleMask::BlockedCount() const {
  size_t count = 0;
  for (uint8_t b : blocked) count += b != 0;
  return count;
}

const std::vector<std::string>& ObstacleSetNames() {
  static const std::vector<std::string> names = {"none", "edge_block", "blocks", "corridor"};
  return names;
}

StatusOr<ObstacleMask> NamedObstacles(const std::string& name, int width, int height) {
  if (width < 10 || height < 10) {
    return Status::InvalidArgument("named obstacle sets need a grid of at least 10 × 10 cells");
  }
  ObstacleMask mask = ObstacleMask::None(width, height);
  if (name == "none") return mask;
  if (name == "edge_block") {
    BlockRect(&mask, 20, 60, 0, 45);
  } else if (name == "blocks") {
    BlockRect(&mask, 12, 24, 14, 26);
    BlockRect(&mask, 62, 74, 10, 22);
    BlockRect(&mask, 20, 32, 64, 76);
    BlockRect(&mask, 70, 82, 58, 70);
    BlockRect(&mask, 40, 52, 80, 92);
    BlockRect(&mask, 84, 96, 34, 46);
  } else if (name == "corridor") {
    BlockRect(&mask, 0, 75, 38, 43);
    BlockRect(&mask, 25, 100, 57, 62);
  } else {
    return Status::InvalidArgument("unknown obstacle set '" + name +
                                   "' (none, edge_block, blocks, corridor, file:PATH)");
  }
  mask.blocked[static_cast<size_t>(height / 2) * width + width / 2] = 0;
  return mask;
}

StatusOr<ObstacleMask> LoadObstacleMask(const std::string& path, int width, int height) {
  std::ifstream in(path);
  if (!in) return Status::NotFound("cannot open obstacle mask " + path);
  ObstacleMask mask = ObstacleMask::None(width, height);
  std::string line;
  int line_number = 0;
  std::vector<std::string> lines;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (static_cast<int>(line.size()) != width) {
      return Status::InvalidArgument(path + " line " + std::to_string(line_number) + " has " +
                                     std::to_string(line.size()) + " cells, the grid " +
                                     std::to_string(width));
    }
    lines.push_back(line);
  }
  if (static_cast<int>(lines.size()) != height) {
    return Status::InvalidArgument(path + " has " + std::to_string(lines.size()) +
                                   " rows, the grid " + std::to_string(height));
  }
  for (int k = 0; k < height; ++k) {
    const int row = height - 1 - k;  // the first line is the northern row
    for (int c = 0; c < width; ++c) {
      const char ch = lines[k][c];
      if (ch == '#' || ch == '1') {
        mask.blocked[static_cast<size_t>(row) * width + c] = 1;
      } else if (ch != '.' && ch != '0') {
        return Status::InvalidArgument(path + ": unexpected character '" + std::string(1, ch) +
                                       "' (use # or 1 for blocked, . or 0 for free)");
      }
    }
  }
  return mask;
}

StatusOr<ObstacleMask> ObstaclesFromSpec(const std::string& spec, int width, int height) {
  if (spec.rfind("file:", 0) == 0) return LoadObstacleMask(spec.substr(5), width, height);
  return NamedObstacles(spec, width, height);
}

}  // namespace bionic::fields
