// The planner service's logic without DDS: joining, answering readings, leaving, restarts.
#include "planner/planner_sessions.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "kriging/kriging_sessions.h"
#include "search/goal_weight.h"
#include "search/strategy.h"
#include "services/test_session.h"

namespace bionic::planner {
namespace {

using testing::TestReading;
using testing::TestSpec;
using testing::TestState;

// A map for the given readings, as the kriging service would publish it.
msg::MapEstimate MapFor(const session::SessionSpec& spec,
                        const std::vector<msg::Measurement>& readings, uint64_t version_floor = 0) {
  kriging::KrigingSessions k({});
  k.OnMapSeen(spec.session_id, version_floor);
  EXPECT_TRUE(k.OnConfig(session::ConfigFromSpec(spec), 0).ok());
  for (const auto& m : readings) k.OnMeasurement(m, 0);
  return k.Flush(0).front();
}

// Agents "a" at (2, 2) and "b" at (17, 17), in opposite corners of the test grid; their first
// goals are not looked at.
void JoinInOppositeCorners(PlannerSessions& planner, const session::SessionSpec& spec) {
  planner.OnAgentState(TestState(spec, "a", 2, 2), 0);
  planner.OnAgentState(TestState(spec, "b", 17, 17), 0);
}

TEST(PlannerSessions, AJoiningAgentGetsAFirstGoalAtOnce) {
  PlannerSessions planner({});
  const session::SessionSpec spec = TestSpec("s1");
  ASSERT_TRUE(planner.OnConfig(session::ConfigFromSpec(spec)).ok());
  const auto goals = planner.OnAgentState(TestState(spec, "a", 10, 10), 0);
  ASSERT_EQ(goals.size(), 1u);
  EXPECT_EQ(goals[0].seq(), 1u);
  EXPECT_EQ(goals[0].for_measurement_id(), "");
  EXPECT_LE(std::abs(goals[0].waypoint().col() - 10), 1);
  // Waypoint and goal are also given in WGS84, at cell centres.
  const LatLon centre = spec.CellCentre(goals[0].waypoint().col(), goals[0].waypoint().row());
  EXPECT_DOUBLE_EQ(goals[0].waypoint_lat_deg(), centre.lat_deg);
  EXPECT_TRUE(planner.OnAgentState(TestState(spec, "a", 10, 11), 0).empty());  // already in
}

TEST(PlannerSessions, AnswersEachTriggeringReadingOnceFromWhereItWasTaken) {
  PlannerSessions planner({});
  const session::SessionSpec spec = TestSpec("s1");
  ASSERT_TRUE(planner.OnConfig(session::ConfigFromSpec(spec)).ok());
  JoinInOppositeCorners(planner, spec);
  std::vector<msg::Measurement> readings = {TestReading(spec, "a", 1, 3, 3, 0.2),
                                            TestReading(spec, "b", 1, 16, 16, 0.5),
                                            TestReading(spec, "b", 2, 15, 16, 0.4)};
  const msg::MapEstimate map = MapFor(spec, readings);
  const auto goals = planner.OnMap(map, 0);
  ASSERT_EQ(goals.size(), 2u);
  for (const auto& g : goals) {
    const search::Cell from = g.agent_id() == "a" ? search::Cell{3, 3} : search::Cell{15, 16};
    EXPECT_EQ(search::ChebyshevSteps({g.waypoint().col(), g.waypoint().row()}, from), 1);
    EXPECT_EQ(g.map_version(), map.version());
    EXPECT_EQ(g.seq(), 2u);  // after the first goal on joining
  }
  // The same map again (a republished sample) answers nothing twice.
  EXPECT_TRUE(planner.OnMap(map, 0).empty());
}

TEST(PlannerSessions, TwoAgentsAFewMetresApartInOneCellGetGoalsOnDifferentSides) {
  PlannerSessions planner({});
  session::SessionSpec spec = TestSpec("s1");
  spec.grid.cell_size_m = 10.0;  // the paper's field cells: both people stand in one of them
  ASSERT_TRUE(planner.OnConfig(session::ConfigFromSpec(spec)).ok());
  msg::AgentState west = TestState(spec, "a", 10, 10), east = TestState(spec, "b", 10, 10);
  west.position().east_m(spec.grid.CentreX(10) - 1.5);  // 3 m apart, west and east of the centre
  east.position().east_m(spec.grid.CentreX(10) + 1.5);
  const auto first = planner.OnAgentState(west, 0);
  const auto second = planner.OnAgentState(east, 0);
  ASSERT_EQ(first.size(), 1u);
  ASSERT_EQ(second.size(), 1u);
  EXPECT_NE(std::make_pair(first[0].goal().col(), first[0].goal().row()),
            std::make_pair(second[0].goal().col(), second[0].goal().row()));
  // Both readings arrive in one map: each is answered, west goes west and east goes east.
  msg::Measurement ra = TestReading(spec, "a", 1, 10, 10, 0.2);
  msg::Measurement rb = TestReading(spec, "b", 1, 10, 10, 0.3);
  ra.position().east_m(west.position().east_m());
  rb.position().east_m(east.position().east_m());
  const auto goals = planner.OnMap(MapFor(spec, {ra, rb}), 0);
  ASSERT_EQ(goals.size(), 2u);
  const msg::GoalAssignment& ga = goals[0].agent_id() == "a" ? goals[0] : goals[1];
  const msg::GoalAssignment& gb = goals[0].agent_id() == "a" ? goals[1] : goals[0];
  // The cell's region is split through its centre (column 10 lies on the line): west of it
  // for a, east of it for b, and never the same cell.
  EXPECT_LE(ga.goal().col(), 10);
  EXPECT_GE(gb.goal().col(), 10);
  EXPECT_LE(ga.waypoint().col(), 10);
  EXPECT_GE(gb.waypoint().col(), 10);
  EXPECT_NE(std::make_pair(ga.waypoint().col(), ga.waypoint().row()),
            std::make_pair(gb.waypoint().col(), gb.waypoint().row()));
  EXPECT_FALSE(ga.goal().col() == 10 && gb.goal().col() == 10);
}

TEST(PlannerSessions, SixteenReadingsInOneMapGetSixteenAnswersWithDistinctGoals) {
  PlannerSessions planner({});
  const session::SessionSpec spec = TestSpec("s1");
  ASSERT_TRUE(planner.OnConfig(session::ConfigFromSpec(spec)).ok());
  std::vector<msg::Measurement> readings;
  for (int k = 0; k < 16; ++k) {
    const std::string agent = "agent-" + std::to_string(k);
    planner.OnAgentState(TestState(spec, agent, 10, 10), 0);
    // All taken at the same millisecond, where everyone stands.
    msg::Measurement m = TestReading(spec, agent, 1, 10, 10, 0.01 * k);
    m.taken_unix_ms(1765760000000LL);
    readings.push_back(m);
  }
  const auto goals = planner.OnMap(MapFor(spec, readings), 0);
  ASSERT_EQ(goals.size(), 16u);
  std::set<std::string> answered;
  std::set<std::pair<int, int>> targets;
  for (const auto& g : goals) {
    EXPECT_EQ(g.for_measurement_id(), g.agent_id() + "-1");
    EXPECT_EQ(g.for_agent_seq(), 1u);
    answered.insert(g.agent_id());
    targets.insert({g.goal().col(), g.goal().row()});
  }
  EXPECT_EQ(answered.size(), 16u);
  EXPECT_EQ(targets.size(), 16u);
}

TEST(PlannerSessions, AMapThatNeverArrivedLeavesNoReadingUnanswered) {
  // Maps are keep-last 1: when v2 is replaced by v3 before the planner takes it, v3 still
  // names every agent's newest reading, so the readings first kriged in v2 are answered.
  PlannerSessions planner({});
  const session::SessionSpec spec = TestSpec("s1");
  ASSERT_TRUE(planner.OnConfig(session::ConfigFromSpec(spec)).ok());
  kriging::KrigingSessions kriging({});
  ASSERT_TRUE(kriging.OnConfig(session::ConfigFromSpec(spec), 0).ok());
  for (const char* agent : {"a", "b", "c"}) planner.OnAgentState(TestState(spec, agent, 10, 10), 0);
  kriging.OnMeasurement(TestReading(spec, "a", 1, 10, 10, 0.2), 0);
  const msg::MapEstimate v1 = kriging.Flush(0).front();
  kriging.OnMeasurement(TestReading(spec, "b", 1, 10, 10, 0.3), 0);
  kriging.OnMeasurement(TestReading(spec, "c", 1, 10, 10, 0.4), 0);
  const msg::MapEstimate v2 = kriging.Flush(0).front();  // never reaches the planner
  kriging.OnMeasurement(TestReading(spec, "a", 2, 11, 10, 0.25), 0);
  const msg::MapEstimate v3 = kriging.Flush(0).front();
  ASSERT_EQ(v3.version(), v2.version() + 1);
  ASSERT_EQ(planner.OnMap(v1, 0).size(), 1u);
  const auto goals = planner.OnMap(v3, 0);
  std::map<std::string, uint32_t> answered;
  for (const auto& g : goals) answered[g.agent_id()] = g.for_agent_seq();
  EXPECT_EQ(answered, (std::map<std::string, uint32_t>{{"a", 2}, {"b", 1}, {"c", 1}}));
}

TEST(PlannerSessions, AnAgentThatLeavesDropsOutOfThePartition) {
  PlannerSessions planner({});
  const session::SessionSpec spec = TestSpec("s1");
  ASSERT_TRUE(planner.OnConfig(session::ConfigFromSpec(spec)).ok());
  JoinInOppositeCorners(planner, spec);
  EXPECT_EQ(planner.Agents("s1").size(), 2u);
  planner.OnAgentGone("s1", "b");
  EXPECT_EQ(planner.Agents("s1").size(), 1u);
  // a alone: its goal may lie anywhere, b's half included.
  const auto alone = planner.OnMap(MapFor(spec, {TestReading(spec, "a", 1, 2, 2, 0.1)}), 0);
  ASSERT_EQ(alone.size(), 1u);
  // A reading from b brings it back into the partition (a phone that slept, say).
  const auto back = planner.OnMap(
      MapFor(spec, {TestReading(spec, "a", 1, 2, 2, 0.1), TestReading(spec, "b", 1, 17, 17, 0.1)},
             1),
      0);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].agent_id(), "b");
  EXPECT_EQ(planner.Agents("s1").size(), 2u);
  // Silence also counts as leaving.
  PlannerSessionsOptions short_timeout;
  short_timeout.agent_timeout_ms = 1000;
  PlannerSessions quiet(short_timeout);
  ASSERT_TRUE(quiet.OnConfig(session::ConfigFromSpec(spec)).ok());
  quiet.OnAgentState(TestState(spec, "a", 2, 2), 0);
  EXPECT_TRUE(quiet.ExpireSilent(500).empty());
  EXPECT_EQ(quiet.ExpireSilent(1500).size(), 1u);
  EXPECT_TRUE(quiet.Agents("s1").empty());
}

