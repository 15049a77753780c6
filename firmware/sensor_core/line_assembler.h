#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace bionic::firmware {

// Collects characters into LF-terminated lines. Bounded, so a sender that never sends LF cannot
// exhaust the ESP32's heap: a line that grows past `max_line_bytes` is dropped whole and
// reported once, when its LF finally arrives.
class LineAssembler {
 public:
  enum class Event { kNone, kLine, kTooLong };

  // `max_line_bytes` counts everything before the LF (a CR included).
  explicit LineAssembler(size_t max_line_bytes);

  // kLine when `c` completed a line (see line()), kTooLong when it ended an overlong one.
  Event Push(char c);
  // The completed line without its LF; valid after Push returned kLine, until the next Push.
  std::string_view line() const { return buffer_; }
  // Bytes of an unfinished line (0 right after a line completed).
  size_t pending_bytes() const { return line_complete_ ? 0 : buffer_.size(); }
  void Clear();

 private:
  size_t max_line_bytes_;
  std::string buffer_;
  bool line_complete_ = false;
  bool overflowed_ = false;
};

}  // namespace bionic::firmware
