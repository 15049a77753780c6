#include "gateway/connection_guard.h"

#include <arpa/inet.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <deque>
#include <vector>

#include "core/log.h"
#include "gateway/socket_stats.h"

// httplib 0.11 declares the per-connection entry point private virtual: it can be overridden,
// but the base version cannot be named from a subclass. The library is a shared object that
// exports it, so the base is called through its symbol (Itanium ABI: `this` first). This is
// the one place that depends on httplib's internals; docs/api.md explains why.
bool HttplibServerProcessAndCloseSocket(httplib::Server* self, int sock) __asm__(
    "_ZN7httplib6Server24process_and_close_socketEi");
bool HttplibSslServerProcessAndCloseSocket(httplib::SSLServer* self, int sock) __asm__(
    "_ZN7httplib9SSLServer24process_and_close_socketEi");

namespace bionic::gateway {
namespace {

thread_local void* current_connection = nullptr;

std::string PeerIp(int sock) {
  sockaddr_storage addr{};
  socklen_t length = sizeof addr;
  if (getpeername(sock, reinterpret_cast<sockaddr*>(&addr), &length) != 0) return "";
  char text[INET6_ADDRSTRLEN] = "";
  if (addr.ss_family == AF_INET) {
    inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(&addr)->sin_addr, text, sizeof text);
  } else if (addr.ss_family == AF_INET6) {
    inet_ntop(AF_INET6, &reinterpret_cast<sockaddr_in6*>(&addr)->sin6_addr, text, sizeof text);
  }
  std::string ip = text;
  if (ip.rfind("::ffff:", 0) == 0) ip = ip.substr(7);
  return ip;
}

// Answers a connection that was not admitted, then closes it without a reset: what the
// client already sent is drained (briefly) so that the kernel sends FIN, not RST.
void Refuse(int sock, bool tls, const std::string& why) {
  if (!tls) {
    const std::string body = "{\"error\": \"" + why + "\"}";
    const std::string response =
        "HTTP/1.1 503 Service Unavailable\r\nContent-Type: application/json\r\n"
        "Retry-After: 5\r\nConnection: close\r\nContent-Length: " +
        std::to_string(body.size()) + "\r\n\r\n" + body;
    (void)!::send(sock, response.data(), response.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    ::shutdown(sock, SHUT_WR);
    char sink[4096];
    pollfd p{sock, POLLIN, 0};
    for (int rounds = 0; rounds < 16 && ::poll(&p, 1, 20) > 0; ++rounds) {
      if (::recv(sock, sink, sizeof sink, MSG_DONTWAIT) <= 0) break;
    }
  }
  ::close(sock);
}

// Ends a connection at once: a reset to the peer, and whatever it already sent is discarded
// (connect with AF_UNSPEC dissolves a TCP socket). A shutdown alone would let httplib's thread
// go on reading and parsing what the kernel had buffered, megabytes of headers included.
void Abort(int fd) {
  sockaddr unspecified{};
  unspecified.sa_family = AF_UNSPEC;
  if (::connect(fd, &unspecified, sizeof unspecified) != 0) ::shutdown(fd, SHUT_RDWR);
}

// The pool's threads wait for connections; one is started whenever none is idle, up to the
// bound. They are kept (not ended when idle): the bound keeps their number finite, and a
// crowd of phones reconnecting does not pay for thread creation twice.
class ElasticPool : public httplib::TaskQueue {
 public:
  explicit ElasticPool(size_t max_threads) : max_threads_(max_threads) {}
  ~ElasticPool() override { shutdown(); }

  void enqueue(std::function<void()> fn) override {
    std::lock_guard<std::mutex> lock(mutex_);
    jobs_.push_back(std::move(fn));
    if (idle_ < jobs_.size() && threads_.size() < max_threads_) {
      threads_.emplace_back([this] { Work(); });
    } else {
      wake_.notify_one();
    }
  }

  void shutdown() override {
    std::vector<std::thread> threads;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
      threads.swap(threads_);
    }
    wake_.notify_all();
    for (std::thread& t : threads) t.join();
  }

 private:
  void Work() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      ++idle_;
      wake_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
      --idle_;
      if (jobs_.empty()) return;  // stopping, nothing left
      std::function<void()> fn = std::move(jobs_.front());
      jobs_.pop_front();
      lock.unlock();
      fn();
      lock.lock();
    }
  }

  const size_t max_threads_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> jobs_;
  std::vector<std::thread> threads_;
  size_t idle_ = 0;
  bool stopping_ = false;
};

}  // namespace

ConnectionGuard::ConnectionGuard(const ConnectionLimits& limits) : limits_(limits) {
  watchdog_ = std::thread([this] { Watch(); });
}

ConnectionGuard::~ConnectionGuard() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  watchdog_.join();
}

ConnectionStats ConnectionGuard::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

httplib::TaskQueue* ConnectionGuard::NewTaskQueue() {
  // The reserve serves refusals while every admitted connection holds its thread.
  return new ElasticPool(static_cast<size_t>(limits_.max_connections) + 32);
}

