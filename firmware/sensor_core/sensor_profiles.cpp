#include "sensor_core/sensor_profiles.h"

namespace bionic::firmware {

std::unique_ptr<SensorProfile> MakeSensorProfile(const SensorProfileOptions& options) {
  if (options.name == Teros12Profile::kName) {
    return std::make_unique<Teros12Profile>(options.teros12);
  }
  if (options.name == SoilPhProfile::kName) {
    return std::make_unique<SoilPhProfile>(options.soil_ph);
  }
  return nullptr;
}

Status SensorProfileOptions::Validate() const {
  const std::unique_ptr<SensorProfile> profile = MakeSensorProfile(*this);
  if (profile == nullptr) {
    std::string names;
    for (const char* known : kSensorProfileNames)
      names += std::string(names.empty() ? "" : ", ") + known;
    return Status::Error(ErrorCode::kInvalidOptions,
                         "unknown sensor profile '" + name + "'; the profiles are " + names);
  }
  if (name == Teros12Profile::kName) {
    if (Status status = teros12.Validate(); !status.ok()) return status;
  }
  return profile->Validate();
}

}  // namespace bionic::firmware
