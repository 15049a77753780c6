#include "sensor_core/sdi12_crc.h"

namespace bionic::firmware {

uint16_t Sdi12Crc16(std::string_view bytes) {
  uint16_t crc = 0;
  for (char c : bytes) {
    crc ^= static_cast<uint8_t>(c);
    for (int bit = 0; bit < 8; ++bit) {
      crc =
          (crc & 1) ? static_cast<uint16_t>((crc >> 1) ^ 0xA001) : static_cast<uint16_t>(crc >> 1);
    }
  }
  return crc;
}

std::array<char, 3> EncodeSdi12Crc(uint16_t crc) {
  return {static_cast<char>(0x40 | (crc >> 12)), static_cast<char>(0x40 | ((crc >> 6) & 0x3F)),
          static_cast<char>(0x40 | (crc & 0x3F))};
}

bool DecodeSdi12Crc(std::string_view encoded, uint16_t* crc) {
  if (encoded.size() != 3) return false;
  const auto c0 = static_cast<uint8_t>(encoded[0]);
  const auto c1 = static_cast<uint8_t>(encoded[1]);
  const auto c2 = static_cast<uint8_t>(encoded[2]);
  // The first character carries only four bits, so it is 0x40..0x4F; the others 0x40..0x7F.
  if ((c0 & 0xF0) != 0x40 || (c1 & 0xC0) != 0x40 || (c2 & 0xC0) != 0x40) return false;
  *crc = static_cast<uint16_t>(((c0 & 0x0F) << 12) | ((c1 & 0x3F) << 6) | (c2 & 0x3F));
  return true;
}

}  // namespace bionic::firmware
