#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "sensor_core/clock.h"
#include "sensor_core/sdi12_bus.h"

namespace bionic::firmware::testing {

// An SDI-12 bus whose sensor is a test's script: `on_command` sees each command (with the
// time it was sent) and schedules replies with ReplyAt/ReplyIn. Characters become readable at
// their scheduled time on the shared clock.
class ScriptedBus : public Sdi12Bus {
 public:
  struct Sent {
    uint32_t at_ms;
    std::string command;
  };

  explicit ScriptedBus(Clock& clock) : clock_(clock) {}

  void SendCommand(std::string_view command) override {
    sent.push_back({clock_.NowMs(), std::string(command)});
    if (on_command) on_command(sent.back().command);
  }

  int ReadByte() override {
    if (incoming_.empty()) return -1;
    if (static_cast<int32_t>(clock_.NowMs() - incoming_.front().due_ms) < 0) return -1;
    const int c = incoming_.front().c;
    incoming_.pop_front();
    return c;
  }

  // `text` becomes readable, all at once, `delay_ms` from now.
  void ReplyIn(uint32_t delay_ms, std::string_view text) {
    for (char c : text) incoming_.push_back({clock_.NowMs() + delay_ms, static_cast<uint8_t>(c)});
  }
  // A character the bus reports as damaged (parity error).
  void DamagedIn(uint32_t delay_ms) {
    incoming_.push_back({clock_.NowMs() + delay_ms, kSdi12DamagedCharacter});
  }

  std::vector<std::string> Commands() const {
    std::vector<std::string> commands;
    for (const Sent& s : sent) commands.push_back(s.command);
    return commands;
  }

  std::function<void(const std::string&)> on_command;
  std::vector<Sent> sent;

 private:
  struct Incoming {
    uint32_t due_ms;
    int c;
  };
  Clock& clock_;
  std::deque<Incoming> incoming_;
};

}  // namespace bionic::firmware::testing
