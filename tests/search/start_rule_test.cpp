// The start rules (search/start_rule.h) and the current-goal weight rules
// (search/goal_weight.h) the study and the live planner share.
#include "search/start_rule.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "search/goal_weight.h"

namespace bionic::search {
namespace {

namespace fs = std::filesystem;

StartRule Rule(const std::string& name) {
  StatusOr<StartRule> rule = StartRule::Parse(name);
  EXPECT_TRUE(rule.ok()) << name << ": " << rule.status().ToString();
  return rule.ok() ? *rule : StartRule{};
}

TEST(StartRule, EveryRuleGivesDistinctFreeCells) {
  const fields::ObstacleMask open = fields::ObstacleMask::None(40, 30);
  for (const char* name : {"centre", "spread", "edges", "random", "ring", "ring:6"}) {
    auto cells = StartCells(Rule(name), open, 8, 5);
    ASSERT_TRUE(cells.ok()) << name;
    ASSERT_EQ(cells->size(), 8u) << name;
    for (size_t i = 0; i < cells->size(); ++i) {
      for (size_t j = 0; j < i; ++j) EXPECT_NE((*cells)[i], (*cells)[j]) << name;
    }
  }
  auto edges = StartCells(Rule("edges"), open, 4, 1);
  for (const Cell& c : *edges) {
    EXPECT_TRUE(c.col == 0 || c.row == 0 || c.col == 39 || c.row == 29) << c.col << "," << c.row;
  }
  EXPECT_EQ(edges->front(), (Cell{20, 0}));
  // Spread: one agent per tile of a 2 × 2 lattice.
  auto spread = StartCells(Rule("spread"), open, 4, 1);
  EXPECT_EQ((*spread)[0], (Cell{9, 7}));
  EXPECT_EQ((*spread)[3], (Cell{29, 22}));
  // Random: seeded.
  EXPECT_EQ(*StartCells(Rule("random"), open, 4, 9), *StartCells(Rule("random"), open, 4, 9));
  EXPECT_NE(*StartCells(Rule("random"), open, 4, 9), *StartCells(Rule("random"), open, 4, 10));
}

TEST(StartRule, ARingPutsTheTeamEvenlyOnACircleAroundTheCentre) {
  const fields::ObstacleMask open = fields::ObstacleMask::None(100, 100);
  auto cells = StartCells(Rule("ring:15"), open, 16, 1);
  ASSERT_TRUE(cells.ok());
  ASSERT_EQ(cells->size(), 16u);
  for (const Cell& c : *cells) {
    // Cell centres within half a cell's diagonal of the circle of radius 15 around the centre
    // of cell (50, 50), where the centre rule starts.
    const double r = std::hypot(c.col - 50.0, c.row - 50.0);
    EXPECT_NEAR(r, 15.0, 0.75) << c.col << "," << c.row;
  }
  // The first point is east of the centre, the fifth (a quarter turn) north.
  EXPECT_EQ((*cells)[0], (Cell{65, 50}));
  EXPECT_EQ((*cells)[4], (Cell{50, 65}));
  // Neighbours on the ring are 2πR/16 ≈ 5.9 cells apart, not a clump.
  EXPECT_GE(ChebyshevSteps((*cells)[0], (*cells)[1]), 4);
  // One agent stands where the centre rule puts it.
  EXPECT_EQ(*StartCells(Rule("ring:15"), open, 1, 1), CentreCells(open, 1));
  // The default radius is 0.15 of the shorter side; a ring wider than the field is clamped.
  EXPECT_DOUBLE_EQ(Rule("ring").RingRadius(100, 60), 9.0);
  auto wide = StartCells(Rule("ring:500"), open, 4, 1);
  ASSERT_TRUE(wide.ok());
  EXPECT_EQ((*wide)[0], (Cell{99, 50}));
  EXPECT_EQ((*wide)[2], (Cell{0, 50}));
}

TEST(StartRule, ABlockedPointMovesToTheNearestFreeCell) {
  fields::ObstacleMask mask = fields::ObstacleMask::None(40, 30);
  mask.blocked[static_cast<size_t>(15) * 40 + 26] = 1;  // the ring's first point, (26, 15)
  auto cells = StartCells(Rule("ring:6"), mask, 4, 1);
  ASSERT_TRUE(cells.ok());
  EXPECT_NE((*cells)[0], (Cell{26, 15}));
  EXPECT_EQ(ChebyshevSteps((*cells)[0], {26, 15}), 1);
}

TEST(StartRule, AFileOfCells) {
  const fields::ObstacleMask open = fields::ObstacleMask::None(40, 30);
  const fs::path file = fs::path(::testing::TempDir()) / "bionic_starts.csv";
  {
    std::ofstream out(file);
    out << "col,row\n3,4\n3,4\n10,20\n";
  }
  auto from_file = StartCells(Rule("file:" + file.string()), open, 3, 1);
  ASSERT_TRUE(from_file.ok()) << from_file.status().ToString();
  EXPECT_EQ((*from_file)[0], (Cell{3, 4}));
  EXPECT_EQ(ChebyshevSteps((*from_file)[1], {3, 4}), 1);  // taken: the next nearest
  EXPECT_EQ((*from_file)[2], (Cell{10, 20}));
  EXPECT_FALSE(StartCells(Rule("file:" + file.string()), open, 4, 1).ok());  // too few
  EXPECT_FALSE(StartCells(Rule("file:/nonexistent.csv"), open, 1, 1).ok());
}

TEST(StartRule, NamesParseAndPrintBack) {
  for (const char* name :
       {"centre", "spread", "edges", "random", "ring", "ring:15", "ring:2.5", "file:starts.csv"}) {
    EXPECT_EQ(Rule(name).Name(), name);
  }
  for (const char* bad : {"", "middle", "ring:", "ring:0", "ring:-3", "ring:x", "file:"}) {
    EXPECT_FALSE(StartRule::Parse(bad).ok()) << bad;
  }
}

TEST(GoalWeightRule, EachRuleGivesItsWeightForTheTeamSize) {
  const GoalWeightRule paper = *GoalWeightRule::Parse("paper");
  EXPECT_EQ(paper.For(1), 10.0);
  EXPECT_EQ(paper.For(2), 10.0);
  EXPECT_EQ(paper.For(4), 1.0);
  EXPECT_EQ(paper.For(16), 1.0);
  EXPECT_EQ(GoalWeightRule::Parse("fixed:3")->For(8), 3.0);
  const GoalWeightRule table = *GoalWeightRule::Parse("table:1=10,4=3,16=0.5");
  EXPECT_EQ(table.For(1), 10.0);
  EXPECT_EQ(table.For(3), 10.0);
  EXPECT_EQ(table.For(4), 3.0);
  EXPECT_EQ(table.For(15), 3.0);
  EXPECT_EQ(table.For(40), 0.5);
  EXPECT_EQ(table.Name(), "table:1=10,4=3,16=0.5");
  // The default is the sweep's table, and the other weights are the paper's.
  const GoalWeightRule tuned;
  for (const auto& [agents, weight] : TunedGoalWeights()) EXPECT_EQ(tuned.For(agents), weight);
  const SbsWeights w = tuned.Weights(4);
  EXPECT_EQ(w.prefer_current_goal, tuned.For(4));
  EXPECT_EQ(w.uncertainty, SbsWeights{}.uncertainty);
  EXPECT_EQ(w.step_cost, SbsWeights{}.step_cost);
  for (const char* bad : {"", "best", "fixed:", "fixed:-1", "fixed:nan", "table:", "table:4=1,2=3",
                          "table:0=1", "table:1=", "table:=3"}) {
    EXPECT_FALSE(GoalWeightRule::Parse(bad).ok()) << bad;
  }
  for (const char* name : {"tuned", "paper", "fixed:10", "table:1=10,8=1"}) {
    EXPECT_EQ(GoalWeightRule::Parse(name)->Name(), name);
  }
}

}  // namespace
}  // namespace bionic::search
