#include "sensor_core/sensor_profile.h"

#include <cmath>
#include <cstring>
#include <string>

#include "sensor_core/printable.h"

namespace bionic::firmware {
namespace {

constexpr size_t kMaxChannelNameChars = 32;
constexpr size_t kMaxUnitChars = 16;

bool IsChannelName(const char* name) {
  const size_t length = std::strlen(name);
  if (length == 0 || length > kMaxChannelNameChars) return false;
  if (!(name[0] >= 'a' && name[0] <= 'z')) return false;
  for (size_t i = 1; i < length; ++i) {
    const char c = name[i];
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

bool IsUnit(const char* unit) {
  const size_t length = std::strlen(unit);
  if (length == 0 || length > kMaxUnitChars) return false;
  for (size_t i = 0; i < length; ++i) {
    if (!IsPrintableAscii(unit[i]) || unit[i] == '"' || unit[i] == '\\') return false;
  }
  return true;
}

Status ProfileError(const char* profile, const std::string& problem) {
  return Status::Error(ErrorCode::kInvalidOptions,
                       std::string("sensor profile ") + profile + ": " + problem);
}

}  // namespace

void SensorProfile::WriteFieldsBeforeChannels(JsonWriter&, const ProfileReading&) const {}
void SensorProfile::WriteFieldsAfterRaw(JsonWriter&, const ProfileReading&) const {}

Status SensorProfile::Validate() const {
  if (value_count() == 0 || value_count() > kMaxSdi12Values) {
    return ProfileError(name(), "an SDI-12 measurement delivers 1 to 9 values");
  }
  if (channel_count() == 0 || channel_count() > kMaxChannels) {
    return ProfileError(name(),
                        "a profile reports 1 to " + std::to_string(kMaxChannels) + " channels");
  }
  for (size_t i = 0; i < channel_count(); ++i) {
    const ChannelSpec& spec = channel(i);
    if (!IsChannelName(spec.name)) {
      return ProfileError(
          name(), std::string("channel name '") + spec.name + "' is not [a-z][a-z0-9_]{0,31}");
    }
    for (size_t j = 0; j < i; ++j) {
      if (std::strcmp(channel(j).name, spec.name) == 0) {
        return ProfileError(name(), std::string("channel '") + spec.name + "' appears twice");
      }
    }
    if (!IsUnit(spec.unit)) {
      return ProfileError(name(), std::string("the unit of '") + spec.name +
                                      "' must be 1 to 16 printable characters");
    }
    if (!(spec.min < spec.max)) {
      return ProfileError(name(), std::string("the range of '") + spec.name +
                                      "' must have its minimum below its maximum");
    }
    if (spec.decimals < 0 || spec.decimals > 6) {
      return ProfileError(name(), std::string("'") + spec.name + "' has 0 to 6 decimals");
    }
  }
  return Status::Ok();
}

bool IsNoMeasurementValue(double value) { return std::fabs(value + 9999.0) < 1e-6; }

}  // namespace bionic::firmware
