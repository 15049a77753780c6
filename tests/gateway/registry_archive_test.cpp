// The Registry over a season, without HTTP or DDS: only active sessions count against the
// cap, ended ones are archived (out of memory and DDS) once past their residency and the
// recorder has their readings, and an archived session is still listed, exported and deletable.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "gateway/event_hub.h"
#include "gateway/gateway_store.h"
#include "gateway/registry.h"
#include "support/session_requests.h"
#include "support/temp_dir.h"

namespace bionic::gateway {
namespace {

namespace fs = std::filesystem;
namespace api = ::bionic::api::v1;

constexpr int64_t kStart = 1'765'760'000'000;  // Unix ms, long before the tests run
constexpr int64_t kDay = 24LL * 3600 * 1000;

RegistryOptions TestOptions() {
  RegistryOptions options;
  options.join_key = "0123456789abcdef0123456789abcdef";
  options.laptop_key = "laptop";
  return options;
}

api::CreateSessionRequest FixedGrid(const std::string& name) {
  return testing::GridRequest(10, 10, 10.0, name);
}

struct Made {
  std::string id, join_token, agent_id, agent_token;
};

class Season {
 public:
  explicit Season(const RegistryOptions& options) : options_(options) {
    dir_ = testing::TestTempDir("bionic_registry_archive");
    auto opened = GatewayStore::Open((dir_ / "gateway.sqlite").string());
    EXPECT_TRUE(opened.ok());
    store_ = std::make_unique<GatewayStore>(std::move(opened).value());
    Restart();
  }

  // A new registry on the same store, as after a restart; what it republishes is `recovered`.
  void Restart() {
    registry.reset();
    recovered = Outbox();
    auto made = Registry::Create(store_.get(), &hub_, options_, &recovered);
    ASSERT_TRUE(made.ok()) << made.status().ToString();
    registry = std::move(made).value();
  }

  // A session with one person and `readings` readings, each confirmed by the recorder unless
  // `confirmed` is false.
  Made SessionWithReadings(const std::string& name, int readings, int64_t now_ms,
                           bool confirmed = true) {
    Made m;
    Outbox out;
    auto created = registry->CreateSession(FixedGrid(name), now_ms, &out);
    EXPECT_TRUE(created.ok()) << created.status().ToString();
    if (!created.ok()) return m;
    m.id = created->session().session_id();
    m.join_token = created->join_token();
    api::JoinRequest join;
    join.set_display_name("Ana");
    auto joined = registry->Join(m.id, join, now_ms);
    EXPECT_TRUE(joined.ok()) << joined.status().ToString();
    m.agent_id = joined->agent_id();
    m.agent_token = joined->agent_token();
    for (int i = 0; i < readings; ++i) {
      api::MeasurementRequest r;
      r.set_reading_id("r-" + std::to_string(i));
      r.set_taken_unix_ms(now_ms + i);
      r.mutable_fix()->set_lat_deg(40.76435 + 0.0001 * i);
      r.mutable_fix()->set_lon_deg(-74.17114);
      r.mutable_fix()->set_accuracy_m(3);
      r.set_value(0.2 + 0.01 * i);
      Outbox posted;
      auto answer = registry->PostMeasurement(m.id, m.agent_id, r, now_ms + i, &posted);
      EXPECT_TRUE(answer.ok()) << answer.status().ToString();
      if (confirmed) {
        for (const msg::Measurement& reading : posted.readings) {
          registry->OnReading(reading, /*from_recorder=*/true);
        }
      }
    }
    registry->FlushAcknowledgments();
    return m;
  }

  Outbox End(const std::string& id, int64_t now_ms) {
    Outbox out;
    auto ended = registry->EndSession(id, now_ms, &out);
    EXPECT_TRUE(ended.ok()) << ended.status().ToString();
    return out;
  }

  GatewayStore& store() { return *store_; }

  std::unique_ptr<Registry> registry;
  Outbox recovered;

