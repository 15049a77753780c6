// Score-Biased-Search and the baselines: score terms, Voronoi, goal choice, routing, spiral,
// wander, determinism, and asynchronous planning.
#include "search/planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "fields/obstacles.h"
#include "search/astar.h"
#include "search/spiral.h"

namespace bionic::search {
namespace {

struct Maps {
  std::vector<double> estimate, uncertainty;
  MapView view() const { return {&estimate, &uncertainty}; }
};

Maps Flat(int w, int h) {
  return {std::vector<double>(w * h, 0.5), std::vector<double>(w * h, 0.0)};
}

PlannerOptions Options(const std::string& s, int w = 30, int h = 30) {
  PlannerOptions o;
  o.obstacles = fields::ObstacleMask::None(w, h);
  o.strategy = s;
  o.weights = SbsWeights::PaperDefaults(1);
  o.spiral_steps = 200;
  return o;
}

TEST(SbsWeights, PaperDefaults) {
  const SbsWeights one = SbsWeights::PaperDefaults(1), four = SbsWeights::PaperDefaults(4);
  EXPECT_EQ(one.expected_value, 1.0);
  EXPECT_EQ(one.uncertainty, 10.0);
  EXPECT_EQ(one.prefer_center, 0.1);
  EXPECT_EQ(one.prefer_closeness, 0.1);
  EXPECT_EQ(one.prefer_current_goal, 10.0);
  EXPECT_EQ(SbsWeights::PaperDefaults(2).prefer_current_goal, 10.0);
  EXPECT_EQ(four.prefer_current_goal, 1.0);
  EXPECT_EQ(one.step_cost, 0.01);
}

TEST(Score, TermsAreNormalisedAndWeighted) {
  const fields::ObstacleMask mask = fields::ObstacleMask::None(11, 11);
  const ScoreGeometry geometry(mask);
  Maps maps = Flat(11, 11);
  maps.uncertainty[static_cast<size_t>(3) * 11 + 9] = 4.0;  // one uncertain cell
  std::vector<double> score;
  SbsWeights only_uncertainty{0, 10, 0, 0, 0, 0.01};
  ComputeScore(geometry, maps.view(), {5, 5}, std::nullopt, only_uncertainty, &score);
  EXPECT_DOUBLE_EQ(score[static_cast<size_t>(3) * 11 + 9], 10.0);
  EXPECT_DOUBLE_EQ(score[0], 0.0);
  SbsWeights only_centre{0, 0, 1, 0, 0, 0.01};
  ComputeScore(geometry, maps.view(), {0, 0}, std::nullopt, only_centre, &score);
  EXPECT_DOUBLE_EQ(score[static_cast<size_t>(5) * 11 + 5], 1.0);  // the centre
  EXPECT_DOUBLE_EQ(score[0], 0.0);                                // a corner, farthest
  SbsWeights only_goal{0, 0, 0, 0, 1, 0.01};
  ComputeScore(geometry, maps.view(), {0, 0}, Cell{2, 8}, only_goal, &score);
  EXPECT_DOUBLE_EQ(score[static_cast<size_t>(8) * 11 + 2], 1.0);
}

TEST(Score, ANormalisedMapGivenOnceScoresAsEachPlanNormalisingItself) {
  fields::ObstacleMask mask = fields::ObstacleMask::None(13, 9);
  mask.blocked[20] = 1;
  const ScoreGeometry geometry(mask);
  Maps maps = Flat(13, 9);
  for (size_t g = 0; g < maps.estimate.size(); ++g) {
    maps.estimate[g] = std::sin(0.37 * static_cast<double>(g));
    maps.uncertainty[g] = 1.0 + std::cos(0.11 * static_cast<double>(g * g % 17));
  }
  const SbsWeights weights;  // every term weighted
  std::vector<double> own, given;
  ComputeScore(geometry, maps.view(), {4, 3}, Cell{9, 7}, weights, &own);
  NormalisedMap normalised;
  MapView view = maps.view();
  normalised.Assign(mask, view);
  view.normalised = &normalised;
  ComputeScore(geometry, view, {4, 3}, Cell{9, 7}, weights, &given);
  EXPECT_EQ(given, own);  // to the last bit
  // It is what the score is made from: the plan does not normalise the map again.
  NormalisedMap flat = normalised;
  flat.estimate.assign(flat.estimate.size(), 0.5);
  view.normalised = &flat;
  ComputeScore(geometry, view, {4, 3}, Cell{9, 7}, weights, &given);
  EXPECT_NE(given, own);
  // One of another size (another grid's) is not used.
  NormalisedMap other;
  other.estimate.assign(4, 1.0);
  other.uncertainty.assign(4, 1.0);
  view.normalised = &other;
  ComputeScore(geometry, view, {4, 3}, Cell{9, 7}, weights, &given);
  EXPECT_EQ(given, own);
}

// Plans every agent of a team once, in order, each seeing the goals given before it.
std::vector<AgentPlan> PlanTeamOnce(Planner& planner, Team* team, const Maps& maps,
                                    std::vector<AgentMemory>* memory) {
  std::vector<AgentPlan> plans;
  for (size_t a = 0; a < team->size(); ++a) {
    auto plan = planner.Plan(a, *team, maps.view(), &(*memory)[a]);
    EXPECT_TRUE(plan.ok()) << plan.status().ToString();
    if (!plan.ok()) return plans;
    (*team)[a].goal = plan->goal;
    (*team)[a].next = plan->next;
    plans.push_back(*plan);
  }
  return plans;
}

TEST(Team, SixteenAgentsOnOneCellGetSixteenRegionsAndSixteenGoals) {
  for (const std::string obstacles : {"none", "blocks"}) {
    PlannerOptions o = Options("sbs", 100, 100);
    if (obstacles == "blocks") {
      StatusOr<fields::ObstacleMask> mask = fields::NamedObstacles("blocks", 100, 100);
      ASSERT_TRUE(mask.ok());
      o.obstacles = *mask;
    }
    o.weights = SbsWeights::PaperDefaults(16);
    auto planner = Planner::Create(o);
    ASSERT_TRUE(planner.ok());
    Cell start{50, 50};
    while (!o.obstacles.Free(start.col, start.row)) ++start.col;
    Team team = TeamAt(std::vector<Cell>(16, start));
    for (size_t a = 0; a < team.size(); ++a) team[a].seed.id = "agent-" + std::to_string(a);
    std::vector<PartitionSeed> seeds;
    for (const TeamMember& m : team) seeds.push_back(m.seed);
    const std::vector<int> owner = PartitionCells(o.obstacles, seeds, PartitionMetric::kWalking);
    std::vector<size_t> region_size(16, 0);
    for (int who : owner) {
      if (who >= 0) ++region_size[static_cast<size_t>(who)];
    }
    for (size_t a = 0; a < 16; ++a) EXPECT_GT(region_size[a], 0u) << obstacles << " agent " << a;
    // Near-equal wedges: every region holds about 1/16 of the free cells.
    const size_t free_cells = o.obstacles.blocked.size() - o.obstacles.BlockedCount();
    for (size_t a = 0; a < 16; ++a) EXPECT_GE(region_size[a], free_cells / 16) << obstacles;

    Maps maps = Flat(100, 100);
    for (size_t g = 0; g < maps.uncertainty.size(); ++g) maps.uncertainty[g] = 1.0;
    std::vector<AgentMemory> memory(16);
    const std::vector<AgentPlan> plans = PlanTeamOnce(**planner, &team, maps, &memory);
    ASSERT_EQ(plans.size(), 16u);
    std::set<std::pair<int, int>> goals, nexts;
    for (size_t a = 0; a < plans.size(); ++a) {
      goals.insert({plans[a].goal.col, plans[a].goal.row});
      nexts.insert({plans[a].next.col, plans[a].next.row});
      // Each goal lies in its agent's own region.
      EXPECT_EQ(owner[static_cast<size_t>(plans[a].goal.row) * 100 + plans[a].goal.col],
                static_cast<int>(a))
          << obstacles;
    }
    EXPECT_EQ(goals.size(), 16u) << obstacles;
    // 8 neighbours for 16 agents: the first 8 take them, the rest must step where one went.
    EXPECT_EQ(nexts.size(), 8u) << obstacles;
  }
}

TEST(Team, TwoAgentsInOneCellAreSentToDifferentSides) {
  auto planner = Planner::Create(Options("sbs", 30, 30));
  ASSERT_TRUE(planner.ok());
  // Uncertainty grows away from where they stand: each goes to the far end of its own side.
  Maps maps = Flat(30, 30);
  for (size_t g = 0; g < maps.uncertainty.size(); ++g) {
    maps.uncertainty[g] =
        std::hypot(static_cast<double>(g % 30) - 15, static_cast<double>(g / 30) - 15);
  }
  Team team = TeamAt({{15, 15}, {15, 15}});
  team[0].seed.x = 15.2;  // west part of the cell
  team[1].seed.x = 15.8;  // east part
  std::vector<AgentMemory> memory(2);
  const std::vector<AgentPlan> plans = PlanTeamOnce(**planner, &team, maps, &memory);
  ASSERT_EQ(plans.size(), 2u);
  EXPECT_LT(plans[0].goal.col, 15);
  EXPECT_GT(plans[1].goal.col, 15);
  EXPECT_LT(plans[0].next.col, 15);
  EXPECT_GT(plans[1].next.col, 15);
}

TEST(Team, NoTwoAgentsHoldTheSameGoalAndGoalsNearOthersArePenalised) {
  // An uncertain blob in agent 0's region; its best cell, on the side facing agent 0, is
  // agent 1's goal already (a goal kept from before, or restored after a restart).
  Maps maps = Flat(30, 30);
  for (int r = 18; r <= 22; ++r) {
    for (int c = 18; c <= 22; ++c) maps.uncertainty[static_cast<size_t>(r) * 30 + c] = 9.0;
  }
  maps.uncertainty[static_cast<size_t>(20) * 30 + 18] = 10.0;
  Team team = TeamAt({{15, 20}, {28, 2}});
  team[1].goal = Cell{18, 20};
  for (double penalty : {0.0, 10.0}) {
    PlannerOptions o = Options("sbs");
    o.team.separation_penalty = penalty;
    auto planner = Planner::Create(o);
    ASSERT_TRUE(planner.ok());
    AgentMemory memory;
    auto plan = (*planner)->Plan(0, team, maps.view(), &memory);
    ASSERT_TRUE(plan.ok());
    EXPECT_NE(plan->goal, (Cell{18, 20}));  // never the goal another holds
    // Without the penalty the next best is beside it; with it, out of its reach.
    const int d = ChebyshevSteps(plan->goal, {18, 20});
    if (penalty > 0) {
      EXPECT_GE(d, 3);
    } else {
      EXPECT_LE(d, 2);
    }
  }
}

TEST(Team, TheNextCellAvoidsCellsOthersHold) {
  auto planner = Planner::Create(Options("sbs"));
  ASSERT_TRUE(planner.ok());
  Maps maps = Flat(30, 30);
  maps.uncertainty[static_cast<size_t>(5) * 30 + 25] = 10.0;  // due east of agent 0
  Team team = TeamAt({{5, 5}, {0, 29}});
  AgentMemory first;
  auto free_plan = (*planner)->Plan(0, team, maps.view(), &first);
  ASSERT_TRUE(free_plan.ok());
  const Cell wanted = free_plan->next;
  EXPECT_FALSE(free_plan->detoured);
  // The other agent, far away, was sent to that cell to measure next: agent 0 takes another
  // neighbour towards the same goal.
  team[1].next = wanted;
  AgentMemory memory;
  auto plan = (*planner)->Plan(0, team, maps.view(), &memory);
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->goal, free_plan->goal);
  EXPECT_NE(plan->next, wanted);
  EXPECT_TRUE(plan->detoured);
  EXPECT_FALSE(plan->blocked);
  EXPECT_EQ(ChebyshevSteps(plan->next, {5, 5}), 1);
  // Still on its way: no other neighbour is closer to where the route goes next.
  int closest = 1000;
  for (int dc = -1; dc <= 1; ++dc) {
    for (int dr = -1; dr <= 1; ++dr) {
      const Cell n{5 + dc, 5 + dr};
      if ((dc != 0 || dr != 0) && n != wanted)
        closest = std::min(closest, ChebyshevSteps(n, free_plan->route[1]));
    }
  }
  EXPECT_EQ(ChebyshevSteps(plan->next, free_plan->route[1]), closest);
  // It stands there: the same.
  team[1] = TeamAt({{5, 5}, wanted})[1];
  auto stands = (*planner)->Plan(0, team, maps.view(), &memory);
  ASSERT_TRUE(stands.ok());
  EXPECT_NE(stands->next, wanted);
  // Boxed in: every neighbour is held, so it steps where one stands and says so.
  fields::ObstacleMask tiny = fields::ObstacleMask::None(3, 3);
  PlannerOptions small = Options("sbs", 3, 3);
  auto boxed_planner = Planner::Create(small);
  ASSERT_TRUE(boxed_planner.ok());
  Maps flat = Flat(3, 3);
  std::vector<Cell> cells = {{1, 1}};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      if (c != 1 || r != 1) cells.push_back({c, r});
    }
  }
  AgentMemory boxed;
  auto stuck = (*boxed_planner)->Plan(0, TeamAt(cells), flat.view(), &boxed);
  ASSERT_TRUE(stuck.ok());
  EXPECT_TRUE(stuck->blocked);
  EXPECT_EQ(ChebyshevSteps(stuck->next, {1, 1}), 1);
}

