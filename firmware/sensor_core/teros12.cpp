#include "sensor_core/teros12.h"

#include <cmath>

namespace bionic::firmware {
namespace {

// Values arrive as decimal text and are compared with integers: a tolerance far below the
// sensor's 0.01 resolution absorbs the binary rounding of the parse.
constexpr double kErrorValueTolerance = 1e-6;

bool Near(double a, double b) { return std::fabs(a - b) < kErrorValueTolerance; }

Channel Check(double value, double min, double max) {
  Channel channel;
  channel.value = value;
  channel.status = (value >= min && value <= max) ? ChannelStatus::kOk : ChannelStatus::kOutOfRange;
  return channel;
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

}  // namespace bionic::firmware
