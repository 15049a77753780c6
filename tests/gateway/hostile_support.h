// Shared by the hostile-client tests (hostile_*_test.cpp, one test per way a client could make
// the gateway hold, starve or lose something): raw sockets from any loopback address, sessions with
// agents, health limits. Every resource a request can make the gateway hold is bounded, reaching a
// bound is a clear 4xx/503, and nothing a client does starves the others. Loopback only: attackers
// connect from other 127.0.0.0/8 addresses (127.0.0.2 …), which the gateway treats as other hosts;
// the phone and the laptop use 127.0.0.1. Counts are bounded; the only time asserted is a
// correctness bound (a phone's post completes within 2 s during an attack). DDS domains 135–159.
#pragma once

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

namespace bionic::gateway::hostile {

// The fixture's names: Api, Body, Fix, FreshDir, GatewayUnderTest, Reading, fs and json.
using namespace ::bionic::testing;  // NOLINT: test helpers only
using Clock = std::chrono::steady_clock;

// --- raw sockets, from any loopback address -------------------------------------------------

inline int ConnectFrom(const std::string& source_ip, int port) {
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

inline bool SendAll(int fd, const std::string& data) {
  size_t sent = 0;
  while (sent < data.size()) {
    const ssize_t n = ::send(fd, data.data() + sent, data.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) return false;
    sent += static_cast<size_t>(n);
  }
  return true;
}

// Everything the peer sends until it closes or `timeout` passes.
inline std::string ReadAll(int fd, std::chrono::milliseconds timeout) {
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
inline bool ClosedByPeer(int fd, std::chrono::milliseconds timeout) {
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

inline std::string RawRequest(const std::string& source_ip, int port, const std::string& request) {
  const int fd = ConnectFrom(source_ip, port);
  if (fd < 0) return "";
  SendAll(fd, request);
  std::string response = ReadAll(fd, std::chrono::seconds(5));
  ::close(fd);
  return response;
}

inline int StatusOf(const std::string& response) {
  if (response.rfind("HTTP/1.1 ", 0) != 0) return 0;
  return std::atoi(response.c_str() + 9);
}

inline int64_t RssBytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::atoll(line.c_str() + 6) * 1024;
  }
  return 0;
}

inline json LimitNamed(const json& health, const std::string& name) {
  for (const json& l : health["limits"]) {
    if (l["name"] == name) return l;
  }
  return json();
}

inline json FixedGrid() {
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

inline Session CreateWithAgents(Api& api, int agents) {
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

inline std::unique_ptr<httplib::SSLClient> Phone(int port) {
  auto client = std::make_unique<httplib::SSLClient>("127.0.0.1", port);
  client->enable_server_certificate_verification(false);
  client->set_read_timeout(10, 0);
  client->set_connection_timeout(5, 0);
  return client;
}

}  // namespace bionic::gateway::hostile
