#pragma once

namespace bionic::firmware {

// Reported by PING. The board build does not go through CMake, so the version lives here
// rather than in the project's generated build_info.h.
constexpr const char* kFirmwareVersion = "0.1.0";

// The version of docs/sensor-protocol.md this firmware speaks; bumped on any change a web app
// would have to handle.
constexpr int kProtocolVersion = 1;

}  // namespace bionic::firmware
