#include "gateway/validation.h"

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>

namespace bionic::gateway {
namespace {

// The TEROS-12 reports these instead of a value when a channel failed.
bool IsSensorErrorValue(double v) { return v == -9999.0 || v == -9992.0 || v == -9991.0; }

Status CheckChannel(bool present, double value, double lo, double hi, const std::string& field,
                    const std::string& unit) {
  if (!present) return Status::Ok();
  if (!std::isfinite(value)) return Status::InvalidArgument(field + " must be a finite number");
  if (IsSensorErrorValue(value)) {
    return Status::OutOfRange(field + " is the sensor's error value " +
                              std::to_string(static_cast<int>(value)) +
                              ": the sensor could not measure; check its contact with the soil");
  }
  if (value < lo || value > hi) {
    char buffer[160];
    std::snprintf(buffer, sizeof buffer, "%s must be between %g and %g %s", field.c_str(), lo, hi,
                  unit.c_str());
    return Status::OutOfRange(buffer);
  }
  return Status::Ok();
}

}  // namespace

Status CheckText(const std::string& value, const std::string& field, size_t max) {
  size_t characters = 0;
  for (unsigned char c : value) characters += (c & 0xC0) != 0x80;  // skip continuation bytes
  if (characters == 0 || characters > max) {
    return Status::InvalidArgument(field + " must have 1 to " + std::to_string(max) +
                                   " characters");
  }
  // Decoded, so that an over-long or truncated sequence cannot smuggle a control character
  // past the checks below.
  for (size_t i = 0; i < value.size();) {
    const unsigned char lead = static_cast<unsigned char>(value[i]);
    const size_t length = lead < 0x80           ? 1
                          : (lead >> 5) == 0x6  ? 2
                          : (lead >> 4) == 0xE  ? 3
                          : (lead >> 3) == 0x1E ? 4
                                                : 0;
    if (length == 0 || i + length > value.size()) {
      return Status::InvalidArgument(field + " must be UTF-8 text");
    }
    uint32_t code = length == 1 ? lead : lead & (0x7F >> length);
    for (size_t k = 1; k < length; ++k) {
      const unsigned char c = static_cast<unsigned char>(value[i + k]);
      if ((c & 0xC0) != 0x80) return Status::InvalidArgument(field + " must be UTF-8 text");
      code = (code << 6) | (c & 0x3F);
    }
    static const uint32_t kSmallest[] = {0, 0, 0x80, 0x800, 0x10000};
    if (code < kSmallest[length] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) {
      return Status::InvalidArgument(field + " must be UTF-8 text");
    }
    i += length;
    if (code < 0x20 || (code >= 0x7F && code <= 0x9F)) {
      return Status::InvalidArgument(field + " must not contain control characters");
    }
    if (IsInvisibleOrBidi(code)) {
      return Status::InvalidArgument(field +
                                     " must not contain invisible or text-direction characters");
    }
  }
  return Status::Ok();
}

bool IsInvisibleOrBidi(uint32_t code) {
  return code == 0x00AD ||                      // soft hyphen
         code == 0x034F ||                      // combining grapheme joiner
         code == 0x061C ||                      // Arabic letter mark
         code == 0x115F || code == 0x1160 ||    // Hangul fillers
         code == 0x180E ||                      // Mongolian vowel separator
         (code >= 0x200B && code <= 0x200F) ||  // zero-width space/joiners, LRM, RLM
         (code >= 0x202A && code <= 0x202E) ||  // bidi embeddings and overrides
         (code >= 0x2060 && code <= 0x206F) ||  // word joiner, invisible operators, bidi isolates
         code == 0x3164 || code == 0xFEFF ||    // Hangul filler, byte-order mark
         code == 0xFFA0 || (code >= 0xFFF0 && code <= 0xFFFB) ||  // specials, annotation marks
         (code >= 0xE0000 && code <= 0xE007F);                    // tag characters
}

Status CheckSensorId(const std::string& value) {
  if (value.size() > 64) {
    return Status::InvalidArgument("sensor.sensorId must have at most 64 characters");
  }
  for (char c : value) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == ':' ||
          c == '-' || c == '/' || c == ' ')) {
      return Status::InvalidArgument(
          "sensor.sensorId may only contain A-Z a-z 0-9 . _ : - / and spaces");
    }
  }
  if (!value.empty() && (value.front() == ' ' || value.front() == '-')) {
    return Status::InvalidArgument("sensor.sensorId must start with a letter or digit");
  }
  return Status::Ok();
}

