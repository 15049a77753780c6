// The registry (search/strategy.h) and the contract every registered strategy keeps, so that a
// new strategy is checked by these tests as soon as its registration line exists.
#include "search/strategy.h"

#include <gtest/gtest.h>

#include <regex>
#include <set>

#include "fields/obstacles.h"
#include "search/planner.h"

namespace bionic::search {
namespace {

TEST(StrategyRegistry, NamesAreUniqueWireSafeAndDescribed) {
  const std::regex wire_safe("[a-z][a-z0-9-]{0,31}");
  std::set<std::string> names;
  for (const StrategyInfo* info : Strategies()) {
    const std::string name = info->name;
    EXPECT_TRUE(std::regex_match(name, wire_safe)) << name;
    EXPECT_TRUE(names.insert(name).second) << name << " is registered twice";
    EXPECT_STRNE(info->label, "") << name;
    EXPECT_STRNE(info->summary, "") << name;
    EXPECT_EQ(info->make == nullptr, info->external) << name;
    EXPECT_EQ(FindStrategy(name), info);
    EXPECT_EQ(Strategies()[static_cast<size_t>(StrategyIndex(name))], info);
  }
  EXPECT_EQ(FindStrategy(kDefaultStrategy)->name, std::string(kDefaultStrategy));
}

// Stored sessions and study folders name these, and the study's random streams derive from a
// strategy's position: the first four keep theirs.
TEST(StrategyRegistry, TheFirstStrategiesKeepTheirPlaces) {
  const char* first[] = {"sbs", "ptp", "spiral", "wander"};
  for (int i = 0; i < 4; ++i) EXPECT_EQ(StrategyIndex(first[i]), i) << first[i];
  EXPECT_EQ(StrategyIndex("zigzag"), -1);
}

TEST(StrategyRegistry, AnUnknownNameIsRefusedWithTheKnownOnes) {
  StatusOr<const StrategyInfo*> unknown = LookUpStrategy("zigzag");
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.status().code(), Status::Code::kInvalidArgument);
  for (const StrategyInfo* info : Strategies()) {
    EXPECT_NE(unknown.status().message().find(info->name), std::string::npos) << info->name;
  }
  PlannerOptions options;
  options.obstacles = fields::ObstacleMask::None(10, 10);
  options.strategy = "zigzag";
  EXPECT_FALSE(Planner::Create(options).ok());
}

// Every strategy the planner runs, on a field with a wall: each plan is one step (or none) to
// a free cell, its goal is a free cell, and it never fails on a valid team and map, even with
// goals restored off the grid or on the wall.
TEST(StrategyContract, EveryPlanIsAStepToAFreeCell) {
  const int w = 24, h = 20;
  fields::ObstacleMask obstacles = fields::ObstacleMask::None(w, h);
  for (int row = 3; row < 15; ++row) obstacles.blocked[static_cast<size_t>(row) * w + 11] = 1;
  std::vector<double> estimate(w * h), uncertainty(w * h);
  for (int g = 0; g < w * h; ++g) {
    estimate[g] = (g * 7 % 11) / 11.0;
    uncertainty[g] = (g * 13 % 17) / 17.0;
  }
  const MapView map{&estimate, &uncertainty};
  for (const StrategyInfo* info : Strategies()) {
    if (info->external) continue;
    SCOPED_TRACE(info->name);
    PlannerOptions options;
    options.obstacles = obstacles;
    options.strategy = info->name;
    options.steps_per_agent = 60;
    options.spiral_steps = 60;
    auto planner = Planner::Create(options);
    ASSERT_TRUE(planner.ok()) << planner.status().ToString();
    const int agents = info->single_agent ? 1 : 3;
    std::vector<Cell> starts = {{2, 2}, {20, 17}, {5, 16}};
    starts.resize(agents);
    Team team = TeamAt(starts);
    std::vector<AgentMemory> memory(agents);
    for (int a = 0; a < agents; ++a) memory[a].seed = 7 + a;
    // Goals restored from a malformed sample: off the grid, and on the wall.
    memory[0].goal = Cell{-5, 99};
    if (agents > 1) memory[1].goal = Cell{11, 5};
    for (int step = 0; step < 60; ++step) {
      for (int a = 0; a < agents; ++a) {
        const Cell here = team[a].seed.cell;
        auto plan = (*planner)->Plan(static_cast<size_t>(a), team, map, &memory[a]);
        ASSERT_TRUE(plan.ok()) << plan.status().ToString();
        EXPECT_LE(ChebyshevSteps(here, plan->next), 1);
        ASSERT_TRUE(obstacles.Free(plan->next.col, plan->next.row));
        EXPECT_TRUE(obstacles.Free(plan->goal.col, plan->goal.row));
        team[a].Follow(*plan);
      }
    }
  }
}

}  // namespace
}  // namespace bionic::search
