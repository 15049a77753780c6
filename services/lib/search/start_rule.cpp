#include "search/start_rule.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numeric>
#include <optional>
#include <sstream>
#include <utility>

#include "core/random.h"

namespace bionic::search {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The free cell nearest (x, y) (cell units, centres at +0.5) that `taken` does not hold.
std::optional<Cell> NearestFree(const fields::ObstacleMask& obstacles, double x, double y,
                                const std::vector<uint8_t>& taken) {
  const int w = obstacles.width, h = obstacles.height;
  double best = INFINITY;
  std::optional<Cell> cell;
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const size_t g = static_cast<size_t>(r) * w + c;
      if (obstacles.blocked[g] || taken[g]) continue;
      const double d = std::hypot(c + 0.5 - x, r + 0.5 - y);
      if (d < best) best = d, cell = Cell{c, r};
    }
  }
  return cell;
}

using Points = std::vector<std::pair<double, double>>;

Points SpreadPoints(int w, int h, int agents) {
  Points points;
  const int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(agents))));
  const int rows = (agents + cols - 1) / cols;
  for (int i = 0; i < agents; ++i) {
    points.emplace_back((i % cols + 0.5) * w / cols, (i / cols + 0.5) * h / rows);
  }
  return points;
}

Points EdgePoints(int w, int h, int agents) {
  // Walk the border (cell centres of the outermost ring) from the middle of row 0.
  Points ring, points;
  for (int c = 0; c < w; ++c) ring.emplace_back(c + 0.5, 0.5);
  for (int r = 1; r < h; ++r) ring.emplace_back(w - 0.5, r + 0.5);
  for (int c = w - 2; c >= 0; --c) ring.emplace_back(c + 0.5, h - 0.5);
  for (int r = h - 2; r >= 1; --r) ring.emplace_back(0.5, r + 0.5);
  const size_t first = static_cast<size_t>(w / 2);
  for (int i = 0; i < agents; ++i) {
    const size_t k = first + static_cast<size_t>(i) * ring.size() / static_cast<size_t>(agents);
    points.push_back(ring[k % ring.size()]);
  }
  return points;
}

// Evenly on the circle from east, counter-clockwise (rows grow northward), around the centre of
// the cell the centre rule starts from, so that the points at quarter turns fall on cell
// centres rather than on the corners between four cells.
Points RingPoints(int w, int h, int agents, double radius) {
  Points points;
  const double cx = w / 2 + 0.5, cy = h / 2 + 0.5;
  for (int i = 0; i < agents; ++i) {
    const double angle = 2.0 * kPi * i / agents;
    points.emplace_back(std::clamp(cx + radius * std::cos(angle), 0.5, w - 0.5),
                        std::clamp(cy + radius * std::sin(angle), 0.5, h - 0.5));
  }
  return points;
}

Points RandomPoints(int w, int h, int agents, uint64_t seed) {
  Points points;
  Random random(Random::Derive(seed, 0x57A27));
  for (int i = 0; i < agents; ++i) {
    points.emplace_back(random.Below(static_cast<uint64_t>(w)) + 0.5,
                        random.Below(static_cast<uint64_t>(h)) + 0.5);
  }
  return points;
}

StatusOr<Points> FilePoints(const std::string& file, int w, int h, int agents) {
  std::ifstream in(file);
  if (!in) return Status::NotFound("cannot open start file " + file);
  Points points;
  std::string line;
  while (std::getline(in, line) && static_cast<int>(points.size()) < agents) {
    std::istringstream s(line);
    double c = 0, r = 0;
    char comma = 0;
    if (!(s >> c >> comma >> r) || comma != ',') continue;  // header or blank line
    if (!(c >= 0 && c < w && r >= 0 && r < h)) {
      return Status::InvalidArgument("start file " + file + ": cell " + line +
                                     " is outside the field");
    }
    points.emplace_back(std::floor(c) + 0.5, std::floor(r) + 0.5);
  }
  if (static_cast<int>(points.size()) < agents) {
    return Status::InvalidArgument("start file " + file + " names fewer cells than agents");
  }
  return points;
}

}  // namespace

const char* StartRuleNames() { return "centre, spread, edges, random, ring[:R], file:PATH"; }

