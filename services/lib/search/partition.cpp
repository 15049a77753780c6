#include "search/partition.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <tuple>

namespace bionic::search {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Floating-point sums that differ by less than this are equal.
constexpr double kTie = 1e-9;

// Agents that stand on one cell; `x`, `y` is their mean position (cell units).
struct Group {
  Cell cell;
  std::vector<size_t> members;
  double x = 0.0, y = 0.0;
};

std::vector<Group> GroupByCell(const fields::ObstacleMask& obstacles,
                               const std::vector<PartitionSeed>& seeds) {
  std::vector<size_t> order(seeds.size());
  std::iota(order.begin(), order.end(), 0);
  auto index = [&](size_t s) {
    return static_cast<long>(seeds[s].cell.row) * obstacles.width + seeds[s].cell.col;
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return index(a) < index(b); });
  std::vector<Group> groups;
  for (size_t s : order) {
    if (groups.empty() || groups.back().cell != seeds[s].cell) {
      groups.emplace_back();
      groups.back().cell = seeds[s].cell;
    }
    groups.back().members.push_back(s);
  }
  for (Group& g : groups) {
    for (size_t s : g.members) {
      g.x += seeds[s].x;
      g.y += seeds[s].y;
    }
    g.x /= static_cast<double>(g.members.size());
    g.y /= static_cast<double>(g.members.size());
  }
  return groups;
}

// Walking distances in integer units: a side step is 985, a diagonal 1393 (1393/985 = √2 to
// 4e-7), exact enough that no two different walks shorter than 1000 cells compare the wrong way,
// and integers let the search use a bucket queue: each cell costs O(1), not O(log cells).
constexpr int64_t kSide = 985, kDiagonal = 1393;

// Multi-source Dijkstra from every group's cell (Dial's buckets): each free cell goes to the
// group it is the shortest walk from (ties to the lower group). A group starts at the distance
// from its mean position to its cell's centre, so a real position shifts the boundaries a little.
// The start distance of a group: from its mean position to its cell's centre, at most half a
// side step (so the offsets stay inside the bucket ring with every later offer).
int64_t StartOffset(const Group& g) {
  return std::llround(
      std::min(0.5, std::hypot(g.x - (g.cell.col + 0.5), g.y - (g.cell.row + 0.5))) * kSide);
}

// On a field without obstacles the shortest walk between two cells is the octile distance, so
// the partition needs no search: each cell takes the group with the least start offset plus
// octile distance (ties to the lower group, as in the search). This is the study's usual case,
// planned for every agent at every step, so the loop is kept free of branches for the compiler
// to vectorise, in `Int`: 32-bit lanes whenever every distance fits, twice as many per vector.
// The arithmetic is exact in either type, so the owners are the same.
template <typename Int>
std::vector<int> OpenFieldOwnersIn(const fields::ObstacleMask& obstacles,
                                   const std::vector<Group>& groups) {
  const int w = obstacles.width, h = obstacles.height;
  std::vector<Int> owner(obstacles.blocked.size(), -1);
  std::vector<Int> best(obstacles.blocked.size(), std::numeric_limits<Int>::max());
  for (size_t g = 0; g < groups.size(); ++g) {
    const Int offset = static_cast<Int>(StartOffset(groups[g]));
    const Int group = static_cast<Int>(g);
    const Cell seed = groups[g].cell;
    for (int r = 0; r < h; ++r) {
      const Int dr = static_cast<Int>(std::abs(r - seed.row));
      Int* __restrict best_row = &best[static_cast<size_t>(r) * w];
      Int* __restrict owner_row = &owner[static_cast<size_t>(r) * w];
      for (int c = 0; c < w; ++c) {
        const Int dc = static_cast<Int>(std::abs(c - seed.col));
        const Int d = offset + std::max(dr, dc) * static_cast<Int>(kSide) +
                      std::min(dr, dc) * static_cast<Int>(kDiagonal - kSide);
        const bool nearer = d < best_row[c];
        best_row[c] = nearer ? d : best_row[c];
        owner_row[c] = nearer ? group : owner_row[c];
      }
    }
  }
  return std::vector<int>(owner.begin(), owner.end());
}

std::vector<int> OpenFieldOwners(const fields::ObstacleMask& obstacles,
                                 const std::vector<Group>& groups) {
  // The longest start offset plus walk: half a side step, then a diagonal per cell.
  const int64_t longest =
      kSide + static_cast<int64_t>(std::max(obstacles.width, obstacles.height)) * kDiagonal;
  if (longest < std::numeric_limits<int32_t>::max() &&
      groups.size() < static_cast<size_t>(std::numeric_limits<int32_t>::max())) {
    return OpenFieldOwnersIn<int32_t>(obstacles, groups);
  }
  return OpenFieldOwnersIn<int64_t>(obstacles, groups);
}

