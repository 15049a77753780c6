// The team's partition (partition.h): Euclidean and walking Voronoi regions, the open-field
// shortcut against the search, and cells nobody can reach.
#include "search/partition.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "fields/obstacles.h"
#include "search/astar.h"

namespace bionic::search {
namespace {

TEST(Partition, EuclideanGivesEveryFreeCellToItsNearestSeed) {
  fields::ObstacleMask mask = fields::ObstacleMask::None(20, 10);
  mask.blocked[5] = 1;
  const std::vector<Cell> cells = {{2, 2}, {17, 7}, {10, 5}};
  std::vector<PartitionSeed> seeds;
  for (const Cell& c : cells) seeds.push_back(PartitionSeed::AtCentre(c));
  const std::vector<int> owner = PartitionCells(mask, seeds, PartitionMetric::kEuclidean);
  EXPECT_EQ(owner[5], -1);
  for (int r = 0; r < 10; ++r) {
    for (int c = 0; c < 20; ++c) {
      if (mask.Blocked(c, r)) continue;
      const int who = owner[static_cast<size_t>(r) * 20 + c];
      const auto d = [&](int k) { return std::hypot(c - cells[k].col, r - cells[k].row); };
      for (int k = 0; k < 3; ++k) EXPECT_LE(d(who), d(k) + 1e-12);
    }
  }
}

// Walking distance over free cells (8 moves, lengths 1 and √2, no corner cutting), brute force.
std::vector<double> WalkingDistances(const fields::ObstacleMask& mask, Cell from) {
  std::vector<double> d(mask.blocked.size(), 1e18);
  d[static_cast<size_t>(from.row) * mask.width + from.col] = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t g = 0; g < d.size(); ++g) {
      if (mask.blocked[g] || d[g] >= 1e18) continue;
      Cell n[8];
      const Cell c{static_cast<int>(g % mask.width), static_cast<int>(g / mask.width)};
      const int count = Neighbours(mask, c, n);
      for (int k = 0; k < count; ++k) {
        const size_t h = static_cast<size_t>(n[k].row) * mask.width + n[k].col;
        const double step = (n[k].col != c.col && n[k].row != c.row) ? std::sqrt(2.0) : 1.0;
        if (d[g] + step < d[h] - 1e-9) {
          d[h] = d[g] + step;
          changed = true;
        }
      }
    }
  }
  return d;
}

TEST(Partition, ACellBehindAWallBelongsToWhoeverWalksThereSoonest) {
  // A wall along x = 10 from row 0 to row 17 of a 20 × 20 field; its gap is at the top.
  fields::ObstacleMask mask = fields::ObstacleMask::None(20, 20);
  for (int r = 0; r < 18; ++r) mask.blocked[static_cast<size_t>(r) * 20 + 10] = 1;
  // A stands just left of the wall at the bottom, B far right near the top.
  const std::vector<PartitionSeed> seeds = {PartitionSeed::AtCentre({8, 1}),
                                            PartitionSeed::AtCentre({18, 15})};
  const std::vector<int> walking = PartitionCells(mask, seeds, PartitionMetric::kWalking);
  const std::vector<int> straight = PartitionCells(mask, seeds, PartitionMetric::kEuclidean);
  const size_t behind = static_cast<size_t>(1) * 20 + 12;  // two cells from A, through the wall
  EXPECT_EQ(straight[behind], 0);                          // nearest in a straight line: A
  EXPECT_EQ(walking[behind], 1);  // but B walks there sooner (A must go round the wall)
  // Every free cell goes to the seed with the shorter walk.
  const std::vector<double> da = WalkingDistances(mask, {8, 1}),
                            db = WalkingDistances(mask, {18, 15});
  for (size_t g = 0; g < mask.blocked.size(); ++g) {
    if (mask.blocked[g]) continue;
    if (da[g] < db[g] - 1e-9) {
      EXPECT_EQ(walking[g], 0) << g;
    } else if (db[g] < da[g] - 1e-9) {
      EXPECT_EQ(walking[g], 1) << g;
    }
  }
}

