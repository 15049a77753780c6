#pragma once

#include <chrono>
#include <cstdint>

namespace bionic {

// Wall-clock time as carried in messages: milliseconds since the Unix epoch, UTC.
inline int64_t NowUnixMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace bionic