// What a planner did before it stopped: agent a's first reading, the map with it, and the goal
// that answered it.
struct BeforeARestart {
  msg::MapEstimate map;
  msg::GoalAssignment answered;
};
BeforeARestart AnswerTheFirstReading(const session::SessionSpec& spec) {
  PlannerSessions before({});
  EXPECT_TRUE(before.OnConfig(session::ConfigFromSpec(spec)).ok());
  before.OnAgentState(TestState(spec, "a", 5, 5), 0);
  BeforeARestart result{MapFor(spec, {TestReading(spec, "a", 1, 5, 5, 0.2)}), {}};
  const auto answered = before.OnMap(result.map, 0);
  EXPECT_EQ(answered.size(), 1u);
  if (!answered.empty()) result.answered = answered[0];
  return result;
}

TEST(PlannerSessions, AfterARestartGoalsContinueAndOldReadingsAreNotAnsweredAgain) {
  const session::SessionSpec spec = TestSpec("s1");
  const BeforeARestart before = AnswerTheFirstReading(spec);

  PlannerSessions after({});
  ASSERT_TRUE(after.OnConfig(session::ConfigFromSpec(spec)).ok());
  after.OnGoalSeen(before.answered);  // from the recorder
  after.OnAgentState(TestState(spec, "a", 6, 5), 0);
  EXPECT_TRUE(after.OnMap(before.map, 0).empty());
  const auto next = after.OnMap(
      MapFor(spec, {TestReading(spec, "a", 1, 5, 5, 0.2), TestReading(spec, "a", 2, 6, 5, 0.3)},
             before.map.version()),
      0);
  ASSERT_EQ(next.size(), 1u);
  EXPECT_EQ(next[0].seq(), before.answered.seq() + 1);
  EXPECT_EQ(next[0].for_agent_seq(), 2u);
}

