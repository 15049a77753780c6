// The kriging service's logic without DDS: validation, deduplication, coalescing, shards.
#include "kriging/kriging_sessions.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <map>
#include <mutex>

#include "dds/cdr_codec.h"
#include "services/test_session.h"
#include "session/map_patch.h"

namespace bionic::kriging {
namespace {

using testing::TestReading;
using testing::TestSpec;

TEST(KrigingSessions, CoalescesABurstIntoOneMapWithATriggerPerAgent) {
  KrigingSessions sessions({});
  const session::SessionSpec spec = TestSpec("s1");
  ASSERT_TRUE(sessions.OnConfig(session::ConfigFromSpec(spec), 0).ok());
  for (uint32_t k = 1; k <= 3; ++k) {
    EXPECT_EQ(sessions.OnMeasurement(TestReading(spec, "a", k, k, 2, 0.1 * k), 0),
              Outcome::kAccepted);
    EXPECT_EQ(sessions.OnMeasurement(TestReading(spec, "b", k, 10, k, 0.2), 0), Outcome::kAccepted);
  }
  const std::vector<msg::MapEstimate> maps = sessions.Flush(0);
  ASSERT_EQ(maps.size(), 1u);
  const msg::MapEstimate& map = maps.front();
  EXPECT_EQ(map.measurement_count(), 6u);
  EXPECT_EQ(map.version(), 1u);
  EXPECT_FALSE(map.provisional());
  EXPECT_EQ(map.estimate().size(), 400u);
  ASSERT_EQ(map.triggers().size(), 2u);  // the newest reading of each agent
  for (const msg::MapTrigger& t : map.triggers()) EXPECT_EQ(t.agent_seq(), 3u);
  EXPECT_TRUE(sessions.Flush(0).empty());  // nothing new, no map
  // The next map names both agents again, though only one has a new reading: a reader that
  // missed a version still learns every agent's newest reading.
  EXPECT_EQ(sessions.OnMeasurement(TestReading(spec, "a", 4, 5, 5, 0.3), 0), Outcome::kAccepted);
  const std::vector<msg::MapEstimate> next = sessions.Flush(0);
  ASSERT_EQ(next.size(), 1u);
  ASSERT_EQ(next[0].triggers().size(), 2u);
  EXPECT_EQ(next[0].triggers()[0].agent_id(), "a");
  EXPECT_EQ(next[0].triggers()[0].agent_seq(), 4u);
  EXPECT_DOUBLE_EQ(next[0].triggers()[0].east_m(), spec.grid.CentreX(5));
  EXPECT_EQ(next[0].triggers()[1].agent_seq(), 3u);
}

TEST(KrigingSessions, RejectsBadReadingsAndCountsThem) {
  KrigingSessions sessions({});
  const session::SessionSpec spec = TestSpec("s1");
  ASSERT_TRUE(sessions.OnConfig(session::ConfigFromSpec(spec), 0).ok());
  msg::Measurement nan = TestReading(spec, "a", 1, 1, 1, std::nan(""));
  msg::Measurement outside = TestReading(spec, "a", 2, 1, 1, 0.3);
  outside.position().east_m(-5.0);
  msg::Measurement too_high = TestReading(spec, "a", 3, 1, 1, 5.0);
  msg::Measurement no_id = TestReading(spec, "a", 4, 1, 1, 0.3);
  no_id.measurement_id("");
  session::Rejection why;
  EXPECT_EQ(sessions.OnMeasurement(nan, 0, &why), Outcome::kRejected);
  EXPECT_EQ(why, session::Rejection::kNotFinite);
  EXPECT_EQ(sessions.OnMeasurement(outside, 0, &why), Outcome::kRejected);
  EXPECT_EQ(why, session::Rejection::kOutsideGrid);
  EXPECT_EQ(sessions.OnMeasurement(too_high, 0, &why), Outcome::kRejected);
  EXPECT_EQ(why, session::Rejection::kOutOfRange);
  EXPECT_EQ(sessions.OnMeasurement(no_id, 0, &why), Outcome::kRejected);
  EXPECT_EQ(sessions.counters().at("rejected_not_finite"), 1u);
  EXPECT_EQ(sessions.counters().at("rejected_outside_grid"), 1u);
  EXPECT_EQ(sessions.counters().at("rejected_out_of_range"), 1u);
  EXPECT_EQ(sessions.counters().at("rejected_malformed"), 1u);
  EXPECT_EQ(sessions.accepted_readings("s1"), 0u);
  EXPECT_TRUE(sessions.Flush(0).empty());
}

TEST(KrigingSessions, DuplicatesAndReplaysAreStoredOnce) {
  KrigingSessions sessions({});
  const session::SessionSpec spec = TestSpec("s1");
  ASSERT_TRUE(sessions.OnConfig(session::ConfigFromSpec(spec), 0).ok());
  const msg::Measurement m = TestReading(spec, "a", 1, 3, 3, 0.3);
  EXPECT_EQ(sessions.OnMeasurement(m, 0), Outcome::kAccepted);
  msg::Measurement retry = m;
  retry.published_unix_ms(m.published_unix_ms() + 5000);  // republished later: same reading
  EXPECT_EQ(sessions.OnMeasurement(retry, 0), Outcome::kDuplicate);
  msg::Measurement conflict = m;
  conflict.value(0.6);
  EXPECT_EQ(sessions.OnMeasurement(conflict, 0), Outcome::kConflictingDuplicate);
  EXPECT_EQ(sessions.accepted_readings("s1"), 1u);
  const auto maps = sessions.Flush(0);
  ASSERT_EQ(maps.size(), 1u);
  EXPECT_EQ(maps.front().measurement_count(), 1u);
  EXPECT_TRUE(maps.front().provisional());  // fewer than three readings
  EXPECT_DOUBLE_EQ(maps.front().estimate()[0], 0.3);
}

TEST(KrigingSessions, ReadingsWaitForTheirSessionThenExpire) {
  KrigingSessionsOptions options;
  options.pending_timeout_ms = 1000;
  KrigingSessions sessions(options);
  const session::SessionSpec early = TestSpec("early"), never = TestSpec("never");
  EXPECT_EQ(sessions.OnMeasurement(TestReading(early, "a", 1, 1, 1, 0.2), 0), Outcome::kPending);
  EXPECT_EQ(sessions.OnMeasurement(TestReading(never, "a", 1, 1, 1, 0.2), 0), Outcome::kPending);
  // Expiring nothing leaves waiting readings intact (they must not be emptied in place).
  sessions.ExpirePending(500);
  ASSERT_TRUE(sessions.OnConfig(session::ConfigFromSpec(early), 500).ok());
  EXPECT_EQ(sessions.accepted_readings("early"), 1u);
  EXPECT_EQ(sessions.counters().count("rejected_malformed"), 0u);
  sessions.ExpirePending(2000);
  EXPECT_EQ(sessions.counters().at("rejected_unknown_session"), 1u);
  EXPECT_EQ(sessions.counters().at("pending"), 0u);
}

TEST(KrigingSessions, ShardsSplitSessionsAndVersionsContinue) {
  KrigingSessionsOptions zero, one;
  zero.shards = one.shards = 2;
  one.shard = 1;
  KrigingSessions a(zero), b(one);
  int served = 0;
  for (const char* id : {"alpha", "beta", "gamma", "delta", "epsilon"}) {
    EXPECT_NE(a.Serves(id), b.Serves(id)) << id;
    served += a.Serves(id);
  }
  EXPECT_GT(served, 0);
  EXPECT_LT(served, 5);
  // After a restart the versions continue from what the topic carried.
  KrigingSessions restarted({});
  const session::SessionSpec spec = TestSpec("s1");
  restarted.OnMapSeen("s1", 41);
  ASSERT_TRUE(restarted.OnConfig(session::ConfigFromSpec(spec), 0).ok());
  restarted.OnMeasurement(TestReading(spec, "a", 1, 1, 1, 0.2), 0);
  EXPECT_EQ(restarted.Flush(0).front().version(), 42u);
}

TEST(KrigingSessions, AMapOutnumberedByAReaderWithFewerReadingsGoesOutAgainAboveIt) {
  // A restarted instance numbered its maps from the recorder's last stored one (v2), below the
  // map the gateway holds (v7, 3 readings, from the instance before): the gateway dropped ours.
  KrigingSessions sessions({});
  const session::SessionSpec spec = TestSpec("s1");
  ASSERT_TRUE(sessions.OnConfig(session::ConfigFromSpec(spec), 0).ok());
  sessions.OnMapSeen("s1", 2, 2);
  for (uint32_t k = 1; k <= 5; ++k) {
    ASSERT_EQ(sessions.OnMeasurement(TestReading(spec, "a", k, k, 1, 0.1 * k), 0),
              Outcome::kAccepted);
  }
  auto first = sessions.Flush(0);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].version(), 3u);
  sessions.OnMapSeen("s1", 7, 3);  // the gateway's heartbeat: it holds v7 of 3 readings
  auto again = sessions.Flush(0);
  ASSERT_EQ(again.size(), 1u) << "the map was not published again";
  EXPECT_EQ(again[0].version(), 8u);
  EXPECT_EQ(again[0].measurement_count(), 5u);
  // Once the reader holds ours, or one with as many readings, nothing goes out again.
  sessions.OnMapSeen("s1", 8, 5);
  sessions.OnMapSeen("s1", 6, 3);
  EXPECT_TRUE(sessions.Flush(0).empty());
}

