#pragma once

#include <array>

#include "sensor_core/channel.h"
#include "sensor_core/result.h"
#include "sensor_core/sdi12_response.h"
#include "sensor_core/sensor_profile.h"

namespace bionic::firmware {

// What the TEROS-12 manual states about its outputs. Defaults are the manual's measurement
// ranges; a value outside them is reported as out_of_range rather than silently passed on,
// because outside its range the calibration no longer holds and a kriging map would take a
// wrong number at face value.
struct Teros12Options {
  // Range of the mineral-soil calibration (m³/m³). θ = 0 at 1793.25 counts, 0.70 at 3597.83.
  double vwc_min_m3m3 = 0.0;
  double vwc_max_m3m3 = 0.70;
  // Temperature range (°C).
  double temperature_min_c = -40.0;
  double temperature_max_c = 60.0;
  // Bulk EC range (µS/cm, normalised to 25 °C by firmware 3.x).
  double ec_min_us_cm = 0.0;
  double ec_max_us_cm = 20000.0;

  // kInvalidOptions naming the field when a minimum is not below its maximum.
  Status Validate() const;
};

// One aD0! of a TEROS-12: "a+<calibrated counts>±<temperature °C>+<EC µS/cm>".
struct Teros12Reading {
  Sdi12Value raw_counts;
  Sdi12Value raw_temperature_c;
  Sdi12Value raw_ec_us_cm;
  Channel vwc_m3m3;
  Channel temperature_c;
  Channel ec_us_cm;
};

// The manual's mineral-soil calibration: θ = 3.879e-4 · RAW − 0.6956 (m³/m³).
double MineralVwcM3M3(double raw_counts);

// −9999, −9992 and −9991: the values the sensor reports "in place of the measured value".
bool IsTeros12ErrorValue(double value);

// The three values of a TEROS-12 reading converted and range-checked. The manual says that
// after −9999 "subsequent measurement values have no meaning", so −9999 anywhere marks every
// channel as sensor_error; −9992 and −9991 mark only their own channel.
Teros12Reading ConvertTeros12(const Sdi12Value& raw_counts, const Sdi12Value& temperature_c,
                              const Sdi12Value& ec_us_cm, const Teros12Options& options);

// The TEROS-12 as a sensor profile: channels vwc (m3/m3), temperature (degC) and ec (uS/cm).
// Its readings also carry the fields of the protocol's first TEROS-only form, vwc_m3m3,
// temperature_c and ec_us_cm before `channels` and `calibration` after `raw`, so apps that
// read those keep working.
class Teros12Profile : public SensorProfile {
 public:
  static constexpr const char* kName = "teros12";

  explicit Teros12Profile(const Teros12Options& options);

  const char* name() const override { return kName; }
  uint8_t value_count() const override { return 3; }
  size_t channel_count() const override { return channels_.size(); }
  const ChannelSpec& channel(size_t index) const override { return channels_[index]; }
  const char* raw_name(size_t index) const override;
  ProfileReading Convert(const Sdi12Value* values) const override;
  void WriteFieldsBeforeChannels(JsonWriter& json, const ProfileReading& reading) const override;
  void WriteFieldsAfterRaw(JsonWriter& json, const ProfileReading& reading) const override;

 private:
  Teros12Options options_;
  std::array<ChannelSpec, 3> channels_;
};

}  // namespace bionic::firmware
