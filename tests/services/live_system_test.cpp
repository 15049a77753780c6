// The live loop as separate processes on a private DDS domain: recorder, kriging, planner and
// simulated agents, each a `bionic` subcommand. The test process creates the session and
// watches the topics. Every wait is for an observable condition, with a generous deadline.
#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>

#include "core/subprocess.h"
#include "dds/cdr_codec.h"
#include "dds/participant.h"
#include "dds/wakeup.h"
#include "fields/fbm.h"
#include "metrics/map_metrics.h"
#include "services/test_session.h"
#include "session/map_patch.h"
#include "store/session_store.h"
#include "support/dds_test_options.h"

namespace bionic {
namespace {

namespace fs = std::filesystem;
using dds::Millis;

class LiveSystem {
 public:
  LiveSystem(int domain, const std::string& name) : domain_(domain) {
    dir_ = fs::path(::testing::TempDir()) / ("bionic_live_" + name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    auto participant = dds::Participant::Create(testing::TestDdsOptions(domain, "observer"));
    EXPECT_TRUE(participant.ok()) << participant.status().ToString();
    participant_ = std::move(participant).value();
    configs_ = std::move(participant_->CreateWriter<msg::SessionConfig>()).value();
    raw_readings_ = std::move(participant_->CreateWriter<msg::Measurement>()).value();
    maps_ = std::move(participant_->CreateReader<msg::MapEstimate>()).value();
    patches_ = std::move(participant_->CreateReader<msg::MapPatch>()).value();
    // Every goal, not only each agent's newest: a restarted planner answers what its
    // predecessor left unanswered and then the next reading, two goals in a few milliseconds.
    goals_ = std::move(participant_->CreateReader<msg::GoalAssignment>(dds::ReaderRole::kArchive))
                 .value();
    readings_ = std::move(participant_->CreateReader<msg::Measurement>()).value();
    statuses_ = std::move(participant_->CreateReader<msg::ServiceStatus>()).value();
    for (auto* r : {static_cast<void*>(maps_.get())}) (void)r;
    maps_->SetDataCallback(wakeup_.Callback());
    patches_->SetDataCallback(wakeup_.Callback());
    goals_->SetDataCallback(wakeup_.Callback());
    readings_->SetDataCallback(wakeup_.Callback());
    statuses_->SetDataCallback(wakeup_.Callback());
  }
  ~LiveSystem() {
    for (auto& [name, p] : processes_) {
      if (p && p->running()) p->Stop(SIGTERM, std::chrono::seconds(10));
    }
  }

  std::string store() const { return (dir_ / "store.sqlite").string(); }

  Subprocess& Start(const std::string& name, std::vector<std::string> args) {
    args.insert(args.begin(), BIONIC_EXE);
    auto& slot = processes_[name];
    slot = std::make_unique<Subprocess>(
        args,
        std::vector<std::string>{"BIONIC_DOMAIN_ID=" + std::to_string(domain_),
                                 "BIONIC_DDS_LOCALHOST=1"},
        (dir_ / (name + ".log")).string());
    EXPECT_TRUE(slot->started()) << name;
    return *slot;
  }
  Subprocess& process(const std::string& name) { return *processes_.at(name); }
  void Kill(const std::string& name) { processes_.at(name)->Stop(SIGKILL); }
  int Stop(const std::string& name) { return processes_.at(name)->Stop(SIGTERM); }

  void StartCore() {
    Start("recorder", {"recorder", "--store", store()});
    Start("kriging", {"kriging", "--id", "kriging-a"});
    Start("planner", {"planner", "--agent-timeout", "30"});
  }

  void Publish(const session::SessionSpec& spec) {
    msg::SessionConfig config = session::ConfigFromSpec(spec);
    ASSERT_TRUE(configs_->Write(config).ok());
  }
  void Inject(const msg::Measurement& m) { ASSERT_TRUE(raw_readings_->Write(m).ok()); }
  std::string Matches() const {
    return "configs→" + std::to_string(configs_->matched_readers()) + " readings→" +
           std::to_string(raw_readings_->matched_readers()) + " maps←" +
           std::to_string(maps_->matched_writers()) + " status←" +
           std::to_string(statuses_->matched_writers());
  }

  // Takes whatever arrived into the observed state.
  void Pump() {
    for (auto& s : maps_->Take()) {
      if (!s.meta.valid_data) continue;
      auto& latest = latest_map_[s.data.session_id()];
      producers_[s.data.session_id()].insert(s.data.producer());
      if (s.data.version() > latest.version()) latest = s.data;
      maps_seen_.push_back({s.data.session_id(), s.data.version(), s.data.measurement_count(),
                            s.data.producer(), s.meta.writer_guid});
      assembled_.OnMap(s.data);
    }
    for (auto& s : patches_->Take()) {
      if (!s.meta.valid_data) continue;
      ++patches_seen_;
      assembled_.OnPatch(std::move(s.data));
    }
    for (auto& s : goals_->Take()) {
      if (!s.meta.valid_data) continue;
      auto& g = goals_by_agent_[s.data.session_id() + "/" + s.data.agent_id()];
      g.insert(s.data.seq());
    }
    for (auto& s : readings_->Take()) {
      if (!s.meta.valid_data) continue;
      if (reading_ids_[s.data.session_id()].insert(s.data.measurement_id()).second)
        reading_values_[s.data.session_id()].push_back(s.data.value());
    }
    for (auto& s : statuses_->Take()) {
      if (!s.meta.valid_data) continue;
      std::map<std::string, uint64_t> counters;
      for (const auto& c : s.data.counters()) counters[c.name()] = c.value();
      status_by_kind_[s.data.kind()] = counters;
      sessions_by_kind_[s.data.kind()] =
          std::set<std::string>(s.data.sessions().begin(), s.data.sessions().end());
    }
  }
  // Pumps until `done` holds or `timeout` passes; returns whether it holds.
  template <typename Predicate>
  bool WaitUntil(const Predicate& done, std::chrono::seconds timeout = std::chrono::seconds(60)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      Pump();
      if (done()) return true;
      if (std::chrono::steady_clock::now() > deadline) return false;
      wakeup_.Wait(Millis(200));
    }
  }

