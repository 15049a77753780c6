#pragma once

#include <cstdint>

#include "sensor_core/clock.h"

namespace bionic::firmware {

// A clock that moves only when told: the simulator's virtual time and the tests' fake clock.
class ManualClock : public Clock {
 public:
  explicit ManualClock(uint32_t start_ms = 0) : now_ms_(start_ms) {}

  uint32_t NowMs() override { return now_ms_; }
  void AdvanceMs(uint32_t ms) { now_ms_ += ms; }

 private:
  uint32_t now_ms_;
};

}  // namespace bionic::firmware
