#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace bionic::firmware {

// True for the characters SDI-12 replies and protocol lines may carry: ASCII 0x20..0x7E.
inline bool IsPrintableAscii(char c) { return c >= 0x20 && c <= 0x7E; }

// `bytes` for an error message: printable ASCII kept, anything else written as \xNN, cut to
// about `max_chars` with "..." so a message never outgrows the response line it goes into.
std::string PrintableExcerpt(std::string_view bytes, size_t max_chars);

}  // namespace bionic::firmware
