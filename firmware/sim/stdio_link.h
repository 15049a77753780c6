#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

#include "sensor_core/phone_link.h"

namespace bionic::firmware {

struct StdioLinkOptions {
  // ATT MTU the simulated phone negotiated; notifications carry MTU − 3 bytes.
  uint16_t att_mtu = 247;
  // false: stdout carries the byte stream the notifications add up to, i.e. whole response
  // lines. true: each notification is one stdout line holding its payload as a JSON string.
  bool one_notification_per_line = false;
};

// The phone as the simulator plays it: what the phone writes comes from stdin (via Deliver),
// notifications go to `out`, flushed at every line so a parent process sees each response as
// soon as it is complete.
class StdioLink : public PhoneLink {
 public:
  StdioLink(const StdioLinkOptions& options, std::FILE* out);

  // Bytes the phone wrote; Receive hands them to the node.
  void Deliver(std::string_view bytes) { inbox_ += bytes; }

  uint32_t ConnectionId() override { return 1; }
  uint16_t AttMtu() override { return options_.att_mtu; }
  size_t Receive(char* buffer, size_t capacity) override;
  bool Notify(const char* data, size_t size) override;

 private:
  StdioLinkOptions options_;
  std::FILE* out_;
  std::string inbox_;
};

}  // namespace bionic::firmware
