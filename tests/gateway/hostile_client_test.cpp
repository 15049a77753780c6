// The gateway against a hostile client (issue 13's probe, one test per finding): every resource
// a request can make it hold is bounded, reaching a bound is a clear 4xx/503, and nothing a
// client does starves the others. Loopback only: attackers connect from other 127.0.0.0/8
// addresses (127.0.0.2 …), which the gateway treats as other hosts; the phone and the laptop
// use 127.0.0.1. Counts are bounded; the only time asserted is the issue's correctness bound
// (a phone's post completes within 2 s during an attack). DDS domains 135–148.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <openssl/err.h>
#include <openssl/ssl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <thread>
#include <vector>

#include <bionic/msg/MapEstimate.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include "core/clock.h"
#include "gateway/event_hub.h"
#include "gateway/gateway_store.h"
#include "gateway/http_api.h"
#include "gateway/json_check.h"
#include "gateway/registry.h"
#include "gateway/secrets.h"
#include "gateway/validation.h"
#include "recorder/recorder_node.h"
#include "store/export.h"
#include "store/session_store.h"
#include "store/sqlite.h"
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
using Clock = std::chrono::steady_clock;

// --- raw sockets, from any loopback address -------------------------------------------------

int ConnectFrom(const std::string& source_ip, int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return -1;
  sockaddr_in source{};
  source.sin_family = AF_INET;
  inet_pton(AF_INET, source_ip.c_str(), &source.sin_addr);
  sockaddr_in target{};
  target.sin_family = AF_INET;
  target.sin_port = htons(static_cast<uint16_t>(port));
  inet_pton(AF_INET, "127.0.0.1", &target.sin_addr);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&source), sizeof source) != 0 ||
      ::connect(fd, reinterpret_cast<sockaddr*>(&target), sizeof target) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

bool SendAll(int fd, const std::string& data) {
  size_t sent = 0;
  while (sent < data.size()) {
    const ssize_t n = ::send(fd, data.data() + sent, data.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) return false;
    sent += static_cast<size_t>(n);
  }
  return true;
}

// Everything the peer sends until it closes or `timeout` passes.
std::string ReadAll(int fd, std::chrono::milliseconds timeout) {
  std::string out;
  const auto until = Clock::now() + timeout;
  char buffer[8192];
  while (Clock::now() < until) {
    pollfd p{fd, POLLIN, 0};
    const int left = static_cast<int>(
        std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now()).count());
    if (::poll(&p, 1, std::max(1, left)) <= 0) break;
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n <= 0) break;
    out.append(buffer, static_cast<size_t>(n));
  }
  return out;
}

// True once the peer has closed `fd` (EOF or reset), waiting up to `timeout`.
bool ClosedByPeer(int fd, std::chrono::milliseconds timeout) {
  const auto until = Clock::now() + timeout;
  char buffer[4096];
  while (Clock::now() < until) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, MSG_DONTWAIT);
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK)) return true;
  }
  return false;
}

std::string RawRequest(const std::string& source_ip, int port, const std::string& request) {
  const int fd = ConnectFrom(source_ip, port);
  if (fd < 0) return "";
  SendAll(fd, request);
  std::string response = ReadAll(fd, std::chrono::seconds(5));
  ::close(fd);
  return response;
}

int StatusOf(const std::string& response) {
  if (response.rfind("HTTP/1.1 ", 0) != 0) return 0;
  return std::atoi(response.c_str() + 9);
}

int64_t RssBytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::atoll(line.c_str() + 6) * 1024;
  }
  return 0;
}

json LimitNamed(const json& health, const std::string& name) {
  for (const json& l : health["limits"]) {
    if (l["name"] == name) return l;
  }
  return json();
}

json FixedGrid() {
  return {{"name", "field"},
          {"grid",
           {{"originLatDeg", 40.7643},
            {"originLonDeg", -74.1712},
            {"cellSizeM", 10},
            {"widthCells", 15},
            {"heightCells", 15}}}};
}

struct Session {
  std::string id, join;
  std::vector<std::pair<std::string, std::string>> agents;  // (id, token)
};

Session CreateWithAgents(Api& api, int agents) {
  auto created = api.Post("/api/v1/sessions", FixedGrid());
  EXPECT_EQ(created->status, 201) << created->body;
  Session s;
  s.id = Body(created)["session"]["sessionId"];
  s.join = Body(created)["joinToken"];
  for (int i = 0; i < agents; ++i) {
    auto joined = api.Post("/api/v1/sessions/" + s.id + "/agents",
                           {{"displayName", std::string("P").append(std::to_string(i))}}, s.join);
    EXPECT_EQ(joined->status, 201) << joined->body;
    s.agents.emplace_back(Body(joined)["agentId"], Body(joined)["agentToken"]);
  }
  return s;
}

std::unique_ptr<httplib::SSLClient> Phone(int port) {
  auto client = std::make_unique<httplib::SSLClient>("127.0.0.1", port);
  client->enable_server_certificate_verification(false);
  client->set_read_timeout(10, 0);
  client->set_connection_timeout(5, 0);
  return client;
}

// --- 1: sessions, readings and agents are bounded below the DDS histories -------------------