StatusOr<StartRule> StartRule::Parse(const std::string& name) {
  StartRule rule;
  if (name.rfind("file:", 0) == 0) {
    rule.kind = StartKind::kFile;
    rule.file = name.substr(5);
    if (rule.file.empty()) return Status::InvalidArgument("start file: needs a path");
    return rule;
  }
  if (name == "ring" || name.rfind("ring:", 0) == 0) {
    rule.kind = StartKind::kRing;
    if (name.size() > 5) {
      const std::string radius = name.substr(5);
      char* end = nullptr;
      rule.ring_radius_cells = std::strtod(radius.c_str(), &end);
      if (*end != '\0' || !(rule.ring_radius_cells > 0.0 && rule.ring_radius_cells <= 1e5)) {
        return Status::InvalidArgument("start ring:R needs a radius R in cells, above 0, not '" +
                                       radius + "'");
      }
    } else if (name.size() == 5) {
      return Status::InvalidArgument("start ring: needs a radius in cells (ring:15) or none");
    }
    return rule;
  }
  const std::pair<const char*, StartKind> kinds[] = {{"centre", StartKind::kCentre},
                                                     {"spread", StartKind::kSpread},
                                                     {"edges", StartKind::kEdges},
                                                     {"random", StartKind::kRandom}};
  for (const auto& [text, kind] : kinds) {
    if (name == text) {
      rule.kind = kind;
      return rule;
    }
  }
  return Status::InvalidArgument(std::string("start must be one of ") + StartRuleNames() +
                                 ", not '" + name + "'");
}

std::string StartRule::Name() const {
  switch (kind) {
    case StartKind::kCentre:
      return "centre";
    case StartKind::kSpread:
      return "spread";
    case StartKind::kEdges:
      return "edges";
    case StartKind::kRandom:
      return "random";
    case StartKind::kRing: {
      if (ring_radius_cells <= 0.0) return "ring";
      std::ostringstream s;
      s << "ring:" << ring_radius_cells;
      return s.str();
    }
    case StartKind::kFile:
      return "file:" + file;
  }
  return "centre";
}

double StartRule::RingRadius(int width, int height) const {
  if (ring_radius_cells > 0.0) return ring_radius_cells;
  return std::max(1.0, 0.15 * std::min(width, height));
}

std::vector<Cell> CentreCells(const fields::ObstacleMask& obstacles, int agents) {
  const int w = obstacles.width, h = obstacles.height;
  std::vector<size_t> order(static_cast<size_t>(w) * h);
  std::iota(order.begin(), order.end(), 0);
  const double cx = w / 2, cy = h / 2;
  auto distance = [&](size_t g) {
    return std::hypot(static_cast<double>(g % w) - cx, static_cast<double>(g / w) - cy);
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return distance(a) < distance(b); });
  std::vector<Cell> cells;
  for (size_t g : order) {
    if (static_cast<int>(cells.size()) == agents) break;
    if (!obstacles.blocked[g]) cells.push_back({static_cast<int>(g % w), static_cast<int>(g / w)});
  }
  return cells;
}

StatusOr<std::vector<Cell>> StartCells(const StartRule& rule, const fields::ObstacleMask& obstacles,
                                       int agents, uint64_t seed) {
  const int w = obstacles.width, h = obstacles.height;
  Points points;
  switch (rule.kind) {
    case StartKind::kCentre:
      return CentreCells(obstacles, agents);
    case StartKind::kSpread:
      points = SpreadPoints(w, h, agents);
      break;
    case StartKind::kEdges:
      points = EdgePoints(w, h, agents);
      break;
    case StartKind::kRandom:
      points = RandomPoints(w, h, agents, seed);
      break;
    case StartKind::kRing:
      // One agent stands where the centre rule puts it, as the paper's single agent "begins in
      // the center" (a circle of one point has no "evenly").
      if (agents == 1) return CentreCells(obstacles, 1);
      points = RingPoints(w, h, agents, rule.RingRadius(w, h));
      break;
    case StartKind::kFile: {
      StatusOr<Points> from_file = FilePoints(rule.file, w, h, agents);
      if (!from_file.ok()) return from_file.status();
      points = std::move(from_file).value();
      break;
    }
  }
  std::vector<uint8_t> taken(obstacles.blocked.size(), 0);
  std::vector<Cell> cells;
  for (const auto& [x, y] : points) {
    std::optional<Cell> c = NearestFree(obstacles, x, y, taken);
    if (!c) break;
    taken[static_cast<size_t>(c->row) * w + c->col] = 1;
    cells.push_back(*c);
  }
  return cells;
}

}  // namespace bionic::search
