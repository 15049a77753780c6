// The gateway against the second hostile-client probe: answers whose memory a request could
// multiply (ranges), bodies in chunks. Loopback only, DDS domains 152–159.
#include "hostile_support.h"

namespace bionic::gateway {
namespace {

using namespace hostile;  // NOLINT: the tests' own helpers

std::string Head(const std::string& request_line, const std::string& extra) {
  return request_line + "\r\nHost: 127.0.0.1\r\n" + extra + "Connection: close\r\n\r\n";
}

TEST(HostileRoundTwo, ManyRangesAreRefusedAndSixtyFourOfThemLeaveMemoryFlat) {
  const fs::path dir = FreshDir("hostile_ranges");
  fs::create_directories(dir / "webapp" / "lib");
  {
    std::ofstream page(dir / "webapp" / "lib" / "map-view.js");
    page << std::string(18500, 'x');
  }
  GatewayUnderTest gateway(152, dir);
  ASSERT_GT(gateway.http_port(), 0);
  const int port = gateway.http_port();

  // The probe: one 8 KB header of 2,700 ranges, each the whole file (50 MB of answer before).
  std::string ranges = "Range: bytes=0-";
  for (int i = 1; i < 2700; ++i) ranges += ",0-";
  const std::string probe = Head("GET /lib/map-view.js HTTP/1.1", ranges + "\r\n");
  const int64_t rss_before = RssBytes();
  std::vector<std::thread> clients;
  std::atomic<int> refused{0}, small{0};
  for (int c = 0; c < 64; ++c) {
    clients.emplace_back([&] {
      const std::string answer = RawRequest("127.0.0.2", port, probe);
      if (StatusOf(answer) == 416) ++refused;
      if (answer.size() < 4096) ++small;
    });
  }
  for (std::thread& t : clients) t.join();
  EXPECT_EQ(refused.load(), 64);
  EXPECT_EQ(small.load(), 64);
  // 64 connections and their threads cost 100–150 MB of this process whatever they ask; the
  // probe's answers took 50 MB each (3 GB for 64) before.
  EXPECT_LT(RssBytes() - rss_before, 512LL << 20) << "the answers grew the gateway's memory";

  // One range of a page is still answered; the API and the health answer whole.
  const std::string one =
      RawRequest("127.0.0.1", port, Head("GET /lib/map-view.js HTTP/1.1", "Range: bytes=0-99\r\n"));
  EXPECT_EQ(StatusOf(one), 206) << one.substr(0, 200);
  EXPECT_EQ(one.size() - one.find("\r\n\r\n") - 4, 100u);
  for (const char* path : {"/healthz", "/api/v1/sessions"}) {
    const std::string answer = RawRequest(
        "127.0.0.1", port,
        Head(std::string("GET ") + path + " HTTP/1.1",
             "Authorization: Bearer " + std::string(kTestLaptopKey) + "\r\n" + ranges + "\r\n"));
    EXPECT_EQ(StatusOf(answer), 200) << path << ": " << answer.substr(0, 200);
    EXPECT_EQ(answer.find("multipart/byteranges"), std::string::npos) << path;
    EXPECT_LT(answer.size(), 8192u) << path << " answered with its ranges";
  }
  const std::string twice = RawRequest(
      "127.0.0.1", port,
      Head("GET /lib/map-view.js HTTP/1.1", "Range: bytes=0-9\r\nRange: bytes=10-19\r\n"));
  EXPECT_EQ(StatusOf(twice), 416) << twice.substr(0, 200);
}

TEST(HostileRoundTwo, ABodyInChunksIsRefusedBeforeItIsRead) {
  GatewayUnderTest gateway(153, FreshDir("hostile_chunked"));
  ASSERT_GT(gateway.http_port(), 0);
  // 75 KB in 1 KB chunks, where 16 KiB is the limit (passed before: only Content-Length was
  // checked).
  std::string body;
  for (int i = 0; i < 75; ++i) {
    body += "400\r\n";
    body.append(1024, ' ');
    body += "\r\n";
  }
  body += "0\r\n\r\n";
  const std::string answer = RawRequest(
      "127.0.0.1", gateway.http_port(),
      "POST /api/v1/sessions HTTP/1.1\r\nHost: 127.0.0.1\r\nAuthorization: Bearer " +
          std::string(kTestLaptopKey) +
          "\r\nContent-Type: application/json\r\nTransfer-Encoding: chunked\r\n\r\n" + body);
  EXPECT_EQ(StatusOf(answer), 411) << answer.substr(0, 300);
  EXPECT_NE(answer.find("Content-Length"), std::string::npos);
  Api api(gateway.http_port());
  EXPECT_EQ(api.Get("/api/v1/sessions")->status, 200) << "the gateway serves on";
}

// A stream opened by `token` on session `id`, once its first bytes arrived; -1 if it did not
// open.
int OpenStream(int port, const std::string& id, const std::string& token) {
  const int fd = ConnectFrom("127.0.0.1", port);
  if (fd < 0) return -1;
  SendAll(fd, Head("GET /api/v1/sessions/" + id + "/events?token=" + token + " HTTP/1.1", ""));
  std::string head;
  char buffer[4096];
  const auto until = Clock::now() + std::chrono::seconds(10);
  while (head.find("retry:") == std::string::npos && Clock::now() < until) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) continue;
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n <= 0) break;
    head.append(buffer, static_cast<size_t>(n));
  }
  if (head.find("retry:") == std::string::npos) {
    ::close(fd);
    return -1;
  }
  return fd;
}

