#pragma once

#include <cstddef>
#include <cstdint>

namespace bionic::firmware {

// The phone's end of the Nordic UART Service as the core sees it. The board binds it to
// NimBLE, the simulator to stdin/stdout, the tests to a fake.
class PhoneLink {
 public:
  virtual ~PhoneLink() = default;
  // 0 while no phone is connected, otherwise an id that changes with every new connection, so
  // the node drops what belonged to an earlier phone even when a reconnect happens between two
  // ticks.
  virtual uint32_t ConnectionId() = 0;
  // The negotiated ATT MTU (23 until the phone negotiates more); a notification carries
  // MTU − 3 bytes.
  virtual uint16_t AttMtu() = 0;
  // Copies up to `capacity` bytes the phone wrote to the RX characteristic, in order, writes
  // concatenated; returns how many. Never blocks.
  virtual size_t Receive(char* buffer, size_t capacity) = 0;
  // Sends `size` bytes as one notification on the TX characteristic. False when the stack
  // cannot take it now; the caller retries the same bytes later.
  virtual bool Notify(const char* data, size_t size) = 0;
};

}  // namespace bionic::firmware