TEST(KrigingSessions, AChangedGridReKrigsEveryReading) {
  KrigingSessions sessions({});
  session::SessionSpec spec = TestSpec("s1");
  ASSERT_TRUE(sessions.OnConfig(session::ConfigFromSpec(spec), 0).ok());
  for (uint32_t k = 1; k <= 5; ++k) sessions.OnMeasurement(TestReading(spec, "a", k, k, k, 0.1), 0);
  ASSERT_EQ(sessions.Flush(0).size(), 1u);
  spec.revision = 2;
  spec.grid.width = spec.grid.height = 30;
  spec.obstacles = fields::ObstacleMask::None(30, 30);
  ASSERT_TRUE(sessions.OnConfig(session::ConfigFromSpec(spec), 0).ok());
  const auto maps = sessions.Flush(0);
  ASSERT_EQ(maps.size(), 1u);
  EXPECT_EQ(maps.front().width_cells(), 30u);
  EXPECT_EQ(maps.front().measurement_count(), 5u);
}

TEST(KrigingSessions, ALargeSessionIsKrigedLocallyAndSaysSoInItsMapAndLoad) {
  KrigingSessionsOptions options;
  options.local.from_readings = 30;
  options.local.neighbourhood.nmax = 12;
  KrigingSessions sessions(options);
  const session::SessionSpec spec = TestSpec("s1");
  ASSERT_TRUE(sessions.OnConfig(session::ConfigFromSpec(spec), 0).ok());
  const auto feed = [&](uint32_t from, uint32_t to) {
    for (uint32_t k = from; k <= to; ++k) {
      const int col = static_cast<int>(k % 20), row = static_cast<int>((k * 7) % 20);
      ASSERT_EQ(sessions.OnMeasurement(TestReading(spec, "a", k, col, row, 0.01 * (k % 13)), 0),
                Outcome::kAccepted);
    }
  };
  feed(1, 29);
  std::vector<msg::MapEstimate> maps = sessions.Flush(0);
  ASSERT_EQ(maps.size(), 1u);
  EXPECT_EQ(maps[0].neighbourhood_nmax(), 0u) << "below the switch: every reading";
  std::vector<KrigingSessions::Load> loads = sessions.Loads();
  ASSERT_EQ(loads.size(), 1u);
  EXPECT_EQ(loads[0].neighbourhood_nmax, 0u);
  const size_t global_bytes = loads[0].memory_bytes;
  EXPECT_GT(global_bytes, 0u);

  feed(30, 40);
  maps = sessions.Flush(0);
  ASSERT_EQ(maps.size(), 1u);
  EXPECT_EQ(maps[0].neighbourhood_nmax(), 12u);
  EXPECT_EQ(maps[0].measurement_count(), 40u);
  for (double v : maps[0].estimate()) EXPECT_TRUE(std::isfinite(v));
  loads = sessions.Loads();
  ASSERT_EQ(loads.size(), 1u);
  EXPECT_EQ(loads[0].session_id, "s1");
  EXPECT_EQ(loads[0].readings, 40u);
  EXPECT_EQ(loads[0].neighbourhood_nmax, 12u);
  EXPECT_GT(loads[0].locations, 0u);
}

