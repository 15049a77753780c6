#include "core/env.h"

#include <cerrno>
#include <cstdlib>

namespace bionic {

std::string GetEnvString(const char* name, const std::string& fallback) {
  const char* value = std::getenv(name);
  if (value == nullptr || *value == '\0') return fallback;
  return value;
}

StatusOr<int> GetEnvInt(const char* name, int fallback, int min_value, int max_value) {
  const char* value = std::getenv(name);
  if (value == nullptr || *value == '\0') return fallback;
  char* end = nullptr;
  errno = 0;
  const long parsed = std::strtol(value, &end, 10);
  if (errno != 0 || end == value || *end != '\0' || parsed < min_value || parsed > max_value) {
    return Status::InvalidArgument(std::string(name) + "=" + value + " is not an integer in [" +
                                   std::to_string(min_value) + ", " + std::to_string(max_value) +
                                   "]");
  }
  return static_cast<int>(parsed);
}

StatusOr<bool> GetEnvBool(const char* name, bool fallback) {
  const char* value = std::getenv(name);
  if (value == nullptr || *value == '\0') return fallback;
  const std::string v(value);
  if (v == "1" || v == "true" || v == "yes" || v == "on") return true;
  if (v == "0" || v == "false" || v == "no" || v == "off") return false;
  return Status::InvalidArgument(std::string(name) + "=" + v +
                                 " is not a boolean (1/0, true/false)");
}

}  // namespace bionic
