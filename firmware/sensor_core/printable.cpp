#include "sensor_core/printable.h"

#include <cstdio>

namespace bionic::firmware {

std::string PrintableExcerpt(std::string_view bytes, size_t max_chars) {
  std::string text;
  for (char c : bytes) {
    if (text.size() >= max_chars) {
      text += "...";
      break;
    }
    if (IsPrintableAscii(c)) {
      text += c;
    } else {
      char escaped[5];
      std::snprintf(escaped, sizeof(escaped), "\\x%02X", static_cast<unsigned char>(c));
      text += escaped;
    }
  }
  return text;
}

}  // namespace bionic::firmware