TEST(KrigingSessions, AVersionThatChangesFewCellsGoesOutAsAPatchAndWholeLater) {
  KrigingSessionsOptions options;
  options.local.from_readings = 30;
  options.local.neighbourhood.nmax = 8;
  options.full_map_every_ms = 1000;
  // The same readings into two: one with somewhere to put patches, one without.
  KrigingSessions patched(options), whole(options);
  const session::SessionSpec spec = TestSpec("s1", 60);
  std::vector<msg::MapPatch> patches;
  session::MapAssembler assembled;
  // Feeds readings `from`..`to` to both at `now_ms` and flushes both: the patched one's
  // maps, and the other's, which the assembled map must equal.
  const auto feed = [&](uint32_t from, uint32_t to, int64_t now_ms) {
    for (uint32_t k = from; k <= to; ++k) {
      const auto m = TestReading(spec, "a", k, static_cast<int>(k * 7 % 60),
                                 static_cast<int>(k * 13 % 60), 0.01 * (k % 17));
      EXPECT_EQ(patched.OnMeasurement(m, now_ms), Outcome::kAccepted);
      EXPECT_EQ(whole.OnMeasurement(m, now_ms), Outcome::kAccepted);
    }
    patches.clear();
    auto maps = patched.Flush(now_ms, {}, &patches);
    auto reference = whole.Flush(now_ms);
    EXPECT_EQ(reference.size(), 1u);
    for (const msg::MapEstimate& m : maps) assembled.OnMap(m);
    for (const msg::MapPatch& p : patches) assembled.OnPatch(p);
    const msg::MapEstimate* got = assembled.Find("s1");
    EXPECT_TRUE(got != nullptr && !reference.empty() &&
                dds::ToCdr(*got) == dds::ToCdr(reference.back()))
        << "readings " << from << "-" << to;
    return maps;
  };
  for (auto* s : {&patched, &whole})
    ASSERT_TRUE(s->OnConfig(session::ConfigFromSpec(spec), 0).ok());
  EXPECT_EQ(feed(1, 10, 0).size(), 1u) << "the first version is whole";
  EXPECT_TRUE(patches.empty());
  EXPECT_EQ(feed(11, 11, 10).size(), 1u) << "kriged from every reading: every cell changes";
  EXPECT_TRUE(patches.empty());
  EXPECT_EQ(feed(12, 40, 20).size(), 1u) << "the switch to a moving neighbourhood: most cells";
  EXPECT_TRUE(patches.empty());

  // One more reading changes the cells whose 8 nearest it joins: a patch, and no full map
  // until a second after the last.
  EXPECT_TRUE(feed(41, 41, 500).empty());
  ASSERT_EQ(patches.size(), 1u);
  EXPECT_GT(patches[0].cells().size(), 0u);
  EXPECT_LT(patches[0].cells().size(), 3600u / 4);
  EXPECT_EQ(patches[0].base_version(), 3u);
  EXPECT_EQ(patches[0].header().version(), 4u);
  EXPECT_EQ(patches[0].header().measurement_count(), 41u);
  EXPECT_EQ(patched.held_until_ms(), 1020);
  EXPECT_TRUE(patched.has_work());
  EXPECT_TRUE(patched.Flush(1019, {}, &patches).empty());
  // The full map of that version follows; the one without patches made the same.
  const msg::MapEstimate reference = *assembled.Find("s1");
  patches.clear();
  const auto maps = patched.Flush(1020, {}, &patches);
  ASSERT_EQ(maps.size(), 1u);
  EXPECT_TRUE(patches.empty());
  EXPECT_EQ(dds::ToCdr(maps[0]), dds::ToCdr(reference));
  EXPECT_FALSE(patched.has_work());
  EXPECT_FALSE(patched.held_until_ms().has_value());
  EXPECT_EQ(patched.counters().at("map_patches_published"), 1u);
  EXPECT_EQ(patched.counters().at("full_maps_after_patches"), 1u);
}

