// Sessions planned on lanes of their own: in the background the goals are those of planning at
// once, a map waiting behind a newer one of its session is passed over without leaving a
// reading unanswered, and a session forgotten while its lane works sends nothing more.
#include "planner/planner_lanes.h"

#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <tuple>

#include "kriging/kriging_sessions.h"
#include "services/test_session.h"

namespace bionic::planner {
namespace {

using testing::TestReading;
using testing::TestSpec;
using testing::TestState;

// The maps the kriging service would publish as the readings arrive, one per reading.
std::vector<msg::MapEstimate> MapsFor(const session::SessionSpec& spec,
                                      const std::vector<msg::Measurement>& readings) {
  kriging::KrigingSessions k({});
  EXPECT_TRUE(k.OnConfig(session::ConfigFromSpec(spec), 0).ok());
  std::vector<msg::MapEstimate> maps;
  for (const auto& m : readings) {
    k.OnMeasurement(m, 0);
    for (msg::MapEstimate& map : k.Flush(0)) maps.push_back(std::move(map));
  }
  return maps;
}

// Two agents walking a session, each reading a cell further along.
std::vector<msg::Measurement> Walk(const session::SessionSpec& spec, int readings) {
  std::vector<msg::Measurement> out;
  for (int i = 1; i <= readings; ++i) {
    out.push_back(TestReading(spec, "a", static_cast<uint32_t>(i), 2 + i % 15, 3, 0.1 + 0.01 * i));
    out.push_back(TestReading(spec, "b", static_cast<uint32_t>(i), 15, 2 + i % 15, 0.5 - 0.01 * i));
  }
  return out;
}

using GoalKey = std::tuple<std::string, std::string, uint64_t, int, int, uint32_t>;
GoalKey KeyOf(const msg::GoalAssignment& g) {
  return {g.session_id(), g.agent_id(), g.seq(), g.goal().col(), g.goal().row(), g.for_agent_seq()};
}

// Both sessions' configurations and agents, then each map handed over one after another.
std::vector<GoalKey> Plan(PlannerLanes& lanes, const std::vector<session::SessionSpec>& specs,
                          const std::map<std::string, std::vector<msg::MapEstimate>>& maps,
                          bool drain_each) {
  std::vector<GoalKey> goals;
  const auto take = [&] {
    if (drain_each) lanes.Drain();
    for (const msg::GoalAssignment& g : lanes.TakeGoals()) goals.push_back(KeyOf(g));
  };
  for (const auto& spec : specs) {
    lanes.OnConfig(session::ConfigFromSpec(spec));
    lanes.OnAgentState(TestState(spec, "a", 2, 3), 0);
    lanes.OnAgentState(TestState(spec, "b", 15, 2), 0);
    take();
  }
  const size_t rounds = maps.begin()->second.size();
  for (size_t i = 0; i < rounds; ++i) {
    for (const auto& spec : specs) lanes.OnMap(maps.at(spec.session_id)[i], 0);
    take();
  }
  lanes.Drain();
  for (const msg::GoalAssignment& g : lanes.TakeGoals()) goals.push_back(KeyOf(g));
  std::sort(goals.begin(), goals.end());
  return goals;
}

TEST(PlannerLanes, InTheBackgroundTheGoalsAreThoseOfPlanningAtOnce) {
  const std::vector<session::SessionSpec> specs = {TestSpec("s1"), TestSpec("s2", 30)};
  std::map<std::string, std::vector<msg::MapEstimate>> maps;
  for (const auto& spec : specs) maps[spec.session_id] = MapsFor(spec, Walk(spec, 6));
  std::atomic<int> woken{0};
  PlannerLanes at_once({}, /*background=*/false, nullptr);
  PlannerLanes background({}, /*background=*/true, [&] { ++woken; });
  const std::vector<GoalKey> expected = Plan(at_once, specs, maps, false);
  // Two first goals per session, then each agent's readings answered.
  EXPECT_GT(expected.size(), 4u);
  EXPECT_EQ(Plan(background, specs, maps, true), expected);
  EXPECT_GT(woken.load(), 0);
  EXPECT_EQ(background.Agents("s2").size(), 2u);
  EXPECT_EQ(background.StatusCounters().at("live_agents"), 4u);
  EXPECT_EQ(background.StatusCounters().at("goals_issued"),
            at_once.StatusCounters().at("goals_issued"));
}

TEST(PlannerLanes, AMapWaitingBehindANewerOneIsPassedOverAndEveryReadingStillAnswered) {
  const session::SessionSpec spec = TestSpec("s1");
  const std::vector<msg::Measurement> readings = Walk(spec, 8);
  const std::vector<msg::MapEstimate> maps = MapsFor(spec, readings);
  PlannerLanes lanes({}, /*background=*/true, nullptr);
  lanes.OnConfig(session::ConfigFromSpec(spec));
  lanes.OnAgentState(TestState(spec, "a", 2, 3), 0);
  lanes.OnAgentState(TestState(spec, "b", 15, 2), 0);
  for (const msg::MapEstimate& map : maps) lanes.OnMap(map, 0);  // all at once: a backlog
  lanes.Drain();
  std::map<std::string, uint32_t> newest_answered;
  size_t goals = 0;
  for (const msg::GoalAssignment& g : lanes.TakeGoals()) {
    ++goals;
    newest_answered[g.agent_id()] = std::max(newest_answered[g.agent_id()], g.for_agent_seq());
  }
  // Whatever was passed over, each agent's newest reading has its goal.
  EXPECT_EQ(newest_answered["a"], 8u);
  EXPECT_EQ(newest_answered["b"], 8u);
  const auto counters = lanes.StatusCounters();
  const uint64_t passed = counters.count("maps_passed_over") ? counters.at("maps_passed_over") : 0;
  EXPECT_LT(passed, maps.size());
  // Two first goals, and at most one goal per agent per map that was planned.
  EXPECT_LE(goals, 2 + 2 * (maps.size() - passed));
}

TEST(PlannerLanes, AForgottenSessionSendsNothingMoreAndWorkForUnknownOnesIsCounted) {
  const session::SessionSpec spec = TestSpec("s1");
  const std::vector<msg::MapEstimate> maps = MapsFor(spec, Walk(spec, 4));
  PlannerLanes lanes({}, /*background=*/true, nullptr);
  lanes.OnConfig(session::ConfigFromSpec(spec));
  lanes.OnAgentState(TestState(spec, "a", 2, 3), 0);
  lanes.OnAgentState(TestState(spec, "b", 15, 2), 0);
  for (const msg::MapEstimate& map : maps) lanes.OnMap(map, 0);
  std::vector<std::string> agents = lanes.Forget("s1");
  std::sort(agents.begin(), agents.end());
  EXPECT_EQ(agents, (std::vector<std::string>{"a", "b"}));
  EXPECT_TRUE(lanes.TakeGoals().empty());
  EXPECT_TRUE(lanes.sessions().empty());
  // What the forgotten session's lane did still counts.
  EXPECT_GE(lanes.StatusCounters().at("goals_issued"), 2u);
  lanes.OnMap(maps.back(), 0);
  lanes.OnAgentState(TestState(spec, "c", 1, 1), 0);
  EXPECT_EQ(lanes.StatusCounters().at("map_unknown_session"), 1u);
  EXPECT_EQ(lanes.StatusCounters().at("agent_state_unknown_session"), 1u);
}

}  // namespace
}  // namespace bionic::planner