TEST(PlannerSessions, AnOldMapAfterARestartDoesNotBringBackAnAgentThatIsGone) {
  const session::SessionSpec spec = TestSpec("s1");
  const BeforeARestart before = AnswerTheFirstReading(spec);

  // Restarted: it learns the goal it gave, then the recorder delivers the old map again; the
  // agent itself has gone (no AgentState).
  PlannerSessions after({});
  ASSERT_TRUE(after.OnConfig(session::ConfigFromSpec(spec)).ok());
  after.OnGoalSeen(before.answered);
  EXPECT_TRUE(after.OnMap(before.map, 1000).empty());
  EXPECT_TRUE(after.Agents("s1").empty());
  EXPECT_TRUE(after.ExpireSilent(1000000).empty());  // nobody to time out
  EXPECT_EQ(after.counters().count("agents_joined_by_reading"), 0u);
}

TEST(PlannerSessions, AnEndedSessionGetsNoMoreGoals) {
  PlannerSessions planner({});
  session::SessionSpec spec = TestSpec("s1");
  ASSERT_TRUE(planner.OnConfig(session::ConfigFromSpec(spec)).ok());
  ASSERT_EQ(planner.OnAgentState(TestState(spec, "a", 2, 2), 0).size(), 1u);
  // The map is computed before the end (kriging drops readings of an inactive session).
  const msg::MapEstimate map = MapFor(spec, {TestReading(spec, "a", 1, 3, 3, 0.2)});
  spec.active = false;
  spec.revision += 1;
  ASSERT_TRUE(planner.OnConfig(session::ConfigFromSpec(spec)).ok());
  EXPECT_TRUE(planner.OnMap(map, 10).empty());
  EXPECT_TRUE(
      planner.OnAgentState(TestState(spec, "b", 5, 5), 10).empty());  // no first goal either
  EXPECT_EQ(planner.counters().at("map_ended_session"), 1u);
  EXPECT_EQ(planner.counters().at("agent_state_ended_session"), 1u);
}