  struct MapSeen {
    std::string session;
    uint64_t version;
    uint32_t count;
    std::string producer;
    std::string writer;  // the kriging service, or the recorder's mirror
  };
  std::map<std::string, msg::MapEstimate> latest_map_;  // the full maps only
  session::MapAssembler assembled_;                     // full maps and patches
  size_t patches_seen_ = 0;
  std::map<std::string, std::set<std::string>> producers_;
  std::vector<MapSeen> maps_seen_;
  std::map<std::string, std::set<uint64_t>> goals_by_agent_;
  std::map<std::string, std::set<std::string>> reading_ids_;
  std::map<std::string, std::vector<double>> reading_values_;  // each reading once, as it came
  std::map<std::string, std::map<std::string, uint64_t>> status_by_kind_;
  std::map<std::string, std::set<std::string>> sessions_by_kind_;

  uint64_t Counter(const std::string& kind, const std::string& name) {
    auto k = status_by_kind_.find(kind);
    if (k == status_by_kind_.end()) return 0;
    auto c = k->second.find(name);
    return c == k->second.end() ? 0 : c->second;
  }
  size_t GoalsFor(const std::string& key) {
    auto f = goals_by_agent_.find(key);
    return f == goals_by_agent_.end() ? 0 : f->second.size();
  }
  uint64_t MapVersion(const std::string& session) {
    auto f = latest_map_.find(session);
    return f == latest_map_.end() ? 0 : f->second.version();
  }