TEST(Team, RoutesStayInTheAgentsRegionWhenThePartitionBindsTheScores) {
  // Agent 0's goal lies north-east in its own region, but the straight way crosses agent 1's
  // region. With per-agent scores the route keeps to its own cells; with the goal-only rule it
  // cuts through.
  Maps maps = Flat(40, 20);
  for (size_t g = 0; g < maps.uncertainty.size(); ++g) maps.uncertainty[g] = 0.5;
  for (int c = 20; c < 40; ++c) maps.uncertainty[static_cast<size_t>(10) * 40 + c] = 1.0;
  maps.uncertainty[static_cast<size_t>(19) * 40 + 2] = 5.0;  // agent 0's best cell, top left
  const Team team = TeamAt({{2, 2}, {30, 10}});
  std::vector<PartitionSeed> seeds = {team[0].seed, team[1].seed};
  for (PartitionScope scope : {PartitionScope::kScores, PartitionScope::kGoal}) {
    PlannerOptions o = Options("sbs", 40, 20);
    o.team.partition_scope = scope;
    auto planner = Planner::Create(o);
    ASSERT_TRUE(planner.ok());
    const std::vector<int> owner = PartitionCells(o.obstacles, seeds, PartitionMetric::kWalking);
    AgentMemory memory;
    auto plan = (*planner)->Plan(0, team, maps.view(), &memory);
    ASSERT_TRUE(plan.ok());
    EXPECT_EQ(plan->goal, (Cell{2, 19}));
    for (const Cell& c : plan->route) {
      if (scope == PartitionScope::kScores) {
        EXPECT_EQ(owner[static_cast<size_t>(c.row) * 40 + c.col], 0) << c.col << "," << c.row;
      }
    }
  }
}

