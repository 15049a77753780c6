#pragma once

#include <memory>
#include <string>

#include "sensor_core/result.h"
#include "sensor_core/sensor_profile.h"
#include "sensor_core/soil_ph.h"
#include "sensor_core/teros12.h"

namespace bionic::firmware {

// Which probe the board is wired to, and each profile's options.
struct SensorProfileOptions {
  // A name of kSensorProfileNames.
  std::string name = Teros12Profile::kName;
  Teros12Options teros12;
  SoilPhOptions soil_ph;

  // kInvalidOptions for an unknown name or a profile whose channels are invalid.
  Status Validate() const;
};

// The profiles this firmware knows, in the order `bionic-sensor-sim --help` lists them.
inline constexpr const char* kSensorProfileNames[] = {Teros12Profile::kName, SoilPhProfile::kName};

// The profile `options.name` names, or nullptr for an unknown name.
std::unique_ptr<SensorProfile> MakeSensorProfile(const SensorProfileOptions& options);

}  // namespace bionic::firmware
