// The largest grid the gateway accepts, carried by the whole system: the real recorder,
// kriging and planner on a private DDS domain (158), three people posting 3 readings a second
// for a minute on a grid at RegistryOptions::max_grid_cells. A map of it is a sample of several
// megabytes after every reading, sent in fragments, and every process loses a fifth of the
// fragments it sends (DdsOptions::drop_fragments_percent), as UDP between containers can. Two
// small sessions get a reading now and then, so that their maps land between the large
// session's versions. A writer that replaced a map before a reader had all of it made Fast DDS
// abort the reader (the paced topics of dds/qos.h); no service may exit, and the maps of all
// three sessions must keep up.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "gateway/registry.h"
#include "support/system_test.h"

namespace bionic {
namespace {

using namespace system_test;  // NOLINT: the system tests' names

constexpr int kDomain = 158;
constexpr int kDropPercent = 50;

TEST(LimitGrid, ThreeReadingsASecondForAMinuteAtTheCellLimitStopNoService) {
  const fs::path dir = testing::FreshDir("limit_grid");
  ServicesUnderTest services(kDomain, dir, "kriging-limit", {},
                             {"BIONIC_DDS_DROP_FRAGMENTS=" + std::to_string(kDropPercent)});
  testing::GatewayUnderTest gateway(kDomain, dir, false, {}, [](dds::DdsOptions& dds) {
    dds.drop_fragments_percent = kDropPercent;
  });
  ASSERT_GT(gateway.http_port(), 0);
  Api api(gateway.http_port());
  ASSERT_TRUE(Eventually([&] { return Body(api.Get("/healthz")).value("status", "") == "ok"; }));
  // The widest square grid within the limit.
  const int64_t cells = gateway::RegistryOptions{}.max_grid_cells;
  const int side = static_cast<int>(std::sqrt(static_cast<double>(cells)));
  auto created = api.Post("/api/v1/sessions", {{"name", "limit"},
                                               {"grid",
                                                {{"originLatDeg", 40.7643},
                                                 {"originLonDeg", -74.1712},
                                                 {"cellSizeM", 2},
                                                 {"widthCells", side},
                                                 {"heightCells", side}}}});
  ASSERT_EQ(created->status, 201) << created->body;
  const std::string id = Body(created)["session"]["sessionId"];
  // The small sessions: 10 x 10 cells, one person each, a reading every `every` rounds.
  struct Small {
    std::string id, token;
    int every, posted = 0;
  };
  std::vector<Small> small;
  for (int every : {4, 7}) {
    auto made = api.Post("/api/v1/sessions", {{"name", "small-" + std::to_string(every)},
                                              {"grid",
                                               {{"originLatDeg", 40.7643},
                                                {"originLonDeg", -74.1712},
                                                {"cellSizeM", 2},
                                                {"widthCells", 10},
                                                {"heightCells", 10}}}});
    ASSERT_EQ(made->status, 201) << made->body;
    const std::string small_id = Body(made)["session"]["sessionId"];
    auto joined = api.Post("/api/v1/sessions/" + small_id + "/agents", {{"displayName", "Dee"}});
    ASSERT_EQ(joined->status, 201) << joined->body;
    small.push_back({small_id, Body(joined)["agentToken"], every});
  }
  std::vector<std::string> tokens;
  for (const char* name : {"Ana", "Ben", "Cleo"}) {
    auto joined = api.Post("/api/v1/sessions/" + id + "/agents", {{"displayName", name}});
    ASSERT_EQ(joined->status, 201) << joined->body;
    tokens.push_back(Body(joined)["agentToken"]);
  }
  // 3 a second for 60 s, paced (this is the load, not a wait for a condition).
  constexpr int kReadings = 180;
  const auto start = Clock::now();
  for (int i = 0; i < kReadings; ++i) {
    std::this_thread::sleep_until(start + std::chrono::milliseconds(333 * i));
    // Spread over the field, about 10 m apart: every reading a new place.
    const double north = 10.0 * (i % 30) + 5, east = 10.0 * (i / 30) + 5;
    const json fix = testing::Fix(40.7643 + north / 111'030.0, -74.1712 + east / 84'360.0, 3.0);
    auto r = api.Post("/api/v1/sessions/" + id + "/measurements",
                      testing::Reading(std::string("r").append(std::to_string(i)), 0.2, fix),
                      tokens[static_cast<size_t>(i) % tokens.size()]);
    ASSERT_TRUE(r) << "the gateway stopped answering at reading " << i;
    ASSERT_EQ(r->status, 201) << r->body;
    for (Small& s : small) {
      if (i % s.every != 0) continue;
      const double at = 2.0 * (s.posted % 10) + 1;
      const json small_fix = testing::Fix(40.7643 + at / 111'030.0, -74.1712 + at / 84'360.0, 3.0);
      auto posted = api.Post(
          "/api/v1/sessions/" + s.id + "/measurements",
          testing::Reading("q" + std::to_string(i), 0.02 * (s.posted % 20), small_fix), s.token);
      ASSERT_TRUE(posted && posted->status == 201) << (posted ? posted->body : "no answer");
      ++s.posted;
    }
    for (size_t p = 0; p < services.processes.size(); ++p) {
      ASSERT_TRUE(services.processes[p]->running())
          << "service " << p << " exited at reading " << i << " (logs in " << dir << ")";
    }
  }
  // The maps catch up with every reading.
  int count = -1;
  EXPECT_TRUE(Eventually(
      [&] {
        auto map = api.Get("/api/v1/sessions/" + id + "/map");
        if (map && map->status == 200) count = json::parse(map->body).value("measurementCount", -1);
        return count == kReadings;
      },
      std::chrono::seconds(120)))
      << "the maps reached " << count << " of " << kReadings << " readings";
  for (const Small& s : small) {
    EXPECT_TRUE(Eventually(
        [&] {
          auto map = api.Get("/api/v1/sessions/" + s.id + "/map");
          return map && map->status == 200 &&
                 json::parse(map->body).value("measurementCount", -1) == s.posted;
        },
        std::chrono::seconds(30)))
        << "a small session's map fell behind its " << s.posted << " readings";
  }
  for (size_t p = 0; p < services.processes.size(); ++p) {
    EXPECT_TRUE(services.processes[p]->running()) << "service " << p << " exited";
  }
  EXPECT_EQ(api.Get("/healthz")->status, 200);
}

}  // namespace
}  // namespace bionic
