#include "gateway/connection_guard.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <deque>
#include <vector>

#include "core/log.h"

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

// Closes `sock` after what was written to it, without a reset: what the client already sent
// is drained (briefly, a bounded amount) so that the kernel sends FIN, not RST, and the client
// reads the answer.
void DrainAndClose(int sock) {
  ::shutdown(sock, SHUT_WR);
  char sink[4096];
  pollfd p{sock, POLLIN, 0};
  for (int rounds = 0; rounds < 16 && ::poll(&p, 1, 20) > 0; ++rounds) {
    if (::recv(sock, sink, sizeof sink, MSG_DONTWAIT) <= 0) break;
  }
  ::close(sock);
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
    DrainAndClose(sock);
    return;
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
    MutexLock lock(&mutex_);
    jobs_.push_back(std::move(fn));
    if (idle_ < jobs_.size() && threads_.size() < max_threads_) {
      threads_.emplace_back([this] { Work(); });
    } else {
      wake_.Signal();
    }
  }

  void shutdown() override {
    std::vector<std::thread> threads;
    {
      MutexLock lock(&mutex_);
      stopping_ = true;
      threads.swap(threads_);
    }
    wake_.SignalAll();
    for (std::thread& t : threads) t.join();
  }

 private:
  void Work() {
    MutexLock lock(&mutex_);
    while (true) {
      ++idle_;
      wake_.Wait(lock, [this]() REQUIRES(mutex_) { return stopping_ || !jobs_.empty(); });
      --idle_;
      if (jobs_.empty()) return;  // stopping, nothing left
      std::function<void()> fn = std::move(jobs_.front());
      jobs_.pop_front();
      lock.Unlock();
      fn();
      lock.Lock();
    }
  }

  const size_t max_threads_;
  Mutex mutex_;
  CondVar wake_;
  std::deque<std::function<void()>> jobs_ GUARDED_BY(mutex_);
  std::vector<std::thread> threads_ GUARDED_BY(mutex_);
  size_t idle_ GUARDED_BY(mutex_) = 0;
  bool stopping_ GUARDED_BY(mutex_) = false;
};

}  // namespace

ConnectionGuard::ConnectionGuard(const ConnectionLimits& limits) : limits_(limits) {
  watchdog_ = std::thread([this] { Watch(); });
}

ConnectionGuard::~ConnectionGuard() {
  {
    MutexLock lock(&mutex_);
    stopping_ = true;
  }
  wake_.SignalAll();
  watchdog_.join();
}

ConnectionStats ConnectionGuard::stats() const {
  MutexLock lock(&mutex_);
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
    MutexLock lock(&mutex_);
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
  MutexLock lock(&mutex_);
  if (c->watch_fd >= 0) ::close(c->watch_fd);
  if (--per_ip_[c->ip] <= 0) per_ip_.erase(c->ip);
  open_.erase(c);
  stats_.open = static_cast<int>(open_.size());
  return result;
}

void ConnectionGuard::OnRequestHead() {
  auto* c = static_cast<Connection*>(current_connection);
  if (c == nullptr) return;
  MutexLock lock(&mutex_);
  c->phase = Phase::kHandling;
  c->since = std::chrono::steady_clock::now();
}

bool ConnectionGuard::ServeRequests(ConnectionStream& stream, size_t max_requests,
                                    std::chrono::milliseconds keep_alive,
                                    const std::atomic<socket_t>& server_socket,
                                    const ProcessRequest& process) {
  auto* c = static_cast<Connection*>(current_connection);
  auto closing = [&] {
    if (c == nullptr) return false;
    MutexLock lock(&mutex_);
    return c->cut || c->close_after;
  };
  if (c != nullptr) {
    MutexLock lock(&mutex_);
    c->stream = &stream;
  }
  bool result = false;
  for (size_t left = max_requests; left > 0; --left) {
    const bool waiting =
        stream.WaitForRequest(keep_alive, [&] { return server_socket == INVALID_SOCKET; });
    // What was read ahead is not served once the connection is closing: its answer could not
    // be written, and the client was told (Connection: close) that it was not taken.
    if (!waiting || closing()) break;
    stream.StartRequest();
    bool closed = false;
    result = process(left == 1, closed);
    if (stream.over_bound()) {
      MutexLock lock(&mutex_);
      ++stats_.cut_large;
      break;
    }
    if (!result || closed) break;
  }
  if (c != nullptr) {
    MutexLock lock(&mutex_);
    c->stream = nullptr;
  }
  return result;
}

ConnectionStreamOptions ConnectionGuard::StreamOptions(
    std::chrono::microseconds read_timeout, std::chrono::microseconds write_timeout) const {
  ConnectionStreamOptions options;
  options.max_head_bytes = limits_.max_head_bytes;
  options.max_body_bytes = limits_.max_body_bytes;
  options.read_timeout = read_timeout;
  options.write_timeout = write_timeout;
  return options;
}

bool ConnectionGuard::HeadOverBound() const {
  auto* c = static_cast<Connection*>(current_connection);
  if (c == nullptr) return false;
  MutexLock lock(&mutex_);
  return c->stream != nullptr && c->stream->head_over_bound();
}

