#include "sensor_core/notification_framer.h"

#include <algorithm>
#include <cassert>

namespace bionic::firmware {

size_t NotificationPayloadBytes(uint16_t att_mtu) {
  const uint16_t mtu = std::clamp(att_mtu, kMinAttMtu, kMaxAttMtu);
  return static_cast<size_t>(mtu) - 3;
}

NotificationFramer::NotificationFramer(size_t max_queued_lines)
    : max_queued_lines_(max_queued_lines) {}

bool NotificationFramer::Enqueue(std::string line) {
  assert(!line.empty() && line.back() == '\n');
  if (lines_.size() >= max_queued_lines_) return false;
  lines_.push_back(std::move(line));
  return true;
}

void NotificationFramer::Pump(PhoneLink& link) {
  while (!lines_.empty()) {
    const std::string& line = lines_.front();
    const size_t chunk =
        std::min(NotificationPayloadBytes(link.AttMtu()), line.size() - sent_of_front_);
    if (!link.Notify(line.data() + sent_of_front_, chunk)) return;
    sent_of_front_ += chunk;
    if (sent_of_front_ == line.size()) {
      lines_.pop_front();
      sent_of_front_ = 0;
    }
  }
}

void NotificationFramer::Clear() {
  lines_.clear();
  sent_of_front_ = 0;
}

}  // namespace bionic::firmware
