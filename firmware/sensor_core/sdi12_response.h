#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "sensor_core/result.h"

namespace bionic::firmware {

// Parsers for the SDI-12 replies the firmware asks for. Each takes the reply without its
// terminating CR LF and the address it was sent to. Anything that does not follow SDI-12 v1.3
// is kSensorGarbled; a CRC that does not match is kSensorCrc.

// `n` in "atttn" is one digit, so a measurement yields at most nine values.
constexpr size_t kMaxSdi12Values = 9;

// Reply to aM! / aMC!: "atttn" — data ready in ttt seconds, n values.
struct MeasureAck {
  uint16_t ready_in_s = 0;
  uint8_t value_count = 0;
};
Result<MeasureAck> ParseMeasureAck(std::string_view reply, char address);

// One value as sent: the number and how many digits followed its decimal point, so it can be
// echoed with the precision the sensor used ("+2650.00" stays 2650.00).
struct Sdi12Value {
  double value = 0.0;
  uint8_t decimals = 0;
};

// Reply to aDn!: "a" then values, each a sign followed by 1–7 digits with at most one decimal
// point ("+2650.00-3.2+120"); with `with_crc`, three CRC characters follow the values (they
// span 0x40..0x7F, so the last can be DEL; every other character must be printable). A reply
// with no values is valid ("the sensor has no (more) data").
struct DataBlock {
  std::array<Sdi12Value, kMaxSdi12Values> values{};
  size_t count = 0;
};
Result<DataBlock> ParseDataBlock(std::string_view reply, char address, bool with_crc);

// Reply to aI!: "a" + SDI-12 version (2 digits) + vendor (8) + model (6) + model version (3)
// + optional serial or other information (up to 13), e.g. "013METER   TER12 201T12-00082937".
// Fields are returned with their trailing padding spaces removed.
struct Identification {
  std::string sdi12_version;  // "1.3"
  std::string vendor;         // "METER"
  std::string model;          // "TER12"
  std::string model_version;  // "201"
  std::string serial;         // "T12-00082937", may be empty
};
Result<Identification> ParseIdentification(std::string_view reply, char address);

// The service request a sensor sends when a measurement finishes early: just "a".
bool IsServiceRequest(std::string_view reply, char address);

}  // namespace bionic::firmware