TEST(HostileClient, ThreeHundredSessionsThenARestartThatComesBackHealthy) {
  const fs::path dir = FreshDir("hostile_sessions");
  std::string kept_id, kept_join;
  {
    GatewayUnderTest gateway(135, dir);
    ASSERT_GT(gateway.http_port(), 0);
    Api api(gateway.http_port());
    int created = 0, refused = 0;
    for (int i = 0; i < 300; ++i) {
      auto r = api.Post("/api/v1/sessions", FixedGrid());
      ASSERT_TRUE(r);
      if (r->status == 201) {
        ++created;
        kept_id = Body(r)["session"]["sessionId"];
        kept_join = Body(r)["joinToken"];
      } else {
        ++refused;
        EXPECT_EQ(r->status, 429) << r->body;
        EXPECT_NE(Body(r)["error"].get<std::string>().find("most sessions"), std::string::npos);
      }
    }
    EXPECT_EQ(created, RegistryOptions{}.max_sessions);
    EXPECT_EQ(refused, 300 - created);
    const json health = Body(api.Get("/healthz"));
    EXPECT_EQ(LimitNamed(health, "sessions")["used"], created);
    EXPECT_EQ(LimitNamed(health, "sessions")["max"], created);
    EXPECT_NE(health["problems"].dump().find("sessions: the limit"), std::string::npos);
  }
  // The restart republishes every stored session: it fits, and the gateway serves.
  GatewayUnderTest again(135, dir);
  ASSERT_GT(again.http_port(), 0) << "the gateway did not come back";
  Api api(again.http_port());
  auto health = api.Get("/healthz");
  ASSERT_EQ(health->status, 200);
  EXPECT_EQ(Body(health)["sessions"], RegistryOptions{}.max_sessions);
  EXPECT_EQ(Body(health)["problems"].dump().find("republishing"), std::string::npos)
      << health->body;
  auto session = api.Get("/api/v1/sessions/" + kept_id, kept_join);
  EXPECT_EQ(session->status, 200) << session->body;
}

TEST(HostileClient, ReadingsAgentsAndGridCellsAreBounded) {
  const fs::path dir = fs::path(::testing::TempDir()) / "bionic_hostile_bounds";
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto store = GatewayStore::Open((dir / "gateway.sqlite").string());
  ASSERT_TRUE(store.ok());
  EventHub hub(1);
  RegistryOptions options;
  options.join_key = "0123456789abcdef0123456789abcdef";
  options.max_sessions = 2;
  options.max_agents = 3;
  options.max_readings_per_session = 2;
  options.max_readings = 3;
  options.join_burst = 100;
  Outbox recovered;
  auto registry = Registry::Create(&*store, &hub, options, &recovered);
  ASSERT_TRUE(registry.ok());
  const int64_t now = NowUnixMs();
  api::CreateSessionRequest request;
  ASSERT_TRUE(FromApiJson(FixedGrid().dump(), &request).ok());
  api::CreateSessionRequest huge = request;
  huge.mutable_grid()->set_width_cells(1000);
  huge.mutable_grid()->set_height_cells(1000);
  Outbox out;
  EXPECT_EQ((*registry)->CreateSession(huge, now, &out).status().code(),
            Status::Code::kInvalidArgument);
  std::vector<std::string> ids;
  for (int i = 0; i < 2; ++i)
    ids.push_back((*registry)->CreateSession(request, now, &out)->session().session_id());
  EXPECT_EQ((*registry)->CreateSession(request, now, &out).status().code(),
            Status::Code::kResourceExhausted);
  api::JoinRequest join;
  std::vector<std::pair<std::string, std::string>> agents;  // (session, agent)
  for (int i = 0; i < 3; ++i) {
    join.set_display_name("Ana " + std::to_string(i));  // names are unique in a session
    auto joined = (*registry)->Join(ids[i % 2], join, now);
    ASSERT_TRUE(joined.ok()) << joined.status().ToString();
    agents.emplace_back(ids[i % 2], joined->agent_id());
  }
  join.set_display_name("Ana 3");
  EXPECT_EQ((*registry)->Join(ids[0], join, now).status().code(), Status::Code::kResourceExhausted);
  auto post = [&](const std::string& session, const std::string& agent, const std::string& id) {
    api::MeasurementRequest m;
    m.set_reading_id(id);
    m.set_taken_unix_ms(now);
    m.mutable_fix()->set_lat_deg(40.7643 + 0.0003);
    m.mutable_fix()->set_lon_deg(-74.1712 + 0.0003);
    m.mutable_fix()->set_accuracy_m(3);
    m.set_value(0.3);
    Outbox o;
    return (*registry)->PostMeasurement(session, agent, m, now, &o).status();
  };
  // agents[0] and agents[2] are in session 0: two readings fill it.
  EXPECT_TRUE(post(agents[0].first, agents[0].second, "r1").ok());
  EXPECT_TRUE(post(agents[2].first, agents[2].second, "r2").ok());
  const Status full = post(agents[0].first, agents[0].second, "r3");
  EXPECT_EQ(full.code(), Status::Code::kFailedPrecondition);
  EXPECT_NE(full.message().find("most readings"), std::string::npos);
  // Three in the gateway fill it, whatever the session.
  EXPECT_TRUE(post(agents[1].first, agents[1].second, "r4").ok());
  EXPECT_EQ(post(agents[1].first, agents[1].second, "r5").code(),
            Status::Code::kFailedPrecondition);
  // Readings arriving on DDS past a session's bound are dropped, and /healthz says so.
  msg::Measurement extra;
  extra.session_id(ids[0]);
  extra.measurement_id("sim-1");
  (*registry)->OnReading(extra, false);
  const api::Health health = (*registry)->Health(now);
  EXPECT_NE(health.DebugString().find("were not kept"), std::string::npos);
  EXPECT_EQ(health.status(), "degraded");
}

// --- 2: no admin from a web page --------------------------------------------------------------

