// A connection's stream and the guarded server's request loop, without the gateway: the head
// and body bounds hold as httplib reads (not when a watchdog looks), and what a client sent
// ahead is kept for its next request. Loopback only, no DDS.
#include "gateway/connection_stream.h"

#include <sys/socket.h>
#include <unistd.h>

#include "gateway/connection_guard.h"
#include "hostile_support.h"

namespace bionic::gateway {
namespace {

using namespace hostile;  // NOLINT: the tests' own helpers

// Both ends of a local stream socket, closed at the end.
struct SocketPair {
  SocketPair() { EXPECT_EQ(::socketpair(AF_UNIX, SOCK_STREAM, 0, fds), 0); }
  ~SocketPair() {
    ::close(fds[0]);
    ::close(fds[1]);
  }
  void Send(const std::string& bytes) const {
    ASSERT_EQ(::send(fds[1], bytes.data(), bytes.size(), 0), static_cast<ssize_t>(bytes.size()));
  }
  int fds[2] = {-1, -1};
};

ConnectionStreamOptions Bounds(size_t head, size_t body) {
  ConnectionStreamOptions options;
  options.max_head_bytes = head;
  options.max_body_bytes = body;
  options.read_timeout = std::chrono::milliseconds(200);
  return options;
}

// Reads byte by byte (as httplib's line reader does) until the stream ends or fails.
std::string ReadByBytes(ConnectionStream& stream, size_t at_most) {
  std::string out;
  char c;
  while (out.size() < at_most && stream.read(&c, 1) == 1) out += c;
  return out;
}

TEST(ConnectionStream, AHeadEndsAtItsByteBoundAsItIsRead) {
  SocketPair pair;
  ConnectionStream stream(pair.fds[0], nullptr, Bounds(64, 16));
  pair.Send("GET / HTTP/1.1\r\nX-Padding: " + std::string(200, 'v') + "\r\n\r\n");
  const std::string head = ReadByBytes(stream, 1000);
  EXPECT_EQ(head.size(), 64u);
  EXPECT_TRUE(stream.over_bound());
  EXPECT_TRUE(stream.head_over_bound());
  char c;
  EXPECT_EQ(stream.read(&c, 1), 0) << "the stream reads as ended past its bound";
}

TEST(ConnectionStream, TheBodyIsCountedFromTheHeadsEmptyLine) {
  SocketPair pair;
  const std::string head = "POST / HTTP/1.1\r\nContent-Length: 9\r\n\r\n";
  ConnectionStream stream(pair.fds[0], nullptr, Bounds(head.size(), 4));
  // The head's end arrives split over two writes: "\r\n\r" then "\n".
  pair.Send(head.substr(0, head.size() - 1));
  std::string read = ReadByBytes(stream, head.size() - 1);
  pair.Send("\nBODY-MORE");
  read += ReadByBytes(stream, 1);
  EXPECT_EQ(read, head);
  EXPECT_FALSE(stream.over_bound()) << "a head of exactly the bound is within it";
  char body[64];
  EXPECT_EQ(stream.read(body, sizeof body), 4);
  EXPECT_EQ(std::string(body, 4), "BODY");
  EXPECT_EQ(stream.read(body, sizeof body), 0);
  EXPECT_TRUE(stream.over_bound());
  EXPECT_FALSE(stream.head_over_bound());
}

TEST(ConnectionStream, WhatWasSentAheadIsTheNextRequestsHead) {
  SocketPair pair;
  const std::string one = "GET /a HTTP/1.1\r\nHost: h\r\n\r\n";
  const std::string two = "GET /b HTTP/1.1\r\nHost: h\r\n\r\n";
  ConnectionStream stream(pair.fds[0], nullptr, Bounds(one.size(), 0));
  pair.Send(one + two);
  EXPECT_EQ(ReadByBytes(stream, one.size()), one);
  // Every byte has reached the stream's buffer: it waits for nothing.
  EXPECT_TRUE(stream.WaitForRequest(std::chrono::milliseconds(0), [] { return false; }));
  stream.StartRequest();
  EXPECT_EQ(ReadByBytes(stream, two.size()), two);
  EXPECT_FALSE(stream.over_bound());
  stream.StartRequest();
  EXPECT_FALSE(stream.WaitForRequest(std::chrono::milliseconds(30), [] { return false; }));
}

// A guarded server on loopback with one route, its guard's head bound `head_bytes`; the error
// handler says 431 where the gateway's does.
class GuardedServerTest : public ::testing::Test {
 protected:
  void Start(size_t head_bytes) {
    ConnectionLimits limits;
    limits.max_head_bytes = head_bytes;
    guard_ = std::make_unique<ConnectionGuard>(limits);
    server_ = std::make_unique<GuardedServer>(guard_.get());
    server_->new_task_queue = [this] { return guard_->NewTaskQueue(); };
    server_->Get("/n", [](const httplib::Request& req, httplib::Response& res) {
      res.set_content(req.get_header_value("N"), "text/plain");
    });
    server_->set_error_handler([this](const httplib::Request&, httplib::Response& res) {
      if (guard_->HeadOverBound()) res.status = 431;
    });
    port_ = server_->bind_to_any_port("127.0.0.1");
    ASSERT_GT(port_, 0);
    thread_ = std::thread([this] { server_->listen_after_bind(); });
  }
  void TearDown() override {
    if (server_) server_->stop();
    if (thread_.joinable()) thread_.join();
  }
  std::unique_ptr<ConnectionGuard> guard_;
  std::unique_ptr<GuardedServer> server_;
  std::thread thread_;
  int port_ = 0;
};

std::string Request(int n, size_t padding, bool close) {
  return "GET /n HTTP/1.1\r\nHost: 127.0.0.1\r\nN: " + std::to_string(n) +
         "\r\nX-Padding: " + std::string(padding, 'v') + "\r\n" +
         (close ? "Connection: close\r\n" : "") + "\r\n";
}

TEST_F(GuardedServerTest, AHeadPastItsBoundIsAnswered431AndTheConnectionCloses) {
  Start(/*head_bytes=*/1024);
  const std::string within = RawRequest("127.0.0.1", port_, Request(1, 900, true));
  EXPECT_EQ(StatusOf(within), 200) << within;
  // Asked to keep the connection alive, the server still closes it after the 431.
  const int fd = ConnectFrom("127.0.0.1", port_);
  ASSERT_GE(fd, 0);
  ASSERT_TRUE(SendAll(fd, Request(2, 2000, false)));
  std::string over;
  while (over.find("\r\n\r\n") == std::string::npos) {
    const std::string more = ReadAll(fd, std::chrono::milliseconds(500));
    if (more.empty()) break;
    over += more;
  }
  EXPECT_EQ(StatusOf(over), 431) << over;
  EXPECT_TRUE(ClosedByPeer(fd, std::chrono::seconds(10)));
  ::close(fd);
  EXPECT_EQ(guard_->stats().cut_large, 1u);
  EXPECT_EQ(guard_->stats().cut_slow, 0u);
}

TEST_F(GuardedServerTest, PipelinedRequestsAreEachAnsweredInOrder) {
  Start(/*head_bytes=*/1024);
  const std::string answer = RawRequest(
      "127.0.0.1", port_, Request(1, 10, false) + Request(2, 10, false) + Request(3, 10, true));
  std::vector<std::string> bodies;
  for (size_t at = answer.find("\r\n\r\n"); at != std::string::npos;
       at = answer.find("\r\n\r\n", at + 4)) {
    bodies.push_back(answer.substr(at + 4, 1));
  }
  EXPECT_EQ(bodies, (std::vector<std::string>{"1", "2", "3"})) << answer;
  EXPECT_EQ(guard_->stats().cut_large, 0u);
}

}  // namespace
}  // namespace bionic::gateway
