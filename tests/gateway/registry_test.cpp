// The Registry without HTTP or DDS, on explicit clocks: which events the dashboard is sent when.
#include "gateway/registry.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "gateway/certificate.h"
#include "gateway/event_hub.h"
#include "gateway/gateway_store.h"
#include "support/session_requests.h"
#include "support/temp_dir.h"

namespace bionic::gateway {
namespace {

namespace fs = std::filesystem;
namespace api = ::bionic::api::v1;

constexpr int64_t kStart = 1'765'760'000'000;  // Unix ms

RegistryOptions TestOptions() {
  RegistryOptions options;
  options.join_key = "0123456789abcdef0123456789abcdef";
  options.laptop_key = "laptop";
  return options;
}

struct Fixture {
  Fixture() {
    const fs::path dir = testing::TestTempDir("bionic_registry");
    auto opened = GatewayStore::Open((dir / "gateway.sqlite").string());
    EXPECT_TRUE(opened.ok());
    store = std::make_unique<GatewayStore>(std::move(opened).value());
    Outbox recovered;
    auto made = Registry::Create(store.get(), &hub, TestOptions(), &recovered);
    EXPECT_TRUE(made.ok());
    registry = std::move(made).value();
    const api::CreateSessionRequest request = testing::GridRequest(10, 10);
    Outbox out;
    auto created = registry->CreateSession(request, kStart, &out);
    EXPECT_TRUE(created.ok()) << created.status().ToString();
    session = created->session().session_id();
  }
  std::string Join(const std::string& name, int64_t now_ms) {
    api::JoinRequest join;
    join.set_display_name(name);
    auto joined = registry->Join(session, join, now_ms);
    EXPECT_TRUE(joined.ok()) << joined.status().ToString();
    return joined->agent_id();
  }
  api::Fix Fix() const {
    api::Fix fix;
    fix.set_lat_deg(40.76435);  // about 5 m north and east of the origin: cell (0, 0)
    fix.set_lon_deg(-74.17114);
    fix.set_accuracy_m(3);
    return fix;
  }
  // The types of the dashboard's events since the last call.
  std::vector<std::string> DashboardEvents() {
    bool gap = false;
    std::vector<std::string> types;
    for (const Event& e : hub.Next({session, ""}, seen, std::chrono::milliseconds(0), &gap)) {
      types.push_back(e.type);
      seen = e.id;
    }
    return types;
  }

