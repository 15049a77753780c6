#pragma once

#include <cstdint>

namespace bionic::firmware {

// Milliseconds since an arbitrary origin. On the board this is Arduino's millis(), which wraps
// after 49.7 days; the core only ever compares differences (`now - start >= timeout`), which
// stay correct across the wrap.
class Clock {
 public:
  virtual ~Clock() = default;
  virtual uint32_t NowMs() = 0;
};

}  // namespace bionic::firmware