std::vector<int> WalkingOwners(const fields::ObstacleMask& obstacles,
                               const std::vector<Group>& groups) {
  if (obstacles.BlockedCount() == 0) return OpenFieldOwners(obstacles, groups);
  const size_t cells = obstacles.blocked.size();
  std::vector<int> owner(cells, -1);
  std::vector<int64_t> distance(cells, std::numeric_limits<int64_t>::max());
  // Every offer is at most one diagonal beyond the bucket being emptied, so kDiagonal + 1
  // buckets in a ring hold every open distance; a bit per bucket finds the next non-empty one.
  // The buckets are kept per thread (study runs plan in parallel) so their storage is reused.
  constexpr size_t kRing = kDiagonal + 1;
  thread_local std::vector<std::vector<uint32_t>> ring(kRing);
  thread_local std::vector<uint32_t> bucket;
  std::array<uint64_t, (kRing + 63) / 64> nonempty{};
  size_t open = 0;
  auto offer = [&](size_t cell, int64_t d, int group) {
    if (d < distance[cell] || (d == distance[cell] && group < owner[cell])) {
      distance[cell] = d;
      owner[cell] = group;
      const size_t slot = static_cast<size_t>(d) % kRing;
      ring[slot].push_back(static_cast<uint32_t>(cell));
      nonempty[slot / 64] |= uint64_t{1} << (slot % 64);
      ++open;
    }
  };
  // The next non-empty bucket at or after `slot`, going round the ring.
  auto next_slot = [&](size_t slot) {
    for (size_t step = 0; step <= nonempty.size(); ++step) {
      const size_t word = (slot / 64 + step) % nonempty.size();
      uint64_t bits = nonempty[word];
      if (step == 0) bits &= ~uint64_t{0} << (slot % 64);
      if (bits != 0) return word * 64 + static_cast<size_t>(__builtin_ctzll(bits));
    }
    return slot;  // unreachable while anything is open
  };
  int64_t d = std::numeric_limits<int64_t>::max();
  for (size_t g = 0; g < groups.size(); ++g) {
    const Cell c = groups[g].cell;
    if (obstacles.Blocked(c.col, c.row)) continue;  // a seed off the free cells owns nothing
    const size_t cell = static_cast<size_t>(c.row) * obstacles.width + c.col;
    const int64_t offset = StartOffset(groups[g]);
    offer(cell, offset, static_cast<int>(g));
    d = std::min(d, offset);
  }
  // The moves of Neighbours (astar.h), inlined: this loop is most of a plan's partition cost.
  const int w = obstacles.width, h = obstacles.height;
  const uint8_t* blocked = obstacles.blocked.data();
  while (open > 0) {
    const size_t slot = static_cast<size_t>(d) % kRing;
    const size_t found = next_slot(slot);
    d += static_cast<int64_t>((found + kRing - slot) % kRing);
    bucket.swap(ring[found]);
    nonempty[found / 64] &= ~(uint64_t{1} << (found % 64));
    for (uint32_t cell : bucket) {
      --open;
      if (distance[cell] != d) continue;  // a stale offer, beaten since
      const int group = owner[cell];
      const int col = static_cast<int>(cell % static_cast<uint32_t>(w));
      const int row = static_cast<int>(cell / static_cast<uint32_t>(w));
      const bool west = col > 0 && !blocked[cell - 1];
      const bool east = col + 1 < w && !blocked[cell + 1];
      const bool south = row > 0 && !blocked[cell - w];
      const bool north = row + 1 < h && !blocked[cell + w];
      const int64_t side = d + kSide, diagonal = d + kDiagonal;
      if (west) offer(cell - 1, side, group);
      if (east) offer(cell + 1, side, group);
      if (south) offer(cell - w, side, group);
      if (north) offer(cell + w, side, group);
      if (south && west && !blocked[cell - w - 1]) offer(cell - w - 1, diagonal, group);
      if (south && east && !blocked[cell - w + 1]) offer(cell - w + 1, diagonal, group);
      if (north && west && !blocked[cell + w - 1]) offer(cell + w - 1, diagonal, group);
      if (north && east && !blocked[cell + w + 1]) offer(cell + w + 1, diagonal, group);
    }
    bucket.clear();
  }
  return owner;
}

// The partition as the paper draws it: straight-line distance, every free cell owned.
std::vector<int> EuclideanOwners(const fields::ObstacleMask& obstacles,
                                 const std::vector<Group>& groups) {
  std::vector<int> owner(obstacles.blocked.size(), -1);
  for (int r = 0; r < obstacles.height; ++r) {
    for (int c = 0; c < obstacles.width; ++c) {
      if (obstacles.Blocked(c, r)) continue;
      double best = std::numeric_limits<double>::infinity();
      for (size_t g = 0; g < groups.size(); ++g) {
        const double dx = c + 0.5 - groups[g].x, dy = r + 0.5 - groups[g].y;
        const double d2 = dx * dx + dy * dy;
        if (d2 < best - kTie) {
          best = d2;
          owner[static_cast<size_t>(r) * obstacles.width + c] = static_cast<int>(g);
        }
      }
    }
  }
  return owner;
}

