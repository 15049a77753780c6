#include "sensor_core/line_assembler.h"

namespace bionic::firmware {

LineAssembler::LineAssembler(size_t max_line_bytes) : max_line_bytes_(max_line_bytes) {
  buffer_.reserve(max_line_bytes);
}

LineAssembler::Event LineAssembler::Push(char c) {
  if (line_complete_) {
    buffer_.clear();
    line_complete_ = false;
  }
  if (c == '\n') {
    if (overflowed_) {
      overflowed_ = false;
      buffer_.clear();
      return Event::kTooLong;
    }
    line_complete_ = true;
    return Event::kLine;
  }
  if (overflowed_) return Event::kNone;
  if (buffer_.size() == max_line_bytes_) {
    overflowed_ = true;
    buffer_.clear();
    return Event::kNone;
  }
  buffer_ += c;
  return Event::kNone;
}

void LineAssembler::Clear() {
  buffer_.clear();
  line_complete_ = false;
  overflowed_ = false;
}

}  // namespace bionic::firmware