TEST(HostileRoundTwo, RevokingAndRotatingAndEndingCloseTheOpenStreams) {
  GatewayUnderTest gateway(154, FreshDir("hostile_revoke_streams"));
  ASSERT_GT(gateway.http_port(), 0);
  Api api(gateway.http_port());
  const Session s = CreateWithAgents(api, 2);
  const int port = gateway.http_port();
  const int revoked = OpenStream(port, s.id, s.agents[0].second);
  const int kept = OpenStream(port, s.id, s.agents[1].second);
  const int old_join = OpenStream(port, s.id, s.join);
  ASSERT_GE(revoked, 0);
  ASSERT_GE(kept, 0);
  ASSERT_GE(old_join, 0);
  // Streams beat every 5 s; each of these must close well before a beat would notice (before,
  // none of them closed at all).
  const auto soon = std::chrono::milliseconds(4000);
  ASSERT_EQ(api.Delete("/api/v1/sessions/" + s.id + "/agents/" + s.agents[0].first)->status, 204);
  EXPECT_TRUE(ClosedByPeer(revoked, soon)) << "the revoked agent's stream stayed open";
  ASSERT_EQ(api.Post("/api/v1/sessions/" + s.id + "/join-token", json::object())->status, 200);
  EXPECT_TRUE(ClosedByPeer(old_join, soon)) << "the old join token's stream stayed open";
  EXPECT_FALSE(ClosedByPeer(kept, std::chrono::milliseconds(300)))
      << "an agent still taking part lost its stream";
  ASSERT_EQ(api.Post("/api/v1/sessions/" + s.id + "/end", json::object())->status, 200);
  EXPECT_TRUE(ClosedByPeer(kept, soon)) << "the ended session's stream stayed open";
  for (int fd : {revoked, kept, old_join}) ::close(fd);
  // A stream asked of an ended session: 204, which tells an EventSource to stop.
  const std::string again = RawRequest(
      "127.0.0.1", port,
      Head("GET /api/v1/sessions/" + s.id + "/events?token=" + s.agents[1].second + " HTTP/1.1",
           ""));
  EXPECT_EQ(StatusOf(again), 204) << again.substr(0, 200);
}

TEST(HostileRoundTwo, OneSessionCannotTakeEveryStreamAndEvery429SaysWhenToRetry) {
  StreamCounter streams(6, 4, 2, 3);
  std::vector<std::shared_ptr<void>> held;
  for (const char* agent : {"a1", "a2", "a3"}) {
    auto slot = streams.Acquire("s-1", agent);
    ASSERT_TRUE(slot.ok()) << agent;
    held.push_back(*slot);
  }
  auto refused = streams.Acquire("s-1", "a4");
  EXPECT_EQ(refused.status().code(), Status::Code::kResourceExhausted);
  EXPECT_NE(refused.status().message().find("this session"), std::string::npos);
  for (const char* agent : {"b1", "b2", "b3"}) {
    auto slot = streams.Acquire("s-2", agent);
    EXPECT_TRUE(slot.ok()) << "another session's " << agent;
    if (slot.ok()) held.push_back(*slot);
  }
  held.erase(held.begin());  // a1's stream ends: s-1 may open one again
  EXPECT_TRUE(streams.Acquire("s-1", "a4").ok());

  // Joins past the burst: 429 with Retry-After (it had none).
  GatewayUnderTest gateway(155, FreshDir("hostile_retry_after"));
  ASSERT_GT(gateway.http_port(), 0);
  Api api(gateway.http_port());
  const Session s = CreateWithAgents(api, 0);
  int limited = 0;
  for (int i = 0; i < 130 && limited == 0; ++i) {
    auto r = api.Post("/api/v1/sessions/" + s.id + "/agents",
                      {{"displayName", std::string("P").append(std::to_string(i))}}, s.join);
    if (r->status != 429) continue;
    ++limited;
    EXPECT_FALSE(r->get_header_value("Retry-After").empty()) << r->body;
  }
  EXPECT_EQ(limited, 1) << "the join burst was never reached";
}

