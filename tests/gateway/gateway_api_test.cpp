// The gateway's HTTP API with a real HTTP client: the happy path, and every bad input answered
// with its status and no change to what was stored. The gateway runs in-process on its own
// DDS domain (no services: what it publishes is not needed here).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "core/clock.h"
#include "dds/participant.h"
#include "gateway/gateway_node.h"
#include "gateway/http_api.h"
#include "support/dds_test_options.h"
#include "support/gateway_under_test.h"

namespace bionic::gateway {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::Api;
using testing::Body;
using testing::Fix;
using testing::FreshDir;
using testing::GatewayUnderTest;
using testing::Reading;

// A session centred on the first agent, one joined agent, its first position posted.
struct Joined {
  std::string session, join, agent, token;
};

Joined CreateAndJoin(Api& api) {
  auto created = api.Post("/api/v1/sessions", {{"name", "field"},
                                               {"centreOnFirstAgent", true},
                                               {"cellSizeM", 10},
                                               {"widthCells", 15},
                                               {"heightCells", 15}});
  EXPECT_EQ(created->status, 201) << created->body;
  Joined j;
  j.session = Body(created)["session"]["sessionId"];
  j.join = Body(created)["joinToken"];
  auto joined =
      api.Post("/api/v1/sessions/" + j.session + "/agents", {{"displayName", "Ana"}}, j.join);
  EXPECT_EQ(joined->status, 201) << joined->body;
  j.agent = Body(joined)["agentId"];
  j.token = Body(joined)["agentToken"];
  auto state = api.Post("/api/v1/sessions/" + j.session + "/agents/" + j.agent + "/state",
                        {{"fix", Fix()}, {"stampUnixMs", std::to_string(NowUnixMs())}}, j.token);
  EXPECT_EQ(state->status, 200) << state->body;
  return j;
}

size_t ReadingCount(Api& api, const Joined& j) {
  auto r = api.Get("/api/v1/sessions/" + j.session + "/readings", j.join);
  return Body(r)["readings"].size();
}

TEST(GatewayApi, HappyPathFromSessionToReading) {
  GatewayUnderTest gateway(121, FreshDir("happy"));
  ASSERT_GT(gateway.http_port(), 0);
  Api api(gateway.http_port());
  auto health = api.Get("/healthz");
  ASSERT_EQ(health->status, 200);
  EXPECT_EQ(Body(health)["status"], "degraded");  // no services on this domain
  const Joined j = CreateAndJoin(api);
  auto session = api.Get("/api/v1/sessions/" + j.session, j.join);
  ASSERT_EQ(session->status, 200);
  EXPECT_TRUE(Body(session)["gridDefined"].get<bool>());  // by the first agent's fix
  // The first fix is the centre: cell (7, 7) of 15 × 15.
  auto state = api.Post("/api/v1/sessions/" + j.session + "/agents/" + j.agent + "/state",
                        {{"fix", Fix()}, {"stampUnixMs", std::to_string(NowUnixMs())}}, j.token);
  EXPECT_EQ(Body(state)["cell"]["col"], 7);
  EXPECT_EQ(Body(state)["cell"]["row"], 7);

  const json reading = Reading("r-1", 0.25);
  auto first = api.Post("/api/v1/sessions/" + j.session + "/measurements", reading, j.token);
  ASSERT_EQ(first->status, 201) << first->body;
  EXPECT_TRUE(Body(first)["accepted"].get<bool>());
  EXPECT_EQ(Body(first)["agentSeq"], 1);
  // A retry of the same reading: 200, stored once.
  auto retry = api.Post("/api/v1/sessions/" + j.session + "/measurements", reading, j.token);
  ASSERT_EQ(retry->status, 200) << retry->body;
  EXPECT_TRUE(Body(retry)["duplicate"].get<bool>());
  EXPECT_EQ(ReadingCount(api, j), 1u);
  // The phone's own id comes back, not the agent-prefixed measurement id used on DDS.
  auto listed = api.Get("/api/v1/sessions/" + j.session + "/readings", j.join);
  EXPECT_EQ(Body(listed)["readings"][0]["readingId"], "r-1");
  EXPECT_EQ(Body(listed)["readings"][0]["agentId"], j.agent);
  // Identifiers up to 128 characters; names counted in characters, not UTF-8 bytes.
  auto longest = api.Post("/api/v1/sessions/" + j.session + "/measurements",
                          Reading(std::string(128, 'r'), 0.25), j.token);
  EXPECT_EQ(longest->status, 201) << longest->body;
  std::string umlauts;
  for (int i = 0; i < 32; ++i) umlauts += "\xc3\xbc";  // ü, two bytes each
  auto named =
      api.Post("/api/v1/sessions/" + j.session + "/agents", {{"displayName", umlauts}}, j.join);
  EXPECT_EQ(named->status, 201) << named->body;

  auto qr = api.Get("/api/v1/sessions/" + j.session + "/qr.svg");
  ASSERT_EQ(qr->status, 200);
  EXPECT_NE(qr->body.find("<svg"), std::string::npos);
  auto csv = api.Get("/api/v1/sessions/" + j.session + "/export.csv", j.join);
  ASSERT_EQ(csv->status, 200);
  EXPECT_NE(csv->body.find(j.agent + ":r-1"), std::string::npos);
  auto geojson = api.Get("/api/v1/sessions/" + j.session + "/export.geojson", j.join);
  ASSERT_EQ(geojson->status, 200);
  EXPECT_EQ(json::parse(geojson->body)["features"].size(), 2u);
  auto agents = api.Get("/api/v1/sessions/" + j.session + "/agents", j.join);
  EXPECT_EQ(Body(agents)["agents"][0]["readings"], 2);
  EXPECT_EQ(api.Get("/api/v1/sessions/" + j.session + "/map", j.join)->status,
            404);  // no kriging here
  EXPECT_EQ(api.Get("/")->body, "<title>dashboard</title>");
  EXPECT_EQ(api.Get("/app/")->body, "<title>phone</title>");

  // Exports are named after the session and its day; a second "Ana" is refused.
  EXPECT_NE(csv->get_header_value("Content-Disposition").find("_20"), std::string::npos);
  auto twin =
      api.Post("/api/v1/sessions/" + j.session + "/agents", {{"displayName", "ana"}}, j.join);
  EXPECT_EQ(twin->status, 409) << twin->body;
  // The laptop ends the session: joins and positions answer 410, the exports still work.
  auto ended = api.Post("/api/v1/sessions/" + j.session + "/end", json::object());
  ASSERT_EQ(ended->status, 200) << ended->body;
  EXPECT_FALSE(Body(ended)["session"]["active"].get<bool>());
  auto late =
      api.Post("/api/v1/sessions/" + j.session + "/agents", {{"displayName", "Late"}}, j.join);
  EXPECT_EQ(late->status, 410) << late->body;
  EXPECT_NE(Body(late)["error"].get<std::string>().find("has ended"), std::string::npos);
  auto moved = api.Post("/api/v1/sessions/" + j.session + "/agents/" + j.agent + "/state",
                        {{"fix", Fix()}, {"stampUnixMs", std::to_string(NowUnixMs())}}, j.token);
  EXPECT_EQ(moved->status, 410) << moved->body;
  EXPECT_EQ(api.Post("/api/v1/sessions/" + j.session + "/end", json::object(), j.join)->status,
            403);  // only the laptop ends a session
  EXPECT_EQ(api.Get("/api/v1/sessions/" + j.session + "/export.csv", j.join)->status, 200);
}

TEST(GatewayApi, BadInputIsAnsweredWithItsStatusAndStoresNothing) {
  GatewayUnderTest gateway(122, FreshDir("bad"));
  Api api(gateway.http_port());
  const Joined j = CreateAndJoin(api);
  const std::string readings = "/api/v1/sessions/" + j.session + "/measurements";
  ASSERT_EQ(api.Post(readings, Reading("ok", 0.3), j.token)->status, 201);
  const size_t before = ReadingCount(api, j);

  struct Case {
    const char* what;
    int status;
    httplib::Result result;
  };
  json future = Reading("future", 0.3);
  future["takenUnixMs"] = std::to_string(NowUnixMs() + 3600 * 1000);
  json sensor_error = Reading("sensor", 0.3);
  sensor_error["sensor"] = {{"vwcM3m3", -9999}};
  json unknown_field = Reading("unknown", 0.3);
  unknown_field["colour"] = "red";
  std::vector<Case> cases;
  // The laptop (its key) is the admin, who has no agent to post for.
  cases.push_back({"no agent token", 403, api.Post(readings, Reading("x1", 0.3))});
  cases.push_back({"unknown token", 401, api.Post(readings, Reading("x2", 0.3), "nope")});
  cases.push_back({"join token", 403, api.Post(readings, Reading("x3", 0.3), j.join)});
  cases.push_back({"malformed JSON", 400, api.PostRaw(readings, "{\"readingId\": ", j.token)});
  cases.push_back({"unknown field", 400, api.Post(readings, unknown_field, j.token)});
  cases.push_back({"bad reading id", 400, api.Post(readings, Reading("has space", 0.3), j.token)});
  cases.push_back(
      {"long reading id", 400, api.Post(readings, Reading(std::string(129, 'r'), 0.3), j.token)});
  cases.push_back({"latitude", 400, api.Post(readings, Reading("x4", 0.3, Fix(95, 0)), j.token)});
  cases.push_back({"poor GPS", 422,
                   api.Post(readings, Reading("x5", 0.3, Fix(40.7643, -74.1712, 80)), j.token)});
  cases.push_back({"outside the field", 422,
                   api.Post(readings, Reading("x6", 0.3, Fix(40.78, -74.1712)), j.token)});
  cases.push_back({"value out of range", 422, api.Post(readings, Reading("x7", 3.5), j.token)});
  cases.push_back({"sensor error value", 422, api.Post(readings, sensor_error, j.token)});
  cases.push_back({"future timestamp", 422, api.Post(readings, future, j.token)});
  cases.push_back({"conflicting retry", 409, api.Post(readings, Reading("ok", 0.4), j.token)});
  cases.push_back({"too large", 413, api.PostRaw(readings, std::string(20000, ' '), j.token)});
  // Only the admin learns that a session does not exist; a token of another session is told so.
  cases.push_back({"unknown session", 403,
                   api.Post("/api/v1/sessions/s-nope/measurements", Reading("x8", 0.3), j.token)});
  cases.push_back(
      {"bad display name", 400,
       api.Post("/api/v1/sessions/" + j.session + "/agents", {{"displayName", ""}}, j.join)});
  cases.push_back({"long display name", 400,
                   api.Post("/api/v1/sessions/" + j.session + "/agents",
                            {{"displayName", std::string(33, 'n')}}, j.join)});
  cases.push_back({"bad grid", 400, api.Post("/api/v1/sessions", {{"cellSizeM", 10}})});
  cases.push_back({"session from off the laptop", 403,
                   api.Post("/api/v1/sessions", {{"centreOnFirstAgent", true}}, j.token)});
  for (const Case& c : cases) {
    ASSERT_TRUE(c.result) << c.what;
    EXPECT_EQ(c.result->status, c.status) << c.what << ": " << c.result->body;
    if (c.result->status >= 400 && c.result->status != 413) {
      EXPECT_TRUE(json::parse(c.result->body).contains("error")) << c.what;
    }
  }
  EXPECT_EQ(ReadingCount(api, j), before);

  // Another agent's token may not act for this one.
  auto other =
      api.Post("/api/v1/sessions/" + j.session + "/agents", {{"displayName", "Ben"}}, j.join);
  const std::string other_token = Body(other)["agentToken"];
  EXPECT_EQ(api.Post("/api/v1/sessions/" + j.session + "/agents/" + j.agent + "/state",
                     {{"fix", Fix()}}, other_token)
                ->status,
            403);
}

TEST(GatewayApi, RateLimitsEachAgent) {
  GatewayUnderTest gateway(123, FreshDir("rate"));
  Api api(gateway.http_port());
  const Joined j = CreateAndJoin(api);
  int limited = 0;
  for (int i = 0; i < 40; ++i) {
    auto r = api.Post("/api/v1/sessions/" + j.session + "/agents/" + j.agent + "/state",
                      {{"fix", Fix()}, {"stampUnixMs", std::to_string(NowUnixMs())}}, j.token);
    limited += r->status == 429;
  }
  EXPECT_GT(limited, 10);
}

TEST(GatewayApi, StaticFilesCannotEscapeTheWebRoot) {
  const fs::path dir = FreshDir("static");
  GatewayUnderTest gateway(124, dir);
  Api api(gateway.http_port());
  for (const char* path :
       {"/../secret.txt", "/app/../../secret.txt", "/%2e%2e/secret.txt", "/..%2fsecret.txt",
        "/app/%2E%2E/%2E%2E/secret.txt", "/.hidden", "/app\\..\\..\\secret.txt"}) {
    auto r = api.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 404) << path;
    EXPECT_EQ(r->body.find("not for phones"), std::string::npos) << path;
  }
  // The web app's own development files stay on the laptop.
  fs::create_directories(dir / "webapp" / "node_modules" / "playwright-core");
  fs::create_directories(dir / "webapp" / "test");
  std::ofstream(dir / "webapp" / "node_modules" / "playwright-core" / "package.json") << "{}";
  std::ofstream(dir / "webapp" / "test" / "geo.test.js") << "//";
  std::ofstream(dir / "webapp" / "package.json") << "{}";
  std::ofstream(dir / "webapp" / "README.md") << "#";
  for (const char* path : {"/node_modules/playwright-core/package.json", "/test/geo.test.js",
                           "/package.json", "/README.md", "/test/"}) {
    EXPECT_EQ(api.Get(path)->status, 404) << path;
  }
  EXPECT_TRUE(StaticFilePath(dir / "webapp", "/app/index.html").ok());
  EXPECT_FALSE(StaticFilePath(dir / "webapp", "/../secret.txt").ok());
}

