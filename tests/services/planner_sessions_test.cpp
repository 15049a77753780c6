// The planner service's logic without DDS: joining, answering readings, leaving, restarts.
#include "planner/planner_sessions.h"

#include <gtest/gtest.h>

#include "kriging/kriging_sessions.h"
#include "services/test_session.h"

namespace bionic::planner {
namespace {

using testing::TestReading;
using testing::TestSpec;

msg::AgentState State(const session::SessionSpec& spec, const std::string& agent, int col,
                      int row) {
  msg::AgentState s;
  s.session_id(spec.session_id);
  s.agent_id(agent);
  s.status(msg::AGENT_ACTIVE);
  s.position().east_m(spec.grid.CentreX(col));
  s.position().north_m(spec.grid.CentreY(row));
  return s;
}

// A map for the given readings, as the kriging service would publish it.
msg::MapEstimate MapFor(const session::SessionSpec& spec,
                        const std::vector<msg::Measurement>& readings, uint64_t version_floor = 0) {
  kriging::KrigingSessions k({});
  k.OnMapSeen(spec.session_id, version_floor);
  EXPECT_TRUE(k.OnConfig(session::ConfigFromSpec(spec), 0).ok());
  for (const auto& m : readings) k.OnMeasurement(m, 0);
  return k.Flush(0).front();
}

TEST(PlannerSessions, AJoiningAgentGetsAFirstGoalAtOnce) {
  PlannerSessions planner({});
  const session::SessionSpec spec = TestSpec("s1");
  ASSERT_TRUE(planner.OnConfig(session::ConfigFromSpec(spec)).ok());
  const auto goals = planner.OnAgentState(State(spec, "a", 10, 10), 0);
  ASSERT_EQ(goals.size(), 1u);
  EXPECT_EQ(goals[0].seq(), 1u);
  EXPECT_EQ(goals[0].for_measurement_id(), "");
  EXPECT_LE(std::abs(goals[0].waypoint().col() - 10), 1);
  // Waypoint and goal are also given in WGS84, at cell centres.
  const LatLon centre = spec.CellCentre(goals[0].waypoint().col(), goals[0].waypoint().row());
  EXPECT_DOUBLE_EQ(goals[0].waypoint_lat_deg(), centre.lat_deg);
  EXPECT_TRUE(planner.OnAgentState(State(spec, "a", 10, 11), 0).empty());  // already in
}

TEST(PlannerSessions, AnswersEachTriggeringReadingOnceFromWhereItWasTaken) {
  PlannerSessions planner({});
  const session::SessionSpec spec = TestSpec("s1");
  ASSERT_TRUE(planner.OnConfig(session::ConfigFromSpec(spec)).ok());
  planner.OnAgentState(State(spec, "a", 2, 2), 0);
  planner.OnAgentState(State(spec, "b", 17, 17), 0);
  std::vector<msg::Measurement> readings = {TestReading(spec, "a", 1, 3, 3, 0.2),
                                            TestReading(spec, "b", 1, 16, 16, 0.5),
                                            TestReading(spec, "b", 2, 15, 16, 0.4)};
  const msg::MapEstimate map = MapFor(spec, readings);
  const auto goals = planner.OnMap(map, 0);
  ASSERT_EQ(goals.size(), 2u);
  for (const auto& g : goals) {
    const planning::Cell from = g.agent_id() == "a" ? planning::Cell{3, 3} : planning::Cell{15, 16};
    EXPECT_EQ(planning::ChebyshevSteps({g.waypoint().col(), g.waypoint().row()}, from), 1);
    EXPECT_EQ(g.map_version(), map.version());
    EXPECT_EQ(g.seq(), 2u);  // after the first goal on joining
  }
  // The same map again (a republished sample) answers nothing twice.
  EXPECT_TRUE(planner.OnMap(map, 0).empty());
}

TEST(PlannerSessions, AnAgentThatLeavesDropsOutOfThePartition) {
  PlannerSessions planner({});
  const session::SessionSpec spec = TestSpec("s1");
  ASSERT_TRUE(planner.OnConfig(session::ConfigFromSpec(spec)).ok());
  planner.OnAgentState(State(spec, "a", 2, 2), 0);
  planner.OnAgentState(State(spec, "b", 17, 17), 0);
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
  PlannerServiceOptions short_timeout;
  short_timeout.agent_timeout_ms = 1000;
  PlannerSessions quiet(short_timeout);
  ASSERT_TRUE(quiet.OnConfig(session::ConfigFromSpec(spec)).ok());
  quiet.OnAgentState(State(spec, "a", 2, 2), 0);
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
  before.OnAgentState(State(spec, "a", 5, 5), 0);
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
  after.OnAgentState(State(spec, "a", 6, 5), 0);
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
  ASSERT_EQ(planner.OnAgentState(State(spec, "a", 2, 2), 0).size(), 1u);
  // The map is computed before the end (kriging drops readings of an inactive session).
  const msg::MapEstimate map = MapFor(spec, {TestReading(spec, "a", 1, 3, 3, 0.2)});
  spec.active = false;
  spec.revision += 1;
  ASSERT_TRUE(planner.OnConfig(session::ConfigFromSpec(spec)).ok());
  EXPECT_TRUE(planner.OnMap(map, 10).empty());
  EXPECT_TRUE(planner.OnAgentState(State(spec, "b", 5, 5), 10).empty());  // no first goal either
  EXPECT_EQ(planner.counters().at("map_ended_session"), 1u);
  EXPECT_EQ(planner.counters().at("agent_state_ended_session"), 1u);
}

TEST(PlannerSessions, ABudgetFinishesTheAgent) {
  session::SessionSpec spec = TestSpec("s1");
  spec.reading_budget = 2;
  PlannerSessions planner({});
  ASSERT_TRUE(planner.OnConfig(session::ConfigFromSpec(spec)).ok());
  planner.OnAgentState(State(spec, "a", 5, 5), 0);
  const auto first = planner.OnMap(MapFor(spec, {TestReading(spec, "a", 1, 5, 5, 0.2)}), 0);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_FALSE(first[0].finished());
  const auto second = planner.OnMap(
      MapFor(spec, {TestReading(spec, "a", 1, 5, 5, 0.2), TestReading(spec, "a", 2, 6, 5, 0.3)}, 1),
      0);
  ASSERT_EQ(second.size(), 1u);
  EXPECT_TRUE(second[0].finished());
}

}  // namespace
}  // namespace bionic::planner