TEST(HostileRoundTwo, AKeyTwiceIsCaughtEscapedOrByItsProtoName) {
  for (const char* body :
       {R"({"value": 1, "valu\u0065": 2})", R"({"readingId": "a", "reading_id": "b"})",
        R"({"fix": {"latDeg": 1, "lat_deg": 2}})"}) {
    auto scanned = ScanJson(body, 8);
    EXPECT_FALSE(scanned.ok()) << body;
    if (!scanned.ok()) {
      EXPECT_NE(scanned.status().message().find("twice"), std::string::npos);
    }
  }
  // A proto name alone is the field it names, and counts as present.
  auto proto = ScanJson(R"({"reading_id": "a", "fix": {"accuracy_m": 3}})", 8);
  ASSERT_TRUE(proto.ok());
  EXPECT_TRUE(RequireFields(*proto, {"readingId", "fix.accuracyM"}).ok());
  auto surrogate = ScanJson(R"({"\ud83d\ude00": 1, "😀": 2})", 8);
  EXPECT_FALSE(surrogate.ok());
}

TEST(HostileRoundTwo, AFixWithoutAccuracyIsRefusedAndAnUnknownSessionLooksLikeAnyOther) {
  GatewayUnderTest gateway(156, FreshDir("hostile_accuracy"));
  ASSERT_GT(gateway.http_port(), 0);
  Api api(gateway.http_port());
  const Session s = CreateWithAgents(api, 1);
  const std::string token = s.agents[0].second, agent = s.agents[0].first;
  json reading = Reading("r-1", 0.3);
  reading["fix"].erase("accuracyM");
  auto posted = api.Post("/api/v1/sessions/" + s.id + "/measurements", reading, token);
  EXPECT_EQ(posted->status, 400) << posted->body;
  EXPECT_NE(posted->body.find("fix.accuracyM is required"), std::string::npos) << posted->body;
  json state = {{"fix", {{"latDeg", 40.7644}, {"lonDeg", -74.1711}}}};
  auto moved = api.Post("/api/v1/sessions/" + s.id + "/agents/" + agent + "/state", state, token);
  EXPECT_EQ(moved->status, 400) << moved->body;
  // Without a token (from another host), an id that exists and one that does not answer alike.
  const auto no_token = [&](const std::string& id) {
    return RawRequest("127.0.0.2", gateway.http_port(),
                      Head("GET /api/v1/sessions/" + id + "/agents HTTP/1.1", ""));
  };
  const std::string existing = no_token(s.id), missing = no_token("s-000000");
  EXPECT_EQ(StatusOf(existing), 401) << existing.substr(0, 200);
  EXPECT_EQ(StatusOf(missing), 401) << missing.substr(0, 200);
  EXPECT_EQ(existing.substr(existing.find("\r\n\r\n")), missing.substr(missing.find("\r\n\r\n")));
  // The laptop learns that it does not exist.
  EXPECT_EQ(api.Get("/api/v1/sessions/s-000000")->status, 404);
}

TEST(HostileRoundTwo, TheRecordersStoreIsOwnerOnly) {
  const fs::path dir = FreshDir("hostile_store_mode");
  const std::string path = (dir / "store.sqlite").string();
  auto store = store::SessionStore::Open(path);
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
}

TEST(HostileRoundTwo, PipelinedRequestsAreAnsweredInOrderAndKeptAliveOnesServed) {
  GatewayUnderTest gateway(159, FreshDir("hostile_pipelining"));
  ASSERT_GT(gateway.http_port(), 0);
  const std::string one = "GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  // Three requests in one write (RFC 9112, section 9.3.2): each is answered, in order, on the
  // one connection; the last asks for the close that ends the exchange.
  const std::string missing = "GET /api/v1/nothing HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  const std::string last = "GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n";
  const std::string answer = RawRequest("127.0.0.1", gateway.http_port(), one + missing + last);
  std::vector<int> statuses;
  for (size_t at = answer.find("HTTP/1.1 "); at != std::string::npos;
       at = answer.find("HTTP/1.1 ", at + 1)) {
    statuses.push_back(StatusOf(answer.substr(at)));
  }
  EXPECT_EQ(statuses, (std::vector<int>{200, 404, 200})) << answer.substr(0, 600);
  const size_t close_at = answer.find("Connection: close");
  EXPECT_GT(close_at, answer.rfind("HTTP/1.1 ")) << "only the last answer closes";
  // One after another on one kept-alive connection: each answered, none refused.
  const int fd = ConnectFrom("127.0.0.1", gateway.http_port());
  ASSERT_GE(fd, 0);
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(SendAll(fd, one));
    std::string head;
    char buffer[4096];
    while (head.find("\r\n\r\n") == std::string::npos || head.find("}") == std::string::npos) {
      pollfd p{fd, POLLIN, 0};
      ASSERT_GT(::poll(&p, 1, 10000), 0) << "no answer to request " << i;
      const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
      ASSERT_GT(n, 0) << "closed before request " << i << " was answered";
      head.append(buffer, static_cast<size_t>(n));
    }
    EXPECT_EQ(StatusOf(head), 200);
    EXPECT_EQ(head.find("Connection: close"), std::string::npos) << "request " << i;
  }
  ::close(fd);
}

}  // namespace
}  // namespace bionic::gateway