// Counts the workers' wake-ups of a KrigingSessions, so that a test can wait for the next.
class WakeCounter {
 public:
  explicit WakeCounter(KrigingSessions& sessions) {
    sessions.SetWake([this] {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++wakes_;
      }
      woken_.notify_all();
    });
  }
  // Takes the next wake-up; false if none came within a minute (bounded so that a lost one
  // fails the test instead of hanging it).
  bool Next() {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!woken_.wait_for(lock, std::chrono::minutes(1), [&] { return wakes_ > 0; })) return false;
    --wakes_;
    return true;
  }

 private:
  std::mutex mutex_;
  std::condition_variable woken_;
  int wakes_ = 0;
};

TEST(KrigingSessions, InTheBackgroundEachSessionsMapComesWhenItsUpdateIsDone) {
  // The same readings krig to the same maps whether Flush krigs them or the workers do.
  KrigingSessionsOptions background;
  background.background = true;
  background.max_batch_readings = 64;  // every queued reading in one update, as Flush takes them
  KrigingSessions sync({}), async(background);
  WakeCounter wakes(async);
  const session::SessionSpec big = TestSpec("big", 60), small = TestSpec("small");
  for (KrigingSessions* k : {&sync, &async}) {
    ASSERT_TRUE(k->OnConfig(session::ConfigFromSpec(big), 0).ok());
    ASSERT_TRUE(k->OnConfig(session::ConfigFromSpec(small), 0).ok());
    for (uint32_t i = 1; i <= 40; ++i) {
      const int c = static_cast<int>(i * 7 % 60), r = static_cast<int>(i * 13 % 60);
      k->OnMeasurement(TestReading(big, "a", i, c, r, 0.01 * (i % 17)), 0);
      if (i <= 5) k->OnMeasurement(TestReading(small, "b", i, i, 2 * i, 0.1 * i), 0);
    }
  }
  std::map<std::string, msg::MapEstimate> expected, got;
  for (msg::MapEstimate& m : sync.Flush(0)) expected[m.session_id()] = m;
  ASSERT_EQ(expected.size(), 2u);
  // The first Flush hands both updates over; each map comes out of a later one.
  for (msg::MapEstimate& m : async.Flush(0)) got[m.session_id()] = m;
  while (got.size() < 2) {
    ASSERT_TRUE(wakes.Next());
    ASSERT_TRUE(async.has_work());
    for (msg::MapEstimate& m : async.Flush(0)) {
      EXPECT_EQ(got.count(m.session_id()), 0u) << "one map per update";
      got[m.session_id()] = m;
    }
  }
  for (const auto& [id, map] : expected) {
    EXPECT_EQ(got[id].measurement_count(), map.measurement_count()) << id;
    EXPECT_EQ(got[id].estimate(), map.estimate()) << id;
    EXPECT_EQ(got[id].variance(), map.variance()) << id;
    EXPECT_EQ(got[id].triggers().size(), map.triggers().size()) << id;
  }
  // A reading that arrives while nothing runs starts the next update.
  async.OnMeasurement(TestReading(small, "b", 6, 9, 9, 0.3), 0);
  EXPECT_TRUE(async.has_work());
}