 private:
  RegistryOptions options_;
  fs::path dir_;
  EventHub hub_{0};
  std::unique_ptr<GatewayStore> store_;
};

std::set<std::string> RetiredIds(const Outbox& out) {
  std::set<std::string> ids;
  for (const RetiredSession& r : out.retired) ids.insert(r.session_id);
  return ids;
}

TEST(RegistryArchive, OnlyActiveSessionsCountAgainstTheCap) {
  RegistryOptions options = TestOptions();
  options.max_sessions = 2;
  Season season(options);
  const Made a = season.SessionWithReadings("a", 0, kStart);
  season.SessionWithReadings("b", 0, kStart + 1);
  Outbox out;
  auto refused = season.registry->CreateSession(FixedGrid("c"), kStart + 2, &out);
  EXPECT_EQ(refused.status().code(), Status::Code::kResourceExhausted);
  EXPECT_NE(refused.status().message().find("end one to start another"), std::string::npos);
  season.End(a.id, kStart + 3);
  EXPECT_TRUE(season.registry->CreateSession(FixedGrid("c"), kStart + 4, &out).ok());
  const api::Health health = season.registry->Health(kStart + 5);
  for (const api::Limit& l : health.limits()) {
    if (l.name() == "sessions") {
      EXPECT_EQ(l.used(), 2u);
    }
  }
  EXPECT_EQ(season.registry->ListSessions().sessions_size(), 3);
}

TEST(RegistryArchive, EndedSessionsPastTheResidentBoundLeaveAndStayListedAndExported) {
  RegistryOptions options = TestOptions();
  options.max_resident_ended = 2;
  Season season(options);
  std::vector<Made> made;
  std::set<std::string> retired;
  for (int i = 0; i < 5; ++i) {
    made.push_back(season.SessionWithReadings("s" + std::to_string(i), 3, kStart + i * 1000));
    for (const std::string& id : RetiredIds(season.End(made.back().id, kStart + i * 1000 + 500)))
      retired.insert(id);
  }
  // The three ended first leave, with every instance the gateway published for them.
  EXPECT_EQ(retired, (std::set<std::string>{made[0].id, made[1].id, made[2].id}));
  const api::SessionList list = season.registry->ListSessions();
  ASSERT_EQ(list.sessions_size(), 5);
  for (const api::Session& s : list.sessions()) {
    EXPECT_FALSE(s.active());
    EXPECT_EQ(s.readings(), 3u) << s.session_id();
    EXPECT_EQ(s.agents(), 1u) << s.session_id();
  }
  const Made& old = made[0];
  auto readings = season.registry->AllReadings(old.id);
  ASSERT_TRUE(readings.ok()) << readings.status().ToString();
  EXPECT_EQ(readings->size(), 3u);
  auto info = season.registry->ExportInfoOf(old.id);
  ASSERT_TRUE(info.ok()) << info.status().ToString();
  EXPECT_EQ(info->name, "s0");
  EXPECT_EQ(info->display_names.at(old.agent_id), "Ana");
  ASSERT_TRUE(info->spec.has_value());
  auto page = season.registry->Readings(old.id, 1, 10);
  ASSERT_TRUE(page.ok());
  EXPECT_EQ(page->readings_size(), 2);
  // The join token still exports; the person's token is refused as for any ended session.
  auto join = season.registry->Authorize(old.id, old.join_token, false);
  ASSERT_TRUE(join.ok());
  EXPECT_EQ(join->role, Role::kJoin);
  auto agent = season.registry->Authorize(old.id, old.agent_token, false);
  EXPECT_TRUE(IsSessionEnded(agent.status())) << agent.status().ToString();
  EXPECT_TRUE(season.registry->Authorize(old.id, "laptop", true).ok());
  EXPECT_TRUE(IsSessionEnded(season.registry->GetGoal(old.id, old.agent_id).status()));
}

TEST(RegistryArchive, AnEndedSessionStaysUntilTheRecorderHasItsReadings) {
  RegistryOptions options = TestOptions();
  options.max_resident_ended = 0;
  Season season(options);
  const Made m = season.SessionWithReadings("pending", 2, kStart, /*confirmed=*/false);
  EXPECT_TRUE(season.End(m.id, kStart + 10).retired.empty());
  Outbox out;
  season.registry->ArchiveEndedSessions(kStart + 20, &out);
  EXPECT_TRUE(out.retired.empty());
  // A delete would drop what the recorder has not got: refused, and nothing is removed.
  Outbox deleted;
  EXPECT_EQ(season.registry->DeleteSession(m.id, m.id, &deleted).code(),
            Status::Code::kUnavailable);
  auto readings = season.registry->AllReadings(m.id);
  ASSERT_TRUE(readings.ok());
  for (const msg::Measurement& r : *readings) season.registry->OnReading(r, true);
  season.registry->FlushAcknowledgments();
  season.registry->ArchiveEndedSessions(kStart + 30, &out);
  ASSERT_EQ(RetiredIds(out), std::set<std::string>{m.id});
  EXPECT_EQ(out.retired[0].measurement_ids.size(), 2u);
  EXPECT_EQ(out.retired[0].agent_ids, std::vector<std::string>{m.agent_id});
}

TEST(RegistryArchive, ARestartKeepsOldEndedSessionsOffDdsButStillSendsUnconfirmedReadings) {
  Season season(TestOptions());
  // Ended "months ago" on the registry's clock: the restart, on the real clock, archives both.
  const Made confirmed = season.SessionWithReadings("confirmed", 3, kStart);
  const Made unconfirmed =
      season.SessionWithReadings("unconfirmed", 2, kStart + 100, /*confirmed=*/false);
  season.End(confirmed.id, kStart + 90 * kDay);
  season.End(unconfirmed.id, kStart + 90 * kDay);
  const Made running = season.SessionWithReadings("running", 1, kStart + 91 * kDay);
  season.Restart();
  std::set<std::string> configs;
  for (const msg::SessionConfig& c : season.recovered.configs) configs.insert(c.session_id());
  EXPECT_EQ(configs, std::set<std::string>{running.id});
  std::multiset<std::string> readings;
  for (const msg::Measurement& m : season.recovered.readings) readings.insert(m.session_id());
  EXPECT_EQ(readings.count(confirmed.id), 0u);
  EXPECT_EQ(readings.count(unconfirmed.id), 2u);  // the recorder still needs them
  EXPECT_EQ(readings.count(running.id), 1u);
  EXPECT_EQ(season.registry->ListSessions().sessions_size(), 3);
  auto exported = season.registry->AllReadings(confirmed.id);
  ASSERT_TRUE(exported.ok());
  EXPECT_EQ(exported->size(), 3u);
  auto view = season.registry->GetSession(confirmed.id, true);
  ASSERT_TRUE(view.ok());
  EXPECT_EQ(view->readings(), 3u);
  EXPECT_EQ(view->ended_unix_ms(), kStart + 90 * kDay);
}

TEST(RegistryArchive, DeletingNeedsTheEndAndTheConfirmation) {
  RegistryOptions options = TestOptions();
  options.max_resident_ended = 1;
  Season season(options);
  const Made archived = season.SessionWithReadings("archived", 1, kStart);
  const Made resident = season.SessionWithReadings("resident", 1, kStart + 10);
  const Made running = season.SessionWithReadings("running", 1, kStart + 20);
  season.End(archived.id, kStart + 30);
  season.End(resident.id, kStart + 40);
  Outbox out;
  EXPECT_EQ(season.registry->DeleteSession(running.id, running.id, &out).code(),
            Status::Code::kFailedPrecondition);
  EXPECT_EQ(season.registry->DeleteSession(resident.id, "", &out).code(),
            Status::Code::kInvalidArgument);
  EXPECT_EQ(season.registry->DeleteSession("s-none", "s-none", &out).code(),
            Status::Code::kNotFound);
  for (const Made* m : {&archived, &resident}) {
    Outbox deleted;
    ASSERT_TRUE(season.registry->DeleteSession(m->id, m->id, &deleted).ok()) << m->id;
    // A resident session leaves DDS too; an archived one had left already.
    EXPECT_EQ(deleted.retired.size(), m == &resident ? 1u : 0u);
    EXPECT_EQ(season.registry->GetSession(m->id, true).status().code(), Status::Code::kNotFound);
  }
  season.Restart();
  EXPECT_EQ(season.registry->ListSessions().sessions_size(), 1);
  auto journal = season.store().JournalOf(archived.id);
  ASSERT_TRUE(journal.ok());
  EXPECT_TRUE(journal->empty());
}

}  // namespace
}  // namespace bionic::gateway