Status CheckId(const std::string& value, const std::string& field, size_t max) {
  if (value.empty() || value.size() > max) {
    return Status::InvalidArgument(field + " must have 1 to " + std::to_string(max) +
                                   " characters");
  }
  for (char c : value) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == ':' ||
          c == '-')) {
      return Status::InvalidArgument(field + " may only contain A-Z a-z 0-9 . _ : -");
    }
  }
  return Status::Ok();
}

Status CheckFix(const ::bionic::api::v1::Fix& fix) {
  if (!std::isfinite(fix.lat_deg()) || fix.lat_deg() < -90.0 || fix.lat_deg() > 90.0) {
    return Status::InvalidArgument("fix.latDeg must be a latitude between -90 and 90");
  }
  if (!std::isfinite(fix.lon_deg()) || fix.lon_deg() < -180.0 || fix.lon_deg() > 180.0) {
    return Status::InvalidArgument("fix.lonDeg must be a longitude between -180 and 180");
  }
  if (fix.lat_deg() == 0.0 && fix.lon_deg() == 0.0) {
    return Status::InvalidArgument("fix is missing (latitude and longitude are both 0)");
  }
  if (!std::isfinite(fix.accuracy_m()) || fix.accuracy_m() < 0.0 || fix.accuracy_m() > 1000.0) {
    return Status::InvalidArgument("fix.accuracyM must be between 0 and 1000 metres");
  }
  if (fix.has_heading_deg() &&
      (!std::isfinite(fix.heading_deg()) || fix.heading_deg() < 0.0 || fix.heading_deg() > 360.0)) {
    return Status::InvalidArgument("fix.headingDeg must be between 0 and 360 degrees");
  }
  return Status::Ok();
}

Status CheckSensor(const ::bionic::api::v1::Sensor& s) {
  BIONIC_RETURN_IF_ERROR(
      CheckChannel(s.has_vwc_m3m3(), s.vwc_m3m3(), 0.0, 0.70, "sensor.vwcM3m3", "m³/m³"));
  BIONIC_RETURN_IF_ERROR(CheckChannel(s.has_temperature_c(), s.temperature_c(), -40.0, 60.0,
                                      "sensor.temperatureC", "°C"));
  BIONIC_RETURN_IF_ERROR(
      CheckChannel(s.has_ec_us_cm(), s.ec_us_cm(), 0.0, 20000.0, "sensor.ecUsCm", "µS/cm"));
  return CheckSensorId(s.sensor_id());
}

Status CheckTimestamp(int64_t unix_ms, int64_t now_ms, int64_t max_age_ms, int64_t max_ahead_ms,
                      const std::string& field) {
  if (unix_ms <= 0) return Status::InvalidArgument(field + " is required (Unix milliseconds)");
  if (unix_ms < now_ms - max_age_ms) {
    return Status::OutOfRange(field + " is more than " + std::to_string(max_age_ms / 86400000) +
                              " days old");
  }
  if (unix_ms > now_ms + max_ahead_ms) {
    return Status::OutOfRange(field + " is ahead of the laptop's clock by more than " +
                              std::to_string(max_ahead_ms / 60000) +
                              " minutes; check the phone's time");
  }
  return Status::Ok();
}

}  // namespace bionic::gateway
