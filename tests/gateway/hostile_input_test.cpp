// The gateway against a hostile client: no admin from a web page, validation without defaults,
// rate limits per address, hashed and revocable tokens, owner-only key files and AEAD-only TLS.
#include "hostile_support.h"

namespace bionic::gateway {
namespace {

using namespace hostile;  // NOLINT: the tests' own helpers

// --- No admin from a web page -------------------------------------------------------------------

TEST(HostileClient, AWebPageOfAnotherOriginIsNotTheAdmin) {
  GatewayUnderTest gateway(136, FreshDir("hostile_origin"));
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

// --- Validation with no defaults ----------------------------------------------------------------

TEST(HostileClient, MissingNullOrRepeatedFieldsAndUnsafeTextAreRefused) {
  GatewayUnderTest gateway(141, FreshDir("hostile_validation"));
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

// --- Rate limits per address, tokens, files and TLS ---------------------------------------------

TEST(HostileClient, FailedLoginsAndJoinsAreRateLimited) {
  GatewayUnderTest gateway(144, FreshDir("hostile_rates"));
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
