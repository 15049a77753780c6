// The recorder's logic without DDS: what is stored, what is mirrored, and that every failure is
// counted and reported rather than lost.
#include "recorder/recorder.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "services/test_session.h"
#include "store/sqlite.h"
#include "support/temp_dir.h"

namespace bionic::recorder {
namespace {

namespace fs = std::filesystem;

struct Fixture {
  Fixture() {
    dir = testing::TestTempDir("bionic_recorder");
    auto opened = store::SessionStore::Open((dir / "store.sqlite").string());
    EXPECT_TRUE(opened.ok());
    db = std::make_unique<store::SessionStore>(std::move(opened).value());
  }
  fs::path dir;
  std::unique_ptr<store::SessionStore> db;
};

TEST(Recorder, ReadingsAreMirroredAlsoWhenRepeatedOtherTopicsOnlyWhenNew) {
  Fixture f;
  Recorder recorder(f.db.get());
  const SampleOrigin origin{"gateway.1", 1, 2};
  EXPECT_TRUE(recorder.Record(testing::IdOnlyReading("r-1"), origin));
  // A gateway's republished reading: stored once, mirrored again (it confirms it).
  EXPECT_TRUE(recorder.Record(testing::IdOnlyReading("r-1"), origin));
  msg::GoalAssignment goal;
  goal.session_id("s-1");
  goal.agent_id("a1");
  goal.seq(1);
  EXPECT_TRUE(recorder.Record(goal, origin));
  EXPECT_FALSE(recorder.Record(goal, origin));
  msg::AgentState state;
  state.session_id("s-1");
  state.agent_id("a1");
  EXPECT_FALSE(recorder.Record(state, origin));  // stored, never mirrored
  ASSERT_TRUE(recorder.Flush().ok());
  EXPECT_EQ(recorder.counters().at("readings_stored"), 1u);
  EXPECT_EQ(recorder.counters().at("goals_stored"), 1u);
  // The repeat is the same raw sample too: stored once.
  EXPECT_EQ(recorder.counters().at("samples_Measurement"), 1u);
  EXPECT_EQ(recorder.counters().count("store_errors"), 0u);
  EXPECT_TRUE(recorder.problem().empty());
  auto rows = f.db->Readings("s-1");
  ASSERT_TRUE(rows.ok());
  EXPECT_EQ(rows->size(), 1u);
}

TEST(Recorder, AFailedStoreOrMirrorIsCountedAndReported) {
  Fixture f;
  Recorder recorder(f.db.get());
  // The goals table gone (as a corrupt or foreign file would be): that row fails, the raw
  // sample is still kept, and the failure is counted and named.
  auto other = store::Database::Open((f.dir / "store.sqlite").string());
  ASSERT_TRUE(other.ok());
  ASSERT_TRUE(other->Exec("DROP TABLE goals").ok());
  msg::GoalAssignment goal;
  goal.session_id("s-1");
  goal.agent_id("a1");
  goal.seq(1);
  EXPECT_FALSE(recorder.Record(goal, SampleOrigin{"planner.1", 1, 2}));
  ASSERT_TRUE(recorder.Flush().ok());
  EXPECT_EQ(recorder.counters().at("store_errors"), 1u);
  EXPECT_EQ(recorder.counters().at("samples_GoalAssignment"), 1u);
  EXPECT_NE(recorder.problem().find("GoalAssignment s-1/a1"), std::string::npos)
      << recorder.problem();
  recorder.MirrorFailed("Measurement", Status::Unavailable("writer history full"));
  EXPECT_EQ(recorder.counters().at("mirror_errors"), 1u);
  EXPECT_NE(recorder.problem().find("writer history full"), std::string::npos);
  // The heartbeat says the store is failing (the gateway's health is degraded by it) until a
  // whole batch is written again.
  const auto failing = [&recorder] {
    for (const msg::Counter& c : recorder.Heartbeat("recorder-1", "store.sqlite").counters()) {
      if (c.name() == "store_failing") return c.value() != 0;
    }
    return false;
  };
  EXPECT_TRUE(failing());
  recorder.Record(testing::IdOnlyReading("r-ok"), SampleOrigin{"gateway.1", 1, 2});
  ASSERT_TRUE(recorder.Flush().ok());
  EXPECT_FALSE(failing());
}

TEST(Recorder, ActiveSessionsAreWhatARestartRepublishes) {
  Fixture f;
  Recorder recorder(f.db.get());
  msg::SessionConfig active, ended;
  active.session_id("s-1");
  active.active(true);
  ended.session_id("s-2");
  ended.active(false);
  recorder.Record(active, SampleOrigin{});
  recorder.Record(ended, SampleOrigin{});
  recorder.Record(testing::IdOnlyReading("r-1"), SampleOrigin{});
  msg::Measurement late = testing::IdOnlyReading("r-2");
  late.session_id("s-2");
  recorder.Record(late, SampleOrigin{});
  ASSERT_TRUE(recorder.Flush().ok());
  auto state = recorder.ActiveSessions();
  ASSERT_TRUE(state.ok()) << state.status().ToString();
  ASSERT_EQ(state->configs.size(), 1u);
  EXPECT_EQ(state->configs[0].session_id(), "s-1");
  ASSERT_EQ(state->readings.size(), 1u);
  EXPECT_EQ(state->readings[0].measurement_id(), "r-1");
  EXPECT_EQ(recorder.counters().at("republished_readings"), 1u);
}

}  // namespace
}  // namespace bionic::recorder
