// Simulated agents: they start near the centre, measure, follow goals, and retry when no goal
// comes.
#include "simagent/sim_swarm.h"

#include <gtest/gtest.h>

#include "services/test_session.h"

namespace bionic::simagent {
namespace {

using testing::TestSpec;

msg::GoalAssignment Goal(const std::string& agent, uint64_t seq, int col, int row) {
  msg::GoalAssignment g;
  g.session_id("s1");
  g.agent_id(agent);
  g.seq(seq);
  g.waypoint().col(col);
  g.waypoint().row(row);
  return g;
}

TEST(SimSwarm, MeasuresFollowsGoalsAndReportsInsideTheField) {
  const session::SessionSpec spec = TestSpec("s1");
  SimSwarmOptions options;
  options.agents = 2;
  options.gps_noise_m = 0.5;
  auto swarm = SimSwarm::Create(spec, options);
  ASSERT_TRUE(swarm.ok()) << swarm.status().ToString();
  // First readings where they stand, within the measuring time.
  std::vector<msg::Measurement> readings;
  std::vector<msg::AgentState> states;
  for (int t = 0; t < 20; ++t) {
    SimOutput out = (*swarm)->Step(0.1, 1000 * t);
    readings.insert(readings.end(), out.readings.begin(), out.readings.end());
    states.insert(states.end(), out.states.begin(), out.states.end());
  }
  ASSERT_EQ(readings.size(), 2u);
  EXPECT_FALSE(states.empty());
  for (const msg::Measurement& m : readings) {
    EXPECT_EQ(m.agent_seq(), 1u);
    EXPECT_EQ(m.measurement_id(), m.agent_id() + "-1");
    EXPECT_GE(m.position().east_m(), 0.0);
    EXPECT_LT(m.position().east_m(), spec.grid.WidthM());
    EXPECT_GE(m.value(), spec.value_min);
    EXPECT_LE(m.value(), spec.value_max);
    EXPECT_TRUE(ValidLatLon(m.fix().lat_deg(), m.fix().lon_deg()));
  }
  // A goal one cell east: walk there (2 m at ~1.4 m/s), measure (1 s), report.
  (*swarm)->OnGoal(Goal("sim-1", 1, 12, 10));
  std::vector<msg::Measurement> next;
  for (int t = 0; t < 40 && next.empty(); ++t) {
    SimOutput out = (*swarm)->Step(0.1, 0);
    for (const auto& m : out.readings) {
      if (m.agent_id() == "sim-1") next.push_back(m);
    }
  }
  ASSERT_EQ(next.size(), 1u);
  EXPECT_EQ(next[0].agent_seq(), 2u);
  EXPECT_NEAR(next[0].position().east_m(), spec.grid.CentreX(12), 0.6 * 2 + 3 * 0.5);
  // An old goal (seq not newer) is ignored.
  (*swarm)->OnGoal(Goal("sim-1", 1, 0, 0));
}

TEST(SimSwarm, MeasuresAgainWhenNoGoalAnswers) {
  SimSwarmOptions options;
  options.agents = 1;
  options.goal_timeout_s = 2.0;
  auto swarm = SimSwarm::Create(TestSpec("s1"), options);
  ASSERT_TRUE(swarm.ok());
  size_t readings = 0;
  // Readings at 0–1 s, then after each 2 s timeout plus 1 s measuring: by 8 s, three.
  for (int t = 0; t < 80; ++t) readings += (*swarm)->Step(0.1, 0).readings.size();
  EXPECT_EQ(readings, 3u);
}

TEST(SimSwarm, ARestartedSimulatorContinuesItsAgentsCountsUnderNewIds) {
  SimSwarmOptions options;
  options.agents = 1;
  options.run_id = "second";
  auto swarm = SimSwarm::Create(TestSpec("s1"), options);
  ASSERT_TRUE(swarm.ok());
  // The planner's newest goal, kept on DDS, answered reading 57 of the first run.
  msg::GoalAssignment old = Goal("sim-1", 60, 12, 10);
  old.for_agent_seq(57);
  (*swarm)->OnGoal(old);
  std::vector<msg::Measurement> readings;
  for (int t = 0; t < 400 && readings.empty(); ++t) {
    for (const msg::Measurement& m : (*swarm)->Step(0.1, 0).readings) readings.push_back(m);
  }
  ASSERT_EQ(readings.size(), 1u);
  EXPECT_EQ(readings[0].agent_seq(), 58u);
  EXPECT_EQ(readings[0].measurement_id(), "sim-1-rsecond-58");
}

TEST(SimSwarm, IsDeterministicForASeed) {
  SimSwarmOptions options;
  options.agents = 3;
  options.sensor_noise = 0.01;
  auto a = SimSwarm::Create(TestSpec("s1"), options);
  auto b = SimSwarm::Create(TestSpec("s1"), options);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ((*a)->truth(), (*b)->truth());
  for (int t = 0; t < 30; ++t) {
    const SimOutput x = (*a)->Step(0.1, 0), y = (*b)->Step(0.1, 0);
    ASSERT_EQ(x.readings.size(), y.readings.size());
    for (size_t i = 0; i < x.readings.size(); ++i) {
      EXPECT_EQ(x.readings[i].value(), y.readings[i].value());
      EXPECT_EQ(x.readings[i].position().east_m(), y.readings[i].position().east_m());
    }
  }
}

}  // namespace
}  // namespace bionic::simagent