TEST(KrigingSessions, AFloodIsKrigedInBatchesWhoseMapsCountWhatTheyHold) {
  KrigingSessionsOptions options;
  options.background = true;
  options.max_batch_readings = 16;
  options.map_mb_per_s = 0.0;  // every batch's map at once (the next test paces them)
  KrigingSessions sessions(options);
  WakeCounter wakes(sessions);
  const session::SessionSpec spec = TestSpec("s1");
  ASSERT_TRUE(sessions.OnConfig(session::ConfigFromSpec(spec), 0).ok());
  for (uint32_t i = 1; i <= 40; ++i) {
    // Two agents in turn: a's readings are 1, 3, 5, …; b's 2, 4, 6, …
    const std::string agent = i % 2 == 1 ? "a" : "b";
    sessions.OnMeasurement(TestReading(spec, agent, (i + 1) / 2, static_cast<int>(i % 20),
                                       static_cast<int>(i / 2 % 20), 0.01 * (i % 7)),
                           0);
  }
  std::vector<uint32_t> counts;
  for (int round = 0; round < 100 && (counts.empty() || counts.back() < 40); ++round) {
    for (const msg::MapEstimate& m : sessions.Flush(0)) {
      counts.push_back(m.measurement_count());
      // Each map names every agent's newest reading among those it holds, and no later one.
      for (const msg::MapTrigger& t : m.triggers()) {
        EXPECT_EQ(t.agent_seq(), m.measurement_count() / 2) << t.agent_id();
      }
    }
    if (!counts.empty() && counts.back() == 40) break;
    ASSERT_TRUE(sessions.has_work()) << "an update is running or due";
    ASSERT_TRUE(wakes.Next());
  }
  // Half of the 40 waiting, then 16 of the 20 left (half would be fewer), then the last 4.
  EXPECT_EQ(counts, (std::vector<uint32_t>{20, 36, 40}));
  EXPECT_FALSE(sessions.has_work());
}

