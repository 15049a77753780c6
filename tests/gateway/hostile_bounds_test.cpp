// The gateway against a hostile client: what it holds is bounded (sessions, readings, agents,
// connections, event streams, headers, map pictures), and one client cannot starve the rest.
#include "hostile_support.h"

namespace bionic::gateway {
namespace {

using namespace hostile;  // NOLINT: the tests' own helpers

// --- Sessions, readings and agents are bounded below the DDS histories --------------------------

// The session count is the bound under test, not the kriging budget (kriging_admission_test).
void RoomForEverySession(GatewayOptions& o) { o.kriging_memory_mib = size_t{1} << 20; }

TEST(HostileClient, ThreeHundredSessionsThenARestartThatComesBackHealthy) {
  const fs::path dir = FreshDir("hostile_sessions");
  std::string kept_id, kept_join;
  {
    GatewayUnderTest gateway(135, dir, /*https=*/false, RoomForEverySession);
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
  GatewayUnderTest again(135, dir, /*https=*/false, RoomForEverySession);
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

// --- One client cannot starve the listener ------------------------------------------------------

TEST(HostileClient, SlowlorisOfThreeHundredConnectionsDoesNotStopAPhone) {
  GatewayUnderTest gateway(137, FreshDir("hostile_slowloris"), /*https=*/true,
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
  // Two sessions: one may hold at most 192 streams (StreamCounter's share per session).
  const Session s = CreateWithAgents(api, 48);
  const Session other = CreateWithAgents(api, 27);
  std::atomic<int> open{0};
  std::vector<std::thread> streams;
  for (int i = 0; i < 300; ++i) {
    const Session& of = i < 192 ? s : other;
    const std::string token = of.agents[static_cast<size_t>((i < 192 ? i : i - 192) / 4)].second;
    const std::string id = of.id;
    streams.emplace_back([&, token, id] {
      auto client = Phone(port);
      client->set_read_timeout(60, 0);
      bool counted = false;
      client->Get(("/api/v1/sessions/" + id + "/events").c_str(),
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

// --- Header count, header size and body size are bounded before they are held -------------------

TEST(HostileClient, FortyRequestsOfAHundredThousandHeadersKeepMemoryBounded) {
  GatewayUnderTest gateway(139, FreshDir("hostile_headers"));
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
  // Few lines, but more bytes than the head's bound: 431 too, with the bound in the message.
  std::string wide = "GET /healthz HTTP/1.1\r\n" + host;
  for (int h = 0; h < 10; ++h)
    wide += "X-W" + std::to_string(h) + ": " + std::string(7000, 'w') + "\r\n";
  const std::string widened = RawRequest("127.0.0.2", port, wide + "\r\n");
  EXPECT_EQ(StatusOf(widened), 431) << widened;
  EXPECT_NE(widened.find("larger than 64 KiB"), std::string::npos) << widened;
  // A body announced larger than the bound: 413 before any of it is read, then closed.
  const int fd = ConnectFrom("127.0.0.2", port);
  ASSERT_GE(fd, 0);
  SendAll(fd, "POST /api/v1/sessions HTTP/1.1\r\n" + host +
                  "Content-Type: application/json\r\nContent-Length: 10000000000\r\n\r\n{");
  const std::string big = ReadAll(fd, std::chrono::seconds(5));
  EXPECT_EQ(StatusOf(big), 413) << big;
  ::close(fd);
}

// --- Renderings bounded and cached --------------------------------------------------------------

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

}  // namespace
}  // namespace bionic::gateway
