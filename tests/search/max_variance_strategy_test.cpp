// The max-variance strategy (search/strategies/max_variance.cpp): the goal is the most
// uncertain cell of the agent's own region.
#include <gtest/gtest.h>

#include <vector>

#include "fields/obstacles.h"
#include "search/planner.h"

namespace bionic::search {
namespace {

PlannerOptions MaxVariance(int w, int h) {
  PlannerOptions options;
  options.obstacles = fields::ObstacleMask::None(w, h);
  options.strategy = "max-variance";
  return options;
}

struct Peak {
  int col, row;
  double variance;
};

// A map of w × h cells, estimate 0.5 and variance 0.1 everywhere but at its peaks.
struct FlatMap {
  FlatMap(int w, int h, const std::vector<Peak>& peaks)
      : width(w), estimate(static_cast<size_t>(w * h), 0.5), variance(estimate.size(), 0.1) {
    for (const Peak& p : peaks) VarianceAt(p.col, p.row) = p.variance;
  }
  double& VarianceAt(int col, int row) { return variance[static_cast<size_t>(row * width + col)]; }
  MapView View() const { return {&estimate, &variance}; }

  int width;
  std::vector<double> estimate, variance;
};

TEST(MaxVarianceStrategy, HeadsForTheMostUncertainCell) {
  auto planner = Planner::Create(MaxVariance(30, 30));
  ASSERT_TRUE(planner.ok());
  FlatMap map(30, 30, {{20, 7, 0.9}, {3, 25, 0.8}});
  AgentMemory memory;
  std::vector<Cell> at = {{10, 10}};
  for (int step = 0; step < 10; ++step) {
    auto plan = (*planner)->Plan(0, at, map.View(), &memory);
    ASSERT_TRUE(plan.ok());
    EXPECT_EQ(plan->goal, (Cell{20, 7}));
    EXPECT_EQ(ChebyshevSteps(plan->next, Cell{20, 7}), ChebyshevSteps(at[0], Cell{20, 7}) - 1);
    at[0] = plan->next;
  }
  EXPECT_EQ(at[0], (Cell{20, 7}));
  // Measured there, the variance drops and the next peak is the goal.
  map.VarianceAt(20, 7) = 0.0;
  auto plan = (*planner)->Plan(0, at, map.View(), &memory);
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->goal, (Cell{3, 25}));
}

// Two people: the larger peak lies in the first one's half, but the second takes the peak of
// its own half rather than joining the first.
TEST(MaxVarianceStrategy, EachPersonTakesThePeakOfItsOwnRegion) {
  auto planner = Planner::Create(MaxVariance(40, 20));
  ASSERT_TRUE(planner.ok());
  FlatMap map(40, 20, {{5, 10, 0.9}, {8, 4, 0.85}, {33, 15, 0.3}});
  Team team = TeamAt({{2, 2}, {37, 17}});
  AgentMemory first, second;
  auto a = (*planner)->Plan(0, team, map.View(), &first);
  ASSERT_TRUE(a.ok());
  team[0].Follow(*a);
  auto b = (*planner)->Plan(1, team, map.View(), &second);
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(a->goal, (Cell{5, 10}));
  EXPECT_EQ(b->goal, (Cell{33, 15}));
}

TEST(MaxVarianceStrategy, RefusesAMapOfAnotherGrid) {
  auto planner = Planner::Create(MaxVariance(30, 30));
  ASSERT_TRUE(planner.ok());
  std::vector<double> small(100, 0.1);
  AgentMemory memory;
  EXPECT_FALSE((*planner)->Plan(0, std::vector<Cell>{{1, 1}}, {&small, &small}, &memory).ok());
}

}  // namespace
}  // namespace bionic::search
