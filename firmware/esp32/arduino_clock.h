#pragma once

#include <Arduino.h>

#include "sensor_core/clock.h"

namespace bionic::firmware {

class ArduinoClock : public Clock {
 public:
  uint32_t NowMs() override { return millis(); }
};

}  // namespace bionic::firmware
