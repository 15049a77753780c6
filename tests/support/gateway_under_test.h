// An in-process gateway on its own DDS domain for HTTP tests, and a small JSON client for it.
#pragma once

#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <sstream>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "core/clock.h"
#include "dds/participant.h"
#include "gateway/gateway_node.h"
#include "support/dds_test_options.h"

namespace bionic::testing {

namespace fs = std::filesystem;
using nlohmann::json;

// What the fixture's gateway asks its loopback callers for (GatewayOptions::laptop_key).
inline constexpr char kTestLaptopKey[] = "laptop-key-of-the-tests";

class GatewayUnderTest {
 public:
  // `tweak` changes the options before the gateway starts, `dds_tweak` its DDS options.
  GatewayUnderTest(int domain, const fs::path& dir, bool https = false,
                   const std::function<void(gateway::GatewayOptions&)>& tweak = {},
                   const std::function<void(dds::DdsOptions&)>& dds_tweak = {}) {
    dds::DdsOptions dds_options = TestDdsOptions(domain, "gateway-test");
    if (dds_tweak) dds_tweak(dds_options);
    auto participant = dds::Participant::Create(dds_options);
    EXPECT_TRUE(participant.ok());
    participant_ = std::move(participant).value();
    options_.http_port = 0;
    options_.https_port = 0;
    options_.bind_address = "127.0.0.1";
    options_.https = https;
    options_.data_dir = (dir / "gateway").string();
    options_.webapp_dir = (dir / "webapp").string();
    options_.admin_token = "admin-secret";
    options_.laptop_key = kTestLaptopKey;
    if (tweak) tweak(options_);
    options_.on_listening = [this](int http, int https_port) {
      std::lock_guard<std::mutex> lock(mutex_);
      http_port_ = http;
      https_port_ = https_port;
      ready_.notify_all();
    };
    thread_ = std::thread([this] {
      const Status s = gateway::RunGatewayNode(
          *participant_, options_, [this] { return stop_.load(); }, sink_);
      EXPECT_TRUE(s.ok()) << s.ToString();
      std::lock_guard<std::mutex> lock(mutex_);
      ended_ = true;
      ready_.notify_all();
    });
    std::unique_lock<std::mutex> lock(mutex_);
    ready_.wait_for(lock, std::chrono::seconds(30), [this] { return http_port_ > 0 || ended_; });
  }
  ~GatewayUnderTest() {
    stop_ = true;
    thread_.join();
  }
  int http_port() const { return http_port_; }
  int https_port() const { return https_port_; }

 private:
  std::unique_ptr<dds::Participant> participant_;
  gateway::GatewayOptions options_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::condition_variable ready_;
  int http_port_ = 0, https_port_ = 0;
  bool ended_ = false;
  std::ostringstream sink_;
};

inline fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("bionic_gateway_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir / "webapp" / "app");
  std::ofstream(dir / "webapp" / "index.html") << "<title>dashboard</title>";
  std::ofstream(dir / "webapp" / "app" / "index.html") << "<title>phone</title>";
  std::ofstream(dir / "secret.txt") << "not for phones";
  return dir;
}

// A caller on the loopback listener: the laptop (with the laptop key) unless a call names
// another token; `laptop_key` "" makes a caller with no key at all.
struct Api {
  explicit Api(int port, std::string laptop_key = kTestLaptopKey)
      : client("127.0.0.1", port), laptop_key(std::move(laptop_key)) {
    client.set_read_timeout(10, 0);
  }
  httplib::Result Post(const std::string& path, const json& body, const std::string& token = "") {
    return client.Post(path.c_str(), Auth(token), body.dump(), "application/json");
  }
  httplib::Result PostRaw(const std::string& path, const std::string& body,
                          const std::string& token) {
    return client.Post(path.c_str(), Auth(token), body, "application/json");
  }
  httplib::Result Get(const std::string& path, const std::string& token = "") {
    return client.Get(path.c_str(), Auth(token));
  }
  httplib::Result Delete(const std::string& path, const std::string& token = "") {
    return client.Delete(path.c_str(), Auth(token));
  }
  httplib::Headers Auth(const std::string& token) const {
    const std::string& used = token.empty() ? laptop_key : token;
    if (used.empty()) return {};
    return {{"Authorization", "Bearer " + used}};
  }
  httplib::Client client;
  std::string laptop_key;
};

inline json Body(const httplib::Result& r) { return json::parse(r->body); }

inline json Fix(double lat = 40.7643, double lon = -74.1712, double accuracy = 4.0) {
  return {{"latDeg", lat}, {"lonDeg", lon}, {"accuracyM", accuracy}};
}

inline json Reading(const std::string& id, double value, json fix = Fix()) {
  return {{"readingId", id},
          {"takenUnixMs", std::to_string(NowUnixMs())},
          {"fix", fix},
          {"value", value},
          {"source", "manual"}};
}

}  // namespace bionic::testing
