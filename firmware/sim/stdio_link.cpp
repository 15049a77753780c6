#include "sim/stdio_link.h"

#include <algorithm>
#include <cstring>

#include "sensor_core/json_writer.h"

namespace bionic::firmware {

StdioLink::StdioLink(const StdioLinkOptions& options, std::FILE* out)
    : options_(options), out_(out) {}

size_t StdioLink::Receive(char* buffer, size_t capacity) {
  const size_t count = std::min(capacity, inbox_.size());
  std::memcpy(buffer, inbox_.data(), count);
  inbox_.erase(0, count);
  return count;
}

bool StdioLink::Notify(const char* data, size_t size) {
  const std::string_view payload(data, size);
  if (options_.one_notification_per_line) {
    JsonWriter json;
    json.String(payload);
    std::fputs(json.str().c_str(), out_);
    std::fputc('\n', out_);
    std::fflush(out_);
  } else {
    std::fwrite(data, 1, size, out_);
    if (!payload.empty() && payload.back() == '\n') std::fflush(out_);
  }
  return true;
}

}  // namespace bionic::firmware