TEST(PlannerSessions, ABudgetFinishesTheAgent) {
  session::SessionSpec spec = TestSpec("s1");
  spec.reading_budget = 2;
  PlannerSessions planner({});
  ASSERT_TRUE(planner.OnConfig(session::ConfigFromSpec(spec)).ok());
  planner.OnAgentState(TestState(spec, "a", 5, 5), 0);
  const auto first = planner.OnMap(MapFor(spec, {TestReading(spec, "a", 1, 5, 5, 0.2)}), 0);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_FALSE(first[0].finished());
  const auto second = planner.OnMap(
      MapFor(spec, {TestReading(spec, "a", 1, 5, 5, 0.2), TestReading(spec, "a", 2, 6, 5, 0.3)}, 1),
      0);
  ASSERT_EQ(second.size(), 1u);
  EXPECT_TRUE(second[0].finished());
}

// Every strategy the planner runs plans a live session: each reading is answered once, by a
// step from where it was taken, and the goal names the session's strategy.
TEST(PlannerSessions, EveryRegisteredStrategyAnswersLiveReadings) {
  for (const search::StrategyInfo* info : search::Strategies()) {
    if (info->external) continue;
    SCOPED_TRACE(info->name);
    session::SessionSpec spec = TestSpec(std::string("s-") + info->name);
    spec.strategy = info->name;
    spec.reading_budget = 30;
    PlannerSessions planner({});
    ASSERT_TRUE(planner.OnConfig(session::ConfigFromSpec(spec)).ok());
    std::vector<std::string> agents = {"a"};
    if (!info->single_agent) agents.push_back("b");
    std::map<std::string, search::Cell> at = {{"a", {3, 3}}, {"b", {16, 16}}};
    for (const std::string& agent : agents) {
      const auto first =
          planner.OnAgentState(TestState(spec, agent, at[agent].col, at[agent].row), 0);
      ASSERT_EQ(first.size(), 1u);
      EXPECT_EQ(first[0].strategy(), info->name);
    }
    std::vector<msg::Measurement> readings;
    for (uint32_t seq = 1; seq <= 6; ++seq) {
      for (const std::string& agent : agents) {
        readings.push_back(TestReading(spec, agent, seq, at[agent].col, at[agent].row,
                                       0.05 * seq + (agent == "a" ? 0.0 : 0.02)));
      }
      const auto goals = planner.OnMap(MapFor(spec, readings, seq), 0);
      ASSERT_EQ(goals.size(), agents.size());
      for (const auto& g : goals) {
        EXPECT_EQ(g.strategy(), info->name);
        EXPECT_EQ(g.for_agent_seq(), seq);
        const search::Cell next{g.waypoint().col(), g.waypoint().row()};
        EXPECT_LE(search::ChebyshevSteps(next, at[g.agent_id()]), 1);
        at[g.agent_id()] = next;
      }
    }
  }
}

