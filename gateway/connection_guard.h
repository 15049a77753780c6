// What keeps one client from starving the gateway's listeners (docs/api.md, "Limits"), on
// Debian's cpp-httplib 0.11, which serves each connection on one thread for its whole life:
// - an elastic thread pool: a thread per connection up to a bound, so a held connection (an
//   event stream, a slow client) never queues another client's post behind it;
// - caps on admitted connections, in total and per client address (127.0.0.1, the laptop's
//   own tools and pages, is exempt from the per-address cap but not from the total);
// - one ConnectionStream per connection, which ends a request's head at 64 KiB and its body at
//   its bound as httplib reads them (httplib counts neither headers nor their total size);
// - a watchdog that cuts a connection whose request head (idle keep-alive time included) or
//   body and handling take longer than the request timeout; event streams are exempt once they
//   have started.
// The servers below hand each accepted socket to the guard before httplib sees it.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_map>

#include <httplib.h>

#include "core/mutex.h"
#include "gateway/connection_stream.h"

namespace bionic::gateway {

struct ConnectionLimits {
  int max_connections = 1024;       // admitted at once on one listener
  int max_connections_per_ip = 64;  // from one address other than 127.0.0.1
  // A request's head must arrive (counting the idle time since the previous response on a
  // kept-alive connection) within this, and its body and answer within this again.
  std::chrono::milliseconds request_timeout{10000};
  size_t max_head_bytes = 64 * 1024;  // request line and headers (431 beyond)
  size_t max_body_bytes = 16 * 1024;  // what httplib may read after a head
  // How often the watchdog looks for connections past the request timeout.
  std::chrono::milliseconds watch_period{10};
};

struct ConnectionStats {
  int open = 0;
  int peak = 0;
  uint64_t refused_total = 0;   // over max_connections
  uint64_t refused_per_ip = 0;  // over max_connections_per_ip
  uint64_t cut_slow = 0;        // request timeout
  uint64_t cut_large = 0;       // head or body past its bound
};

class ConnectionGuard {
 public:
  explicit ConnectionGuard(const ConnectionLimits& limits);
  ~ConnectionGuard();
  ConnectionGuard(const ConnectionGuard&) = delete;
  ConnectionGuard& operator=(const ConnectionGuard&) = delete;

  const ConnectionLimits& limits() const { return limits_; }
  ConnectionStats stats() const;

  // Serves `sock` with `serve` (httplib's own processing) if it is admitted, else answers 503
  // (plain HTTP) or closes it (TLS). Runs on the pool thread that picked the socket up.
  bool Serve(int sock, bool tls, const std::function<bool()>& serve);

  // The request loop of the calling thread's connection: httplib's own (wait for a request,
  // process it, keep the connection alive up to `max_requests`), with one stream kept for the
  // connection's life. It ends when the server stops (`server_socket` is closed), the client
  // is idle for `keep_alive`, a request goes past a bound of the stream, or the guard closes or
  // cuts the connection. `process` is httplib's process_request on `stream`.
  using ProcessRequest = std::function<bool(bool close_connection, bool& connection_closed)>;
  bool ServeRequests(ConnectionStream& stream, size_t max_requests,
                     std::chrono::milliseconds keep_alive,
                     const std::atomic<socket_t>& server_socket, const ProcessRequest& process);
  // What the calling thread's connection streams are bounded to.
  ConnectionStreamOptions StreamOptions(std::chrono::microseconds read_timeout,
                                        std::chrono::microseconds write_timeout) const;
  // Whether the calling thread's request went past the head's byte bound (it is answered 431).
  bool HeadOverBound() const;

  // Phases of the calling thread's connection, from the server's hooks. The request's head
  // has been read: the body and handler get their own timeout.
  void OnRequestHead();
  // The answer has been written: the next request's head (or idle time) starts.
  void OnResponseDone();
  // The handler streams events from now on: no timeout or byte bound.
  void OnStreaming();
  // The connection closes after this answer (it was refused before its body was read).
  void CloseAfterResponse();

  // A thread per connection up to max_connections plus a reserve for refusing the rest.
  httplib::TaskQueue* NewTaskQueue();

 private:
  enum class Phase { kHead, kHandling, kStreaming };
  struct Connection {
    int watch_fd = -1;  // a dup: the watchdog never touches a descriptor number httplib reused
    std::string ip;
    Phase phase = Phase::kHead;
    std::chrono::steady_clock::time_point since;
    bool tls = false;
    const ConnectionStream* stream = nullptr;
    bool cut = false;
    bool close_after = false;
  };
  void Watch();

  ConnectionLimits limits_;
  mutable Mutex mutex_;
  // A Connection's fields too are read and written only with mutex_ held.
  std::unordered_map<Connection*, std::unique_ptr<Connection>> open_ GUARDED_BY(mutex_);
  std::unordered_map<std::string, int> per_ip_ GUARDED_BY(mutex_);
  ConnectionStats stats_ GUARDED_BY(mutex_);
  bool stopping_ GUARDED_BY(mutex_) = false;
  CondVar wake_;
  std::thread watchdog_;
};

// httplib's servers with every accepted socket going through a ConnectionGuard. `Base` is
// httplib::Server or httplib::SSLServer; both instances are compiled in connection_guard.cpp.
template <typename Base>
class GuardedServerOf : public Base {
 protected:
  template <typename... BaseArgs>
  explicit GuardedServerOf(ConnectionGuard* guard, BaseArgs&&... base_args)
      : Base(std::forward<BaseArgs>(base_args)...), guard_(guard) {}

  // Serves one accepted connection's requests through the guard's stream, plain when `ssl` is
  // null; `on_request` (may be empty) completes each request before it is handled. Closes the
  // socket, draining it first when a request went past a bound. True when the connection ended
  // well.
  bool ServeConnection(socket_t sock, SSL* ssl,
                       const std::function<void(httplib::Request&)>& on_request);

  ConnectionGuard* guard_;
};

class GuardedServer : public GuardedServerOf<httplib::Server> {
 public:
  explicit GuardedServer(ConnectionGuard* guard) : GuardedServerOf(guard) {}

 private:
  bool process_and_close_socket(socket_t sock) override;
};

class GuardedSslServer : public GuardedServerOf<httplib::SSLServer> {
 public:
  GuardedSslServer(const char* cert_path, const char* key_path, ConnectionGuard* guard)
      : GuardedServerOf(guard, cert_path, key_path) {}

 private:
  bool process_and_close_socket(socket_t sock) override;
};

}  // namespace bionic::gateway
