#pragma once

#include <cstdint>

namespace bionic::firmware::board {

// The probe on the SDI-12 bus: a name of kSensorProfileNames (sensor_core/sensor_profiles.h).
constexpr const char* kSensorProfile = "teros12";

// GPIO wired to the TEROS-12's orange data wire (docs/firmware.md). GPIO 4 of the
// ESP32-S3-DevKitC-1 is not a strapping pin (0, 3, 45, 46), not USB (19, 20) and not used by
// flash or PSRAM (26–37).
constexpr int8_t kSdi12DataPin = 4;

// Shown in the phone's device chooser; the web app filters on the service UUID, not the name.
constexpr const char* kDeviceName = "Bionic TEROS-12";

// ATT MTU the board offers. 247 makes a 244-byte notification fill one LE Data Length
// Extension packet (251 bytes); a phone that offers less gets less.
constexpr uint16_t kPreferredAttMtu = 247;

// USB serial log.
constexpr uint32_t kSerialBaud = 115200;

}  // namespace bionic::firmware::board