double AngleBetween(double a, double b) { return std::fabs(std::remainder(a - b, 2.0 * kPi)); }

// Splits a shared region into wedges of equally many cells (sizes differ by at most one), one
// per member, each turned towards its member's direction from the group's mean position.
// Members at the mean itself (the usual case: everyone at the cell centre) are spread evenly
// around the circle in id order.
void SplitGroup(const fields::ObstacleMask& obstacles, const Group& group,
                const std::vector<PartitionSeed>& seeds, const std::vector<size_t>& cells,
                std::vector<int>* owner) {
  const size_t k = group.members.size();
  struct Member {
    double angle;
    const std::string* id;
    size_t seed;
  };
  std::vector<Member> members;
  std::vector<size_t> undirected;
  for (size_t s : group.members) {
    const double dx = seeds[s].x - group.x, dy = seeds[s].y - group.y;
    if (std::hypot(dx, dy) > 1e-9) {
      members.push_back({std::atan2(dy, dx), &seeds[s].id, s});
    } else {
      undirected.push_back(s);
    }
  }
  std::stable_sort(undirected.begin(), undirected.end(),
                   [&](size_t a, size_t b) { return seeds[a].id < seeds[b].id; });
  for (size_t j = 0; j < undirected.size(); ++j) {
    const double angle =
        -kPi + 2.0 * kPi * (static_cast<double>(j) + 0.5) / static_cast<double>(undirected.size());
    members.push_back({angle, &seeds[undirected[j]].id, undirected[j]});
  }
  std::stable_sort(members.begin(), members.end(), [](const Member& a, const Member& b) {
    return std::tie(a.angle, *a.id, a.seed) < std::tie(b.angle, *b.id, b.seed);
  });

  struct Around {
    double angle, distance;
    size_t cell;
  };
  std::vector<Around> around;
  around.reserve(cells.size());
  for (size_t cell : cells) {
    const double dx = static_cast<double>(cell % obstacles.width) + 0.5 - group.x;
    const double dy = static_cast<double>(cell / obstacles.width) + 0.5 - group.y;
    around.push_back({std::atan2(dy, dx), std::hypot(dx, dy), cell});
  }
  std::sort(around.begin(), around.end(), [](const Around& a, const Around& b) {
    return std::tie(a.angle, a.distance, a.cell) < std::tie(b.angle, b.distance, b.cell);
  });
  const size_t n = around.size();
  if (n == 0) return;
  std::vector<size_t> first(k), size(k), middle(k);
  for (size_t j = 0, at = 0; j < k; ++j) {
    size[j] = n / k + (j < n % k ? 1 : 0);
    first[j] = at;
    middle[j] = at + (size[j] > 0 ? (size[j] - 1) / 2 : 0);
    at += size[j];
  }
  // The rotation of the wedges that best matches the members' directions.
  size_t best_shift = 0;
  double best_cost = std::numeric_limits<double>::infinity();
  for (size_t shift = 0; shift < n; ++shift) {
    double cost = 0.0;
    for (size_t j = 0; j < k && cost < best_cost; ++j) {
      if (size[j] > 0)
        cost += AngleBetween(around[(shift + middle[j]) % n].angle, members[j].angle);
    }
    if (cost < best_cost - kTie) {
      best_cost = cost;
      best_shift = shift;
    }
  }
  for (size_t j = 0; j < k; ++j) {
    for (size_t t = 0; t < size[j]; ++t) {
      (*owner)[around[(best_shift + first[j] + t) % n].cell] = static_cast<int>(members[j].seed);
    }
  }
}

}  // namespace

const char* PartitionMetricName(PartitionMetric m) {
  return m == PartitionMetric::kWalking ? "walking" : "euclidean";
}

PartitionSeed PartitionSeed::AtCentre(Cell c, std::string id) {
  PartitionSeed seed;
  seed.cell = c;
  seed.x = c.col + 0.5;
  seed.y = c.row + 0.5;
  seed.id = std::move(id);
  return seed;
}

std::vector<int> PartitionCells(const fields::ObstacleMask& obstacles,
                                const std::vector<PartitionSeed>& seeds, PartitionMetric metric) {
  const std::vector<Group> groups = GroupByCell(obstacles, seeds);
  const std::vector<int> group_of = metric == PartitionMetric::kWalking
                                        ? WalkingOwners(obstacles, groups)
                                        : EuclideanOwners(obstacles, groups);
  std::vector<int> owner(group_of.size(), -1);
  std::vector<std::vector<size_t>> shared(groups.size());
  for (size_t cell = 0; cell < group_of.size(); ++cell) {
    const int g = group_of[cell];
    if (g < 0) continue;
    if (groups[g].members.size() == 1) {
      owner[cell] = static_cast<int>(groups[g].members[0]);
    } else {
      shared[g].push_back(cell);
    }
  }
  for (size_t g = 0; g < groups.size(); ++g) {
    if (groups[g].members.size() > 1) SplitGroup(obstacles, groups[g], seeds, shared[g], &owner);
  }
  return owner;
}

}  // namespace bionic::search
