// One accepted connection's bytes as httplib reads and writes them, for the connection's whole
// life. Debian's cpp-httplib 0.11 makes a fresh stream for each request of a kept-alive
// connection (what it read ahead of one request is lost) and bounds neither a request head's
// size nor its number of header lines. This stream is kept across the connection's requests,
// and it reads as ended once a request's head or body reaches its bound: a request of 100,000
// header lines costs its connection 64 KiB of parsing, however late any other thread runs.
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <httplib.h>

namespace bionic::gateway {

struct ConnectionStreamOptions {
  size_t max_head_bytes = 64 * 1024;  // request line, headers and the empty line ending them
  size_t max_body_bytes = 16 * 1024;  // what follows one request's head
  // One read or write waits at most this long for the socket (httplib's read and write
  // timeouts); the guard bounds a whole request separately.
  std::chrono::microseconds read_timeout{std::chrono::seconds(5)};
  std::chrono::microseconds write_timeout{std::chrono::seconds(5)};

  // Whether the options can be used; otherwise false, with "ConnectionStreamOptions.<field> …" in
  // *error.
  bool IsValid(std::string* error) const;
};

class ConnectionStream : public httplib::Stream {
 public:
  // `ssl` is null on a plain connection. Neither the socket nor `ssl` is owned.
  ConnectionStream(int sock, SSL* ssl, const ConnectionStreamOptions& options);

  // The next request starts: its head is counted from the next byte read.
  void StartRequest();
  // Whether the current request reached a bound: the stream reads as ended from then on, and
  // the connection closes after the answer.
  bool over_bound() const { return over_bound_; }
  // Whether the bound it reached is the head's (httplib then answers 400; the gateway says 431).
  bool head_over_bound() const { return over_bound_ && in_head_; }
  // Waits up to `timeout` for the next request's first byte, true once one has arrived (or the
  // peer closed: the read then says so). Bytes already read ahead count at once. Gives up, false,
  // as soon as `stopping` says so (polled every 10 ms).
  bool WaitForRequest(std::chrono::milliseconds timeout, const std::function<bool()>& stopping);

  bool is_readable() const override;
  bool is_writable() const override;
  ssize_t read(char* ptr, size_t size) override;
  ssize_t write(const char* ptr, size_t size) override;
  void get_remote_ip_and_port(std::string& ip, int& port) const override;
  void get_local_ip_and_port(std::string& ip, int& port) const override;
  socket_t socket() const override { return sock_; }

 private:
  // Reads what the socket (or OpenSSL) has, up to the buffer's size, into the empty buffer.
  ssize_t Fill();
  bool Buffered() const;

  const int sock_;
  SSL* const ssl_;
  const ConnectionStreamOptions options_;
  std::vector<char> buffer_;
  size_t begin_ = 0, end_ = 0;
  bool in_head_ = true;
  size_t taken_ = 0;          // bytes of the current head, or body, handed to httplib
  int head_end_matched_ = 0;  // how much of "\r\n\r\n" the last bytes of the head match
  bool over_bound_ = false;
};

}  // namespace bionic::gateway