  EventHub hub{0};
  std::unique_ptr<GatewayStore> store;
  std::unique_ptr<Registry> registry;
  std::string session;
  uint64_t seen = 0;
};

TEST(Registry, OnlyAFixWithinTheGpsLimitPlacesACentredGrid) {
  Fixture f;
  api::CreateSessionRequest centred;
  centred.set_centre_on_first_agent(true);
  centred.set_cell_size_m(10);
  centred.set_width_cells(15);
  centred.set_height_cells(15);
  centred.set_max_gps_accuracy_m(10);
  Outbox out;
  auto created = f.registry->CreateSession(centred, kStart, &out);
  ASSERT_TRUE(created.ok()) << created.status().ToString();
  f.session = created->session().session_id();
  const std::string ana = f.Join("Ana", kStart);
  // The phone's first fix, 900 m from the field and 900 m uncertain.
  api::AgentStateRequest coarse;
  *coarse.mutable_fix() = f.Fix();
  coarse.mutable_fix()->set_lat_deg(f.Fix().lat_deg() + 0.0081);
  coarse.mutable_fix()->set_accuracy_m(900);
  out = Outbox();
  auto answered = f.registry->PostState(f.session, ana, coarse, kStart + 100, &out);
  ASSERT_TRUE(answered.ok()) << answered.status().ToString();
  EXPECT_FALSE(answered->session().grid_defined());
  EXPECT_FALSE(answered->in_field());
  EXPECT_TRUE(out.configs.empty());
  EXPECT_TRUE(out.states.empty());
  // A reading with it is refused and places nothing either.
  api::MeasurementRequest reading;
  reading.set_reading_id("r-1");
  reading.set_taken_unix_ms(kStart + 150);
  *reading.mutable_fix() = coarse.fix();
  reading.set_value(0.3);
  EXPECT_EQ(
      f.registry->PostMeasurement(f.session, ana, reading, kStart + 200, &out).status().code(),
      Status::Code::kOutOfRange);
  EXPECT_FALSE(f.registry->GetSession(f.session, false)->grid_defined());
  // The first good fix places the grid around the person.
  api::AgentStateRequest good;
  *good.mutable_fix() = f.Fix();
  good.mutable_fix()->set_accuracy_m(4);
  out = Outbox();
  answered = f.registry->PostState(f.session, ana, good, kStart + 300, &out);
  ASSERT_TRUE(answered.ok());
  EXPECT_TRUE(answered->session().grid_defined());
  ASSERT_EQ(out.configs.size(), 1u);
  EXPECT_TRUE(answered->in_field());
  EXPECT_EQ(answered->cell().col(), 7);
  EXPECT_EQ(answered->cell().row(), 7);
}

TEST(Registry, APhoneWhoseClockIsAnHourFastLosesNoReading) {
  Fixture f;
  const std::string ana = f.Join("Ana", kStart);
  constexpr int64_t kHour = 3'600'000;
  Outbox out;
  for (int i = 0; i < 5; ++i) {
    const int64_t now = kStart + 10'000 * (i + 1);
    api::MeasurementRequest reading;
    reading.set_reading_id("r-" + std::to_string(i));
    // Taken 4 s before it was sent, both on the phone's clock, an hour ahead of the laptop's.
    reading.set_taken_unix_ms(now + kHour - 4'000);
    reading.set_sent_unix_ms(now + kHour);
    *reading.mutable_fix() = f.Fix();
    reading.set_value(0.3);
    auto posted = f.registry->PostMeasurement(f.session, ana, reading, now, &out);
    ASSERT_TRUE(posted.ok()) << posted.status().ToString();
    EXPECT_TRUE(posted->response.accepted());
  }
  auto stored = f.registry->AllReadings(f.session);
  ASSERT_TRUE(stored.ok());
  ASSERT_EQ(stored->size(), 5u);
  for (size_t i = 0; i < stored->size(); ++i) {
    const int64_t now = kStart + 10'000 * static_cast<int64_t>(i + 1);
    EXPECT_EQ((*stored)[i].taken_unix_ms(), now - 4'000);  // on the laptop's clock
    EXPECT_EQ((*stored)[i].phone_taken_unix_ms(), now + kHour - 4'000);
    EXPECT_EQ((*stored)[i].published_unix_ms(), now);
  }
  // A retry with another sending time is the same reading, stored once.
  api::MeasurementRequest retry;
  retry.set_reading_id("r-0");
  retry.set_taken_unix_ms(kStart + 10'000 + kHour - 4'000);
  retry.set_sent_unix_ms(kStart + 90'000 + kHour);
  *retry.mutable_fix() = f.Fix();
  retry.set_value(0.3);
  auto again = f.registry->PostMeasurement(f.session, ana, retry, kStart + 90'000, &out);
  ASSERT_TRUE(again.ok()) << again.status().ToString();
  EXPECT_TRUE(again->response.duplicate());
  // Without the sending time the laptop cannot tell a fast clock from a reading of the future.
  api::MeasurementRequest unsent = retry;
  unsent.set_reading_id("r-9");
  unsent.clear_sent_unix_ms();
  EXPECT_EQ(
      f.registry->PostMeasurement(f.session, ana, unsent, kStart + 90'000, &out).status().code(),
      Status::Code::kOutOfRange);
  // A clock more than a year off is refused, naming the field.
  unsent.set_sent_unix_ms(kStart + 400LL * 24 * kHour);
  auto far = f.registry->PostMeasurement(f.session, ana, unsent, kStart + 90'000, &out);
  ASSERT_FALSE(far.ok());
  EXPECT_NE(far.status().message().find("sentUnixMs"), std::string::npos);
}

TEST(Registry, APhoneIsGoneWhenThePlannerDropsItNotLater) {
  // One figure for the dashboard's "gone", the gateway's leaving and the planner's timeout.
  const RegistryOptions options;
  EXPECT_EQ(options.agent_active_ms, session::kAgentSilenceTimeoutMs);
  EXPECT_EQ(options.agent_silence_ms, session::kAgentSilenceTimeoutMs);
  Fixture f;
  const std::string ana = f.Join("Ana", kStart);
  api::AgentStateRequest state;
  *state.mutable_fix() = f.Fix();
  Outbox out;
  ASSERT_TRUE(f.registry->PostState(f.session, ana, state, kStart, &out).ok());
  const auto active = [&](int64_t now) {
    return f.registry->Agents(f.session, now)->agents(0).active();
  };
  EXPECT_TRUE(active(kStart + session::kAgentSilenceTimeoutMs));
  EXPECT_FALSE(active(kStart + session::kAgentSilenceTimeoutMs + 1));
  out = Outbox();
  f.registry->ExpireSilentAgents(kStart + session::kAgentSilenceTimeoutMs + 1, &out);
  ASSERT_EQ(out.states.size(), 1u);
  EXPECT_EQ(out.states[0].status(), msg::AGENT_LEFT);
}

TEST(Registry, AJoinIsAnnouncedAtOnceAndMovesAtMostOnceASecond) {
  Fixture f;
  f.DashboardEvents();
  const std::string ana = f.Join("Ana", kStart);
  EXPECT_EQ(f.DashboardEvents(), std::vector<std::string>{"agents"});
  const std::string ben = f.Join("Ben", kStart + 10);  // joins are never held back
  EXPECT_EQ(f.DashboardEvents(), std::vector<std::string>{"agents"});

  api::AgentStateRequest state;
  *state.mutable_fix() = f.Fix();
  Outbox out;
  ASSERT_TRUE(f.registry->PostState(f.session, ana, state, kStart + 200, &out).ok());
  ASSERT_TRUE(f.registry->PostState(f.session, ben, state, kStart + 400, &out).ok());
  EXPECT_TRUE(f.DashboardEvents().empty());  // within a second of Ben's join
  f.registry->FlushAgentEvents(kStart + 900);
  EXPECT_TRUE(f.DashboardEvents().empty());
  f.registry->FlushAgentEvents(kStart + 1010);
  EXPECT_EQ(f.DashboardEvents(), std::vector<std::string>{"agents"});  // both moves, once
  f.registry->FlushAgentEvents(kStart + 5000);
  EXPECT_TRUE(f.DashboardEvents().empty());  // nothing changed since

  // A reading: its own event at once, the agents' new counts with the next interval.
  api::MeasurementRequest reading;
  reading.set_reading_id("r-1");
  reading.set_taken_unix_ms(kStart + 5400);
  *reading.mutable_fix() = f.Fix();
  reading.set_value(0.3);
  ASSERT_TRUE(f.registry->PostMeasurement(f.session, ana, reading, kStart + 5500, &out).ok());
  EXPECT_EQ(f.DashboardEvents(), (std::vector<std::string>{"reading", "agents"}));
  auto listed = f.registry->Readings(f.session, 0, 10);
  ASSERT_TRUE(listed.ok());
  ASSERT_EQ(listed->readings_size(), 1);
  EXPECT_EQ(listed->readings(0).reading_id(), "r-1");  // not "a1:r-1"
  EXPECT_EQ(listed->readings(0).agent_id(), ana);
}

api::MeasurementRequest Reading(const std::string& id, int64_t taken_ms, const api::Fix& fix) {
  api::MeasurementRequest r;
  r.set_reading_id(id);
  r.set_taken_unix_ms(taken_ms);
  *r.mutable_fix() = fix;
  r.set_value(0.3);
  return r;
}

std::unique_ptr<Registry> Restarted(Fixture& f) {
  Outbox recovered;
  auto made = Registry::Create(f.store.get(), &f.hub, TestOptions(), &recovered);
  EXPECT_TRUE(made.ok()) << made.status().ToString();
  return std::move(made).value();
}

TEST(Registry, AnEndedSessionRefusesJoinsPositionsAndLaterReadingsButTakesEarlierOnes) {
  Fixture f;
  const std::string ana = f.Join("Ana", kStart);
  Outbox out;
  auto ended = f.registry->EndSession(f.session, kStart + 1000, &out);
  ASSERT_TRUE(ended.ok()) << ended.status().ToString();
  EXPECT_FALSE(ended->active());
  EXPECT_EQ(ended->ended_unix_ms(), kStart + 1000);
  // The services hear it: the SessionConfig goes out inactive, with a newer revision.
  ASSERT_EQ(out.configs.size(), 1u);
  EXPECT_FALSE(out.configs[0].active());
  EXPECT_EQ(out.configs[0].revision(), 2u);
  // Ending again changes nothing.
  Outbox again;
  auto twice = f.registry->EndSession(f.session, kStart + 5000, &again);
  ASSERT_TRUE(twice.ok());
  EXPECT_EQ(twice->ended_unix_ms(), kStart + 1000);
  EXPECT_TRUE(again.configs.empty());

  api::JoinRequest join;
  join.set_display_name("Ben");
  EXPECT_TRUE(IsSessionEnded(f.registry->Join(f.session, join, kStart + 1100).status()));
  api::AgentStateRequest state;
  *state.mutable_fix() = f.Fix();
  EXPECT_TRUE(
      IsSessionEnded(f.registry->PostState(f.session, ana, state, kStart + 1100, &out).status()));
  // Taken before the end, sent after it (it waited in the phone's outbox): stored.
  auto early = f.registry->PostMeasurement(f.session, ana, Reading("r-1", kStart + 900, f.Fix()),
                                           kStart + 1200, &out);
  ASSERT_TRUE(early.ok()) << early.status().ToString();
  EXPECT_TRUE(early->created);
  auto late = f.registry->PostMeasurement(f.session, ana, Reading("r-2", kStart + 1001, f.Fix()),
                                          kStart + 1200, &out);
  EXPECT_TRUE(IsSessionEnded(late.status())) << late.status().ToString();

  // The end survives a restart of the gateway.
  auto restarted = Restarted(f);
  auto session = restarted->GetSession(f.session, false);
  ASSERT_TRUE(session.ok());
  EXPECT_FALSE(session->active());
  EXPECT_EQ(session->ended_unix_ms(), kStart + 1000);
  EXPECT_TRUE(IsSessionEnded(restarted->Join(f.session, join, kStart + 9000).status()));
}

TEST(Registry, ANameTakenInTheSessionIsRefused) {
  Fixture f;
  f.Join("Ana", kStart);
  api::JoinRequest join;
  join.set_display_name(" ana ");
  auto twin = f.registry->Join(f.session, join, kStart + 10);
  EXPECT_EQ(twin.status().code(), Status::Code::kAlreadyExists) << twin.status().ToString();
  EXPECT_NE(twin.status().message().find("taken"), std::string::npos);
  join.set_display_name("Ana B");
  EXPECT_TRUE(f.registry->Join(f.session, join, kStart + 20).ok());
}

TEST(Registry, LastSeenAndPositionSurviveARestartFromTheNewestReading) {
  Fixture f;
  const std::string ana = f.Join("Ana", kStart);
  const std::string ben = f.Join("Ben", kStart);
  Outbox out;
  ASSERT_TRUE(f.registry
                  ->PostMeasurement(f.session, ana, Reading("r-1", kStart + 400, f.Fix()),
                                    kStart + 500, &out)
                  .ok());
  ASSERT_TRUE(f.registry
                  ->PostMeasurement(f.session, ana, Reading("r-2", kStart + 1400, f.Fix()),
                                    kStart + 1500, &out)
                  .ok());
  auto restarted = Restarted(f);
  auto agents = restarted->Agents(f.session, kStart + 2000);
  ASSERT_TRUE(agents.ok());
  ASSERT_EQ(agents->agents_size(), 2);
  for (const api::AgentInfo& a : agents->agents()) {
    if (a.agent_id() == ana) {
      EXPECT_EQ(a.last_seen_unix_ms(), kStart + 1500);
      EXPECT_NEAR(a.fix().lat_deg(), f.Fix().lat_deg(), 1e-12);
      EXPECT_TRUE(a.active());
    } else {
      EXPECT_EQ(a.agent_id(), ben);
      EXPECT_EQ(a.last_seen_unix_ms(), 0);  // never sent anything: never seen
      EXPECT_FALSE(a.active());
    }
  }
}

TEST(Registry, ARestartRepublishesTheUnconfirmedFirstAndNoEndedSessionsConfirmedReadings) {
  Fixture f;
  const std::string ana = f.Join("Ana", kStart);
  Outbox out;
  for (int i = 1; i <= 3; ++i) {
    const std::string id = "r-" + std::to_string(i);
    ASSERT_TRUE(f.registry
                    ->PostMeasurement(f.session, ana, Reading(id, kStart + 100 * i, f.Fix()),
                                      kStart + 100 * i + 50, &out)
                    .ok());
  }
  ASSERT_EQ(out.readings.size(), 3u);
  // The recorder's mirror of the first two comes back; the third's never does.
  f.registry->OnReading(out.readings[0], /*from_recorder=*/true);
  f.registry->OnReading(out.readings[1], /*from_recorder=*/true);
  f.registry->FlushAcknowledgments();
  EXPECT_EQ(f.registry->Health(kStart + 1000).journal_pending(), 1u);

  const auto ids = [](const Outbox& o) {
    std::vector<std::string> v;
    for (const msg::Measurement& m : o.readings) v.push_back(m.measurement_id());
    return v;
  };
  Outbox recovered;
  auto made = Registry::Create(f.store.get(), &f.hub, TestOptions(), &recovered);
  ASSERT_TRUE(made.ok()) << made.status().ToString();
  // The unconfirmed one first; the confirmed ones after it, for a recorder restored from a
  // backup older than them.
  EXPECT_EQ(ids(recovered), (std::vector<std::string>{out.readings[2].measurement_id(),
                                                      out.readings[0].measurement_id(),
                                                      out.readings[1].measurement_id()}));
  // All three are still known: a phone's retry of the first is answered as a duplicate.
  Outbox again;
  auto retry = (*made)->PostMeasurement(f.session, ana, Reading("r-1", kStart + 100, f.Fix()),
                                        kStart + 2000, &again);
  ASSERT_TRUE(retry.ok()) << retry.status().ToString();
  EXPECT_FALSE(retry->created);
  EXPECT_TRUE(again.readings.empty());
  // The recorder's answer to the republished one (it had it already) confirms it at last.
  (*made)->OnReading(recovered.readings[0], /*from_recorder=*/true);
  (*made)->FlushAcknowledgments();
  EXPECT_EQ((*made)->Health(kStart + 3000).journal_pending(), 0u);

  // An ended session, all confirmed: nothing of it is republished.
  ASSERT_TRUE((*made)->EndSession(f.session, kStart + 4000, &again).ok());
  Outbox after_end;
  auto ended = Registry::Create(f.store.get(), &f.hub, TestOptions(), &after_end);
  ASSERT_TRUE(ended.ok()) << ended.status().ToString();
  EXPECT_TRUE(after_end.readings.empty()) << after_end.readings.size();
}

TEST(Registry, EachAgentHasItsOwnRateLimit) {
  Fixture f;
  const std::string ana = f.Join("Ana", kStart);
  const std::string ben = f.Join("Ben", kStart);
  const RegistryOptions options = TestOptions();
  // Ana spends her burst at one instant; Ben, at the same instant, still has all of his.
  int ana_allowed = 0;
  for (int i = 0; i < 100; ++i) ana_allowed += f.registry->RateLimit(f.session, ana, kStart).ok();
  EXPECT_EQ(ana_allowed, static_cast<int>(options.rate_burst));
  const Status refused = f.registry->RateLimit(f.session, ana, kStart);
  EXPECT_EQ(refused.code(), Status::Code::kResourceExhausted);
  int ben_allowed = 0;
  for (int i = 0; i < 100; ++i) ben_allowed += f.registry->RateLimit(f.session, ben, kStart).ok();
  EXPECT_EQ(ben_allowed, static_cast<int>(options.rate_burst));
  // A second later Ana has rate_per_s requests again, no more.
  int refilled = 0;
  for (int i = 0; i < 100; ++i)
    refilled += f.registry->RateLimit(f.session, ana, kStart + 1000).ok();
  EXPECT_EQ(refilled, static_cast<int>(options.rate_per_s));
}

// Through the façade: a retry of a reading is answered with its first number and stored once; the
// same id with other content is refused and changes nothing.
TEST(Registry, AReadingSentTwiceIsStoredOnceAndAConflictingOneIsRefused) {
  Fixture f;
  const std::string ana = f.Join("Ana", kStart);
  api::MeasurementRequest r;
  r.set_reading_id("r1");
  r.set_taken_unix_ms(kStart);
  *r.mutable_fix() = f.Fix();
  r.set_value(0.21);
  Outbox out;
  auto first = f.registry->PostMeasurement(f.session, ana, r, kStart + 10, &out);
  ASSERT_TRUE(first.ok()) << first.status().ToString();
  EXPECT_TRUE(first->created);
  EXPECT_EQ(first->response.agent_seq(), 1u);
  ASSERT_EQ(out.readings.size(), 1u);
  Outbox again_out;
  auto again = f.registry->PostMeasurement(f.session, ana, r, kStart + 20, &again_out);
  ASSERT_TRUE(again.ok());
  EXPECT_FALSE(again->created);
  EXPECT_TRUE(again->response.duplicate());
  EXPECT_EQ(again->response.agent_seq(), 1u);
  EXPECT_TRUE(again_out.readings.empty());
  api::MeasurementRequest other = r;
  other.set_value(0.35);
  Outbox other_out;
  auto conflict = f.registry->PostMeasurement(f.session, ana, other, kStart + 30, &other_out);
  EXPECT_EQ(conflict.status().code(), Status::Code::kAlreadyExists);
  EXPECT_EQ(conflict.status().message(), "readingId r1 was sent before with other content");
  EXPECT_TRUE(other_out.readings.empty());
  auto list = f.registry->Readings(f.session, 0, 10);
  ASSERT_TRUE(list.ok());
  ASSERT_EQ(list->readings_size(), 1);
  EXPECT_DOUBLE_EQ(list->readings(0).value(), 0.21);
}

TEST(Registry, AJoinLinkPhonesMayNotReachIsAWarningAndAStoreThatFailsAProblem) {
  EXPECT_EQ(JoinHostWarning("", {"192.168.43.10"}, "vm"), "");
  EXPECT_EQ(JoinHostWarning("field-laptop.local", {}, "vm"), "");
  const std::string warning = JoinHostWarning("", {}, "vm");
  EXPECT_NE(warning.find("'vm'"), std::string::npos) << warning;
  EXPECT_NE(warning.find("--public-host"), std::string::npos) << warning;

  const fs::path dir = testing::TestTempDir("bionic_registry_warning");
  auto store = GatewayStore::Open((dir / "gateway.sqlite").string());
  ASSERT_TRUE(store.ok());
  EventHub hub(0);
  RegistryOptions options = TestOptions();
  options.join_host_warning = warning;
  Outbox recovered;
  auto registry = Registry::Create(&*store, &hub, options, &recovered);
  ASSERT_TRUE(registry.ok());
  msg::ServiceStatus status;
  for (const char* kind : {"kriging", "planner", "recorder"}) {
    status.kind(kind);
    status.service_id(std::string(kind) + "-1");
    (*registry)->OnServiceSeen(status, kStart);
  }
  const api::Health health = (*registry)->Health(kStart + 1000);
  EXPECT_EQ(health.status(), "ok");
  EXPECT_EQ(health.problems_size(), 0);
  ASSERT_EQ(health.warnings_size(), 1);
  // A recorder that cannot write its store degrades the health until it writes again.
  status.counters({msg::Counter()});
  status.counters()[0].name("store_failing");
  status.counters()[0].value(1);
  status.detail("store.sqlite; committing: attempt to write a readonly database");
  (*registry)->OnServiceSeen(status, kStart + 1500);
  const api::Health failing = (*registry)->Health(kStart + 2000);
  EXPECT_EQ(failing.status(), "degraded");
  ASSERT_EQ(failing.problems_size(), 1);
  EXPECT_NE(failing.problems(0).find("cannot write its store"), std::string::npos);
  status.counters()[0].value(0);
  (*registry)->OnServiceSeen(status, kStart + 2500);
  EXPECT_EQ((*registry)->Health(kStart + 3000).status(), "ok");
  EXPECT_EQ(health.warnings(0), warning);
}

TEST(Registry, ARevokedAgentFreesItsSlotAndItsIdIsNotGivenAgain) {
  const fs::path dir = testing::TestTempDir("bionic_registry_slots");
  auto store = GatewayStore::Open((dir / "gateway.sqlite").string());
  ASSERT_TRUE(store.ok());
  EventHub hub(0);
  RegistryOptions options = TestOptions();
  options.max_agents_per_session = 2;
  Outbox recovered;
  auto registry = Registry::Create(&*store, &hub, options, &recovered);
  ASSERT_TRUE(registry.ok());
  const api::CreateSessionRequest request = testing::GridRequest(10, 10);
  Outbox out;
  auto created = (*registry)->CreateSession(request, kStart, &out);
  ASSERT_TRUE(created.ok());
  const std::string id = created->session().session_id();
  const auto join = [&](const std::string& name) {
    api::JoinRequest r;
    r.set_display_name(name);
    return (*registry)->Join(id, r, kStart + 1);
  };
  auto ana = join("Ana");
  ASSERT_TRUE(ana.ok());
  ASSERT_TRUE(join("Ben").ok());
  EXPECT_EQ(join("Cleo").status().code(), Status::Code::kResourceExhausted);
  ASSERT_TRUE((*registry)->RevokeAgent(id, ana->agent_id(), kStart + 2, &out).ok());
  auto cleo = join("Cleo");
  ASSERT_TRUE(cleo.ok()) << cleo.status().ToString();
  EXPECT_NE(cleo->agent_id(), ana->agent_id());
}

// Goals may come from a planner outside the project: one off the grid never reaches the phone,
// and a cell sent without its WGS84 centre gets it.
TEST(Registry, AGoalOffTheGridIsDroppedAndOneWithoutCoordinatesGetsTheCellCentre) {
  Fixture f;
  const std::string agent = f.Join("Ana", kStart);
  msg::GoalAssignment goal;
  goal.session_id(f.session);
  goal.agent_id(agent);
  goal.seq(5);
  goal.waypoint().col(3);
  goal.waypoint().row(4);
  goal.goal().col(10);  // one past the 10-cell grid
  goal.goal().row(4);
  f.registry->OnGoal(goal);
  EXPECT_FALSE(f.registry->GetGoal(f.session, agent).ok());
  goal.goal().col(9);
  goal.route().push_back(goal.waypoint());
  msg::GridCell outside;
  outside.col(-1);
  outside.row(4);
  goal.route().push_back(outside);
  f.registry->OnGoal(goal);
  auto kept = f.registry->GetGoal(f.session, agent);
  ASSERT_TRUE(kept.ok()) << kept.status().ToString();
  EXPECT_NEAR(kept->waypoint_lat_deg(), 40.7643 + 45.0 / 111030.0, 2e-6);  // 4.5 cells north
  EXPECT_NEAR(kept->waypoint_lon_deg(), -74.1712 + 35.0 / 84390.0, 2e-6);  // 3.5 cells east
  EXPECT_GT(kept->goal_lon_deg(), kept->waypoint_lon_deg());
  EXPECT_EQ(kept->route_size(), 1);  // the cell off the grid left out
}

}  // namespace
}  // namespace bionic::gateway