TEST(GatewayApi, EventStreamsDeliverAndResumeFromLastEventId) {
  GatewayUnderTest gateway(125, FreshDir("events"));
  Api api(gateway.http_port());
  const Joined j = CreateAndJoin(api);
  std::vector<std::string> types;  // of every event read, in order
  // A dashboard stream (join token) receives each accepted reading.
  // Reads a stream until `want` reading events arrived; `on_open` runs once the first event
  // (the snapshot) is in, so what it posts comes after the stream is open.
  auto read_events = [&](const std::string& last_id, int want, std::vector<json>* readings,
                         std::string* newest_id, const std::function<void()>& on_open) {
    bool opened = false;
    httplib::Client stream("127.0.0.1", gateway.http_port());
    stream.set_read_timeout(10, 0);
    httplib::Headers headers;
    if (!last_id.empty()) headers.emplace("Last-Event-ID", last_id);
    std::string buffer;
    stream.Get(("/api/v1/sessions/" + j.session + "/events?token=" + j.join).c_str(), headers,
               [&](const char* data, size_t length) {
                 buffer.append(data, length);
                 for (size_t end; (end = buffer.find("\n\n")) != std::string::npos;) {
                   const std::string block = buffer.substr(0, end);
                   buffer.erase(0, end + 2);
                   std::string id, type, payload;
                   std::istringstream lines(block);
                   for (std::string line; std::getline(lines, line);) {
                     if (line.rfind("id: ", 0) == 0) id = line.substr(4);
                     if (line.rfind("event: ", 0) == 0) type = line.substr(7);
                     if (line.rfind("data: ", 0) == 0) payload = line.substr(6);
                   }
                   if (!type.empty()) types.push_back(type);
                   if (type == "reading") {
                     readings->push_back(json::parse(payload));
                     *newest_id = id;
                   }
                   if (!opened && !type.empty()) {
                     opened = true;
                     if (on_open) on_open();
                   }
                 }
                 return static_cast<int>(readings->size()) < want;
               });
  };
  std::vector<json> first;
  std::string last_id;
  read_events("", 1, &first, &last_id, [&] {
    Api poster(gateway.http_port());
    poster.Post("/api/v1/sessions/" + j.session + "/measurements", Reading("e-1", 0.2), j.token);
  });
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0]["readingId"], "e-1");
  EXPECT_EQ(first[0]["agentId"], j.agent);
  // Someone joins and two more readings arrive while nobody listens; resuming from the last id
  // delivers exactly them, after the dashboard's list of agents that the join sent at once.
  api.Post("/api/v1/sessions/" + j.session + "/agents", {{"displayName", "Cai"}}, j.join);
  api.Post("/api/v1/sessions/" + j.session + "/measurements", Reading("e-2", 0.2), j.token);
  api.Post("/api/v1/sessions/" + j.session + "/measurements", Reading("e-3", 0.2), j.token);
  std::vector<json> missed;
  std::string ignored;
  types.clear();
  read_events(last_id, 2, &missed, &ignored, nullptr);
  ASSERT_EQ(missed.size(), 2u);
  const auto first_reading = std::find(types.begin(), types.end(), "reading");
  EXPECT_NE(std::find(types.begin(), first_reading, "agents"), first_reading);
  EXPECT_EQ(std::count(types.begin(), types.end(), "reading"), 2);
  EXPECT_EQ(missed[0]["readingId"], "e-2");
  EXPECT_EQ(missed[1]["readingId"], "e-3");
}

