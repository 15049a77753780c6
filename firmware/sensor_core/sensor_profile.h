#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "sensor_core/channel.h"
#include "sensor_core/json_writer.h"
#include "sensor_core/result.h"
#include "sensor_core/sdi12_response.h"

namespace bionic::firmware {

// One measurement as a profile converted it: a Channel per ChannelSpec, in the profile's order,
// and the values exactly as the sensor sent them.
struct ProfileReading {
  std::array<Channel, kMaxChannels> channels{};
  size_t channel_count = 0;
  std::array<Sdi12Value, kMaxSdi12Values> raw{};
  size_t raw_count = 0;
};

// What the firmware knows about one kind of SDI-12 probe: how many values its measurement
// delivers, how they become named channels with units and ranges, and what its readings add
// for apps that predate channels. The rest of the firmware (the SDI-12 transactions, the
// phone protocol, the queueing) is the same for every probe, so a new sensor is one subclass
// and a line in sensor_profiles.cpp (docs/sensor-protocol.md, "Other sensors").
class SensorProfile {
 public:
  virtual ~SensorProfile() = default;

  // INFO's `profile`: "teros12", "soil-ph".
  virtual const char* name() const = 0;
  // Values one aM!/aMC! announces and aD0!… deliver (1 to 9).
  virtual uint8_t value_count() const = 0;
  virtual size_t channel_count() const = 0;
  virtual const ChannelSpec& channel(size_t index) const = 0;
  // The key of value `index` in a reading's `raw` object.
  virtual const char* raw_name(size_t index) const = 0;
  // `values` holds value_count() values. Every channel of the result is set.
  virtual ProfileReading Convert(const Sdi12Value* values) const = 0;

  // Fields of a reading response written before `channels` and after `raw`: a profile's own
  // fields, kept for apps that read them by name. Nothing by default.
  virtual void WriteFieldsBeforeChannels(JsonWriter& json, const ProfileReading& reading) const;
  virtual void WriteFieldsAfterRaw(JsonWriter& json, const ProfileReading& reading) const;

  // kInvalidOptions naming the first problem: a channel count of 0 or above kMaxChannels, a
  // value count outside 1..9, a name that is not [a-z][a-z0-9_]{0,31}, a repeated name, a
  // unit that is not 1 to 16 printable characters, a range that is not min < max.
  Status Validate() const;
};

// −9999: the value SDI-12 probes conventionally send "in place of the measured value".
bool IsNoMeasurementValue(double value);

}  // namespace bionic::firmware
