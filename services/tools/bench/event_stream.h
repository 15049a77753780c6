// A server-sent event stream read as a browser's EventSource reads it: it reconnects with
// Last-Event-ID until stopped, and hands each event's type and data to a handler (on its own
// thread). The benchmarks' phones and dashboards each hold one.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <thread>

#include <httplib.h>

namespace bionic::bench {

// A client of the gateway on loopback, kept alive as a phone's browser keeps it.
inline std::unique_ptr<httplib::Client> MakeClient(bool https, int port) {
  const std::string scheme = https ? "https://" : "http://";
  auto client = std::make_unique<httplib::Client>(scheme + "127.0.0.1:" + std::to_string(port));
  client->enable_server_certificate_verification(false);  // the gateway's own self-signed one
  client->set_keep_alive(true);
  client->set_tcp_nodelay(true);  // as browsers do
  client->set_connection_timeout(10, 0);
  client->set_read_timeout(30, 0);
  return client;
}

// An event stream that reconnects with Last-Event-ID, as EventSource does, until stopped.
class EventStream {
 public:
  using Handler = std::function<void(const std::string& type, const std::string& data)>;
  EventStream(bool https, int port, std::string path, Handler handler)
      : client_(MakeClient(https, port)), path_(std::move(path)), handler_(std::move(handler)) {
    thread_ = std::thread([this] { Run(); });
  }
  ~EventStream() { Stop(); }
  void Stop() {
    stop_ = true;
    client_->stop();
    if (thread_.joinable()) thread_.join();
  }
  bool opened() const { return opened_; }
  int reconnects() const { return reconnects_; }

 private:
  void Run() {
    while (!stop_) {
      httplib::Headers headers;
      if (!last_id_.empty()) headers.emplace("Last-Event-ID", last_id_);
      std::string buffer;
      client_->Get(path_, headers, [&](const char* data, size_t length) {
        buffer.append(data, length);
        for (size_t end; (end = buffer.find("\n\n")) != std::string::npos;) {
          std::istringstream lines(buffer.substr(0, end));
          buffer.erase(0, end + 2);
          std::string type, payload;
          for (std::string line; std::getline(lines, line);) {
            if (line.rfind("id: ", 0) == 0) last_id_ = line.substr(4);
            if (line.rfind("event: ", 0) == 0) type = line.substr(7);
            if (line.rfind("data: ", 0) == 0) payload = line.substr(6);
          }
          opened_ = true;
          if (!type.empty()) handler_(type, payload);
        }
        return !stop_.load();
      });
      if (!stop_) {
        ++reconnects_;
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
    }
  }

  std::unique_ptr<httplib::Client> client_;
  std::string path_;
  Handler handler_;
  std::string last_id_;
  std::atomic<bool> stop_{false}, opened_{false};
  std::atomic<int> reconnects_{0};
  std::thread thread_;
};

}  // namespace bionic::bench