 private:
  int domain_;
  fs::path dir_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Writer<msg::SessionConfig>> configs_;
  std::unique_ptr<dds::Writer<msg::Measurement>> raw_readings_;
  std::unique_ptr<dds::Reader<msg::MapEstimate>> maps_;
  std::unique_ptr<dds::Reader<msg::MapPatch>> patches_;
  std::unique_ptr<dds::Reader<msg::GoalAssignment>> goals_;
  std::unique_ptr<dds::Reader<msg::Measurement>> readings_;
  std::unique_ptr<dds::Reader<msg::ServiceStatus>> statuses_;
  dds::Wakeup wakeup_;
  std::map<std::string, std::unique_ptr<Subprocess>> processes_;
};

std::vector<std::string> SimArgs(const std::string& session, int agents, const std::string& prefix,
                                 const std::string& seed = "7") {
  return {"simagent", "--session",   session,  "--agents", std::to_string(agents),
          "--prefix", prefix,        "--seed", seed,       "--time-scale",
          "25",       "--gps-noise", "0.3"};
}

// Publishes `spec`, starts the core services and `agents` simulated agents (sim-1 …) in it.
void StartWithSimAgents(LiveSystem& live, const session::SessionSpec& spec, int agents) {
  live.Publish(spec);
  live.StartCore();
  live.Start("simagent", SimArgs(spec.session_id, agents, "sim"));
}

TEST(LiveSystem, FourAgentsGetGoalsMapsRiseAndTheMapImproves) {
  LiveSystem live(111, "loop");
  const session::SessionSpec spec = testing::TestSpec("loop");
  StartWithSimAgents(live, spec, 4);

  // The truth the agents sample: the fBm field of seed 7, over the session's value range.
  fields::FbmOptions fbm;
  fbm.width = fbm.height = 20;
  auto field = fields::FractionalBrownianField(fbm, 7);
  ASSERT_TRUE(field.ok());
  std::vector<double> truth;
  for (double v : field->values)
    truth.push_back(spec.value_min + v * (spec.value_max - spec.value_min));
  const metrics::MapScorer scorer(truth);

  ASSERT_TRUE(live.WaitUntil([&] {
    const auto m = live.latest_map_.find("loop");
    return m != live.latest_map_.end() && !m->second.provisional() &&
           m->second.measurement_count() >= 6;
  })) << "no kriged map";
  const metrics::MapScore early = scorer.Score(live.latest_map_["loop"].estimate());
  const uint32_t early_count = live.latest_map_["loop"].measurement_count();
  ASSERT_TRUE(live.WaitUntil([&] {
    bool all = true;
    for (int a = 1; a <= 4; ++a) all &= live.GoalsFor("loop/sim-" + std::to_string(a)) >= 8;
    return all && live.latest_map_["loop"].measurement_count() >= 80;
  })) << "agents did not all get goals";
  const metrics::MapScore late = scorer.Score(live.latest_map_["loop"].estimate());
  const uint32_t late_count = live.latest_map_["loop"].measurement_count();
  // The first kriged map seen holds 6 to about 30 readings, as the services' timing goes; the
  // later one at least 80. It is better than that one, and better than what the readings say
  // without kriging: their mean everywhere. Which readings the agents took depends on timing,
  // and with them the variogram: the empirical one ends at a third of the diagonal, so a short
  // range with a low sill fits it about as well as the long one and gives a map several times
  // worse. Against the field's own mean such a map can lose; against the readings' mean, which
  // score-biased sampling pulls towards the high values, it does not.
  EXPECT_LT(late.sse, early.sse) << "readings in the maps: " << early_count << ", " << late_count;
  EXPECT_GE(late.ca[0], early.ca[0])
      << "readings in the maps: " << early_count << ", " << late_count;
  const std::vector<double>& taken = live.reading_values_["loop"];
  ASSERT_GE(taken.size(), late_count);
  double mean = 0.0;
  for (size_t i = 0; i < late_count; ++i) mean += taken[i] / late_count;
  const metrics::MapScore flat = scorer.Score(std::vector<double>(truth.size(), mean));
  EXPECT_LT(late.sse, flat.sse) << "readings in the late map: " << late_count;
  // From each writer, versions only rise and no map counts fewer readings than the one before.
  std::map<std::string, std::pair<uint64_t, uint32_t>> previous;
  for (const auto& m : live.maps_seen_) {
    auto& [version, count] = previous[m.writer];
    EXPECT_GT(m.version, version);
    EXPECT_GE(m.count, count);
    version = m.version;
    count = m.count;
  }
  EXPECT_EQ(previous.size(), 2u);  // the kriging service and the recorder's mirror
  EXPECT_EQ(live.Stop("simagent"), 0);
}

TEST(LiveSystem, ABigSessionsMapsTravelAsPatchesThatAddUpToItsFullMap) {
  LiveSystem live(173, "patches");
  const session::SessionSpec spec = testing::TestSpec("patches", 60);
  live.Publish(spec);
  live.Start("kriging", {"kriging", "--id", "kriging-p", "--local-from", "20", "--nmax", "8"});
  const auto reading = [&](uint32_t k) {
    live.Inject(testing::TestReading(spec, "a", k, static_cast<int>(k * 7 % 60),
                                     static_cast<int>(k * 13 % 60), 0.01 * (k % 17)));
  };
  const auto assembled_count = [&] {
    const msg::MapEstimate* map = live.assembled_.Find("patches");
    return map == nullptr ? 0u : map->measurement_count();
  };
  for (uint32_t k = 1; k <= 40; ++k) reading(k);
  ASSERT_TRUE(live.WaitUntil([&] { return assembled_count() >= 40; })) << live.Matches();
  // One at a time, each its own version: in a moving neighbourhood a reading changes the cells
  // around it, so the versions go out as patches.
  for (uint32_t k = 41; k <= 60; ++k) {
    reading(k);
    ASSERT_TRUE(live.WaitUntil([&] { return assembled_count() >= k; })) << k;
  }
  ASSERT_TRUE(
      live.WaitUntil([&] { return live.Counter("kriging", "map_patches_published") >= 10; }));
  EXPECT_GE(live.patches_seen_, 10u);
  // The full map of the newest version follows within seconds, and what the patches made of
  // the earlier full maps is it, bit for bit.
  const uint64_t newest = live.assembled_.Find("patches")->version();
  ASSERT_TRUE(live.WaitUntil([&] { return live.MapVersion("patches") >= newest; }));
  EXPECT_EQ(live.latest_map_["patches"].measurement_count(), 60u);
  EXPECT_EQ(live.MapVersion("patches"), newest);
  EXPECT_EQ(dds::ToCdr(live.latest_map_["patches"]), dds::ToCdr(*live.assembled_.Find("patches")));
  EXPECT_EQ(live.assembled_.refused_patches(), 0u);
}

TEST(LiveSystem, KilledKrigingRebuildsFromTheRecorderAndCountsEveryReading) {
  LiveSystem live(112, "kriging_restart");
  const session::SessionSpec spec = testing::TestSpec("krs");
  StartWithSimAgents(live, spec, 3);
  ASSERT_TRUE(live.WaitUntil([&] { return live.latest_map_["krs"].measurement_count() >= 30; }));
  // Stop the agents, so the readings the new instance must count are fixed, and so that only
  // the recorder still holds them on DDS.
  EXPECT_EQ(live.Stop("simagent"), 0);
  ASSERT_TRUE(live.WaitUntil([&] {
    return live.Counter("recorder", "readings_stored") == live.reading_ids_["krs"].size() &&
           live.latest_map_["krs"].measurement_count() == live.reading_ids_["krs"].size();
  })) << "stored "
      << live.Counter("recorder", "readings_stored") << ", seen " << live.reading_ids_["krs"].size()
      << ", mapped " << live.latest_map_["krs"].measurement_count();
  const size_t readings = live.reading_ids_["krs"].size();
  live.Kill("kriging");
  live.Start("kriging2", {"kriging", "--id", "kriging-b"});
  // Rebuilt, it holds only what the newest map on the topic holds, and publishes nothing until
  // something new arrives (the reading waits in our writer's history until it matches).
  live.Inject(testing::TestReading(spec, "late", 1, 2, 3, 0.4));
  ASSERT_TRUE(live.WaitUntil([&] { return live.producers_["krs"].count("kriging-b") > 0; }));
  for (const auto& m : live.maps_seen_) {
    if (m.producer == "kriging-b") {
      EXPECT_EQ(m.count, readings + 1);  // its first map counts every reading
      break;
    }
  }
  // Its versions continue after the old instance's.
  uint64_t old_max = 0, new_min = UINT64_MAX;
  for (const auto& m : live.maps_seen_) {
    if (m.producer == "kriging-a") old_max = std::max(old_max, m.version);
    if (m.producer == "kriging-b") new_min = std::min(new_min, m.version);
  }
  EXPECT_GT(new_min, old_max);
}

TEST(LiveSystem, KilledPlannerRestartsWhereItStopped) {
  LiveSystem live(113, "planner_restart");
  const session::SessionSpec spec = testing::TestSpec("prs");
  StartWithSimAgents(live, spec, 2);
  ASSERT_TRUE(live.WaitUntil(
      [&] { return live.GoalsFor("prs/sim-1") >= 5 && live.GoalsFor("prs/sim-2") >= 5; }));
  live.Kill("planner");
  live.Pump();
  const uint64_t before = *live.goals_by_agent_["prs/sim-1"].rbegin();
  live.Start("planner2", {"planner", "--agent-timeout", "30"});
  // The agents keep being answered, with goal numbers that continue.
  ASSERT_TRUE(
      live.WaitUntil([&] { return *live.goals_by_agent_["prs/sim-1"].rbegin() >= before + 5; }));
  const std::set<uint64_t>& seqs = live.goals_by_agent_["prs/sim-1"];
  EXPECT_EQ(seqs.size(), static_cast<size_t>(*seqs.rbegin() - *seqs.begin() + 1))
      << "goal numbers skipped or restarted";
}

TEST(LiveSystem, KilledRecorderMissesNothingAfterItsRestart) {
  LiveSystem live(114, "recorder_restart");
  const session::SessionSpec spec = testing::TestSpec("rrs");
  StartWithSimAgents(live, spec, 3);
  ASSERT_TRUE(live.WaitUntil([&] { return live.reading_ids_["rrs"].size() >= 20; }));
  live.Kill("recorder");
  const size_t at_kill = live.reading_ids_["rrs"].size();
  ASSERT_TRUE(live.WaitUntil([&] { return live.reading_ids_["rrs"].size() >= at_kill + 20; }));
  live.Start("recorder2", {"recorder", "--store", live.store()});
  ASSERT_TRUE(live.WaitUntil([&] { return live.reading_ids_["rrs"].size() >= at_kill + 40; }));
  EXPECT_EQ(live.Stop("simagent"), 0);
  ASSERT_TRUE(live.WaitUntil([&] {
    return live.Counter("recorder", "readings_stored") + 0 > 0 &&
           live.latest_map_["rrs"].measurement_count() == live.reading_ids_["rrs"].size();
  }));
  EXPECT_EQ(live.Stop("recorder2"), 0);
  auto store = store::SessionStore::Open(live.store(), true);
  ASSERT_TRUE(store.ok());
  auto rows = store->Readings("rrs");
  ASSERT_TRUE(rows.ok());
  std::set<std::string> stored;
  for (const auto& r : *rows) stored.insert(r.reading.measurement_id());
  EXPECT_EQ(stored, live.reading_ids_["rrs"]);
  // Every goal the planner published is there too.
  auto goals = store->Goals("rrs");
  ASSERT_TRUE(goals.ok());
  std::map<std::string, std::set<uint64_t>> stored_goals;
  for (const auto& g : *goals) stored_goals["rrs/" + g.agent_id()].insert(g.seq());
  for (const auto& [agent, seqs] : live.goals_by_agent_) {
    for (uint64_t s : seqs) EXPECT_TRUE(stored_goals[agent].count(s)) << agent << " goal " << s;
  }
}

TEST(LiveSystem, AnAgentThatDisappearsLeavesThePartitionWithinSeconds) {
  LiveSystem live(115, "agent_drop");
  const session::SessionSpec spec = testing::TestSpec("drop");
  live.Publish(spec);
  live.StartCore();
  live.Start("team_a", SimArgs("drop", 2, "a", "7"));
  live.Start("team_b", SimArgs("drop", 2, "b", "7"));
  ASSERT_TRUE(live.WaitUntil([&] { return live.Counter("planner", "live_agents") == 4; }));
  live.Kill("team_b");
  const auto killed = std::chrono::steady_clock::now();
  ASSERT_TRUE(live.WaitUntil([&] { return live.Counter("planner", "live_agents") == 2; },
                             std::chrono::seconds(20)));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  EXPECT_LT(seconds, 6.0) << "the planner dropped the killed agents after " << seconds << " s";
}

TEST(LiveSystem, TwoSessionsStaySeparateAndTwoKrigingInstancesSplitThem) {
  // Two ids that fall on different shards of two.
  std::string first, second;
  for (int i = 0; first.empty() || second.empty(); ++i) {
    const std::string id = "field-" + std::to_string(i);
    (session::ShardOf(id, 2) == 0 ? first : second) = id;
  }
  LiveSystem live(116, "two_sessions");
  live.Publish(testing::TestSpec(first));
  live.Publish(testing::TestSpec(second, 15));
  live.Start("recorder", {"recorder", "--store", live.store()});
  live.Start("kriging0", {"kriging", "--shard", "0/2", "--id", "kriging-0"});
  live.Start("kriging1", {"kriging", "--shard", "1/2", "--id", "kriging-1"});
  live.Start("planner", {"planner"});
  live.Start("team1", SimArgs(first, 2, "one"));
  live.Start("team2", SimArgs(second, 2, "two"));
  ASSERT_TRUE(live.WaitUntil([&] {
    return live.latest_map_[first].measurement_count() >= 20 &&
           live.latest_map_[second].measurement_count() >= 20;
  }));
  EXPECT_EQ(live.producers_[first], (std::set<std::string>{"kriging-0"}));
  EXPECT_EQ(live.producers_[second], (std::set<std::string>{"kriging-1"}));
  EXPECT_EQ(live.latest_map_[second].width_cells(), 15u);
  for (const std::string& id : live.reading_ids_[first]) EXPECT_EQ(id.rfind("one-", 0), 0u) << id;
  for (const std::string& id : live.reading_ids_[second]) EXPECT_EQ(id.rfind("two-", 0), 0u) << id;
  for (const auto& [agent, seqs] : live.goals_by_agent_) {
    const bool in_first = agent.rfind(first + "/one-", 0) == 0;
    const bool in_second = agent.rfind(second + "/two-", 0) == 0;
    EXPECT_TRUE(in_first || in_second) << agent;
  }
}

TEST(LiveSystem, BadSamplesAreRejectedCountedAndNeverReachTheMap) {
  LiveSystem live(117, "bad_samples");
  const session::SessionSpec spec = testing::TestSpec("bad");
  live.Publish(spec);
  live.Start("kriging", {"kriging", "--id", "kriging-a", "--pending-timeout-ms", "500"});
  // Readings for a session the service does not know yet wait only 500 ms here, so send them
  // once it serves the session.
  ASSERT_TRUE(live.WaitUntil([&] { return live.sessions_by_kind_["kriging"].count("bad") > 0; }));
  for (uint32_t k = 1; k <= 4; ++k)
    live.Inject(testing::TestReading(spec, "good", k, k, k, 0.1 * k));
  // A second write of the same key replaces the first in the writer's history unless it was
  // delivered: wait for the originals before sending their duplicates.
  ASSERT_TRUE(live.WaitUntil([&] { return live.latest_map_["bad"].measurement_count() == 4; }))
      << live.Matches();
  msg::Measurement nan = testing::TestReading(spec, "bad", 1, 1, 1, std::nan(""));
  msg::Measurement outside = testing::TestReading(spec, "bad", 2, 1, 1, 0.2);
  outside.position().north_m(1000.0);
  msg::Measurement unknown = testing::TestReading(testing::TestSpec("nobody"), "bad", 3, 1, 1, 0.2);
  msg::Measurement duplicate = testing::TestReading(spec, "good", 2, 2, 2, 0.2);
  msg::Measurement conflicting = testing::TestReading(spec, "good", 3, 3, 3, 0.65);
  for (const auto& m : {nan, outside, unknown, duplicate, conflicting}) live.Inject(m);
  ASSERT_TRUE(live.WaitUntil([&] {
    return live.Counter("kriging", "rejected_not_finite") == 1 &&
           live.Counter("kriging", "rejected_outside_grid") == 1 &&
           live.Counter("kriging", "rejected_unknown_session") == 1 &&
           live.Counter("kriging", "duplicate") == 1 &&
           live.Counter("kriging", "conflicting_duplicate") == 1 &&
           live.latest_map_["bad"].measurement_count() == 4;
  })) << "counters or map not as expected";
  for (double v : live.latest_map_["bad"].estimate()) ASSERT_TRUE(std::isfinite(v));
  EXPECT_EQ(live.Counter("kriging", "accepted"), 4u);
}

// Running or not: a pid whose process is gone, or only a zombie waiting for init, is not.
bool Alive(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const size_t close = line.rfind(')');
  return close != std::string::npos && close + 2 < line.size() && line[close + 2] != 'Z';
}

std::vector<pid_t> ChildrenOf(pid_t pid) {
  std::ifstream list("/proc/" + std::to_string(pid) + "/task/" + std::to_string(pid) + "/children");
  std::vector<pid_t> children;
  for (pid_t child; list >> child;) children.push_back(child);
  return children;
}

TEST(LiveSystem, ALauncherKilledWithSigkillLeavesNoServicesBehind) {
  LiveSystem live(118, "orphans");
  Subprocess& up = live.Start(
      "up", {"up", "--no-gateway", "--localhost", "--domain", "118", "--store", live.store()});
  std::vector<pid_t> services;
  ASSERT_TRUE(live.WaitUntil(
      [&] {
        services = ChildrenOf(up.pid());
        return services.size() >= 3;
      },
      std::chrono::seconds(30)))
      << "the launcher started " << services.size() << " services";
  live.Kill("up");
  const bool gone =
      live.WaitUntil([&] { return std::none_of(services.begin(), services.end(), Alive); },
                     std::chrono::seconds(30));
  for (pid_t pid : services) {
    EXPECT_FALSE(Alive(pid)) << "service " << pid << " outlived its launcher";
    if (!gone && Alive(pid)) kill(pid, SIGKILL);
  }
}

// `bionic status` as the containers' health check: exit 0 once the named service's heartbeat
// arrives, 1 for one that is not running or has been killed.
TEST(LiveSystem, StatusAnswersForRunningServicesOnly) {
  LiveSystem live(119, "status");
  live.StartCore();
  const std::vector<std::string> env{"BIONIC_DOMAIN_ID=119", "BIONIC_DDS_LOCALHOST=1"};
  auto probe = [&](std::vector<std::string> args) {
    args.insert(args.begin(), {BIONIC_EXE, "status"});
    Subprocess status(args, env);
    return status.Wait(std::chrono::seconds(90));
  };
  EXPECT_EQ(probe({"--kind", "kriging", "--instance", "kriging-a", "--wait", "60"}), 0);
  EXPECT_EQ(probe({"--kind", "planner", "--wait", "60"}), 0);
  EXPECT_EQ(probe({"--kind", "recorder", "--wait", "60"}), 0);
  EXPECT_EQ(probe({"--instance", "kriging-b", "--wait", "1"}), 1);
  live.Kill("kriging");
  EXPECT_EQ(probe({"--kind", "kriging", "--wait", "2"}), 1);
}

}  // namespace
}  // namespace bionic