TEST(Ptp, AnUnreachableGoalIsNeverChosen) {
  PlannerOptions o = Options("ptp");
  for (int c = 0; c < 30; ++c) o.obstacles.blocked[static_cast<size_t>(15) * 30 + c] = 1;
  auto planner = Planner::Create(o);
  ASSERT_TRUE(planner.ok());
  Maps maps = Flat(30, 30);
  maps.uncertainty[static_cast<size_t>(25) * 30 + 25] = 10.0;  // the best cell, walled off
  maps.uncertainty[static_cast<size_t>(3) * 30 + 20] = 5.0;    // the best reachable one
  AgentMemory memory;
  auto plan = (*planner)->Plan(0, std::vector<Cell>{{5, 5}}, maps.view(), &memory);
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->goal, (Cell{20, 3}));
  EXPECT_EQ(ChebyshevSteps(plan->next, {5, 5}), 1);
}

TEST(Ptp, AGoalOffTheGridIsReplaced) {
  // A goal restored from a malformed sample after a restart: never indexed, chosen anew.
  auto planner = Planner::Create(Options("ptp"));
  ASSERT_TRUE(planner.ok());
  Maps maps = Flat(30, 30);
  maps.uncertainty[static_cast<size_t>(20) * 30 + 20] = 10.0;
  for (const Cell bad : {Cell{-5, 100}, Cell{30, 2}, Cell{3, -1}}) {
    AgentMemory memory;
    memory.goal = bad;
    auto plan = (*planner)->Plan(0, std::vector<Cell>{{5, 5}}, maps.view(), &memory);
    ASSERT_TRUE(plan.ok());
    EXPECT_EQ(plan->goal, (Cell{20, 20}));
  }
}

