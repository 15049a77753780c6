#include "sensor_core/channel.h"

namespace bionic::firmware {

const char* ChannelStatusName(ChannelStatus status) {
  switch (status) {
    case ChannelStatus::kOk:
      return "ok";
    case ChannelStatus::kOutOfRange:
      return "out_of_range";
    case ChannelStatus::kSensorError:
      return "sensor_error";
  }
  return "sensor_error";
}

Channel CheckRange(double value, const ChannelSpec& spec) {
  Channel channel;
  channel.value = value;
  channel.status =
      (value >= spec.min && value <= spec.max) ? ChannelStatus::kOk : ChannelStatus::kOutOfRange;
  return channel;
}

}  // namespace bionic::firmware