TEST(KrigingSessions, ASessionsMapsArePacedByTheirBytesAndItsUpdatesStartToEndOnTime) {
  KrigingSessionsOptions options;
  options.background = true;
  options.map_mb_per_s = 1.0;  // 60 × 60 cells: 57,600 bytes, a map at most every 55 ms
  KrigingSessions sessions(options);
  WakeCounter wakes(sessions);
  const session::SessionSpec spec = TestSpec("s1", 60);
  ASSERT_TRUE(sessions.OnConfig(session::ConfigFromSpec(spec), 0).ok());
  uint32_t seq = 0;
  const auto reading = [&](int64_t now_ms) {
    ++seq;
    sessions.OnMeasurement(TestReading(spec, "a", seq, static_cast<int>(seq * 7 % 60),
                                       static_cast<int>(seq * 13 % 60), 0.05 * seq),
                           now_ms);
  };
  // Waits for the update handed over and flushes at `now_ms`: the maps that come out.
  const auto flushed_after_update = [&](int64_t now_ms) {
    EXPECT_TRUE(wakes.Next());
    return sessions.Flush(now_ms);
  };
  for (int i = 0; i < 5; ++i) reading(1000);
  EXPECT_TRUE(sessions.Flush(1000).empty());  // handed over
  // Found done at 1010: this session's updates take 10 ms. The next map may go at 1065.
  auto maps = flushed_after_update(1010);
  ASSERT_EQ(maps.size(), 1u);
  EXPECT_EQ(maps[0].measurement_count(), 5u);

  // The sixth reading's update waits to start until 1055, to end as its map may go out.
  reading(1011);
  EXPECT_TRUE(sessions.Flush(1011).empty());
  EXPECT_EQ(sessions.held_until_ms(), 1055);
  EXPECT_TRUE(sessions.has_work());
  // A seventh that comes meanwhile joins it.
  reading(1030);
  EXPECT_TRUE(sessions.Flush(1054).empty());
  EXPECT_EQ(sessions.held_until_ms(), 1055);
  EXPECT_TRUE(sessions.Flush(1055).empty());  // handed over
  EXPECT_FALSE(sessions.held_until_ms().has_value());
  // Done in 5 ms, early: its map waits for 1065. The estimate falls by a quarter, to 7 ms.
  EXPECT_TRUE(flushed_after_update(1060).empty());
  EXPECT_EQ(sessions.held_until_ms(), 1065);
  maps = sessions.Flush(1065);
  ASSERT_EQ(maps.size(), 1u);
  EXPECT_EQ(maps[0].measurement_count(), 7u);
  EXPECT_FALSE(sessions.has_work());

  reading(1070);
  EXPECT_TRUE(sessions.Flush(1070).empty());
  EXPECT_EQ(sessions.held_until_ms(), 1120 - 7);
  EXPECT_TRUE(sessions.Flush(1113).empty());  // handed over
  // Done in 17 ms, later than expected: its map goes at once, 10 ms after its slot, and the
  // estimate rises to 17 ms.
  maps = flushed_after_update(1130);
  ASSERT_EQ(maps.size(), 1u);
  EXPECT_EQ(maps[0].measurement_count(), 8u);
  reading(1131);
  EXPECT_TRUE(sessions.Flush(1131).empty());
  EXPECT_EQ(sessions.held_until_ms(), 1185 - 17);
}

}  // namespace
}  // namespace bionic::kriging
