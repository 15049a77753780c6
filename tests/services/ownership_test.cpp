// Kriging instances sharing sessions by rendezvous hashing over their heartbeats: the rule,
// takeover of a silent peer, and hand-back without two publishers. No DDS: heartbeats are
// passed by hand, with explicit clocks.
#include "kriging/ownership.h"

#include <gtest/gtest.h>

#include <set>

#include "kriging/kriging_sessions.h"
#include "services/test_session.h"

namespace bionic::kriging {
namespace {

using testing::TestReading;
using testing::TestSpec;

OwnershipOptions For(const std::string& id) {
  OwnershipOptions o;
  o.instance_id = id;
  o.takeover_after_ms = 5000;
  o.rejoin_hold_ms = 2000;
  return o;
}

msg::ServiceStatus Heartbeat(const std::string& instance, const std::set<std::string>& owned,
                             uint64_t version = 0, const std::string& kind = "kriging") {
  msg::ServiceStatus s;
  s.service_id(instance + "@host:1");
  s.kind(kind);
  for (const std::string& id : owned) {
    msg::SessionClaim c;
    c.session_id(id);
    c.owned(true);
    c.map_version(version);
    s.claims().push_back(c);
  }
  return s;
}

// Two sessions that the rule gives to different instances of {b, c}.
void SplitSessions(std::string* for_b, std::string* for_c) {
  for (int i = 0; for_b->empty() || for_c->empty(); ++i) {
    const std::string id = "field-" + std::to_string(i);
    const bool b_wins =
        SessionOwnership::Score("kriging-b", id) > SessionOwnership::Score("kriging-c", id);
    (b_wins ? *for_b : *for_c) = id;
  }
}

TEST(SessionOwnership, ScoresSpreadSessionsAndAnInstanceLeavingMovesOnlyItsOwn) {
  const std::vector<std::string> instances = {"kriging-0", "kriging-1", "kriging-2"};
  std::map<std::string, int> per_instance;
  int moved_needlessly = 0;
  for (int i = 0; i < 300; ++i) {
    const std::string session = "s-" + std::to_string(i);
    auto best = [&](const std::vector<std::string>& among) {
      std::string winner = among.front();
      for (const std::string& id : among) {
        if (SessionOwnership::Score(id, session) > SessionOwnership::Score(winner, session))
          winner = id;
      }
      return winner;
    };
    const std::string all = best(instances);
    ++per_instance[all];
    // Without kriging-2, only its sessions move.
    const std::string without = best({"kriging-0", "kriging-1"});
    if (all != "kriging-2" && without != all) ++moved_needlessly;
  }
  for (const std::string& id : instances) {
    EXPECT_GT(per_instance[id], 70) << id;  // 100 each expected
    EXPECT_LT(per_instance[id], 130) << id;
  }
  EXPECT_EQ(moved_needlessly, 0);
}

TEST(SessionOwnership, APeerSilentPastTheTimeoutLosesItsSessionsAndGetsThemBack) {
  std::string for_b, for_c;
  SplitSessions(&for_b, &for_c);
  SessionOwnership c(For("kriging-c"));
  const std::vector<std::string> known = {for_b, for_c};
  c.OnHeartbeat(Heartbeat("kriging-b", {for_b}, 7), 0);
  c.OnHeartbeat(Heartbeat("recorder", {}, 0, "recorder"), 0);
  auto step = c.Decide(known, {}, 100);
  EXPECT_EQ(step.acquire, std::vector<std::string>{for_c});
  EXPECT_TRUE(step.release.empty());
  EXPECT_EQ(c.OwnerOf(for_b, 100), "kriging-b");

  // The recorder keeps talking, kriging-b falls silent: at 4.9 s it still owns its session.
  for (int64_t t = 1000; t <= 4000; t += 1000)
    c.OnHeartbeat(Heartbeat("recorder", {}, 0, "recorder"), t);
  EXPECT_TRUE(c.Decide(known, {for_c}, 4900).acquire.empty());
  c.OnHeartbeat(Heartbeat("recorder", {}, 0, "recorder"), 5000);
  step = c.Decide(known, {for_c}, 5001);
  EXPECT_EQ(step.acquire, std::vector<std::string>{for_b});
  uint64_t version;
  uint32_t count;
  c.Floors(for_b, &version, &count);
  EXPECT_EQ(version, 7u);  // continue after what kriging-b published
  EXPECT_TRUE(c.MayPublish(for_b, 5001));

  // kriging-b is back and still claims its session (it was cut off, not dead): c hands it
  // back at once, and b may publish only once c's heartbeat no longer claims it.
  for (int64_t t = 6000; t <= 9000; t += 1000)
    c.OnHeartbeat(Heartbeat("recorder", {}, 0, "recorder"), t);
  c.OnHeartbeat(Heartbeat("kriging-b", {for_b}, 7), 9000);
  step = c.Decide(known, {for_b, for_c}, 9000);
  EXPECT_EQ(step.release, std::vector<std::string>{for_b});
  EXPECT_TRUE(step.acquire.empty());

  SessionOwnership b(For("kriging-b"));
  b.OnHeartbeat(Heartbeat("kriging-c", {for_b, for_c}, 12), 9000);
  EXPECT_FALSE(b.MayPublish(for_b, 9000));
  EXPECT_TRUE(b.Decide(known, {for_b}, 9000).release.empty());  // b keeps its claim
  b.OnHeartbeat(Heartbeat("kriging-c", {for_c}, 12), 9100);
  EXPECT_TRUE(b.MayPublish(for_b, 9100));
}

TEST(SessionOwnership, ACutOffInstanceTakesNothingOverAndWaitsAfterRejoining) {
  std::string for_b, for_c;
  SplitSessions(&for_b, &for_c);
  const std::vector<std::string> known = {for_b, for_c};
  SessionOwnership b(For("kriging-b"));
  b.OnHeartbeat(Heartbeat("kriging-c", {for_c}), 0);
  b.OnHeartbeat(Heartbeat("recorder", {}, 0, "recorder"), 0);
  EXPECT_EQ(b.Decide(known, {}, 10).acquire, std::vector<std::string>{for_b});
  // Nobody heard for 2.5 s (half the takeover time): b is cut off, before c looks gone.
  EXPECT_FALSE(b.Isolated(2400));
  EXPECT_TRUE(b.Isolated(2500));
  // The recorder spoke last, after c: when c has been silent for 5 s, b takes nothing over.
  b.OnHeartbeat(Heartbeat("recorder", {}, 0, "recorder"), 900);
  EXPECT_TRUE(b.Decide(known, {for_b}, 5100).acquire.empty());
  EXPECT_EQ(b.OwnerOf(for_c, 5100), "kriging-b");  // c looks gone, yet is not taken
  EXPECT_FALSE(b.MayPublish(for_b, 19000));        // readings may be arriving again: hold them
  // Heard again (c's claim not yet): b holds its maps for the rejoin hold.
  b.OnHeartbeat(Heartbeat("recorder", {}, 0, "recorder"), 20000);
  EXPECT_FALSE(b.Isolated(20000));
  EXPECT_FALSE(b.MayPublish(for_b, 21000));
  EXPECT_TRUE(b.MayPublish(for_b, 22000));
}

TEST(SessionOwnership, WithTakeoverOffASilentPeerKeepsItsSessions) {
  std::string for_b, for_c;
  SplitSessions(&for_b, &for_c);
  OwnershipOptions options = For("kriging-c");
  options.takeover_after_ms = 0;
  SessionOwnership c(options);
  c.OnHeartbeat(Heartbeat("kriging-b", {for_b}), 0);
  EXPECT_EQ(c.Decide({for_b, for_c}, {for_c}, 600000).acquire.size(), 0u);
  EXPECT_EQ(c.OwnerOf(for_b, 600000), "kriging-b");
}

TEST(SessionOwnership, ARestartedPeerReplacesItsEarlierIncarnation) {
  SessionOwnership c(For("kriging-c"));
  c.OnHeartbeat(Heartbeat("kriging-b", {"x"}), 0);
  msg::ServiceStatus again = Heartbeat("kriging-b", {});
  again.service_id("kriging-b@host:2");
  c.OnHeartbeat(again, 100);
  EXPECT_EQ(c.LivePeers(100), std::vector<std::string>{"kriging-b"});
  EXPECT_TRUE(c.MayPublish("x", 100));  // the old claim went with the old process
  EXPECT_EQ(SessionOwnership::InstanceOf("kriging-b@host:2"), "kriging-b");
}

// Sessions shared out over the instances heard on ServiceStatus.
KrigingSessionsOptions Rendezvous() {
  KrigingSessionsOptions options;
  options.assignment = Assignment::kRendezvous;
  return options;
}

TEST(KrigingSessions, AStandbyKeepsReadingsAndATakeoverContinuesTheVersions) {
  const KrigingSessionsOptions options = Rendezvous();
  KrigingSessions standby(options);
  const session::SessionSpec spec = TestSpec("s1");
  ASSERT_TRUE(standby.OnConfig(session::ConfigFromSpec(spec), 0).ok());
  for (uint32_t k = 1; k <= 6; ++k)
    EXPECT_EQ(standby.OnMeasurement(TestReading(spec, "a", k, k, k, 0.1 * k), 0),
              Outcome::kAccepted);
  EXPECT_FALSE(standby.Serves("s1"));
  EXPECT_TRUE(standby.Flush(0).empty());  // kept, not kriged
  // The owner's last map counted 5 readings, version 9; ours counts 6.
  standby.OnMapSeen("s1", 9, 5);
  ASSERT_TRUE(standby.Acquire("s1", 8, 4));
  auto maps = standby.Flush(0);
  ASSERT_EQ(maps.size(), 1u);
  EXPECT_EQ(maps[0].version(), 9u + options.takeover_version_gap + 1);
  EXPECT_EQ(maps[0].measurement_count(), 6u);

  // Handed back: nothing published, the readings still kept.
  standby.Release("s1");
  standby.OnMeasurement(TestReading(spec, "a", 7, 7, 7, 0.7), 0);
  EXPECT_TRUE(standby.Flush(0).empty());
  EXPECT_EQ(standby.accepted_readings("s1"), 7u);
  const auto claims = standby.Claims();
  ASSERT_EQ(claims.size(), 1u);
  EXPECT_FALSE(claims[0].owned);
  EXPECT_EQ(claims[0].map_version, maps[0].version());
}

TEST(KrigingSessions, ANewOwnerPublishesNothingTheTopicAlreadyHasAndHoldsWhenTold) {
  KrigingSessions k(Rendezvous());
  const session::SessionSpec spec = TestSpec("s1");
  ASSERT_TRUE(k.OnConfig(session::ConfigFromSpec(spec), 0).ok());
  for (uint32_t n = 1; n <= 4; ++n) k.OnMeasurement(TestReading(spec, "a", n, n, n, 0.1 * n), 0);
  // The previous owner's last map already counted all four: no map until a fifth.
  ASSERT_TRUE(k.Acquire("s1", 3, 4));
  EXPECT_TRUE(k.Flush(0).empty());
  k.OnMeasurement(TestReading(spec, "a", 5, 5, 5, 0.5), 0);
  EXPECT_TRUE(k.Flush(0, [](const std::string&) { return false; }).empty());  // held back
  auto maps = k.Flush(0, [](const std::string&) { return true; });
  ASSERT_EQ(maps.size(), 1u);
  EXPECT_EQ(maps[0].version(), 3u + Rendezvous().takeover_version_gap + 1);
  EXPECT_EQ(maps[0].measurement_count(), 5u);
  EXPECT_FALSE(k.Acquire("unknown", 0, 0));
}

}  // namespace
}  // namespace bionic::kriging
