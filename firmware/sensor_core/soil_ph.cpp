#include "sensor_core/soil_ph.h"

namespace bionic::firmware {

SoilPhProfile::SoilPhProfile(const SoilPhOptions& options) {
  channels_[0] = {"ph", "pH", 2, options.ph_min, options.ph_max};
  channels_[1] = {"temperature", "degC", 1, options.temperature_min_c, options.temperature_max_c};
}

const char* SoilPhProfile::raw_name(size_t index) const {
  static constexpr const char* kRawNames[] = {"ph", "temperature_c"};
  return kRawNames[index];
}

ProfileReading SoilPhProfile::Convert(const Sdi12Value* values) const {
  ProfileReading reading;
  reading.channel_count = channels_.size();
  reading.raw_count = channels_.size();
  bool failed = false;
  for (size_t i = 0; i < channels_.size(); ++i) {
    reading.raw[i] = values[i];
    failed = failed || IsNoMeasurementValue(values[i].value);
  }
  if (failed) return reading;  // every channel stays kSensorError
  for (size_t i = 0; i < channels_.size(); ++i) {
    reading.channels[i] = CheckRange(values[i].value, channels_[i]);
  }
  return reading;
}

}  // namespace bionic::firmware
