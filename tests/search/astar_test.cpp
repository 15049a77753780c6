// A* against brute-force shortest paths, with and without obstacles.
#include "search/astar.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/random.h"

namespace bionic::search {
namespace {

// Bellman–Ford over the same moves: the reference shortest-path costs from `start`.
std::vector<double> BruteForce(const fields::ObstacleMask& mask, const std::vector<double>& cost,
                               Cell start) {
  const int w = mask.width;
  std::vector<double> dist(mask.blocked.size(), std::numeric_limits<double>::infinity());
  dist[static_cast<size_t>(start.row) * w + start.col] = 0.0;
  Cell next[8];
  for (size_t round = 0; round < mask.blocked.size(); ++round) {
    bool changed = false;
    for (int r = 0; r < mask.height; ++r) {
      for (int c = 0; c < w; ++c) {
        const size_t u = static_cast<size_t>(r) * w + c;
        if (mask.blocked[u] || !std::isfinite(dist[u])) continue;
        const int n = Neighbours(mask, {c, r}, next);
        for (int k = 0; k < n; ++k) {
          const size_t v = static_cast<size_t>(next[k].row) * w + next[k].col;
          if (dist[u] + cost[v] < dist[v] - 1e-12) {
            dist[v] = dist[u] + cost[v];
            changed = true;
          }
        }
      }
    }
    if (!changed) break;
  }
  return dist;
}

fields::ObstacleMask RandomMask(int w, int h, double density, Random* random) {
  fields::ObstacleMask mask = fields::ObstacleMask::None(w, h);
  for (uint8_t& b : mask.blocked) b = random->Uniform() < density;
  return mask;
}

void CheckPath(const fields::ObstacleMask& mask, const std::vector<double>& cost,
               const PathResult& path, Cell start, Cell goal) {
  ASSERT_FALSE(path.path.empty());
  EXPECT_EQ(path.path.front(), start);
  EXPECT_EQ(path.path.back(), goal);
  double sum = 0.0;
  for (size_t i = 1; i < path.path.size(); ++i) {
    const Cell a = path.path[i - 1], b = path.path[i];
    ASSERT_TRUE(mask.Free(b.col, b.row));
    ASSERT_EQ(ChebyshevSteps(a, b), 1);
    if (a.col != b.col && a.row != b.row) {
      // No corner cutting.
      ASSERT_TRUE(mask.Free(b.col, a.row) && mask.Free(a.col, b.row));
    }
    sum += cost[static_cast<size_t>(b.row) * mask.width + b.col];
  }
  EXPECT_NEAR(sum, path.cost, 1e-9);
}

TEST(AStar, MatchesBruteForceOnRandomGrids) {
  Random random(5);
  for (int trial = 0; trial < 40; ++trial) {
    const int w = 6 + static_cast<int>(random.Below(10)),
              h = 5 + static_cast<int>(random.Below(10));
    const double density = trial % 2 ? 0.25 : 0.0;
    fields::ObstacleMask mask = RandomMask(w, h, density, &random);
    std::vector<double> cost(mask.blocked.size());
    for (double& c : cost) c = 1.01 + 40.0 * random.Uniform();  // like 1/score + step cost
    Cell start{static_cast<int>(random.Below(w)), static_cast<int>(random.Below(h))};
    mask.blocked[static_cast<size_t>(start.row) * w + start.col] = 0;
    const std::vector<double> reference = BruteForce(mask, cost, start);
    for (int g = 0; g < 6; ++g) {
      const Cell goal{static_cast<int>(random.Below(w)), static_cast<int>(random.Below(h))};
      const PathResult path = ShortestPath(mask, cost, 1.01, start, goal);
      const double want = reference[static_cast<size_t>(goal.row) * w + goal.col];
      if (!mask.Free(goal.col, goal.row) || !std::isfinite(want)) {
        EXPECT_FALSE(path.found);
        continue;
      }
      ASSERT_TRUE(path.found) << "trial " << trial;
      EXPECT_NEAR(path.cost, want, 1e-9) << "trial " << trial;
      CheckPath(mask, cost, path, start, goal);
    }
  }
}

TEST(AStar, PrefersCheapCellsOverShortRoutes) {
  // A detour through cheap cells beats the straight line through expensive ones.
  fields::ObstacleMask mask = fields::ObstacleMask::None(7, 3);
  std::vector<double> cost(21, 1.01);
  for (int c = 1; c < 6; ++c) cost[static_cast<size_t>(1) * 7 + c] = 100.0;  // middle row
  const PathResult path = ShortestPath(mask, cost, 1.01, {0, 1}, {6, 1});
  ASSERT_TRUE(path.found);
  for (size_t i = 1; i + 1 < path.path.size(); ++i) EXPECT_NE(path.path[i].row, 1);
}

TEST(AStar, UnreachableGoalAndBlockedEndpoints) {
  fields::ObstacleMask mask = fields::ObstacleMask::None(5, 5);
  for (int r = 0; r < 5; ++r) mask.blocked[static_cast<size_t>(r) * 5 + 2] = 1;  // a wall
  const std::vector<double> cost(25, 1.0);
  EXPECT_FALSE(ShortestPath(mask, cost, 1.0, {0, 0}, {4, 4}).found);
  EXPECT_FALSE(ShortestPath(mask, cost, 1.0, {2, 2}, {0, 0}).found);
  const PathResult same = ShortestPath(mask, cost, 1.0, {1, 1}, {1, 1});
  ASSERT_TRUE(same.found);
  EXPECT_EQ(same.path.size(), 1u);
}

TEST(StraightPath, StepsOnTheDigitalLineAndNeverTurnsBack) {
  const fields::ObstacleMask open = fields::ObstacleMask::None(20, 20);
  const PathResult line = StraightPath(open, {2, 3}, {17, 9});
  ASSERT_TRUE(line.found);
  ASSERT_EQ(line.path.size(), 16u);  // Chebyshev distance 15, the start first
  EXPECT_EQ(line.path.front(), (Cell{2, 3}));
  EXPECT_EQ(line.path.back(), (Cell{17, 9}));
  for (size_t i = 1; i < line.path.size(); ++i) {
    EXPECT_EQ(ChebyshevSteps(line.path[i - 1], line.path[i]), 1);
    EXPECT_GT(line.path[i].col, line.path[i - 1].col);  // monotone: it never walks back
    EXPECT_GE(line.path[i].row, line.path[i - 1].row);
    // Each cell is the one nearest the straight segment at its column.
    const double exact = 3.0 + 6.0 * (line.path[i].col - 2) / 15.0;
    EXPECT_LE(std::abs(line.path[i].row - exact), 0.5 + 1e-9);
  }
  EXPECT_EQ(line.cost, 15.0);
  EXPECT_TRUE(StraightPath(open, {4, 4}, {4, 4}).found);
}

TEST(StraightPath, IsNotFoundThroughAWallOrAcrossItsCorner) {
  fields::ObstacleMask mask = fields::ObstacleMask::None(10, 10);
  mask.blocked[static_cast<size_t>(5) * 10 + 5] = 1;
  EXPECT_FALSE(StraightPath(mask, {0, 5}, {9, 5}).found);  // through the wall
  EXPECT_FALSE(StraightPath(mask, {4, 4}, {6, 6}).found);  // the diagonal passes (5, 5)
  mask.blocked[static_cast<size_t>(5) * 10 + 5] = 0;
  mask.blocked[static_cast<size_t>(5) * 10 + 4] = 1;
  EXPECT_FALSE(StraightPath(mask, {4, 6}, {5, 5}).found);  // (4, 5) beside the diagonal
  EXPECT_TRUE(StraightPath(mask, {6, 6}, {7, 7}).found);
}

}  // namespace
}  // namespace bionic::search
