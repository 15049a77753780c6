// The API's views of the registry's records and of DDS samples, and a phone's reading as the
// sample it becomes.
#include "gateway/api_views.h"

#include <gtest/gtest.h>

#include <cmath>

#include "gateway/session_rules.h"
#include "support/session_requests.h"

namespace bionic::gateway {
namespace {

SessionRecord FixedSession() {
  const api::CreateSessionRequest r = testing::GridRequest(10, 10, 10.0, "North field");
  SessionRecord s;
  s.id = "s-1";
  s.join_token = "jt";
  s.created_ms = 1000;
  s.request = CheckSessionRequest(r, {})->request;
  auto config = MakeGridConfig(s.id, s.created_ms, s.request, 40.7643, -74.1712, false);
  EXPECT_TRUE(config.ok());
  s.spec = *session::SpecFromConfig(*config);
  return s;
}

TEST(RegistryApiViews, APhonesReadingIdIsShownWithoutItsAgentPrefix) {
  EXPECT_EQ(ReadingIdOf("a1:r7", "a1"), "r7");
  EXPECT_EQ(ReadingIdOf("sim-3-12", "sim-3"), "sim-3-12");  // published straight to DDS
  msg::GoalAssignment g;
  g.agent_id("a1");
  g.for_measurement_id("a1:r7");
  g.route().push_back(msg::GridCell());
  const api::Goal goal = GoalView(g);
  EXPECT_EQ(goal.for_reading_id(), "r7");
  EXPECT_EQ(goal.route_size(), 1);
  EXPECT_EQ(JoinUrlOf("https://10.0.0.2:8443", "s-1", "jt"),
            "https://10.0.0.2:8443/app/#s=s-1&t=jt");
}

TEST(RegistryApiViews, APhonesReadingBecomesASampleInTheSessionsFrame) {
  const SessionRecord s = FixedSession();
  api::MeasurementRequest r;
  r.set_reading_id("r1");
  r.set_taken_unix_ms(5000);
  r.mutable_fix()->set_lat_deg(40.76435);
  r.mutable_fix()->set_lon_deg(-74.17114);
  r.mutable_fix()->set_accuracy_m(3);
  r.set_value(0.25);
  r.mutable_sensor()->set_temperature_c(18.5);
  const msg::Measurement m = MeasurementMessage(s.id, "a1", r, 4, 6000, *s.spec);
  EXPECT_EQ(m.measurement_id(), "a1:r1");
  EXPECT_EQ(m.agent_seq(), 4u);
  EXPECT_EQ(m.published_unix_ms(), 6000);
  EXPECT_EQ(m.source(), "phone");
  EXPECT_TRUE(std::isnan(m.vwc_m3m3()));
  EXPECT_DOUBLE_EQ(m.temperature_c(), 18.5);
  EXPECT_NEAR(m.position().east_m(), 5.0, 1.0);  // about 5 m east and north of the origin
  EXPECT_NEAR(m.position().north_m(), 5.5, 1.0);
  // Listed back: the channels the sensor did not give are left out, not NaN.
  msg::Measurement stored = m;
  stored.position().col(0);
  stored.position().row(0);
  stored.fix().accuracy_m(std::nan(""));
  const api::Reading view = ReadingView(stored, 3);
  EXPECT_EQ(view.reading_id(), "r1");
  EXPECT_EQ(view.index(), 3u);
  EXPECT_FALSE(view.sensor().has_vwc_m3m3());
  EXPECT_TRUE(view.sensor().has_temperature_c());
  EXPECT_DOUBLE_EQ(view.fix().accuracy_m(), 0.0);
}

TEST(RegistryApiViews, OnlyTheAdminSeesTheJoinUrlAndAnAgentIsActiveWhileSeen) {
  SessionRecord s = FixedSession();
  EXPECT_EQ(SessionView(s, true, "https://h:1").join_url(), "https://h:1/app/#s=s-1&t=jt");
  EXPECT_TRUE(SessionView(s, false, "https://h:1").join_url().empty());
  EXPECT_TRUE(SessionView(s, false, "").grid_defined());
  AgentRecord a;
  a.agent_id = "a1";
  a.display_name = "Ana";
  a.last_seen_ms = 10'000;
  a.has_fix = true;
  a.fix.set_lat_deg(40.76435);
  a.fix.set_lon_deg(-74.17114);
  s.agents["a1"] = a;
  s.admission.Restore("a1:r1", "a1", "h", 3);
  const api::AgentInfo seen = AgentView(s, a, 10'000 + 120'000, 120'000);
  EXPECT_TRUE(seen.active());
  EXPECT_EQ(seen.readings(), 3u);
  EXPECT_EQ(seen.cell().col(), 0);
  EXPECT_FALSE(AgentView(s, a, 10'000 + 120'001, 120'000).active());
  const msg::AgentState state = StateMessage(s, a, 20'000);
  EXPECT_EQ(state.readings(), 3u);
  EXPECT_EQ(state.position().col(), 0);
  EXPECT_EQ(AgentListView(s, 20'000, 120'000).agents_size(), 1);
}

}  // namespace
}  // namespace bionic::gateway
