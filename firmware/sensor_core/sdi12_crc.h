#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace bionic::firmware {

// CRC-16 of SDI-12 v1.3 §4.4.12: polynomial 0xA001 (0x8005 reflected), initial value 0, no
// final XOR — the same as CRC-16/ARC. It covers a reply from its address up to the last value
// character.
uint16_t Sdi12Crc16(std::string_view bytes);

// The CRC as the three printable characters the sensor appends: 0x40 | bits 15..12,
// 0x40 | bits 11..6, 0x40 | bits 5..0.
std::array<char, 3> EncodeSdi12Crc(uint16_t crc);

// Inverse of EncodeSdi12Crc. False when `encoded` is not three characters of that form.
bool DecodeSdi12Crc(std::string_view encoded, uint16_t* crc);

}  // namespace bionic::firmware
