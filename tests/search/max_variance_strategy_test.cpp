// The max-variance strategy (search/strategies/max_variance.cpp): the goal is the most
// uncertain cell of the agent's own region.
#include <gtest/gtest.h>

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

size_t At(int col, int row, int w) { return static_cast<size_t>(row) * w + col; }

TEST(MaxVarianceStrategy, HeadsForTheMostUncertainCell) {
  auto planner = Planner::Create(MaxVariance(30, 30));
  ASSERT_TRUE(planner.ok());
  std::vector<double> estimate(900, 0.5), variance(900, 0.1);
  variance[At(20, 7, 30)] = 0.9;
  variance[At(3, 25, 30)] = 0.8;
  AgentMemory memory;
  std::vector<Cell> at = {{10, 10}};
  for (int step = 0; step < 10; ++step) {
    auto plan = (*planner)->Plan(0, at, {&estimate, &variance}, &memory);
    ASSERT_TRUE(plan.ok());
    EXPECT_EQ(plan->goal, (Cell{20, 7}));
    EXPECT_EQ(ChebyshevSteps(plan->next, Cell{20, 7}), ChebyshevSteps(at[0], Cell{20, 7}) - 1);
    at[0] = plan->next;
  }
  EXPECT_EQ(at[0], (Cell{20, 7}));
  // Measured there, the variance drops and the next peak is the goal.
  variance[At(20, 7, 30)] = 0.0;
  auto plan = (*planner)->Plan(0, at, {&estimate, &variance}, &memory);
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->goal, (Cell{3, 25}));
}

// Two people: the larger peak lies in the first one's half, but the second takes the peak of
// its own half rather than joining the first.
TEST(MaxVarianceStrategy, EachPersonTakesThePeakOfItsOwnRegion) {
  auto planner = Planner::Create(MaxVariance(40, 20));
  ASSERT_TRUE(planner.ok());
  std::vector<double> estimate(800, 0.5), variance(800, 0.1);
  variance[At(5, 10, 40)] = 0.9;
  variance[At(8, 4, 40)] = 0.85;
  variance[At(33, 15, 40)] = 0.3;
  Team team = TeamAt({{2, 2}, {37, 17}});
  AgentMemory first, second;
  auto a = (*planner)->Plan(0, team, {&estimate, &variance}, &first);
  ASSERT_TRUE(a.ok());
  team[0].Follow(*a);
  auto b = (*planner)->Plan(1, team, {&estimate, &variance}, &second);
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
