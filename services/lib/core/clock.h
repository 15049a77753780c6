// Wall-clock time as the messages carry it. Every *_unix_ms field of the IDL types (a reading's
// taken_unix_ms, a map's computed_unix_ms, a heartbeat's stamp_unix_ms) is milliseconds since
// the Unix epoch, UTC, and NowUnixMs is where a process reads it.
//
// A process reads it at its edges (a service's node, the gateway's routes, the tools); the logic
// classes take the time as an argument, so that a test drives them with any time it likes:
//
//   kriging.OnMeasurement(sample.data, NowUnixMs());   // in the node
//   kriging.OnMeasurement(reading, 1000);               // in a test
//
// Wall time can jump (NTP, a phone's clock being set), so an interval that must not go
// backwards (a period, a timeout) is measured with std::chrono::steady_clock instead.
#pragma once

#include <chrono>
#include <cstdint>

namespace bionic {

// Milliseconds since the Unix epoch, UTC, from the system clock. Thread-safe.
inline int64_t NowUnixMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace bionic