TEST(HostileClient, AWebPageOfAnotherOriginIsNotTheAdmin) {
  const fs::path dir = FreshDir("hostile_origin");
  GatewayUnderTest gateway(136, dir);
  ASSERT_GT(gateway.http_port(), 0);
  const int port = gateway.http_port();
  Api api(port);
  const std::string body = FixedGrid().dump();
  const std::string host = "127.0.0.1:" + std::to_string(port);
  // Being on loopback is not enough: any process or page of the laptop is there too.
  Api nobody(port, "");
  auto keyless = nobody.Post("/api/v1/sessions", FixedGrid());
  EXPECT_EQ(keyless->status, 401) << keyless->body;
  EXPECT_NE(keyless->body.find("laptop key"), std::string::npos) << keyless->body;
  EXPECT_EQ(nobody.Get("/api/v1/sessions")->status, 401);
  EXPECT_EQ(Api(port, "a-guessed-key").Get("/api/v1/sessions")->status, 401);
  // A no-cors POST from a page is text/plain: refused, nothing made (even with the key, which
  // such a page cannot send).
  const std::pair<std::string, std::string> key = {
      "Authorization", "Bearer " + std::string(testing::kTestLaptopKey)};
  auto plain = api.client.Post("/api/v1/sessions", {key}, body, "text/plain");
  EXPECT_EQ(plain->status, 400) << plain->body;
  // JSON with a foreign Origin, or marked cross-site by the browser.
  auto foreign = api.client.Post("/api/v1/sessions", {{"Origin", "http://evil.example"}, key}, body,
                                 "application/json");
  EXPECT_EQ(foreign->status, 403) << foreign->body;
  auto cross = api.client.Post("/api/v1/sessions", {{"Sec-Fetch-Site", "cross-site"}, key}, body,
                               "application/json");
  EXPECT_EQ(cross->status, 403) << cross->body;
  auto same_site = api.client.Post("/api/v1/sessions", {{"Sec-Fetch-Site", "same-site"}, key}, body,
                                   "application/json");
  EXPECT_EQ(same_site->status, 403) << same_site->body;
  EXPECT_EQ(Body(api.Get("/api/v1/sessions"))["sessions"].size(), 0u);
  // The dashboard's own page: same origin.
  auto own = api.client.Post("/api/v1/sessions",
                             {{"Origin", "http://" + host}, {"Sec-Fetch-Site", "same-origin"}, key},
                             body, "application/json");
  ASSERT_EQ(own->status, 201) << own->body;
  const std::string session = Body(own)["session"]["sessionId"];
  const std::string join = Body(own)["joinToken"];

  // DNS rebinding: the attacker's name in Host gets no join link.
  const std::string rebound =
      RawRequest("127.0.0.1", port,
                 "GET /api/v1/sessions HTTP/1.1\r\nHost: evil.example:" + std::to_string(port) +
                     "\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(StatusOf(rebound), 403) << rebound;
  EXPECT_EQ(rebound.find(join), std::string::npos);

  // The laptop (or the admin token) is not an agent: it cannot post an agent's state.
  auto joined = api.Post("/api/v1/sessions/" + session + "/agents", {{"displayName", "Ana"}}, join);
  ASSERT_EQ(joined->status, 201);
  const std::string agent = Body(joined)["agentId"], token = Body(joined)["agentToken"];
  const json state = {{"fix", Fix()}, {"stampUnixMs", std::to_string(NowUnixMs())}};
  const std::string state_path = "/api/v1/sessions/" + session + "/agents/" + agent + "/state";
  EXPECT_EQ(api.Post(state_path, state)->status, 403);
  EXPECT_EQ(api.Post(state_path, state, "admin-secret")->status, 403);
  // A token in the query string of a POST is not a credential (it would sit in logs).
  EXPECT_EQ(api.Post(state_path + "?token=" + token, state)->status, 403);
  EXPECT_EQ(api.Post(state_path, state, token)->status, 200);

  // Every answer, page or API, carries the security headers.
  for (const std::string& path :
       std::vector<std::string>{"/", "/healthz", "/api/v1/sessions/" + session}) {
    auto r = api.Get(path, join);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->get_header_value("Content-Security-Policy"), kContentSecurityPolicy) << path;
    EXPECT_EQ(r->get_header_value("X-Content-Type-Options"), "nosniff") << path;
    EXPECT_EQ(r->get_header_value("X-Frame-Options"), "DENY") << path;
    EXPECT_EQ(r->get_header_value("Referrer-Policy"), "no-referrer") << path;
  }
}

// --- 3: one client cannot starve the listener -------------------------------------------------

