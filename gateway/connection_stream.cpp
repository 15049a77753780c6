#include "gateway/connection_stream.h"
#include "core/options_check.h"

#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>

#include <algorithm>
#include <cassert>
#include <cerrno>
#include <climits>
#include <cstring>

namespace bionic::gateway {
namespace {

// What poll says of `events` on `sock` within `timeout`: > 0 ready, 0 not, < 0 failed.
int PollFor(int sock, short events, std::chrono::microseconds timeout) {
  pollfd p{sock, events, 0};
  const int ms = static_cast<int>((timeout.count() + 999) / 1000);
  int r;
  do {
    r = ::poll(&p, 1, ms);
  } while (r < 0 && errno == EINTR);
  if (r > 0 && (p.revents & POLLNVAL) != 0) return -1;
  return r;
}

void IpAndPort(const sockaddr_storage& addr, socklen_t length, std::string& ip, int& port) {
  if (addr.ss_family == AF_INET) {
    port = ntohs(reinterpret_cast<const sockaddr_in&>(addr).sin_port);
  } else if (addr.ss_family == AF_INET6) {
    port = ntohs(reinterpret_cast<const sockaddr_in6&>(addr).sin6_port);
  } else {
    return;
  }
  char host[NI_MAXHOST] = "";
  if (::getnameinfo(reinterpret_cast<const sockaddr*>(&addr), length, host, sizeof host, nullptr, 0,
                    NI_NUMERICHOST) == 0) {
    ip = host;
  }
}

}  // namespace

ConnectionStream::ConnectionStream(int sock, SSL* ssl, const ConnectionStreamOptions& options)
    : sock_(sock), ssl_(ssl), options_(options), buffer_(CPPHTTPLIB_RECV_BUFSIZ) {
  assert(options.IsValid(nullptr));
}

void ConnectionStream::StartRequest() {
  in_head_ = true;
  taken_ = 0;
  head_end_matched_ = 0;
}

bool ConnectionStream::Buffered() const {
  return begin_ < end_ || (ssl_ != nullptr && SSL_pending(ssl_) > 0);
}

bool ConnectionStream::WaitForRequest(std::chrono::milliseconds timeout,
                                      const std::function<bool()>& stopping) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!stopping()) {
    if (Buffered()) return true;
    const int r = PollFor(sock_, POLLIN, std::chrono::milliseconds(10));
    if (r < 0) return false;
    if (r > 0) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
  }
  return false;
}

bool ConnectionStream::is_readable() const {
  return Buffered() || PollFor(sock_, POLLIN, options_.read_timeout) > 0;
}

bool ConnectionStream::is_writable() const {
  pollfd p{sock_, POLLOUT, 0};
  const int ms = static_cast<int>((options_.write_timeout.count() + 999) / 1000);
  int r;
  do {
    r = ::poll(&p, 1, ms);
  } while (r < 0 && errno == EINTR);
  return r > 0 && (p.revents & POLLOUT) != 0 && (p.revents & (POLLERR | POLLHUP | POLLNVAL)) == 0;
}

ssize_t ConnectionStream::Fill() {
  begin_ = end_ = 0;
  if (ssl_ == nullptr) {
    if (!is_readable()) return -1;
    ssize_t n;
    do {
      n = ::recv(sock_, buffer_.data(), buffer_.size(), 0);
    } while (n < 0 && errno == EINTR);
    if (n > 0) end_ = static_cast<size_t>(n);
    return n;
  }
  // The socket is blocking after the handshake; a read can still want more of a record.
  for (int attempt = 0; attempt < 1000; ++attempt) {
    if (SSL_pending(ssl_) <= 0 && PollFor(sock_, POLLIN, options_.read_timeout) <= 0) return -1;
    const int n = SSL_read(ssl_, buffer_.data(), static_cast<int>(buffer_.size()));
    if (n > 0) {
      end_ = static_cast<size_t>(n);
      return n;
    }
    const int error = SSL_get_error(ssl_, n);
    if (error == SSL_ERROR_ZERO_RETURN) return 0;
    if (error != SSL_ERROR_WANT_READ) return -1;
  }
  return -1;
}

ssize_t ConnectionStream::read(char* ptr, size_t size) {
  if (over_bound_) return 0;
  if (begin_ == end_) {
    const ssize_t n = Fill();
    if (n <= 0) return n;
  }
  const size_t bound = in_head_ ? options_.max_head_bytes : options_.max_body_bytes;
  if (taken_ >= bound) {
    over_bound_ = true;
    return 0;
  }
  size_t n = std::min({size, end_ - begin_, bound - taken_});
  bool head_ended = false;
  if (in_head_) {
    // The head ends at its first "\r\n\r\n" (httplib's own rule); what follows is the body.
    static constexpr char kEnd[] = "\r\n\r\n";
    for (size_t i = 0; i < n; ++i) {
      const char c = buffer_[begin_ + i];
      head_end_matched_ = c == kEnd[head_end_matched_] ? head_end_matched_ + 1 : (c == '\r');
      if (head_end_matched_ == 4) {
        n = i + 1;
        head_ended = true;
        break;
      }
    }
  }
  std::memcpy(ptr, buffer_.data() + begin_, n);
  begin_ += n;
  taken_ += n;
  if (head_ended) {
    in_head_ = false;
    taken_ = 0;
  }
  return static_cast<ssize_t>(n);
}

ssize_t ConnectionStream::write(const char* ptr, size_t size) {
  if (!is_writable()) return -1;
  if (ssl_ == nullptr) {
    ssize_t n;
    do {
      n = ::send(sock_, ptr, size, MSG_NOSIGNAL);
    } while (n < 0 && errno == EINTR);
    return n;
  }
  const int length = static_cast<int>(std::min<size_t>(size, INT_MAX));
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const int n = SSL_write(ssl_, ptr, length);
    if (n > 0) return n;
    if (SSL_get_error(ssl_, n) != SSL_ERROR_WANT_WRITE ||
        PollFor(sock_, POLLOUT, options_.write_timeout) <= 0) {
      return -1;
    }
  }
  return -1;
}

void ConnectionStream::get_remote_ip_and_port(std::string& ip, int& port) const {
  sockaddr_storage addr{};
  socklen_t length = sizeof addr;
  if (::getpeername(sock_, reinterpret_cast<sockaddr*>(&addr), &length) == 0) {
    IpAndPort(addr, length, ip, port);
  }
}

void ConnectionStream::get_local_ip_and_port(std::string& ip, int& port) const {
  sockaddr_storage addr{};
  socklen_t length = sizeof addr;
  if (::getsockname(sock_, reinterpret_cast<sockaddr*>(&addr), &length) == 0) {
    IpAndPort(addr, length, ip, port);
  }
}

bool ConnectionStreamOptions::IsValid(std::string* error) const {
  return OptionsCheck("ConnectionStreamOptions", error)
      .AtLeast("max_head_bytes", static_cast<double>(max_head_bytes), 1024)
      .Positive("read_timeout", static_cast<double>(read_timeout.count()))
      .Positive("write_timeout", static_cast<double>(write_timeout.count()))
      .ok();
}

}  // namespace bionic::gateway