TEST(Ptp, ChoosesGoalsWithTheCurrentGoalTermUnlessTurnedOff) {
  // Having reached its goal at (10, 10), the agent weighs a slightly less uncertain cell near
  // it against a more uncertain one far away: the current-goal term brings the near one ahead.
  Maps maps = Flat(30, 30);
  maps.uncertainty[static_cast<size_t>(12) * 30 + 12] = 9.0;   // near (10, 10)
  maps.uncertainty[static_cast<size_t>(28) * 30 + 28] = 10.0;  // far
  for (bool term : {true, false}) {
    PlannerOptions o = Options("ptp");
    o.team.ptp_current_goal_term = term;
    o.weights = SbsWeights{0, 10, 0, 0, 10, 0.01};
    auto planner = Planner::Create(o);
    ASSERT_TRUE(planner.ok());
    AgentMemory memory;
    memory.goal = Cell{10, 10};
    auto plan = (*planner)->Plan(0, std::vector<Cell>{{10, 10}}, maps.view(), &memory);
    ASSERT_TRUE(plan.ok());
    EXPECT_EQ(plan->goal, term ? (Cell{12, 12}) : (Cell{28, 28})) << term;
  }
}

TEST(Sbs, GoalIsTheBestCellOfTheAgentsOwnRegion) {
  auto planner = Planner::Create(Options("sbs"));
  ASSERT_TRUE(planner.ok());
  Maps maps = Flat(30, 30);
  maps.uncertainty[static_cast<size_t>(25) * 30 + 28] = 9.0;  // in agent 1's half
  maps.uncertainty[static_cast<size_t>(4) * 30 + 3] = 5.0;    // in agent 0's half
  const std::vector<Cell> positions = {{5, 5}, {25, 25}};
  AgentMemory m0, m1;
  auto p0 = (*planner)->Plan(0, positions, maps.view(), &m0);
  auto p1 = (*planner)->Plan(1, positions, maps.view(), &m1);
  ASSERT_TRUE(p0.ok() && p1.ok());
  EXPECT_EQ(p0->goal, (Cell{3, 4}));
  EXPECT_EQ(p1->goal, (Cell{28, 25}));
  EXPECT_EQ(ChebyshevSteps(p0->next, positions[0]), 1);
  EXPECT_EQ(*m0.goal, p0->goal);
}