TEST(HostileClient, SlowlorisOfThreeHundredConnectionsDoesNotStopAPhone) {
  const fs::path dir = FreshDir("hostile_slowloris");
  GatewayUnderTest gateway(137, dir, /*https=*/true,
                           [](GatewayOptions& o) { o.request_timeout_ms = 2000; });
  ASSERT_GT(gateway.https_port(), 0);
  Api api(gateway.http_port());
  const Session s = CreateWithAgents(api, 1);
  const int port = gateway.https_port();

  // 300 attackers from ten addresses (under the per-address cap): half trickle a byte now and
  // then (a TLS record that never completes), half stay silent.
  std::vector<int> attackers;
  for (int i = 0; i < 300; ++i) {
    const int fd = ConnectFrom("127.0.0." + std::to_string(2 + i % 10), port);
    ASSERT_GE(fd, 0);
    attackers.push_back(fd);
  }
  // From one more address, more than it may hold: the rest are closed at once.
  std::vector<int> greedy;
  for (int i = 0; i < 80; ++i) greedy.push_back(ConnectFrom("127.0.0.20", port));
  std::atomic<bool> dripping{true};
  std::thread drip([&] {
    while (dripping) {
      for (size_t i = 0; i < attackers.size(); i += 2) SendAll(attackers[i], "\x16");
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
    }
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // let the attack settle in

  auto phone = Phone(port);
  const auto started = Clock::now();
  auto posted = phone->Post(("/api/v1/sessions/" + s.id + "/measurements").c_str(),
                            {{"Authorization", "Bearer " + s.agents[0].second}},
                            Reading("r-1", 0.3).dump(), "application/json");
  const auto took = Clock::now() - started;
  ASSERT_TRUE(posted) << httplib::to_string(posted.error());
  EXPECT_EQ(posted->status, 201) << posted->body;
  EXPECT_LT(took, std::chrono::seconds(2));
  auto health = phone->Get("/healthz");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);

  int refused = 0;
  for (int fd : greedy) refused += fd < 0 || ClosedByPeer(fd, std::chrono::milliseconds(100));
  EXPECT_GE(refused, 80 - GatewayOptions{}.max_connections_per_ip);
  // Every attacker is cut once its head has not arrived within the request timeout.
  int cut = 0;
  for (int fd : attackers) cut += ClosedByPeer(fd, std::chrono::seconds(6));
  dripping = false;
  drip.join();
  EXPECT_EQ(cut, 300);
  for (int fd : attackers) ::close(fd);
  for (int fd : greedy) {
    if (fd >= 0) ::close(fd);
  }
}

TEST(HostileClient, ThreeHundredEventStreamsDoNotBlockPosts) {
  const fs::path dir = FreshDir("hostile_streams");
  auto gateway = std::make_unique<GatewayUnderTest>(138, dir, /*https=*/true);
  ASSERT_GT(gateway->https_port(), 0);
  const int port = gateway->https_port();
  Api api(gateway->http_port());
  const Session s = CreateWithAgents(api, 75);
  std::atomic<int> open{0};
  std::vector<std::thread> streams;
  for (int i = 0; i < 300; ++i) {
    const std::string token = s.agents[static_cast<size_t>(i / 4)].second;
    streams.emplace_back([&, token] {
      auto client = Phone(port);
      client->set_read_timeout(60, 0);
      bool counted = false;
      client->Get(("/api/v1/sessions/" + s.id + "/events").c_str(),
                  {{"Authorization", "Bearer " + token}}, [&](const char*, size_t) {
                    if (!counted) ++open;
                    counted = true;
                    return true;
                  });
    });
  }
  for (const auto until = Clock::now() + std::chrono::seconds(60);
       open < 300 && Clock::now() < until;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_EQ(open.load(), 300);
  // A fifth stream of one agent is refused at once, not held.
  auto phone = Phone(port);
  auto fifth = phone->Get(("/api/v1/sessions/" + s.id + "/events").c_str(),
                          {{"Authorization", "Bearer " + s.agents[0].second}});
  ASSERT_TRUE(fifth);
  EXPECT_EQ(fifth->status, 429) << fifth->body;
  // While every stream is open, phones still post.
  for (int i = 0; i < 10; ++i) {
    auto posted =
        phone->Post(("/api/v1/sessions/" + s.id + "/measurements").c_str(),
                    {{"Authorization", "Bearer " + s.agents[static_cast<size_t>(i)].second}},
                    Reading("r-" + std::to_string(i), 0.3).dump(), "application/json");
    ASSERT_TRUE(posted) << httplib::to_string(posted.error());
    EXPECT_EQ(posted->status, 201) << posted->body;
  }
  const json health = Body(api.Get("/healthz"));
  EXPECT_EQ(LimitNamed(health, "eventStreams")["used"], 300);
  gateway.reset();  // ends the streams
  for (std::thread& t : streams) t.join();
}

// --- 4: header count, header size and body size are bounded before they are held ------------

TEST(HostileClient, FortyRequestsOfAHundredThousandHeadersKeepMemoryBounded) {
  const fs::path dir = FreshDir("hostile_headers");
  GatewayUnderTest gateway(139, dir);
  ASSERT_GT(gateway.http_port(), 0);
  const int port = gateway.http_port();
  const std::string host = "Host: 127.0.0.1:" + std::to_string(port) + "\r\n";
  // Warm up: the first requests allocate what any gateway keeps (threads, buffers).
  for (int i = 0; i < 3; ++i) {
    RawRequest("127.0.0.2", port, "GET /healthz HTTP/1.1\r\n" + host + "Connection: close\r\n\r\n");
  }
  const int64_t before = RssBytes();
  std::vector<std::thread> clients;
  std::atomic<int> answered_ok{0};
  for (int c = 0; c < 40; ++c) {
    clients.emplace_back([&, c] {
      const int fd = ConnectFrom("127.0.0." + std::to_string(2 + c % 4), port);
      if (fd < 0) return;
      std::string chunk = "GET /healthz HTTP/1.1\r\n" + host;
      bool sending = true;
      for (int h = 0; h < 100000 && sending; ++h) {
        chunk += "X-Padding-" + std::to_string(h) + ": " + std::string(60, 'v') + "\r\n";
        if (chunk.size() > 64 * 1024) {
          sending = SendAll(fd, chunk);
          chunk.clear();
        }
      }
      if (sending) SendAll(fd, chunk + "\r\n");
      const std::string response = ReadAll(fd, std::chrono::seconds(5));
      if (StatusOf(response) == 200) ++answered_ok;
      ::close(fd);
    });
  }
  for (std::thread& t : clients) t.join();
  const int64_t after = RssBytes();
  EXPECT_EQ(answered_ok.load(), 0);
  EXPECT_LT(after - before, 50LL * 1024 * 1024) << "RSS " << before << " -> " << after;

  // Just over the header count: 431, with a message.
  std::string many = "GET /healthz HTTP/1.1\r\n" + host;
  for (int h = 0; h < 101; ++h) many += "X-H" + std::to_string(h) + ": 1\r\n";
  const std::string counted = RawRequest("127.0.0.2", port, many + "\r\n");
  EXPECT_EQ(StatusOf(counted), 431) << counted;
  EXPECT_NE(counted.find("header lines"), std::string::npos);
  // A body announced larger than the bound: 413 before any of it is read, then closed.
  const int fd = ConnectFrom("127.0.0.2", port);
  ASSERT_GE(fd, 0);
  SendAll(fd, "POST /api/v1/sessions HTTP/1.1\r\n" + host +
                  "Content-Type: application/json\r\nContent-Length: 10000000000\r\n\r\n{");
  const std::string big = ReadAll(fd, std::chrono::seconds(5));
  EXPECT_EQ(StatusOf(big), 413) << big;
  ::close(fd);
}

// --- 5, 7, 12: validation with no defaults ----------------------------------------------------

TEST(HostileClient, MissingNullOrRepeatedFieldsAndUnsafeTextAreRefused) {
  const fs::path dir = FreshDir("hostile_validation");
  GatewayUnderTest gateway(141, dir);
  ASSERT_GT(gateway.http_port(), 0);
  Api api(gateway.http_port());
  const Session s = CreateWithAgents(api, 1);
  const std::string path = "/api/v1/sessions/" + s.id + "/measurements";
  const std::string token = s.agents[0].second;
  json missing = Reading("r-1", 0.3);
  missing.erase("value");
  json null_value = Reading("r-2", 0.3);
  null_value["value"] = nullptr;
  json no_lat = Reading("r-3", 0.3);
  no_lat["fix"].erase("latDeg");
  struct Case {
    std::string what, body, error;
  };
  const std::vector<Case> cases = {
      {"missing value", missing.dump(), "value is required"},
      {"null value", null_value.dump(), "value is required"},
      {"missing latitude", no_lat.dump(), "fix.latDeg is required"},
      {"repeated key", R"({"readingId": "r-4", "value": 0.3, "value": 0.6})", "twice"},
  };
  for (const Case& c : cases) {
    auto r = api.PostRaw(path, c.body, token);
    EXPECT_EQ(r->status, 400) << c.what << ": " << r->body;
    EXPECT_NE(r->body.find(c.error), std::string::npos) << c.what << ": " << r->body;
  }
  json formula = Reading("r-5", 0.3);
  formula["sensor"] = {{"sensorId", "=HYPERLINK(\"http://evil.example\")"}};
  EXPECT_EQ(api.Post(path, formula, token)->status, 400);
  json newline = Reading("r-6", 0.3);
  newline["sensor"] = {{"sensorId", "T12\r\nx"}};
  EXPECT_EQ(api.Post(path, newline, token)->status, 400);
  EXPECT_EQ(Body(api.Get("/api/v1/sessions/" + s.id + "/readings", s.join))["readings"].size(), 0u);
  json serial = Reading("r-7", 0.3);
  serial["sensor"] = {{"sensorId", "TEROS12-1-4Z2"}};
  EXPECT_EQ(api.Post(path, serial, token)->status, 201);

  // Names: no bidi overrides or invisible characters (one name passing for another).
  // (Raw JSON: some of these are not valid UTF-8, which a JSON library would refuse to write.)
  for (const char* name : {"Ana\xe2\x80\xaelI",  // U+202E
                           "A\xe2\x80\x8bna",    // U+200B
                           "Ana\xef\xbb\xbf",    // U+FEFF
                           "An\xc0\xa1",         // over-long '!'
                           "A\xc2\x85"}) {       // U+0085 (C1 control)
    auto r = api.PostRaw("/api/v1/sessions/" + s.id + "/agents",
                         std::string("{\"displayName\": \"") + name + "\"}", s.join);
    EXPECT_EQ(r->status, 400) << r->body;
  }
  EXPECT_EQ(
      api.Post("/api/v1/sessions/" + s.id + "/agents", {{"displayName", "Zoë"}}, s.join)->status,
      201);
  auto renamed = FixedGrid();
  renamed["name"] = "Field\xe2\x81\xa6";  // U+2066, a bidi isolate
  EXPECT_EQ(api.Post("/api/v1/sessions", renamed)->status, 400);
}

TEST(HostileClient, CsvExportNeutralisesFormulasAndQuotesLineBreaks) {
  // Readings from DDS (simulated agents, replays) are not checked by the gateway's rules, so
  // the export itself must be safe.
  msg::Measurement m;
  m.session_id("s-1");
  m.measurement_id("=cmd|'/c calc'!A1");
  m.agent_id("a1");
  m.sensor_id("@SUM(1+1)\r\nx");
  m.source("+phone");
  const std::string csv = store::ReadingsCsv({m});
  EXPECT_NE(csv.find(",'=cmd|'/c calc'!A1,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",\"'@SUM(1+1)\r\nx\","), std::string::npos) << csv;
  // The source column, followed by the session name, person, variable and unit (empty here).
  EXPECT_NE(csv.find(",'+phone,"), std::string::npos) << csv;
  EXPECT_EQ(csv.find(",=cmd"), std::string::npos);
}

TEST(HostileClient, JsonScannerRefusesRepeatsAtAnyDepthAndKnowsNulls) {
  EXPECT_FALSE(ScanJson(R"({"fix": {"latDeg": 1, "latDeg": 2}})").ok());
  EXPECT_FALSE(ScanJson(R"({"a": [{"b": 1, "b": 1}]})").ok());
  EXPECT_FALSE(ScanJson(R"({"a": 1} x)").ok());
  EXPECT_FALSE(ScanJson(std::string(100, '[') + std::string(100, ']')).ok());
  auto shape = ScanJson(R"({"a": null, "b": {"c": 0}, "d": [1, 2]})");
  ASSERT_TRUE(shape.ok());
  EXPECT_EQ(shape->present, (std::set<std::string>{"b", "b.c", "d"}));
  EXPECT_FALSE(RequireFields(*shape, {"a"}).ok());
  EXPECT_TRUE(ConstantTimeEquals("abc", "abc"));
  EXPECT_FALSE(ConstantTimeEquals("abc", "abd"));
  EXPECT_FALSE(ConstantTimeEquals("abc", "abcd"));
}

// --- 6, 10, 11: disk faults are loud and consistent -------------------------------------------

TEST(HostileClient, ANonWritableJournalIsRefusedLoudlyAndCountsNothing) {
  const fs::path dir = FreshDir("hostile_disk");
  GatewayUnderTest gateway(142, dir);
  ASSERT_GT(gateway.http_port(), 0);
  Api api(gateway.http_port());
  api.client.set_read_timeout(30, 0);
  auto created = api.Post(
      "/api/v1/sessions",
      {{"centreOnFirstAgent", true}, {"cellSizeM", 10}, {"widthCells", 15}, {"heightCells", 15}});
  ASSERT_EQ(created->status, 201);
  const std::string id = Body(created)["session"]["sessionId"], join = Body(created)["joinToken"];
  auto joined = api.Post("/api/v1/sessions/" + id + "/agents", {{"displayName", "Ana"}}, join);
  ASSERT_EQ(joined->status, 201);
  const std::string agent = Body(joined)["agentId"], token = Body(joined)["agentToken"];
  const std::string db_path = (dir / "gateway" / "gateway.sqlite").string();

  // Another writer holds the file (as a full disk would refuse the write): the first fix
  // cannot store the grid, so it is not defined.
  auto blocker = store::Database::Open(db_path);
  ASSERT_TRUE(blocker.ok());
  ASSERT_TRUE(blocker->Exec("BEGIN EXCLUSIVE").ok());
  const json state = {{"fix", Fix()}, {"stampUnixMs", std::to_string(NowUnixMs())}};
  const std::string state_path = "/api/v1/sessions/" + id + "/agents/" + agent + "/state";
  auto first_fix = api.Post(state_path, state, token);
  EXPECT_EQ(first_fix->status, 503) << first_fix->body;
  EXPECT_FALSE(Body(api.Get("/api/v1/sessions/" + id, join))["gridDefined"].get<bool>());
  ASSERT_TRUE(blocker->Exec("COMMIT").ok());
  ASSERT_EQ(api.Post(state_path, state, token)->status, 200);
  EXPECT_TRUE(Body(api.Get("/api/v1/sessions/" + id, join))["gridDefined"].get<bool>());

  // A reading that cannot be journaled: 503, /healthz says why, and it is not counted.
  ASSERT_TRUE(blocker->Exec("BEGIN EXCLUSIVE").ok());
  auto refused = api.Post("/api/v1/sessions/" + id + "/measurements", Reading("r-1", 0.3), token);
  EXPECT_EQ(refused->status, 503) << refused->body;
  EXPECT_NE(Body(api.Get("/healthz"))["problems"].dump().find("journal cannot be written"),
            std::string::npos);
  ASSERT_TRUE(blocker->Exec("COMMIT").ok());
  auto stored = api.Post("/api/v1/sessions/" + id + "/measurements", Reading("r-2", 0.3), token);
  ASSERT_EQ(stored->status, 201) << stored->body;
  EXPECT_EQ(Body(stored)["agentSeq"], 1);
  EXPECT_EQ(Body(api.Get("/healthz"))["problems"].dump().find("journal"), std::string::npos);

  // A journal folder that cannot be made: the error names the file.
  const fs::path not_a_dir = dir / "plain-file";
  std::ofstream(not_a_dir) << "x";
  auto opened = GatewayStore::Open((not_a_dir / "gateway.sqlite").string());
  ASSERT_FALSE(opened.ok());
  EXPECT_NE(opened.status().message().find((not_a_dir / "gateway.sqlite").string()),
            std::string::npos)
      << opened.status().ToString();
}

// A reading whose confirmation from the recorder was lost (its write failed on a full disk, or
// the gateway died first) is republished at the restart, and the recorder's answer, though it
// had the reading already, confirms it: journalPending comes back to 0 and the store holds it
// once.
TEST(HostileClient, AnUnconfirmedReadingIsConfirmedAfterARestart) {
  const fs::path dir = FreshDir("hostile_pending");
  constexpr int kDomain = 147;
  std::atomic<bool> stop_recorder{false};
  auto participant = dds::Participant::Create(testing::TestDdsOptions(kDomain, "recorder-test"));
  ASSERT_TRUE(participant.ok());
  recorder::RecorderOptions recorder_options;
  recorder_options.store_path = (dir / "store.sqlite").string();
  std::thread recorder_thread([&] {
    const Status s = recorder::RunRecorderNode(**participant, recorder_options,
                                               [&] { return stop_recorder.load(); });
    EXPECT_TRUE(s.ok()) << s.ToString();
  });
  const auto pending_becomes = [](Api& api, int want) {
    for (const auto until = Clock::now() + std::chrono::seconds(30); Clock::now() < until;) {
      auto h = api.Get("/healthz");
      if (h && Body(h).value("journalPending", -1) == want) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
  };
  std::string id;
  {
    GatewayUnderTest gateway(kDomain, dir);
    ASSERT_GT(gateway.http_port(), 0);
    Api api(gateway.http_port());
    const Session s = CreateWithAgents(api, 1);
    id = s.id;
    for (const char* reading : {"r-1", "r-2"}) {
      auto posted = api.Post("/api/v1/sessions/" + s.id + "/measurements", Reading(reading, 0.3),
                             s.agents[0].second);
      ASSERT_EQ(posted->status, 201) << posted->body;
    }
    EXPECT_TRUE(pending_becomes(api, 0)) << "the recorder did not confirm both readings";
  }
  // The confirmation of r-2 is lost.
  {
    auto db = store::Database::Open((dir / "gateway" / "gateway.sqlite").string());
    ASSERT_TRUE(db.ok());
    ASSERT_TRUE(db->Exec("UPDATE journal SET acknowledged = 0 WHERE measurement_id = 'r-2'").ok());
  }
  {
    GatewayUnderTest again(kDomain, dir);
    Api api(again.http_port());
    EXPECT_TRUE(pending_becomes(api, 0))
        << "journalPending stayed at " << Body(api.Get("/healthz"))["journalPending"];
  }
  stop_recorder = true;
  recorder_thread.join();
  auto store = store::SessionStore::Open(recorder_options.store_path);
  ASSERT_TRUE(store.ok());
  auto rows = store->Readings(id);
  ASSERT_TRUE(rows.ok());
  EXPECT_EQ(rows->size(), 2u);
}

// --- 8: renderings bounded and cached -----------------------------------------------------------

// A map.png of a big grid at the biggest scale is capped at max_map_png_side_px (2048) pixels on
// a side, and a crowd asking for it costs one rendering per map version.
TEST(HostileClient, MapPicturesAreCappedAndRenderedOncePerVersion) {
  const fs::path dir = FreshDir("hostile_map_png");
  constexpr int kDomain = 148;
  GatewayUnderTest gateway(kDomain, dir);
  ASSERT_GT(gateway.http_port(), 0);
  Api api(gateway.http_port());
  json request = FixedGrid();
  request["grid"]["widthCells"] = 400;
  request["grid"]["heightCells"] = 100;
  auto created = api.Post("/api/v1/sessions", request);
  ASSERT_EQ(created->status, 201) << created->body;
  const std::string id = Body(created)["session"]["sessionId"];
  const std::string join = Body(created)["joinToken"];

  auto participant = dds::Participant::Create(testing::TestDdsOptions(kDomain, "kriging-test"));
  ASSERT_TRUE(participant.ok());
  auto maps = (*participant)->CreateWriter<msg::MapEstimate>();
  ASSERT_TRUE(maps.ok());
  ASSERT_TRUE((*maps)->WaitForMatched(1, std::chrono::seconds(20)));
  const auto publish = [&](uint64_t version) {
    msg::MapEstimate map;
    map.session_id(id);
    map.version(version);
    map.width_cells(400);
    map.height_cells(100);
    std::vector<double> estimate(400 * 100), variance(400 * 100, 0.01);
    for (size_t g = 0; g < estimate.size(); ++g) estimate[g] = 0.1 + 0.5 * (g % 400) / 400.0;
    map.estimate(estimate);
    map.variance(variance);
    EXPECT_TRUE((*maps)->Write(map).ok());
    for (const auto until = Clock::now() + std::chrono::seconds(20); Clock::now() < until;) {
      auto m = api.Get("/api/v1/sessions/" + id + "/map", join);
      if (m && m->status == 200 && Body(m).value("version", "") == std::to_string(version)) {
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  };
  ASSERT_TRUE(publish(1));
  const std::string png = "/api/v1/sessions/" + id + "/map.png?scale=32";
  // PNG: the width and height are big-endian at bytes 16 and 20 of the IHDR chunk.
  const auto side = [](const std::string& body, int at) {
    const auto* b = reinterpret_cast<const unsigned char*>(body.data());
    return (b[at] << 24) | (b[at + 1] << 16) | (b[at + 2] << 8) | b[at + 3];
  };
  auto first = api.Get(png, join);
  ASSERT_EQ(first->status, 200) << first->body;
  ASSERT_GT(first->body.size(), 24u);
  EXPECT_EQ(side(first->body, 16), 2000);  // 400 cells at the scale that fits: 5, not 32
  EXPECT_EQ(side(first->body, 20), 500);
  EXPECT_EQ(first->get_header_value("Cache-Status"), "bionic-gateway; fwd=miss; stored");
  for (int i = 0; i < 5; ++i) {
    auto again = api.Get(png, join);
    EXPECT_EQ(again->get_header_value("Cache-Status"), "bionic-gateway; hit");
    EXPECT_EQ(again->body, first->body);
  }
  // The biggest scale is asked for in another spelling: the same picture, from the cache.
  EXPECT_EQ(api.Get("/api/v1/sessions/" + id + "/map.png?scale=6", join)
                ->get_header_value("Cache-Status"),
            "bionic-gateway; hit");
  EXPECT_EQ(api.Get("/api/v1/sessions/" + id + "/map.png?scale=33", join)->status, 400);
  // A new version is drawn anew.
  ASSERT_TRUE(publish(2));
  EXPECT_EQ(api.Get(png, join)->get_header_value("Cache-Status"),
            "bionic-gateway; fwd=miss; stored");
}

// --- 9, 12: rate limits per address, tokens, files and TLS ------------------------------------

TEST(HostileClient, FailedLoginsAndJoinsAreRateLimited) {
  const fs::path dir = FreshDir("hostile_rates");
  GatewayUnderTest gateway(144, dir);
  ASSERT_GT(gateway.http_port(), 0);
  const int port = gateway.http_port();
  Api api(port);
  const Session s = CreateWithAgents(api, 0);
  // Guessing tokens from another host: 401 each, then 429 for that address only.
  int unauthorized = 0, limited = 0;
  for (int i = 0; i < 40; ++i) {
    const std::string r = RawRequest("127.0.0.3", port,
                                     "GET /api/v1/sessions/" + s.id +
                                         " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                                         "\r\nAuthorization: Bearer guess" + std::to_string(i) +
                                         "\r\nConnection: close\r\n\r\n");
    unauthorized += StatusOf(r) == 401;
    limited += StatusOf(r) == 429;
  }
  EXPECT_GE(unauthorized, 20);
  EXPECT_GE(limited, 1);
  EXPECT_EQ(api.Get("/api/v1/sessions/" + s.id, s.join)->status, 200);
  // One join token cannot make agents without bound.
  int joined = 0, refused = 0;
  for (int i = 0; i < 160; ++i) {
    auto r = api.Post("/api/v1/sessions/" + s.id + "/agents",
                      {{"displayName", std::string("P").append(std::to_string(i))}}, s.join);
    joined += r->status == 201;
    refused += r->status == 429;
  }
  EXPECT_GE(joined, static_cast<int>(RegistryOptions{}.join_burst));
  EXPECT_GE(refused, 1);
}

TEST(HostileClient, TokensAreHashedRevocableAndTlsIsAeadOnly) {
  const fs::path dir = FreshDir("hostile_tokens");
  std::string session, join, agent, token, first_join;
  {
    GatewayUnderTest gateway(145, dir, /*https=*/true);
    ASSERT_GT(gateway.https_port(), 0);
    Api api(gateway.http_port());
    const Session s = CreateWithAgents(api, 2);
    session = s.id;
    join = s.join;
    agent = s.agents[0].first;
    token = s.agents[0].second;
    // Revoked: that token stops, the other agent's does not.
    const std::string state_path = "/api/v1/sessions/" + session + "/agents/";
    const json state = {{"fix", Fix()}, {"stampUnixMs", std::to_string(NowUnixMs())}};
    EXPECT_EQ(
        api.client
            .Delete(("/api/v1/sessions/" + session + "/agents/" + agent).c_str(), api.Auth(""))
            ->status,
        204);
    EXPECT_EQ(api.Post(state_path + agent + "/state", state, token)->status, 401);
    EXPECT_EQ(
        api.Post(state_path + s.agents[1].first + "/state", state, s.agents[1].second)->status,
        200);
    // A new join token: the old one stops.
    auto rotated = api.Post("/api/v1/sessions/" + session + "/join-token", json::object());
    ASSERT_EQ(rotated->status, 200) << rotated->body;
    EXPECT_EQ(api.Get("/api/v1/sessions/" + session, join)->status, 401);
    join = Body(rotated)["joinToken"];
    EXPECT_EQ(api.Get("/api/v1/sessions/" + session, join)->status, 200);
    first_join = s.join;

    // HTTPS: HSTS, and no CBC suite on TLS 1.2.
    auto phone = Phone(gateway.https_port());
    // The laptop key is good on loopback only; the admin token anywhere.
    auto keyed = phone->Get(
        "/api/v1/sessions",
        httplib::Headers{{"Authorization", "Bearer " + std::string(testing::kTestLaptopKey)}});
    ASSERT_TRUE(keyed);
    EXPECT_EQ(keyed->status, 401);
    EXPECT_EQ(
        phone->Get("/api/v1/sessions", httplib::Headers{{"Authorization", "Bearer admin-secret"}})
            ->status,
        200);
    auto page = phone->Get("/healthz");
    ASSERT_TRUE(page);
    EXPECT_EQ(page->get_header_value("Strict-Transport-Security"), "max-age=31536000");
    auto handshake = [&](const char* ciphers) {
      SSL_CTX* ctx = SSL_CTX_new(TLS_client_method());
      SSL_CTX_set_max_proto_version(ctx, TLS1_2_VERSION);
      SSL_CTX_set_cipher_list(ctx, ciphers);
      const int fd = ConnectFrom("127.0.0.1", gateway.https_port());
      SSL* ssl = SSL_new(ctx);
      SSL_set_fd(ssl, fd);
      const bool ok = SSL_connect(ssl) == 1;
      SSL_free(ssl);
      ::close(fd);
      SSL_CTX_free(ctx);
      ERR_clear_error();
      return ok;
    };
    EXPECT_FALSE(
        handshake("AES128-SHA:AES256-SHA:ECDHE-RSA-AES128-SHA:ECDHE-ECDSA-AES128-SHA:"
                  "ECDHE-RSA-AES256-SHA:ECDHE-ECDSA-AES256-SHA"));
    EXPECT_TRUE(handshake("ECDHE-RSA-AES128-GCM-SHA256:ECDHE-ECDSA-AES128-GCM-SHA256"));
  }
  // The files are the owner's only; the database holds no agent token and no join token (those
  // are derived from join.key, which a copy of the database does not carry).
  const fs::path db = dir / "gateway" / "gateway.sqlite";
  for (const fs::path& file : {db, dir / "gateway" / "join.key"}) {
    struct stat info {};
    ASSERT_EQ(::stat(file.c_str(), &info), 0) << file;
    EXPECT_EQ(info.st_mode & 0777, 0600u) << file;
  }
  for (const fs::path& file : {db, fs::path(db.string() + "-wal")}) {
    std::ifstream in(file, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (const std::string& secret : {token, join, first_join}) {
      EXPECT_EQ(bytes.find(secret), std::string::npos) << file;
    }
  }
  // After a restart the revocation and the new join token hold.
  GatewayUnderTest again(145, dir);
  Api api(again.http_port());
  const json state = {{"fix", Fix()}, {"stampUnixMs", std::to_string(NowUnixMs())}};
  EXPECT_EQ(
      api.Post("/api/v1/sessions/" + session + "/agents/" + agent + "/state", state, token)->status,
      401);
  EXPECT_EQ(api.Get("/api/v1/sessions/" + session, join)->status, 200);
  // The dashboard can still show the join link: the same token, derived again.
  const json view = Body(api.Get("/api/v1/sessions/" + session));
  EXPECT_NE(view["joinUrl"].get<std::string>().find("&t=" + join), std::string::npos) << view;
}

TEST(HostileClient, TheLaptopKeyIsAnOwnerOnlyFileKeptAcrossRestarts) {
  const fs::path dir = FreshDir("hostile_laptop_key");
  const auto from_file = [](gateway::GatewayOptions& o) { o.laptop_key.clear(); };
  const fs::path file = dir / "gateway" / "laptop.key";
  std::string key;
  {
    GatewayUnderTest gateway(146, dir, false, from_file);
    ASSERT_GT(gateway.http_port(), 0);
    struct stat info {};
    ASSERT_EQ(::stat(file.c_str(), &info), 0);
    EXPECT_EQ(info.st_mode & 0777, 0600u);
    std::ifstream(file) >> key;
    EXPECT_EQ(key.size(), 64u);
    EXPECT_EQ(Api(gateway.http_port(), key).Get("/api/v1/sessions")->status, 200);
    EXPECT_EQ(Api(gateway.http_port()).Get("/api/v1/sessions")->status, 401);
  }
  {
    // A restart (the supervisor's) keeps it: open dashboards go on working.
    GatewayUnderTest again(146, dir, false, from_file);
    EXPECT_EQ(Api(again.http_port(), key).Get("/api/v1/sessions")->status, 200);
  }
  // A file that holds no key is refused, by name, rather than used.
  std::ofstream(file, std::ios::trunc) << "short\n";
  const auto loaded = LoadOrCreateSecret(file.string());
  ASSERT_FALSE(loaded.ok());
  EXPECT_NE(loaded.status().message().find(file.string()), std::string::npos);
  // Removed (what `bionic up` does at each start): a new one.
  fs::remove(file);
  const auto made = LoadOrCreateSecret(file.string());
  ASSERT_TRUE(made.ok()) << made.status().ToString();
  EXPECT_NE(*made, key);
}

}  // namespace
}  // namespace bionic::gateway
