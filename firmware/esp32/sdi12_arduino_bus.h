#pragma once

#include <SDI12.h>

#include <cstdint>
#include <string_view>

#include "sensor_core/sdi12_bus.h"

namespace bionic::firmware {

// The SDI-12 data line through the EnviroDIY Arduino-SDI-12 library, which does the break,
// the marking, 1200 baud 7E1 and interrupt-driven reception into its own buffer.
class Sdi12ArduinoBus : public Sdi12Bus {
 public:
  explicit Sdi12ArduinoBus(int8_t data_pin);
  void Begin();

  void SendCommand(std::string_view command) override;
  int ReadByte() override;

 private:
  SDI12 sdi12_;
};

}  // namespace bionic::firmware