TEST(Sbs, PlanningOneAgentNeedsNoMoveFromTheOthers) {
  // Asynchronous agents: agent 2 plans repeatedly while the others stand still.
  auto planner = Planner::Create(Options("sbs"));
  ASSERT_TRUE(planner.ok());
  Maps maps = Flat(30, 30);
  for (size_t g = 0; g < maps.uncertainty.size(); ++g) maps.uncertainty[g] = (g * 37 % 101) / 100.0;
  std::vector<Cell> positions = {{3, 3}, {26, 4}, {15, 15}};
  AgentMemory memory;
  for (int k = 0; k < 10; ++k) {
    auto plan = (*planner)->Plan(2, positions, maps.view(), &memory);
    ASSERT_TRUE(plan.ok());
    EXPECT_EQ(ChebyshevSteps(plan->next, positions[2]), 1);
    positions[2] = plan->next;
  }
  EXPECT_EQ(memory.steps, 10);
}

TEST(Sbs, NeverRoutesThroughObstacles) {
  PlannerOptions o = Options("sbs");
  for (int r = 0; r < 25; ++r) o.obstacles.blocked[static_cast<size_t>(r) * 30 + 15] = 1;
  auto planner = Planner::Create(o);
  ASSERT_TRUE(planner.ok());
  Maps maps = Flat(30, 30);
  maps.uncertainty[static_cast<size_t>(2) * 30 + 28] = 10.0;  // behind the wall
  std::vector<Cell> positions = {{2, 2}};
  AgentMemory memory;
  for (int k = 0; k < 80; ++k) {
    auto plan = (*planner)->Plan(0, positions, maps.view(), &memory);
    ASSERT_TRUE(plan.ok());
    ASSERT_TRUE(o.obstacles.Free(plan->next.col, plan->next.row));
    positions[0] = plan->next;
    if (positions[0] == Cell{28, 2}) break;
  }
  EXPECT_EQ(positions[0], (Cell{28, 2}));
}

