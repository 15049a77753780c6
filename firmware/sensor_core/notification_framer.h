#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>

#include "sensor_core/phone_link.h"

namespace bionic::firmware {

// Bluetooth Core spec limits of the ATT MTU: every link starts at 23; 517 is the largest a
// notification can use.
constexpr uint16_t kMinAttMtu = 23;
constexpr uint16_t kMaxAttMtu = 517;

// Bytes one notification carries at `att_mtu` (clamped to kMinAttMtu..kMaxAttMtu): MTU − 3,
// the ATT opcode and handle taking the rest.
size_t NotificationPayloadBytes(uint16_t att_mtu);

// Cuts response lines into notifications. Each notification holds bytes of one line only, so
// the last notification of a line ends with its LF; the chunk size follows the MTU at the
// moment each chunk is sent.
class NotificationFramer {
 public:
  explicit NotificationFramer(size_t max_queued_lines);

  // Queues `line` (which ends with LF). False, and the line dropped, when the queue is full.
  bool Enqueue(std::string line);
  // Sends chunks until everything is sent or the link refuses one (it is retried next time).
  void Pump(PhoneLink& link);
  void Clear();
  bool empty() const { return lines_.empty(); }
  size_t queued_lines() const { return lines_.size(); }

 private:
  size_t max_queued_lines_;
  std::deque<std::string> lines_;
  size_t sent_of_front_ = 0;  // bytes of lines_.front() already notified
};

}  // namespace bionic::firmware
