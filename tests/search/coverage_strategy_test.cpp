// The coverage strategy (search/strategies/coverage.cpp): a k-means coverage design
// (coverage_design.h) walked as short tours, one per agent's region, sized by the budget, the
// budget left after the tour spent on the largest gaps, and blind to the map.
#include "search/strategies/coverage_design.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "fields/obstacles.h"
#include "search/partition.h"
#include "search/planner.h"

namespace bionic::search {
namespace {

using Cells = std::vector<Cell>;

// The farthest any free cell lies (Chebyshev cells) from the nearest of `cells`.
int FarthestGap(const fields::ObstacleMask& obstacles, const Cells& cells) {
  int farthest = 0;
  for (int row = 0; row < obstacles.height; ++row) {
    for (int col = 0; col < obstacles.width; ++col) {
      if (!obstacles.Free(col, row)) continue;
      int nearest = 1 << 20;
      for (const Cell& c : cells) nearest = std::min(nearest, ChebyshevSteps(c, Cell{col, row}));
      farthest = std::max(farthest, nearest);
    }
  }
  return farthest;
}

bool Contains(const Cells& cells, Cell c) {
  return std::find(cells.begin(), cells.end(), c) != cells.end();
}

TEST(CoverageDesign, SpreadsTheAskedNumberOfPointsOverTheFreeCells) {
  const fields::ObstacleMask open = fields::ObstacleMask::None(40, 40);
  const Cells design = CoverageDesign(open, 16, {});
  ASSERT_EQ(design.size(), 16u);
  std::set<std::pair<int, int>> distinct;
  for (const Cell& c : design) distinct.insert({c.col, c.row});
  EXPECT_EQ(distinct.size(), 16u);
  // Sixteen compact strata of a 40 × 40 square are about 10 × 10: no cell is more than a
  // stratum's half-diagonal from its point.
  EXPECT_LE(FarthestGap(open, design), 7);
  // Deterministic for a seed, another design for another seed.
  EXPECT_EQ(CoverageDesign(open, 16, {}), design);
  EXPECT_NE(CoverageDesign(open, 16, {.iterations = 30, .seed = 9}), design);
}

TEST(CoverageDesign, PointsAreFreeCellsOnBothSidesOfAWall) {
  fields::ObstacleMask mask = fields::ObstacleMask::None(30, 30);
  for (int row = 0; row < 24; ++row) mask.blocked[static_cast<size_t>(row) * 30 + 15] = 1;
  for (int col = 5; col < 10; ++col)
    for (int row = 20; row < 25; ++row) mask.blocked[static_cast<size_t>(row) * 30 + col] = 1;
  const Cells design = CoverageDesign(mask, 12, {});
  ASSERT_EQ(design.size(), 12u);
  for (const Cell& c : design) EXPECT_TRUE(mask.Free(c.col, c.row));
  EXPECT_TRUE(std::any_of(design.begin(), design.end(), [](Cell c) { return c.col > 15; }));
  EXPECT_TRUE(std::any_of(design.begin(), design.end(), [](Cell c) { return c.col < 15; }));
  EXPECT_LE(FarthestGap(mask, design), 8);
}

TEST(CoverageDesign, ATourVisitsEveryPointAndTwoOptUntanglesIt) {
  // Points on a line, given out of order: the tour from one end walks them in order.
  const Cells points = {{9, 0}, {1, 0}, {5, 0}, {3, 0}, {7, 0}};
  const Cells tour = ShortTour({0, 0}, points);
  EXPECT_EQ(tour, (Cells{{1, 0}, {3, 0}, {5, 0}, {7, 0}, {9, 0}}));
  EXPECT_EQ(TourSteps({0, 0}, tour), 9);
  // A crossing nearest-neighbour tour is shortened.
  const Cells square = {{0, 10}, {10, 0}, {10, 10}, {1, 1}, {0, 5}, {10, 5}};
  const Cells short_tour = ShortTour({0, 0}, square);
  ASSERT_EQ(short_tour.size(), square.size());
  for (const Cell& c : square) EXPECT_TRUE(Contains(short_tour, c));
  EXPECT_LE(TourSteps({0, 0}, short_tour), 31);
}

struct Walked {
  std::vector<Cells> path;  // per agent, every cell stood on (start first)
};

Walked Walk(const PlannerOptions& options, const Cells& starts, int steps, const MapView& map) {
  auto planner = Planner::Create(options);
  EXPECT_TRUE(planner.ok()) << planner.status().ToString();
  Walked walked;
  if (!planner.ok()) return walked;
  Team team = TeamAt(starts);
  std::vector<AgentMemory> memory(starts.size());
  walked.path.resize(starts.size());
  for (size_t a = 0; a < starts.size(); ++a) walked.path[a].push_back(starts[a]);
  for (int step = 0; step < steps; ++step) {
    for (size_t a = 0; a < starts.size(); ++a) {
      auto plan = (*planner)->Plan(a, team, map, &memory[a]);
      EXPECT_TRUE(plan.ok()) << plan.status().ToString();
      if (!plan.ok()) return walked;
      team[a].Follow(*plan);
      walked.path[a].push_back(plan->next);
    }
  }
  return walked;
}

PlannerOptions Coverage(int w, int h, int budget,
                        nlohmann::json options = nlohmann::json::object()) {
  PlannerOptions o;
  o.obstacles = fields::ObstacleMask::None(w, h);
  o.strategy = "coverage";
  o.steps_per_agent = budget;
  o.strategy_options = std::move(options);
  return o;
}

const std::vector<double> kFlat(40 * 40, 0.5), kZero(40 * 40, 0.0);

// One person, 16 points, 160 steps on 40 × 40 cells: every point is reached within the budget,
// and the walk itself leaves no large gap.
TEST(CoverageStrategy, OnePersonReachesEveryPointOfTheDesignWithinTheBudget) {
  const PlannerOptions options = Coverage(40, 40, 160, {{"points", 16}});
  const Walked walked = Walk(options, {{0, 0}}, 160, {&kFlat, &kZero});
  const Cells design = CoverageDesign(options.obstacles, 16, {});
  for (const Cell& p : design) {
    EXPECT_TRUE(Contains(walked.path[0], p)) << "point (" << p.col << ", " << p.row << ")";
  }
  std::set<std::pair<int, int>> distinct;
  for (const Cell& c : walked.path[0]) distinct.insert({c.col, c.row});
  EXPECT_GE(distinct.size(), 150u);  // a tour does not walk back over itself
}

// Without `points`, the budget sizes the design: 160 steps on 1600 cells give 160² / 1600 = 16
// points, so the person ends about as far from any cell as a 16-point design would.
TEST(CoverageStrategy, TheBudgetSizesTheDesign) {
  const PlannerOptions options = Coverage(40, 40, 160);
  const Walked walked = Walk(options, {{0, 0}}, 160, {&kFlat, &kZero});
  EXPECT_LE(FarthestGap(options.obstacles, walked.path[0]), 7);
  // A short budget gives a coarser design, 60² / 1600 = 2 points, that the tour still finishes.
  const Walked short_walk = Walk(Coverage(40, 40, 60), {{0, 0}}, 60, {&kFlat, &kZero});
  for (const Cell& p : CoverageDesign(options.obstacles, 2, {})) {
    EXPECT_TRUE(Contains(short_walk.path[0], p)) << "point (" << p.col << ", " << p.row << ")";
  }
}

TEST(CoverageStrategy, IgnoresTheMap) {
  std::vector<double> peak(40 * 40, 0.0);
  peak[static_cast<size_t>(30) * 40 + 30] = 5.0;
  const PlannerOptions options = Coverage(40, 40, 100);
  const Walked a = Walk(options, {{3, 3}, {36, 36}}, 50, {&kFlat, &kZero});
  const Walked b = Walk(options, {{3, 3}, {36, 36}}, 50, {&peak, &peak});
  EXPECT_EQ(a.path, b.path);
}

// Two people from opposite corners: each design point is reached by the person in whose half
// (the partition of their starts) it lies.
TEST(CoverageStrategy, EachPersonToursThePointsOfItsOwnRegion) {
  const PlannerOptions options = Coverage(40, 40, 120, {{"points", 16}});
  const Cells starts = {{2, 2}, {37, 37}};
  const Walked walked = Walk(options, starts, 120, {&kFlat, &kZero});
  const std::vector<int> owner = PartitionCells(
      options.obstacles,
      {PartitionSeed::AtCentre(starts[0], "0"), PartitionSeed::AtCentre(starts[1], "1")},
      options.team.partition_metric);
  for (const Cell& p : CoverageDesign(options.obstacles, 16, {})) {
    const int a = owner[static_cast<size_t>(p.row) * 40 + p.col];
    EXPECT_TRUE(Contains(walked.path[a], p))
        << "agent " << a << ", (" << p.col << ", " << p.row << ")";
  }
}

// Budget left after a short tour goes to the largest gaps, not back over the path.
TEST(CoverageStrategy, BudgetLeftAfterTheTourFillsTheGaps) {
  const std::vector<double> flat(900, 0.5), zero(900, 0.0);
  const PlannerOptions options = Coverage(30, 30, 200, {{"points", 4}});
  const Walked walked = Walk(options, {{15, 15}}, 200, {&flat, &zero});
  std::set<std::pair<int, int>> distinct;
  for (const Cell& c : walked.path[0]) distinct.insert({c.col, c.row});
  // Walking the 4-point tour again would measure a fifth as many new cells.
  EXPECT_GE(distinct.size(), 160u);
  EXPECT_LE(FarthestGap(options.obstacles, walked.path[0]), 6);
}

// More people than a quarter of the free cells: the design is capped at that quarter, and
// everyone still gets a step to a free cell.
TEST(CoverageStrategy, ATeamLargerThanItsFieldStillPlans) {
  const std::vector<double> flat(16, 0.5), zero(16, 0.0);
  const Walked walked = Walk(Coverage(4, 4, 10), {{0, 0}, {1, 0}, {2, 0}, {3, 0}, {0, 3}, {3, 3}},
                             10, {&flat, &zero});
  ASSERT_EQ(walked.path.size(), 6u);
  for (const Cells& path : walked.path) {
    ASSERT_EQ(path.size(), 11u);
    for (size_t k = 1; k < path.size(); ++k) EXPECT_LE(ChebyshevSteps(path[k - 1], path[k]), 1);
  }
}

TEST(CoverageStrategy, BadOptionsAreRefusedByName) {
  for (const nlohmann::json& bad :
       {nlohmann::json{{"pionts", 5}}, nlohmann::json{{"points", -1}},
        nlohmann::json{{"points", "many"}}, nlohmann::json{{"spacing_cells", 0}},
        nlohmann::json{{"iterations", 0}}}) {
    StatusOr<std::unique_ptr<Planner>> planner = Planner::Create(Coverage(40, 40, 0, bad));
    ASSERT_FALSE(planner.ok()) << bad.dump();
    EXPECT_NE(planner.status().message().find("coverage"), std::string::npos);
  }
}

TEST(CoverageStrategy, IsDeterministic) {
  const PlannerOptions options = Coverage(40, 40, 80);
  const Walked a = Walk(options, {{5, 30}, {30, 5}, {20, 20}}, 80, {&kFlat, &kZero});
  const Walked b = Walk(options, {{5, 30}, {30, 5}, {20, 20}}, 80, {&kFlat, &kZero});
  EXPECT_EQ(a.path, b.path);
}

}  // namespace
}  // namespace bionic::search
