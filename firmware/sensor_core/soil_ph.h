#pragma once

#include <array>

#include "sensor_core/result.h"
#include "sensor_core/sensor_profile.h"

namespace bionic::firmware {

// An SDI-12 soil pH probe with a temperature element: aM! announces 2 values, aD0! sends
// "a+<pH>±<temperature °C>", and −9999 stands in for a measurement it could not make. Glass
// electrodes are calibrated with buffers over a span narrower than the 0–14 scale; outside the
// span the reading is an extrapolation, so it is reported as out_of_range rather than mapped.
struct SoilPhOptions {
  // The calibrated span (pH).
  double ph_min = 2.0;
  double ph_max = 12.0;
  // Temperature range of the probe (°C).
  double temperature_min_c = -20.0;
  double temperature_max_c = 60.0;
};

// Channels ph (pH, 0.01) and temperature (degC, 0.1). A −9999 in either value marks both
// channels sensor_error: like the TEROS-12, the probe reports a failed measurement as a whole.
class SoilPhProfile : public SensorProfile {
 public:
  static constexpr const char* kName = "soil-ph";

  explicit SoilPhProfile(const SoilPhOptions& options);

  const char* name() const override { return kName; }
  uint8_t value_count() const override { return 2; }
  size_t channel_count() const override { return channels_.size(); }
  const ChannelSpec& channel(size_t index) const override { return channels_[index]; }
  const char* raw_name(size_t index) const override;
  ProfileReading Convert(const Sdi12Value* values) const override;

 private:
  std::array<ChannelSpec, 2> channels_;
};

}  // namespace bionic::firmware