// A session planned outside the project: this planner answers nothing and counts nothing for
// it, and takes it up again if its strategy changes back.
TEST(PlannerSessions, AnExternalSessionIsLeftToItsPlanner) {
  PlannerSessions planner({});
  session::SessionSpec spec = TestSpec("s-ext");
  spec.strategy = "external";
  ASSERT_TRUE(planner.OnConfig(session::ConfigFromSpec(spec)).ok());
  EXPECT_TRUE(planner.OnAgentState(TestState(spec, "a", 3, 3), 0).empty());
  EXPECT_TRUE(planner.OnMap(MapFor(spec, {TestReading(spec, "a", 1, 3, 3, 0.2)}), 0).empty());
  for (const auto& [name, count] : planner.counters()) {
    EXPECT_EQ(name.find("unknown_session"), std::string::npos) << name << " " << count;
    EXPECT_NE(name, "planning_errors");
  }
  spec.strategy = "sbs";
  spec.revision = 2;
  ASSERT_TRUE(planner.OnConfig(session::ConfigFromSpec(spec)).ok());
  EXPECT_EQ(planner.OnAgentState(TestState(spec, "a", 3, 3), 0).size(), 1u);
}

TEST(PlannerSessionsTeam, FourActiveAgentsPlanWithTheTunedTablesWeight) {
  PlannerSessions planner({});
  const session::SessionSpec spec = TestSpec("s1");
  ASSERT_TRUE(spec.auto_goal_weight);
  ASSERT_TRUE(planner.OnConfig(session::ConfigFromSpec(spec)).ok());
  for (const char* agent : {"a", "b", "c", "d"})
    planner.OnAgentState(TestState(spec, agent, 3, 3), 0);
  ASSERT_EQ(planner.Agents("s1").size(), 4u);
  const search::GoalWeightRule tuned;
  EXPECT_EQ(planner.WeightsNow("s1").prefer_current_goal, tuned.For(4));
  // The tuned table, not the paper's 10 / 1 (which would give 1 here).
  EXPECT_NE(tuned.For(4), search::GoalWeightRule::Parse("paper")->For(4));
  // Keyed by the agents that take part now: one leaves, the weight for three applies.
  planner.OnAgentGone("s1", "d");
  EXPECT_EQ(planner.WeightsNow("s1").prefer_current_goal, tuned.For(3));
  // A session that fixes its weights keeps them whatever the team.
  session::SessionSpec fixed = TestSpec("s2");
  fixed.auto_goal_weight = false;
  fixed.weights.prefer_current_goal = 7.0;
  ASSERT_TRUE(planner.OnConfig(session::ConfigFromSpec(fixed)).ok());
  for (const char* agent : {"a", "b", "c", "d"})
    planner.OnAgentState(TestState(fixed, agent, 3, 3), 0);
  EXPECT_EQ(planner.WeightsNow("s2").prefer_current_goal, 7.0);
}

TEST(PlannerSessionsTeam, ASilentAgentLeavesWhenTheDashboardSaysGone) {
  EXPECT_EQ(PlannerSessionsOptions{}.agent_timeout_ms, session::kAgentSilenceTimeoutMs);
}

