// A season of sessions on one laptop, with the real kriging, planner and recorder processes on
// a private DDS domain (151): seventy sessions created and ended, a 71st created, a restart
// that is healthy and creates another, and a session ended months ago that still exports and
// can be deleted. Ended sessions past the resident bound leave DDS: a late reader of
// SessionConfig gets none of them, from the gateway or from the recorder's mirror.
#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <set>

#include "dds/participant.h"
#include "gateway/registry.h"
#include "store/sqlite.h"
#include "support/dds_test_options.h"
#include "support/system_test.h"

namespace bionic {
namespace {

using namespace system_test;  // NOLINT: the system tests' names

constexpr int kDomain = 151;
constexpr int kEnded = 70;

json Health(Api& api) {
  auto h = api.Get("/healthz");
  return h ? json::parse(h->body, nullptr, false) : json();
}

json FixedGrid(const std::string& name) {
  return {{"name", name},
          {"grid",
           {{"originLatDeg", 40.7643},
            {"originLonDeg", -74.1712},
            {"cellSizeM", 10},
            {"widthCells", 8},
            {"heightCells", 8}}}};
}

std::string Create(Api& api, const std::string& name) {
  auto r = api.Post("/api/v1/sessions", FixedGrid(name));
  EXPECT_TRUE(r);
  if (!r) return "";
  EXPECT_EQ(r->status, 201) << r->body;
  return r->status == 201 ? Body(r)["session"]["sessionId"].get<std::string>() : "";
}

// The session ids a reader that joins now receives on SessionConfig, once every writer it
// matched (the gateway, the recorder's mirror) has delivered `expected` of them.
std::set<std::string> LateConfigIds(size_t expected) {
  auto participant = dds::Participant::Create(testing::TestDdsOptions(kDomain, "season-late"));
  EXPECT_TRUE(participant.ok());
  if (!participant.ok()) return {};
  auto reader = (*participant)->CreateReader<msg::SessionConfig>(dds::ReaderRole::kLatest);
  EXPECT_TRUE(reader.ok());
  if (!reader.ok()) return {};
  EXPECT_TRUE((*reader)->WaitForMatched(2, std::chrono::seconds(30)));
  std::map<std::string, std::set<std::string>> by_writer;
  std::set<std::string> all;
  Eventually(
      [&] {
        for (auto& s : (*reader)->Take()) {
          if (!s.meta.valid_data) continue;
          by_writer[s.meta.writer_guid].insert(s.data.session_id());
          all.insert(s.data.session_id());
        }
        if (by_writer.size() < 2) return false;
        for (const auto& [writer, ids] : by_writer) {
          if (ids.size() < expected) return false;
        }
        return true;
      },
      std::chrono::seconds(30));
  return all;
}

TEST(Season, SeventyEndedSessionsThenARestartIsHealthyAndAnOldOneStillExports) {
  const fs::path dir = testing::FreshDir("season");
  testing::ServicesUnderTest services(kDomain, dir, "kriging-season");
  std::string old_id, old_agent, old_agent_token, active_id;
  std::vector<std::string> ended_order;
  {
    testing::GatewayUnderTest gateway(kDomain, dir);
    ASSERT_GT(gateway.http_port(), 0);
    Api api(gateway.http_port());
    ASSERT_TRUE(Eventually([&] { return Health(api).value("status", "") == "ok"; }))
        << Health(api).dump();
    // The first session has a person, readings and a map before it ends.
    old_id = Create(api, "spring survey");
    auto joined = api.Post("/api/v1/sessions/" + old_id + "/agents", {{"displayName", "Ana"}});
    ASSERT_EQ(joined->status, 201) << joined->body;
    old_agent = Body(joined)["agentId"];
    old_agent_token = Body(joined)["agentToken"];
    for (int i = 0; i < 3; ++i) {
      auto posted = api.Post("/api/v1/sessions/" + old_id + "/measurements",
                             testing::Reading("r" + std::to_string(i), 0.2 + 0.05 * i,
                                              testing::Fix(40.76435 + 0.0002 * i, -74.17105)),
                             old_agent_token);
      ASSERT_EQ(posted->status, 201) << posted->body;
    }
    ASSERT_TRUE(Eventually([&] {
      auto map = api.Get("/api/v1/sessions/" + old_id + "/export.tif");
      return map && map->status == 200 && Health(api).value("journalPending", 1) == 0;
    })) << "no map, or readings the recorder has not confirmed";
    for (int i = 0; i < kEnded; ++i) {
      const std::string id = i == 0 ? old_id : Create(api, "day " + std::to_string(i));
      ASSERT_FALSE(id.empty());
      auto ended = api.Post("/api/v1/sessions/" + id + "/end", json::object());
      ASSERT_EQ(ended->status, 200) << ended->body;
      ended_order.push_back(id);
    }
    // Ended sessions do not count against the cap.
    active_id = Create(api, "day 71");
    ASSERT_FALSE(active_id.empty());
    const json health = Health(api);
    for (const json& l : health["limits"]) {
      if (l["name"] == "sessions") {
        EXPECT_EQ(l["used"], 1) << health.dump();
      }
    }
    // Only the newest ended sessions and the running one stay on DDS.
    const size_t resident = gateway::RegistryOptions{}.max_resident_ended;
    const std::set<std::string> archived(ended_order.begin(),
                                         ended_order.end() - static_cast<long>(resident));
    ASSERT_TRUE(Eventually(
        [&] {
          const std::set<std::string> seen = LateConfigIds(resident + 1);
          for (const std::string& id : archived) {
            if (seen.count(id)) return false;
          }
          return seen.size() == resident + 1;
        },
        std::chrono::seconds(90)))
        << "a late reader still gets archived sessions from the gateway or the recorder";
  }
  // The first session ended months ago.
  {
    auto db = store::Database::Open((dir / "gateway" / "gateway.sqlite").string());
    ASSERT_TRUE(db.ok());
    const int64_t months_ago = NowUnixMs() - 120LL * 24 * 3600 * 1000;
    ASSERT_TRUE(db->Exec("UPDATE session_ends SET ended_unix_ms = " + std::to_string(months_ago) +
                         " WHERE session_id = '" + old_id + "'")
                    .ok());
  }
  testing::GatewayUnderTest again(kDomain, dir);
  ASSERT_GT(again.http_port(), 0) << "the gateway did not come back";
  Api api(again.http_port());
  ASSERT_TRUE(Eventually([&] { return Health(api).value("status", "") == "ok"; }))
      << Health(api).dump();
  EXPECT_FALSE(Create(api, "after the restart").empty());
  auto list = api.Get("/api/v1/sessions");
  ASSERT_EQ(list->status, 200);
  EXPECT_EQ(Body(list)["sessions"].size(), static_cast<size_t>(kEnded + 2));
  auto old = api.Get("/api/v1/sessions/" + old_id);
  ASSERT_EQ(old->status, 200) << old->body;
  EXPECT_FALSE(Body(old).value("active", true));
  EXPECT_EQ(Body(old)["readings"], 3);
  auto csv = api.Get("/api/v1/sessions/" + old_id + "/export.csv");
  ASSERT_EQ(csv->status, 200) << csv->body;
  EXPECT_EQ(std::count(csv->body.begin(), csv->body.end(), '\n'), 4) << csv->body;
  EXPECT_NE(csv->body.find("Ana"), std::string::npos);
  auto geojson = api.Get("/api/v1/sessions/" + old_id + "/export.geojson");
  ASSERT_EQ(geojson->status, 200);
  EXPECT_EQ(Body(geojson)["features"].size(), 3u);
  auto tif = api.Get("/api/v1/sessions/" + old_id + "/export.tif");
  ASSERT_EQ(tif->status, 200) << tif->body;
  EXPECT_EQ(tif->get_header_value("Content-Type"), "image/tiff");
  // Its person's token is refused as for any ended session.
  auto late = api.Post("/api/v1/sessions/" + old_id + "/measurements", testing::Reading("r9", 0.3),
                       old_agent_token);
  EXPECT_EQ(late->status, 410) << late->body;
  // Deleting: the running session first has to end; the confirmation repeats the id.
  EXPECT_EQ(api.Delete("/api/v1/sessions/" + active_id + "?confirm=" + active_id)->status, 409);
  EXPECT_EQ(api.Delete("/api/v1/sessions/" + old_id)->status, 400);
  auto deleted = api.Delete("/api/v1/sessions/" + old_id + "?confirm=" + old_id);
  ASSERT_EQ(deleted->status, 200) << deleted->body;
  EXPECT_TRUE(Body(deleted)["deleted"].get<bool>());
  EXPECT_EQ(api.Get("/api/v1/sessions/" + old_id)->status, 404);
  EXPECT_EQ(Body(api.Get("/api/v1/sessions"))["sessions"].size(), static_cast<size_t>(kEnded + 1));
}

}  // namespace
}  // namespace bionic