TEST(Partition, OnAnOpenFieldTheWalkIsTheOctileDistance) {
  // No obstacles: the partition takes a shortcut past the search; it must agree with it.
  const fields::ObstacleMask open = fields::ObstacleMask::None(30, 20);
  const std::vector<Cell> cells = {{3, 4}, {25, 17}, {14, 9}, {15, 9}, {28, 1}};
  std::vector<PartitionSeed> seeds;
  for (const Cell& c : cells) seeds.push_back(PartitionSeed::AtCentre(c));
  const std::vector<int> owner = PartitionCells(open, seeds, PartitionMetric::kWalking);
  std::vector<std::vector<double>> d;
  for (const Cell& c : cells) d.push_back(WalkingDistances(open, c));
  for (size_t g = 0; g < open.blocked.size(); ++g) {
    size_t best = 0;
    bool tie = false;
    for (size_t k = 1; k < cells.size(); ++k) {
      if (d[k][g] < d[best][g] - 1e-9) {
        best = k;
        tie = false;
      } else if (std::fabs(d[k][g] - d[best][g]) <= 1e-9) {
        tie = true;
      }
    }
    if (!tie) {
      EXPECT_EQ(owner[g], static_cast<int>(best)) << g;
    }
  }
}

TEST(Partition, OnAnOpenFieldTheShortcutGivesTheSearchsOwnersTiesIncluded) {
  // The open-field shortcut against the search itself: one blocked corner makes the partition
  // search, and a corner cell is on no other cell's shortest walk, so every other cell must get
  // the same owner. The seeds make exact ties (mirror images, two agents on one cell) and stand
  // off their cell centres, so the start offsets and "ties to the lower group" both count.
  const fields::ObstacleMask open = fields::ObstacleMask::None(41, 31);
  fields::ObstacleMask corner = open;
  corner.blocked[0] = 1;
  std::vector<PartitionSeed> seeds;
  for (const Cell& c : std::vector<Cell>{{10, 15}, {30, 15}, {20, 5}, {20, 25}, {33, 28}}) {
    seeds.push_back(
        PartitionSeed::AtCentre(c, std::string(1, static_cast<char>('a' + seeds.size()))));
  }
  PartitionSeed off = PartitionSeed::AtCentre({5, 3}, "off");
  off.x += 0.31;
  off.y -= 0.17;
  seeds.push_back(off);
  seeds.push_back(PartitionSeed::AtCentre({33, 28}, "shared"));
  const std::vector<int> shortcut = PartitionCells(open, seeds, PartitionMetric::kWalking);
  const std::vector<int> searched = PartitionCells(corner, seeds, PartitionMetric::kWalking);
  for (size_t g = 1; g < open.blocked.size(); ++g) {
    EXPECT_EQ(shortcut[g], searched[g]) << "cell " << g;
  }
  // (20, 15) is ten side steps from each of the first four: a four-way tie, which goes to the
  // lowest group, the lowest cell index: (20, 5), the third seed.
  EXPECT_EQ(shortcut[static_cast<size_t>(15) * 41 + 20], 2);
}

TEST(Partition, CellsNoAgentCanReachBelongToNobody) {
  fields::ObstacleMask mask = fields::ObstacleMask::None(10, 10);
  for (int c = 0; c < 10; ++c) mask.blocked[static_cast<size_t>(5) * 10 + c] = 1;  // cut in two
  const std::vector<int> owner =
      PartitionCells(mask, {PartitionSeed::AtCentre({2, 2})}, PartitionMetric::kWalking);
  EXPECT_EQ(owner[static_cast<size_t>(8) * 10 + 3], -1);
  EXPECT_EQ(owner[static_cast<size_t>(1) * 10 + 3], 0);
}

}  // namespace
}  // namespace bionic::search
