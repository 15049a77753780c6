#include "sensor_core/sdi12_crc.h"

#include <gtest/gtest.h>

#include <string>

namespace bionic::firmware {
namespace {

std::string Encoded(uint16_t crc) {
  const auto chars = EncodeSdi12Crc(crc);
  return std::string(chars.data(), chars.size());
}

TEST(Sdi12Crc, MatchesTheCrc16ArcCheckValue) {
  // The catalogue check value of CRC-16/ARC (poly 0x8005 reflected, init 0, no xorout).
  EXPECT_EQ(Sdi12Crc16("123456789"), 0xBB3D);
  EXPECT_EQ(Sdi12Crc16(""), 0x0000);
}

TEST(Sdi12Crc, ReproducesTheSdi12SpecificationExample) {
  // SDI-12 v1.3 §4.4.12.3: "0+3.14" is sent as "0+3.14OqZ".
  EXPECT_EQ(Encoded(Sdi12Crc16("0+3.14")), "OqZ");
}

TEST(Sdi12Crc, EncodesSixBitsPerCharacter) {
  EXPECT_EQ(Encoded(0x0000), "@@@");
  EXPECT_EQ(Encoded(0xFFFF), "O\x7F\x7F");
  EXPECT_EQ(Encoded(0x1041), "AAA");
}

TEST(Sdi12Crc, DecodeInvertsEncode) {
  for (uint32_t crc = 0; crc <= 0xFFFF; crc += 257) {
    uint16_t decoded = 0;
    ASSERT_TRUE(DecodeSdi12Crc(Encoded(static_cast<uint16_t>(crc)), &decoded));
    EXPECT_EQ(decoded, crc);
  }
}

TEST(Sdi12Crc, DecodeRejectsCharactersOutsideTheEncoding) {
  uint16_t crc = 0;
  EXPECT_FALSE(DecodeSdi12Crc("OqZ1", &crc));  // four characters
  EXPECT_FALSE(DecodeSdi12Crc("Oq", &crc));
  EXPECT_FALSE(DecodeSdi12Crc("PqZ", &crc));  // 'P' = 0x50: more than four bits
  EXPECT_FALSE(DecodeSdi12Crc("O1Z", &crc));  // '1' = 0x31: no 0x40 bit
  EXPECT_FALSE(DecodeSdi12Crc("120", &crc));  // digits of a reply without CRC
}

}  // namespace
}  // namespace bionic::firmware