TEST(Ptp, KeepsItsGoalUntilReached) {
  auto planner = Planner::Create(Options("ptp"));
  ASSERT_TRUE(planner.ok());
  Maps maps = Flat(30, 30);
  maps.uncertainty[static_cast<size_t>(20) * 30 + 20] = 10.0;
  std::vector<Cell> positions = {{5, 5}};
  AgentMemory memory;
  auto first = (*planner)->Plan(0, positions, maps.view(), &memory);
  ASSERT_TRUE(first.ok());
  EXPECT_EQ(first->goal, (Cell{20, 20}));
  // Even when the map changes, the goal stays until the agent gets there.
  maps.uncertainty[static_cast<size_t>(20) * 30 + 20] = 0.0;
  maps.uncertainty[static_cast<size_t>(2) * 30 + 28] = 10.0;
  positions[0] = first->next;
  int steps = 1;
  while (positions[0] != Cell{20, 20} && steps < 100) {
    auto plan = (*planner)->Plan(0, positions, maps.view(), &memory);
    ASSERT_TRUE(plan.ok());
    EXPECT_EQ(plan->goal, (Cell{20, 20}));
    positions[0] = plan->next;
    ++steps;
  }
  EXPECT_EQ(steps, 15);  // the shortest route: 15 diagonal steps
  auto after = (*planner)->Plan(0, positions, maps.view(), &memory);
  EXPECT_EQ(after->goal, (Cell{28, 2}));
}

TEST(Spiral, StartsAtTheCentreMovesOneCellPerStepAndCoversTheDomain) {
  const std::vector<Cell> route = SpiralRoute(100, 100, 800);
  ASSERT_EQ(route.size(), 800u);
  EXPECT_EQ(route.front(), (Cell{50, 50}));
  int max_radius = 0;
  for (size_t i = 1; i < route.size(); ++i) {
    EXPECT_LE(ChebyshevSteps(route[i - 1], route[i]), 1) << i;
    max_radius = std::max(max_radius, ChebyshevSteps(route[i], {50, 50}));
  }
  EXPECT_GE(max_radius, 40);  // reaches out to the edge of the inscribed circle
  std::set<std::pair<int, int>> distinct;
  for (const Cell& c : route) distinct.insert({c.col, c.row});
  EXPECT_GT(distinct.size(), 700u);
}

TEST(Planner, IsDeterministic) {
  for (const char* s : {"sbs", "ptp", "spiral", "wander"}) {
    auto a = Planner::Create(Options(s));
    auto b = Planner::Create(Options(s));
    ASSERT_TRUE(a.ok() && b.ok());
    Maps maps = Flat(30, 30);
    for (size_t g = 0; g < maps.uncertainty.size(); ++g) maps.uncertainty[g] = (g * 13 % 17) / 17.0;
    std::vector<Cell> pa = {{15, 15}}, pb = {{15, 15}};
    AgentMemory ma, mb;
    ma.seed = mb.seed = 99;
    for (int k = 0; k < 30; ++k) {
      auto x = (*a)->Plan(0, pa, maps.view(), &ma);
      auto y = (*b)->Plan(0, pb, maps.view(), &mb);
      ASSERT_TRUE(x.ok() && y.ok());
      ASSERT_EQ(x->next, y->next) << s;
      pa[0] = x->next;
      pb[0] = y->next;
    }
  }
}

TEST(Planner, RejectsBadInput) {
  PlannerOptions o = Options("sbs");
  auto planner = Planner::Create(o);
  ASSERT_TRUE(planner.ok());
  Maps small = Flat(10, 10);
  AgentMemory memory;
  using Cells = std::vector<Cell>;
  EXPECT_FALSE((*planner)->Plan(0, Cells{{1, 1}}, small.view(), &memory).ok());  // wrong map size
  Maps maps = Flat(30, 30);
  EXPECT_FALSE((*planner)->Plan(0, Cells{{40, 1}}, maps.view(), &memory).ok());  // outside
  EXPECT_FALSE((*planner)->Plan(3, Cells{{1, 1}}, maps.view(), &memory).ok());   // no such agent
  // Another agent of the team outside the grid.
  EXPECT_FALSE((*planner)->Plan(0, Cells{{1, 1}, {30, 2}}, maps.view(), &memory).ok());
  o.team.separation_cells = -1;
  EXPECT_FALSE(Planner::Create(o).ok());
  o.team.separation_cells = 3;
  o.weights.uncertainty = -1;
  EXPECT_FALSE(Planner::Create(o).ok());
  EXPECT_FALSE(LookUpStrategy("zigzag").ok());
}

}  // namespace
}  // namespace bionic::search
