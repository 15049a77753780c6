// The logic behind the planner and simagent nodes, without DDS: the planner holds states and
// maps until an earlier planner's goals stop arriving and drops the agents of a lost writer;
// the simulated agents start on their session's configuration only, give up when it never
// comes, and say goodbye for every agent.
#include <gtest/gtest.h>

#include <memory>

#include "planner/planner_service.h"
#include "services/test_session.h"
#include "simagent/simagent_service.h"

namespace bionic {
namespace {

using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;
using testing::TestSpec;

node::Received<msg::AgentState> StateSample(const session::SessionSpec& spec,
                                            const std::string& agent, int col, int row,
                                            const std::string& writer, uint8_t instance) {
  node::Received<msg::AgentState> s;
  s.data.session_id(spec.session_id);
  s.data.agent_id(agent);
  s.data.status(msg::AGENT_ACTIVE);
  s.data.position().east_m(spec.grid.CentreX(col));
  s.data.position().north_m(spec.grid.CentreY(row));
  s.meta.writer_guid = writer;
  s.meta.instance[0] = instance;
  return s;
}

// A planner started at `t0` with session s1 (`spec`) configured.
class PlannerServiceTest : public ::testing::Test {
 protected:
  // Starts it settling after `quiet_ms` without goals (at most `max_ms`).
  void Start(int quiet_ms, int max_ms) {
    planner::PlannerServiceOptions options;
    options.settle_quiet_ms = quiet_ms;
    options.settle_max_ms = max_ms;
    auto made = planner::PlannerService::Create(options, t0);
    ASSERT_TRUE(made.ok()) << made.status().ToString();
    service = std::move(made).value();
    service->OnConfig(session::ConfigFromSpec(spec));
  }