bool ConnectionGuard::Serve(int sock, bool tls, const std::function<bool()>& serve) {
  const std::string ip = PeerIp(sock);
  auto connection = std::make_unique<Connection>();
  Connection* c = connection.get();
  std::string refusal;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto count = per_ip_.find(ip);
    const int from_ip = count == per_ip_.end() ? 0 : count->second;
    if (static_cast<int>(open_.size()) >= limits_.max_connections) {
      ++stats_.refused_total;
      refusal = "the gateway has the most connections it serves at once (" +
                std::to_string(limits_.max_connections) + "); try again shortly";
    } else if (ip != "127.0.0.1" && from_ip >= limits_.max_connections_per_ip) {
      ++stats_.refused_per_ip;
      refusal = "too many connections from " + ip + " (at most " +
                std::to_string(limits_.max_connections_per_ip) + ")";
    } else {
      c->watch_fd = ::dup(sock);
      c->ip = ip;
      c->since = std::chrono::steady_clock::now();
      c->bytes_at_start = c->watch_fd >= 0 ? TcpBytesReceived(c->watch_fd) : 0;
      c->tls = tls;
      ++per_ip_[ip];
      open_[c] = std::move(connection);
      stats_.open = static_cast<int>(open_.size());
      stats_.peak = std::max(stats_.peak, stats_.open);
    }
  }
  if (!refusal.empty()) {
    Refuse(sock, tls, refusal);
    return true;
  }
  current_connection = c;
  const bool result = serve();
  current_connection = nullptr;
  std::lock_guard<std::mutex> lock(mutex_);
  if (c->watch_fd >= 0) ::close(c->watch_fd);
  if (--per_ip_[c->ip] <= 0) per_ip_.erase(c->ip);
  open_.erase(c);
  stats_.open = static_cast<int>(open_.size());
  return result;
}

void ConnectionGuard::OnRequestHead() {
  auto* c = static_cast<Connection*>(current_connection);
  if (c == nullptr) return;
  std::lock_guard<std::mutex> lock(mutex_);
  c->phase = Phase::kHandling;
  c->since = std::chrono::steady_clock::now();
}

bool ConnectionGuard::ReadAhead(uint64_t request_bytes) {
  auto* c = static_cast<Connection*>(current_connection);
  if (c == nullptr || c->tls || c->watch_fd < 0) return false;
  int waiting = 0;
  if (::ioctl(c->watch_fd, FIONREAD, &waiting) != 0) return false;
  const uint64_t received = TcpBytesReceived(c->watch_fd);
  if (received == 0) return false;  // the kernel cannot say
  std::lock_guard<std::mutex> lock(mutex_);
  c->requested += request_bytes;
  // The kernel counts from the connection's first byte, which may have come before it was
  // admitted.
  const uint64_t read = received - static_cast<uint64_t>(waiting);
  return read > c->requested;
}

void ConnectionGuard::OnResponseDone() {
  auto* c = static_cast<Connection*>(current_connection);
  if (c == nullptr) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (c->close_after && c->watch_fd >= 0) {
    // The answer is in the socket's buffer; FIN follows it. Nothing more is read.
    ::shutdown(c->watch_fd, SHUT_RDWR);
  }
  c->phase = Phase::kHead;
  c->since = std::chrono::steady_clock::now();
  c->bytes_at_start = c->watch_fd >= 0 ? TcpBytesReceived(c->watch_fd) : 0;
}

void ConnectionGuard::OnStreaming() {
  auto* c = static_cast<Connection*>(current_connection);
  if (c == nullptr) return;
  std::lock_guard<std::mutex> lock(mutex_);
  c->phase = Phase::kStreaming;
}

void ConnectionGuard::CloseAfterResponse() {
  auto* c = static_cast<Connection*>(current_connection);
  if (c == nullptr) return;
  std::lock_guard<std::mutex> lock(mutex_);
  c->close_after = true;
}

void ConnectionGuard::Watch() {
  std::unique_lock<std::mutex> lock(mutex_);
  std::vector<pollfd> fds;
  std::vector<Connection*> watched;
  for (uint64_t round = 1; !stopping_; ++round) {
    wake_.wait_for(lock, limits_.watch_period);
    const auto now = std::chrono::steady_clock::now();
    auto cut = [&](Connection* c, bool large) {
      Abort(c->watch_fd);
      c->cut = true;
      ++(large ? stats_.cut_large : stats_.cut_slow);
      BIONIC_LOG(Info) << "connection from " << c->ip << " cut: "
                       << (large ? "request larger than the gateway reads"
                                 : "request not complete within the request timeout");
    };
    fds.clear();
    watched.clear();
    for (auto& [key, c] : open_) {
      if (c->cut || c->watch_fd < 0 || c->phase == Phase::kStreaming) continue;
      if (now - c->since > limits_.request_timeout) {
        cut(c.get(), /*large=*/false);
        continue;
      }
      fds.push_back({c->watch_fd, POLLIN, 0});
      watched.push_back(c.get());
    }
    // The byte counter is read for connections with data waiting (one poll for all of them),
    // and for every connection each tenth round: idle kept-alive phones cost nothing, and a
    // sender that is read as fast as it writes is still caught within ten periods.
    const bool sweep = round % 10 == 0;
    if (!sweep && !fds.empty()) ::poll(fds.data(), fds.size(), 0);
    for (size_t i = 0; i < watched.size(); ++i) {
      if (!sweep && (fds[i].revents & POLLIN) == 0) continue;
      Connection* c = watched[i];
      const uint64_t bytes = TcpBytesReceived(c->watch_fd) - c->bytes_at_start;
      const size_t bound = c->phase == Phase::kHead
                               ? limits_.max_head_bytes
                               : limits_.max_head_bytes + limits_.max_body_bytes;
      if (bytes > bound) cut(c, /*large=*/true);
    }
  }
}

bool GuardedServer::process_and_close_socket(socket_t sock) {
  return guard_->Serve(sock, /*tls=*/false,
                       [this, sock] { return HttplibServerProcessAndCloseSocket(this, sock); });
}

bool GuardedSslServer::process_and_close_socket(socket_t sock) {
  return guard_->Serve(sock, /*tls=*/true,
                       [this, sock] { return HttplibSslServerProcessAndCloseSocket(this, sock); });
}

}  // namespace bionic::gateway