TEST(PlannerSessionsTeam, EachAgentThatJoinsIsSentToItsOwnStartSpotFirst) {
  session::SessionSpec spec = TestSpec("s1");
  spec.start = "ring:6";
  ASSERT_TRUE(session::SpecFromConfig(session::ConfigFromSpec(spec)).ok());
  PlannerSessions planner({});
  ASSERT_TRUE(planner.OnConfig(session::ConfigFromSpec(spec)).ok());
  const auto spots = search::StartCells(*spec.StartSpots(), spec.obstacles, 4, 0);
  ASSERT_TRUE(spots.ok());
  std::set<std::pair<int, int>> given;
  // Four people at the centre: each first goal is a spot of the ring, none given twice.
  for (const char* agent : {"a", "b", "c", "d"}) {
    const auto goals = planner.OnAgentState(TestState(spec, agent, 10, 10), 0);
    ASSERT_EQ(goals.size(), 1u) << agent;
    const msg::GoalAssignment& g = goals[0];
    EXPECT_TRUE(g.start_spot()) << agent;
    EXPECT_EQ(g.waypoint().col(), g.goal().col());
    EXPECT_EQ(g.waypoint().row(), g.goal().row());
    const search::Cell cell{g.goal().col(), g.goal().row()};
    EXPECT_NE(std::find(spots->begin(), spots->end(), cell), spots->end())
        << agent << " at " << cell.col << "," << cell.row;
    EXPECT_NEAR(std::hypot(cell.col - 10.0, cell.row - 10.0), 6.0, 0.75);
    given.insert({cell.col, cell.row});
  }
  EXPECT_EQ(given.size(), 4u);
  // A fifth person finds every spot given: the planner plans from where it stands.
  const auto fifth = planner.OnAgentState(TestState(spec, "e", 10, 10), 0);
  ASSERT_EQ(fifth.size(), 1u);
  EXPECT_FALSE(fifth[0].start_spot());
  EXPECT_LE(std::abs(fifth[0].waypoint().col() - 10), 1);
  // A restarted planner learns the spots from the goals it sees and gives the others.
  PlannerSessions after({});
  ASSERT_TRUE(after.OnConfig(session::ConfigFromSpec(spec)).ok());
  PlannerSessions before({});
  ASSERT_TRUE(before.OnConfig(session::ConfigFromSpec(spec)).ok());
  const auto a_goal = before.OnAgentState(TestState(spec, "a", 10, 10), 0);
  ASSERT_EQ(a_goal.size(), 1u);
  after.OnGoalSeen(a_goal[0]);
  const auto b_goal = after.OnAgentState(TestState(spec, "b", 10, 10), 0);
  ASSERT_EQ(b_goal.size(), 1u);
  EXPECT_TRUE(b_goal[0].start_spot());
  EXPECT_FALSE(b_goal[0].goal().col() == a_goal[0].goal().col() &&
               b_goal[0].goal().row() == a_goal[0].goal().row());
  // Without a start rule (or with users' choice) nobody gets a start spot.
  for (const char* start : {"", "users"}) {
    session::SessionSpec plain = TestSpec(std::string("p") + start);
    plain.start = start;
    PlannerSessions free_start({});
    ASSERT_TRUE(free_start.OnConfig(session::ConfigFromSpec(plain)).ok());
    const auto goals = free_start.OnAgentState(TestState(plain, "a", 10, 10), 0);
    ASSERT_EQ(goals.size(), 1u);
    EXPECT_FALSE(goals[0].start_spot()) << start;
  }
}

TEST(PlannerSessionsTeam, ABadStartRuleIsRefusedInTheConfig) {
  const std::string long_ring = "ring:5." + std::string(80, '0');  // a valid radius, too long
  for (const std::string& start :
       {std::string("middle"), std::string("ring:"), std::string("ring:-1"),
        std::string("file:/etc/passwd"), long_ring}) {
    session::SessionSpec spec = TestSpec("s1");
    spec.start = start;
    EXPECT_FALSE(session::SpecFromConfig(session::ConfigFromSpec(spec)).ok()) << start;
  }
  session::SessionSpec spec = TestSpec("s1");
  spec.start = "ring";
  spec.start_team_size = session::kMaxStartTeamSize + 1;
  EXPECT_FALSE(session::SpecFromConfig(session::ConfigFromSpec(spec)).ok());
}

}  // namespace
}  // namespace bionic::planner