TEST(GatewayApi, ARestartedGatewayKeepsTokensReadingsAndItsCertificate) {
  const fs::path dir = FreshDir("restart");
  Joined j;
  std::string fingerprint;
  const json kept = Reading("k-1", 0.2);
  {
    GatewayUnderTest gateway(126, dir, /*https=*/true);
    ASSERT_GT(gateway.https_port(), 0);
    httplib::SSLClient tls("127.0.0.1", gateway.https_port());
    tls.enable_server_certificate_verification(false);  // self-signed
    auto health = tls.Get("/healthz");
    ASSERT_TRUE(health) << "no TLS answer";
    fingerprint = Body(health)["certificateSha256"];
    EXPECT_EQ(fingerprint.size(), 95u);  // 32 bytes as AA:BB:…
    Api api(gateway.http_port());
    j = CreateAndJoin(api);
    ASSERT_EQ(api.Post("/api/v1/sessions/" + j.session + "/measurements", kept, j.token)->status,
              201);
  }
  GatewayUnderTest again(126, dir, /*https=*/true);
  Api api(again.http_port());
  EXPECT_EQ(ReadingCount(api, j), 1u);
  EXPECT_EQ(api.Post("/api/v1/sessions/" + j.session + "/measurements", kept, j.token)->status,
            200);  // still a duplicate
  EXPECT_EQ(
      api.Post("/api/v1/sessions/" + j.session + "/measurements", Reading("k-2", 0.2), j.token)
          ->status,
      201);
  EXPECT_EQ(Body(api.Get("/healthz"))["certificateSha256"], fingerprint);
}

}  // namespace
}  // namespace bionic::gateway
