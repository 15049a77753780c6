// The map catches up after crashes, with the real services on a private DDS domain (157): the
// recorder is killed mid-burst, then kriging, while readings keep coming; restarted, kriging
// numbers its maps from the recorder's last stored one, below the map the gateway holds, and
// must still get a map covering every stored reading to the gateway, with no new reading.
#include <gtest/gtest.h>

#include <chrono>

#include "support/system_test.h"

namespace bionic {
namespace {

using namespace system_test;  // NOLINT: the system tests' names

constexpr int kDomain = 157;

int MapCount(Api& api, const std::string& id) {
  auto r = api.Get("/api/v1/sessions/" + id + "/map");
  if (!r || r->status != 200) return -1;
  return json::parse(r->body, nullptr, false).value("measurementCount", -1);
}

TEST(MapCatchUp, KillingTheRecorderThenKrigingMidBurstLeavesNoMapBehind) {
  const fs::path dir = testing::FreshDir("map_catch_up");
  ServicesUnderTest services(kDomain, dir, "kriging-catch-up");
  testing::GatewayUnderTest gateway(kDomain, dir);
  ASSERT_GT(gateway.http_port(), 0);
  Api api(gateway.http_port());
  ASSERT_TRUE(Eventually([&] { return Body(api.Get("/healthz")).value("status", "") == "ok"; },
                         std::chrono::seconds(60)));
  auto created = api.Post("/api/v1/sessions", {{"name", "catch up"},
                                               {"grid",
                                                {{"originLatDeg", 40.7643},
                                                 {"originLonDeg", -74.1712},
                                                 {"cellSizeM", 5},
                                                 {"widthCells", 20},
                                                 {"heightCells", 20}}}});
  ASSERT_EQ(created->status, 201) << created->body;
  const std::string id = Body(created)["session"]["sessionId"];
  // Four people, so that the burst stays within each one's request rate.
  std::vector<std::string> tokens;
  for (const char* name : {"Ana", "Ben", "Cleo", "Dan"}) {
    auto joined = api.Post("/api/v1/sessions/" + id + "/agents", {{"displayName", name}});
    ASSERT_EQ(joined->status, 201);
    tokens.push_back(Body(joined)["agentToken"]);
  }
  int posted = 0;
  const auto post = [&](int n) {
    for (int i = 0; i < n; ++i, ++posted) {
      const double lat = 40.76432 + 0.000045 * (posted % 20),
                   lon = -74.17117 + 0.00006 * (posted / 20);
      auto r = api.Post("/api/v1/sessions/" + id + "/measurements",
                        testing::Reading(std::string("r").append(std::to_string(posted)),
                                         0.2 + 0.002 * posted, testing::Fix(lat, lon, 3.0)),
                        tokens[static_cast<size_t>(posted) % tokens.size()]);
      ASSERT_EQ(r->status, 201) << r->body;
    }
  };
  post(30);
  ASSERT_TRUE(Eventually([&] { return MapCount(api, id) == 30; }, std::chrono::seconds(60)));
  // The recorder goes first: the maps after this one are stored nowhere.
  services.Kill(ServicesUnderTest::kRecorder);
  post(20);
  ASSERT_TRUE(Eventually([&] { return MapCount(api, id) == 50; }, std::chrono::seconds(60)));
  // Then kriging, while readings keep coming (journaled, published, kriged by nobody).
  services.Kill(ServicesUnderTest::kKriging);
  post(20);
  services.Start(ServicesUnderTest::kRecorder);
  services.Start(ServicesUnderTest::kKriging);
  // No reading after this: the gateway's map must come to cover all 70.
  EXPECT_TRUE(Eventually([&] { return MapCount(api, id) == 70; }, std::chrono::seconds(60)))
      << "the gateway's map stayed at " << MapCount(api, id) << " readings";
  auto map = Body(api.Get("/api/v1/sessions/" + id + "/map"));
  EXPECT_GT(std::stoull(map["version"].get<std::string>()), 0u);
}

}  // namespace
}  // namespace bionic
