// The packet capture of multi_host_test: every frame that crosses the bridge between the
// test's network namespaces, counted as multicast or unicast, RTPS discovery (to and from the
// Discovery Server, or between clients) or user data. Linux only (AF_PACKET); needs root.
#pragma once

#include <arpa/inet.h>
#include <fcntl.h>
#include <linux/if_packet.h>
#include <net/ethernet.h>
#include <net/if.h>
#include <poll.h>
#include <sched.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <set>
#include <string>
#include <vector>

namespace bionic::testing {

// Moves the calling thread into the network namespace /run/netns/<name>.
inline bool EnterNamespace(const std::string& name) {
  const int fd = open(("/run/netns/" + name).c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = setns(fd, CLONE_NEWNET) == 0;
  close(fd);
  return ok;
}

// What crossed the bridge, frame by frame as each entered it from its sender's port.
struct Capture {
  // The Discovery Server's address: discovery to it, or from its GUID prefix, is expected.
  std::string server_ip;
  int server_port = 0;
  std::atomic<bool> stop{false};
  std::atomic<bool> ready{false};
  std::atomic<bool> failed{false};
  std::mutex mutex;
  uint64_t udp = 0, rtps = 0, multicast_or_broadcast = 0;
  uint64_t discovery = 0, discovery_via_server = 0, user_data = 0;
  std::set<std::string> discovery_between_clients;  // "src -> dst" of offending packets
  std::set<std::string> unicast_pairs;              // "198.18.0.2 -> 198.18.0.3"
  std::array<uint8_t, 12> server_prefix{};
};

inline uint32_t ReadU32(const uint8_t* p, bool little) {
  return little ? (p[0] | p[1] << 8 | p[2] << 16 | static_cast<uint32_t>(p[3]) << 24)
                : (static_cast<uint32_t>(p[0]) << 24 | p[1] << 16 | p[2] << 8 | p[3]);
}

// SPDP and EDP endpoints (RTPS 2.x, 9.3.1.4): the discovery traffic a Discovery Server relays.
inline bool IsDiscoveryEntity(uint32_t id) {
  switch (id) {
    case 0x000100c2:
    case 0x000100c7:  // SPDP writer, reader
    case 0x000003c2:
    case 0x000003c7:  // EDP publications
    case 0x000004c2:
    case 0x000004c7:  // EDP subscriptions
      return true;
  }
  return false;
}

// Counts one frame that crossed the bridge into `c`.
inline void Inspect(Capture* c, const uint8_t* frame, size_t n) {
  if (n < 14 + 20 || frame[12] != 0x08 || frame[13] != 0x00) return;  // IPv4 only
  const uint8_t* ip = frame + 14;
  const size_t ihl = (ip[0] & 0x0f) * 4;
  if (ip[9] != 17 || n < 14 + ihl + 8) return;  // UDP
  char src[INET_ADDRSTRLEN], dst[INET_ADDRSTRLEN];
  inet_ntop(AF_INET, ip + 12, src, sizeof src);
  inet_ntop(AF_INET, ip + 16, dst, sizeof dst);
  const uint8_t* udp = ip + ihl;
  const int dst_port = udp[2] << 8 | udp[3];
  const uint8_t* rtps = udp + 8;
  const size_t len = n - (rtps - frame);
  std::lock_guard<std::mutex> lock(c->mutex);
  ++c->udp;
  const bool multicast = (ip[16] & 0xf0) == 0xe0 || ip[19] == 255;
  if (multicast) ++c->multicast_or_broadcast;
  if (len < 20 || std::memcmp(rtps, "RTPS", 4) != 0) return;
  ++c->rtps;
  if (!multicast) c->unicast_pairs.insert(std::string(src) + " -> " + dst);
  const bool from_server = std::memcmp(rtps + 8, c->server_prefix.data(), 12) == 0;
  const bool to_server = std::string(dst) == c->server_ip && dst_port == c->server_port;
  bool discovery = false;
  for (size_t at = 20; at + 4 <= len;) {
    const uint8_t id = rtps[at];
    const bool little = rtps[at + 1] & 1;
    const uint16_t length =
        little ? (rtps[at + 2] | rtps[at + 3] << 8) : (rtps[at + 2] << 8 | rtps[at + 3]);
    const uint8_t* body = rtps + at + 4;
    // DATA and DATA_FRAG: reader and writer ids after 4 bytes; ACKNACK, HEARTBEAT, GAP,
    // NACK_FRAG, HEARTBEAT_FRAG: reader and writer ids first.
    size_t ids = SIZE_MAX;
    if (id == 0x15 || id == 0x16) ids = 4;
    if (id == 0x06 || id == 0x07 || id == 0x08 || id == 0x12 || id == 0x13) ids = 0;
    if (ids != SIZE_MAX && at + 4 + ids + 8 <= len) {
      discovery |= IsDiscoveryEntity(ReadU32(body + ids, false)) ||
                   IsDiscoveryEntity(ReadU32(body + ids + 4, false));
    }
    // Length 0: the last submessage, extending to the end (but PAD and INFO_TS may be empty).
    if (length == 0 && id != 0x01 && id != 0x09) break;
    at += 4 + length;
  }
  if (!discovery) {
    ++c->user_data;
    return;
  }
  ++c->discovery;
  if (from_server || to_server) {
    ++c->discovery_via_server;
  } else {
    c->discovery_between_clients.insert(std::string(src) + " -> " + dst + ":" +
                                        std::to_string(dst_port));
  }
}

// Captures every frame on the bridge of namespace `switch_ns` until c->stop (run it on a thread
// of its own: it enters the namespace).
inline void RunCapture(Capture* c, const std::string& switch_ns) {
  if (!EnterNamespace(switch_ns)) {
    c->failed = true;
    c->ready = true;
    return;
  }
  const int fd = socket(AF_PACKET, SOCK_RAW | SOCK_CLOEXEC, htons(ETH_P_ALL));
  if (fd < 0) {
    c->failed = true;
    c->ready = true;
    return;
  }
  c->ready = true;
  std::vector<uint8_t> buffer(65536);
  while (!c->stop) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 100) <= 0) continue;
    sockaddr_ll from{};
    socklen_t from_len = sizeof from;
    const ssize_t n = recvfrom(fd, buffer.data(), buffer.size(), 0,
                               reinterpret_cast<sockaddr*>(&from), &from_len);
    // Each frame shows up on its sender's port (incoming) and on the receiver's (outgoing):
    // count it once, and not on br0 itself.
    if (n <= 0 || from.sll_pkttype == PACKET_OUTGOING) continue;
    char name[IF_NAMESIZE] = "";
    if_indextoname(from.sll_ifindex, name);
    if (name[0] != 'v') continue;
    Inspect(c, buffer.data(), static_cast<size_t>(n));
  }
  close(fd);
}

}  // namespace bionic::testing
