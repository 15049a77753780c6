#pragma once

#include <cstddef>
#include <cstdint>

namespace bionic::firmware {

// At most this many channels per reading; a profile with more does not fit the 512-byte line.
constexpr size_t kMaxChannels = 8;

enum class ChannelStatus : uint8_t {
  kOk,
  kOutOfRange,   // a number, but outside the channel's range
  kSensorError,  // the sensor sent one of its error values instead of a measurement
};
// "ok", "out_of_range", "sensor_error" (the names docs/sensor-protocol.md defines).
const char* ChannelStatusName(ChannelStatus status);

// What a sensor profile states about one channel it reports. `name` is what a session's
// variable names; `unit` is printable ASCII (m3/m3, degC, uS/cm, pH).
struct ChannelSpec {
  const char* name = "";
  const char* unit = "";
  // Digits after the point in responses: the sensor's resolution.
  int decimals = 0;
  // The range in which the value is passed on (limits included), in `unit`.
  double min = 0.0;
  double max = 0.0;
};

struct Channel {
  double value = 0.0;  // meaningful only when status is kOk
  ChannelStatus status = ChannelStatus::kSensorError;
};

// `value` as kOk when it lies within the spec's range, otherwise kOutOfRange.
Channel CheckRange(double value, const ChannelSpec& spec);

}  // namespace bionic::firmware
