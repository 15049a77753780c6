#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "sensor_core/phone_link.h"

namespace bionic::firmware::testing {

// The phone of a test: Write() is what the phone writes, `notifications` what it received.
class FakePhoneLink : public PhoneLink {
 public:
  uint32_t ConnectionId() override { return connection_id; }
  uint16_t AttMtu() override { return att_mtu; }

  size_t Receive(char* buffer, size_t capacity) override {
    const size_t count = inbox_.size() < capacity ? inbox_.size() : capacity;
    std::memcpy(buffer, inbox_.data(), count);
    inbox_.erase(0, count);
    return count;
  }

  bool Notify(const char* data, size_t size) override {
    ++notify_calls;
    if (refuse_every_other && (notify_calls % 2 == 1)) return false;
    notifications.emplace_back(data, size);
    return true;
  }

  void Write(std::string_view bytes) { inbox_ += bytes; }

  // The notified bytes, concatenated and split at LF (each line without its LF).
  std::vector<std::string> Lines() const {
    std::vector<std::string> lines;
    std::string current;
    for (const std::string& n : notifications) {
      for (char c : n) {
        if (c == '\n') {
          lines.push_back(current);
          current.clear();
        } else {
          current += c;
        }
      }
    }
    return lines;
  }

  uint32_t connection_id = 1;
  uint16_t att_mtu = 247;
  bool refuse_every_other = false;
  int notify_calls = 0;
  std::vector<std::string> notifications;

 private:
  std::string inbox_;
};

}  // namespace bionic::firmware::testing
