#include "sensor_core/teros12.h"

#include <cmath>

namespace bionic::firmware {
namespace {

// Values arrive as decimal text and are compared with integers: a tolerance far below the
// sensor's 0.01 resolution absorbs the binary rounding of the parse.
constexpr double kErrorValueTolerance = 1e-6;

bool Near(double a, double b) { return std::fabs(a - b) < kErrorValueTolerance; }

// Indexes of the profile's channels, in the order readings list them.
constexpr size_t kVwc = 0;
constexpr size_t kTemperature = 1;
constexpr size_t kEc = 2;

Channel Check(double value, double min, double max) {
  ChannelSpec range;
  range.min = min;
  range.max = max;
  return CheckRange(value, range);
}

Status RangeError(const char* min_field, const char* max_field) {
  return Status::Error(ErrorCode::kInvalidOptions,
                       std::string("Teros12Options: ") + min_field + " must be below " + max_field);
}

}  // namespace

Status Teros12Options::Validate() const {
  if (!(vwc_min_m3m3 < vwc_max_m3m3)) return RangeError("vwc_min_m3m3", "vwc_max_m3m3");
  if (!(temperature_min_c < temperature_max_c)) {
    return RangeError("temperature_min_c", "temperature_max_c");
  }
  if (!(ec_min_us_cm < ec_max_us_cm)) return RangeError("ec_min_us_cm", "ec_max_us_cm");
  return Status::Ok();
}

double MineralVwcM3M3(double raw_counts) { return 3.879e-4 * raw_counts - 0.6956; }

bool IsTeros12ErrorValue(double value) {
  return Near(value, -9999.0) || Near(value, -9992.0) || Near(value, -9991.0);
}

Teros12Reading ConvertTeros12(const Sdi12Value& raw_counts, const Sdi12Value& temperature_c,
                              const Sdi12Value& ec_us_cm, const Teros12Options& options) {
  Teros12Reading reading;
  reading.raw_counts = raw_counts;
  reading.raw_temperature_c = temperature_c;
  reading.raw_ec_us_cm = ec_us_cm;

  const bool vector_invalid = Near(raw_counts.value, -9999.0) ||
                              Near(temperature_c.value, -9999.0) || Near(ec_us_cm.value, -9999.0);
  if (vector_invalid) return reading;  // every channel stays kSensorError

  if (!IsTeros12ErrorValue(raw_counts.value)) {
    reading.vwc_m3m3 =
        Check(MineralVwcM3M3(raw_counts.value), options.vwc_min_m3m3, options.vwc_max_m3m3);
  }
  if (!IsTeros12ErrorValue(temperature_c.value)) {
    reading.temperature_c =
        Check(temperature_c.value, options.temperature_min_c, options.temperature_max_c);
  }
  if (!IsTeros12ErrorValue(ec_us_cm.value)) {
    reading.ec_us_cm = Check(ec_us_cm.value, options.ec_min_us_cm, options.ec_max_us_cm);
  }
  return reading;
}

Teros12Profile::Teros12Profile(const Teros12Options& options) : options_(options) {
  // Decimals follow the sensor's resolution: 0.001 m³/m³, 0.1 °C, 1 µS/cm.
  channels_[kVwc] = {"vwc", "m3/m3", 3, options.vwc_min_m3m3, options.vwc_max_m3m3};
  channels_[kTemperature] = {"temperature", "degC", 1, options.temperature_min_c,
                             options.temperature_max_c};
  channels_[kEc] = {"ec", "uS/cm", 0, options.ec_min_us_cm, options.ec_max_us_cm};
}

const char* Teros12Profile::raw_name(size_t index) const {
  static constexpr const char* kRawNames[] = {"counts", "temperature_c", "ec_us_cm"};
  return kRawNames[index];
}

ProfileReading Teros12Profile::Convert(const Sdi12Value* values) const {
  const Teros12Reading teros = ConvertTeros12(values[0], values[1], values[2], options_);
  ProfileReading reading;
  reading.channel_count = 3;
  reading.channels[kVwc] = teros.vwc_m3m3;
  reading.channels[kTemperature] = teros.temperature_c;
  reading.channels[kEc] = teros.ec_us_cm;
  reading.raw_count = 3;
  reading.raw[0] = teros.raw_counts;
  reading.raw[1] = teros.raw_temperature_c;
  reading.raw[2] = teros.raw_ec_us_cm;
  return reading;
}

void Teros12Profile::WriteFieldsBeforeChannels(JsonWriter& json,
                                               const ProfileReading& reading) const {
  static constexpr const char* kFieldNames[] = {"vwc_m3m3", "temperature_c", "ec_us_cm"};
  for (size_t i = 0; i < channels_.size(); ++i) {
    json.Key(kFieldNames[i]);
    if (reading.channels[i].status == ChannelStatus::kOk) {
      json.Fixed(reading.channels[i].value, channels_[i].decimals);
    } else {
      json.Null();
    }
  }
}

void Teros12Profile::WriteFieldsAfterRaw(JsonWriter& json, const ProfileReading&) const {
  json.Key("calibration").String("mineral");
}

}  // namespace bionic::firmware