void ConnectionGuard::OnResponseDone() {
  auto* c = static_cast<Connection*>(current_connection);
  if (c == nullptr) return;
  MutexLock lock(&mutex_);
  if (c->close_after && c->watch_fd >= 0) {
    // The answer is in the socket's buffer; FIN follows it. Nothing more is read.
    ::shutdown(c->watch_fd, SHUT_RDWR);
  }
  c->phase = Phase::kHead;
  c->since = std::chrono::steady_clock::now();
}

void ConnectionGuard::OnStreaming() {
  auto* c = static_cast<Connection*>(current_connection);
  if (c == nullptr) return;
  MutexLock lock(&mutex_);
  c->phase = Phase::kStreaming;
}

void ConnectionGuard::CloseAfterResponse() {
  auto* c = static_cast<Connection*>(current_connection);
  if (c == nullptr) return;
  MutexLock lock(&mutex_);
  c->close_after = true;
}

void ConnectionGuard::Watch() {
  MutexLock lock(&mutex_);
  while (!stopping_) {
    wake_.WaitFor(lock, limits_.watch_period);
    const auto now = std::chrono::steady_clock::now();
    for (auto& [key, c] : open_) {
      if (c->cut || c->watch_fd < 0 || c->phase == Phase::kStreaming) continue;
      if (now - c->since <= limits_.request_timeout) continue;
      Abort(c->watch_fd);
      c->cut = true;
      ++stats_.cut_slow;
      BIONIC_LOG(Info) << "connection from " << c->ip
                       << " cut: request not complete within the request timeout";
    }
  }
}

namespace {

std::chrono::microseconds Timeout(time_t seconds, time_t microseconds) {
  return std::chrono::seconds(seconds) + std::chrono::microseconds(microseconds);
}

// OpenSSL's server side of the handshake on `sock`, within `timeout` for each wait; the socket
// is blocking again afterwards (as httplib leaves it). Null when the client did not complete it.
SSL* AcceptTls(SSL_CTX* context, int sock, std::chrono::microseconds timeout) {
  SSL* ssl = SSL_new(context);
  if (ssl == nullptr) return nullptr;
  const int flags = ::fcntl(sock, F_GETFL);
  ::fcntl(sock, F_SETFL, flags | O_NONBLOCK);
  SSL_set_fd(ssl, sock);
  const int ms = static_cast<int>((timeout.count() + 999) / 1000);
  bool accepted = false;
  while (true) {
    const int r = SSL_accept(ssl);
    if (r == 1) {
      accepted = true;
      break;
    }
    const int error = SSL_get_error(ssl, r);
    pollfd p{sock, 0, 0};
    if (error == SSL_ERROR_WANT_READ) p.events = POLLIN;
    if (error == SSL_ERROR_WANT_WRITE) p.events = POLLOUT;
    if (p.events == 0 || ::poll(&p, 1, ms) <= 0) break;
  }
  ::fcntl(sock, F_SETFL, flags);
  if (!accepted) {
    SSL_free(ssl);
    return nullptr;
  }
  return ssl;
}

// Ends a served connection: drained first when a request went past a bound, so that its 431
// or 413 reaches the client instead of a reset.
void CloseServed(int sock, const ConnectionStream& stream) {
  if (stream.over_bound()) {
    DrainAndClose(sock);
    return;
  }
  ::shutdown(sock, SHUT_RDWR);
  ::close(sock);
}

}  // namespace

template <typename Base>
bool GuardedServerOf<Base>::ServeConnection(
    socket_t sock, SSL* ssl, const std::function<void(httplib::Request&)>& on_request) {
  ConnectionStream stream(
      sock, ssl,
      guard_->StreamOptions(Timeout(this->read_timeout_sec_, this->read_timeout_usec_),
                            Timeout(this->write_timeout_sec_, this->write_timeout_usec_)));
  const bool result = guard_->ServeRequests(
      stream, this->keep_alive_max_count_, std::chrono::seconds(this->keep_alive_timeout_sec_),
      this->svr_sock_, [&](bool close, bool& closed) {
        return this->process_request(stream, close, closed, on_request);
      });
  if (ssl != nullptr) {
    // A close_notify only after a connection that ended well (as httplib does).
    if (result) SSL_shutdown(ssl);
    SSL_free(ssl);
  }
  CloseServed(sock, stream);
  return result;
}

template class GuardedServerOf<httplib::Server>;
template class GuardedServerOf<httplib::SSLServer>;

bool GuardedServer::process_and_close_socket(socket_t sock) {
  return guard_->Serve(sock, /*tls=*/false,
                       [this, sock] { return ServeConnection(sock, nullptr, {}); });
}

bool GuardedSslServer::process_and_close_socket(socket_t sock) {
  return guard_->Serve(sock, /*tls=*/true, [this, sock] {
    SSL* ssl = AcceptTls(ssl_context(), sock, Timeout(read_timeout_sec_, read_timeout_usec_));
    if (ssl == nullptr) {
      ::shutdown(sock, SHUT_RDWR);
      ::close(sock);
      return false;
    }
    return ServeConnection(sock, ssl, [ssl](httplib::Request& req) { req.ssl = ssl; });
  });
}

}  // namespace bionic::gateway