  const Clock::time_point t0 = Clock::now();
  const session::SessionSpec spec = TestSpec("s1");
  std::unique_ptr<planner::PlannerService> service;
};

TEST_F(PlannerServiceTest, HoldsStatesUntilTheEarlierGoalsStopArriving) {
  ASSERT_NO_FATAL_FAILURE(Start(300, 3000));
  planner::PlannerService& p = *service;
  auto a = StateSample(spec, "a", 5, 5, "w1", 1);
  p.OnAgentState(a);
  msg::GoalAssignment earlier;  // another agent's goal from before a restart
  earlier.session_id("s1");
  earlier.agent_id("z");
  earlier.seq(7);
  p.OnGoalSeen(earlier, t0 + milliseconds(100));
  EXPECT_TRUE(p.Turn(t0 + milliseconds(350), 0).empty());  // 250 ms quiet: still held
  const auto goals = p.Turn(t0 + milliseconds(400), 0);    // 300 ms quiet: answered
  ASSERT_EQ(goals.size(), 1u);
  EXPECT_EQ(goals[0].agent_id(), "a");
  EXPECT_EQ(p.lanes().Agents("s1").size(), 1u);
}

TEST_F(PlannerServiceTest, GoalsThatNeverStopDelayOnlyUntilTheMaximum) {
  ASSERT_NO_FATAL_FAILURE(Start(300, 1000));
  auto a = StateSample(spec, "a", 5, 5, "w1", 1);
  service->OnAgentState(a);
  msg::GoalAssignment earlier;
  earlier.session_id("s1");
  earlier.agent_id("z");
  for (int ms = 0; ms < 1000; ms += 100) {
    earlier.seq(static_cast<uint64_t>(ms / 100 + 1));
    service->OnGoalSeen(earlier, t0 + milliseconds(ms));
    EXPECT_TRUE(service->Turn(t0 + milliseconds(ms + 50), 0).empty()) << ms;
  }
  EXPECT_EQ(service->Turn(t0 + milliseconds(1000), 0).size(), 1u);
}

TEST_F(PlannerServiceTest, AgentsOfALostWriterOrADisposedInstanceLeave) {
  ASSERT_NO_FATAL_FAILURE(Start(0, 0));
  planner::PlannerService& p = *service;
  auto a = StateSample(spec, "a", 2, 2, "phone-writer", 1);
  auto b = StateSample(spec, "b", 17, 17, "sim-writer", 2);
  auto c = StateSample(spec, "c", 2, 17, "sim-writer", 3);
  p.OnAgentState(a);
  p.OnAgentState(b);
  p.OnAgentState(c);
  EXPECT_EQ(p.Turn(t0, 0).size(), 3u);
  EXPECT_EQ(p.lanes().Agents("s1").size(), 3u);
  // a's instance disposed (a notification without data).
  auto disposed = StateSample(spec, "", 0, 0, "phone-writer", 1);
  disposed.meta.valid_data = false;
  disposed.meta.instance_alive = false;
  p.OnAgentState(disposed);
  EXPECT_EQ(p.lanes().Agents("s1").size(), 2u);
  // The simulator's writer lost its liveliness: both of its agents leave; an unknown writer
  // changes nothing.
  p.OnLostWriters({"someone-else"});
  EXPECT_EQ(p.lanes().Agents("s1").size(), 2u);
  p.OnLostWriters({"sim-writer"});
  EXPECT_TRUE(p.lanes().Agents("s1").empty());
}

TEST(PlannerService, RefusesSettleTimesThatCannotBe) {
  planner::PlannerServiceOptions options;
  options.settle_quiet_ms = 500;
  options.settle_max_ms = 100;
  const Status refused = planner::PlannerService::Create(options, Clock::now()).status();
  EXPECT_EQ(refused.code(), Status::Code::kInvalidArgument);
  // The message names the struct and its field.
  EXPECT_NE(refused.message().find("PlannerServiceOptions.settle_quiet_ms"), std::string::npos)
      << refused.message();
}

TEST(SimAgentService, StartsOnItsSessionsConfigurationOnly) {
  simagent::SimAgentNodeOptions options;
  options.session_id = "s1";
  options.swarm.agents = 3;
  options.swarm.run_id = "r1";
  options.session_timeout_ms = 1000;
  const Clock::time_point t0 = Clock::now();
  simagent::SimAgentService sim(options, t0);
  EXPECT_TRUE(sim.Step(t0, 0).readings.empty());  // nothing before the session
  ASSERT_TRUE(sim.OnConfig(session::ConfigFromSpec(TestSpec("other")), 0).ok());
  EXPECT_FALSE(sim.started());
  EXPECT_TRUE(sim.CheckStarted(t0 + milliseconds(999)).ok());
  ASSERT_TRUE(sim.OnConfig(session::ConfigFromSpec(TestSpec("s1")), 0).ok());
  ASSERT_TRUE(sim.started());
  EXPECT_TRUE(sim.CheckStarted(t0 + milliseconds(5000)).ok());  // started: no deadline
  // Each agent measures where it starts within the first simulated seconds.
  size_t readings = 0;
  for (int i = 0; i <= 30; ++i) readings += sim.Step(t0 + milliseconds(100 * i), i).readings.size();
  EXPECT_EQ(readings, 3u);
  const auto goodbyes = sim.Goodbyes(42);
  ASSERT_EQ(goodbyes.size(), 3u);
  for (const msg::AgentState& left : goodbyes) {
    EXPECT_EQ(left.status(), msg::AGENT_LEFT);
    EXPECT_EQ(left.session_id(), "s1");
    EXPECT_EQ(left.stamp_unix_ms(), 42);
  }
}

TEST(SimAgentService, GivesUpWhenTheSessionNeverAppears) {
  simagent::SimAgentNodeOptions options;
  options.session_id = "s1";
  options.session_timeout_ms = 1000;
  const Clock::time_point t0 = Clock::now();
  simagent::SimAgentService sim(options, t0);
  EXPECT_TRUE(sim.CheckStarted(t0 + milliseconds(1000)).ok());
  const Status late = sim.CheckStarted(t0 + milliseconds(1001));
  EXPECT_EQ(late.code(), Status::Code::kDeadlineExceeded);
  EXPECT_NE(late.message().find("session s1 did not appear"), std::string::npos);
  EXPECT_TRUE(sim.Goodbyes(0).empty());
}

TEST(SimAgentService, RefusesOptionsItCannotRun) {
  simagent::SimAgentNodeOptions options;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));  // no session
  EXPECT_EQ(error, "SimAgentNodeOptions.session_id must not be empty");
  options.session_id = "s1";
  options.time_scale = 0;
  EXPECT_FALSE(options.IsValid(&error));
  options.time_scale = 2;
  EXPECT_TRUE(options.IsValid(&error)) << error;
}

}  // namespace
}  // namespace bionic
