#include "sensor_core/sdi12_response.h"

#include <cstdio>

#include "sensor_core/printable.h"
#include "sensor_core/sdi12_crc.h"

namespace bionic::firmware {
namespace {

// SDI-12 v1.3: a value has at most 7 digits, and the values of one aDn! reply take at most 75
// characters (35 after aM!, 75 after aC!/aR!; the parser accepts the larger bound).
constexpr int kMaxValueDigits = 7;
constexpr size_t kMaxValueCharacters = 75;
// aI!: address, version, vendor, model, model version = 20 characters, then up to 13 more.
constexpr size_t kIdentificationMinLength = 20;
constexpr size_t kIdentificationMaxLength = 33;
constexpr size_t kExcerptChars = 48;

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

Status Garbled(std::string_view reply, const char* problem) {
  std::string message = problem;
  message += " in reply '";
  message += PrintableExcerpt(reply, kExcerptChars);
  message += "'";
  return Status::Error(ErrorCode::kSensorGarbled, std::move(message));
}

// Checks what every reply shares: non-empty, printable, from the address that was asked.
Status CheckFrame(std::string_view reply, char address) {
  if (reply.empty()) return Garbled(reply, "nothing before CR LF");
  for (char c : reply) {
    if (!IsPrintableAscii(c)) return Garbled(reply, "non-printable character");
  }
  if (reply[0] != address) {
    char problem[48];
    std::snprintf(problem, sizeof(problem), "address '%c' where '%c' was asked", reply[0], address);
    return Garbled(reply, problem);
  }
  return Status::Ok();
}

std::string TrimTrailingSpaces(std::string_view text) {
  size_t end = text.size();
  while (end > 0 && text[end - 1] == ' ') --end;
  return std::string(text.substr(0, end));
}

}  // namespace

Result<MeasureAck> ParseMeasureAck(std::string_view reply, char address) {
  if (Status frame = CheckFrame(reply, address); !frame.ok()) return frame;
  if (reply.size() != 5) return Garbled(reply, "not the five characters of 'atttn'");
  for (size_t i = 1; i < 5; ++i) {
    if (!IsDigit(reply[i])) return Garbled(reply, "non-digit in 'atttn'");
  }
  MeasureAck ack;
  ack.ready_in_s =
      static_cast<uint16_t>((reply[1] - '0') * 100 + (reply[2] - '0') * 10 + (reply[3] - '0'));
  ack.value_count = static_cast<uint8_t>(reply[4] - '0');
  return ack;
}

Result<DataBlock> ParseDataBlock(std::string_view reply, char address, bool with_crc) {
  std::string_view body = reply;
  // The CRC is checked before the frame: its characters span 0x40..0x7F, and 0x7F (DEL) is not
  // printable, so the printable check applies to what precedes them.
  if (with_crc) {
    if (reply.size() < 4) {
      return Status::Error(ErrorCode::kSensorCrc,
                           "reply '" + PrintableExcerpt(reply, kExcerptChars) + "' has no CRC");
    }
    body = reply.substr(0, reply.size() - 3);
    uint16_t sent = 0;
    if (!DecodeSdi12Crc(reply.substr(reply.size() - 3), &sent)) {
      return Status::Error(
          ErrorCode::kSensorCrc,
          "reply '" + PrintableExcerpt(reply, kExcerptChars) + "' does not end in a CRC");
    }
    const uint16_t computed = Sdi12Crc16(body);
    if (sent != computed) {
      char numbers[64];
      std::snprintf(numbers, sizeof(numbers), "' carries CRC 0x%04X, its content gives 0x%04X",
                    sent, computed);
      return Status::Error(ErrorCode::kSensorCrc,
                           "reply '" + PrintableExcerpt(reply, kExcerptChars) + numbers);
    }
  }
  if (Status frame = CheckFrame(body, address); !frame.ok()) return frame;

  const std::string_view values = body.substr(1);
  if (values.size() > kMaxValueCharacters) return Garbled(reply, "more than 75 value characters");

  DataBlock block;
  size_t pos = 0;
  while (pos < values.size()) {
    const char sign = values[pos];
    if (sign != '+' && sign != '-') return Garbled(reply, "value without a leading sign");
    ++pos;
    int64_t mantissa = 0;
    int digits = 0;
    uint8_t decimals = 0;
    bool seen_point = false;
    while (pos < values.size() && values[pos] != '+' && values[pos] != '-') {
      const char c = values[pos];
      if (IsDigit(c)) {
        if (++digits > kMaxValueDigits) return Garbled(reply, "value with more than 7 digits");
        mantissa = mantissa * 10 + (c - '0');
        if (seen_point) ++decimals;
      } else if (c == '.' && !seen_point) {
        seen_point = true;
      } else {
        return Garbled(reply, "unexpected character in a value");
      }
      ++pos;
    }
    if (digits == 0) return Garbled(reply, "value without digits");
    if (seen_point && decimals == 0) return Garbled(reply, "decimal point without digits after it");
    if (block.count == kMaxSdi12Values) return Garbled(reply, "more than 9 values");

    double scale = 1.0;
    for (uint8_t i = 0; i < decimals; ++i) scale *= 10.0;
    const double magnitude = static_cast<double>(mantissa) / scale;
    block.values[block.count].value = sign == '-' ? -magnitude : magnitude;
    block.values[block.count].decimals = decimals;
    ++block.count;
  }
  return block;
}

Result<Identification> ParseIdentification(std::string_view reply, char address) {
  if (Status frame = CheckFrame(reply, address); !frame.ok()) return frame;
  if (reply.size() < kIdentificationMinLength || reply.size() > kIdentificationMaxLength) {
    return Garbled(reply, "identification not 20 to 33 characters long");
  }
  if (!IsDigit(reply[1]) || !IsDigit(reply[2])) {
    return Garbled(reply, "SDI-12 version is not two digits");
  }
  Identification id;
  id.sdi12_version = std::string{reply[1], '.', reply[2]};
  id.vendor = TrimTrailingSpaces(reply.substr(3, 8));
  id.model = TrimTrailingSpaces(reply.substr(11, 6));
  id.model_version = TrimTrailingSpaces(reply.substr(17, 3));
  id.serial = TrimTrailingSpaces(reply.substr(20));
  return id;
}

bool IsServiceRequest(std::string_view reply, char address) {
  return reply.size() == 1 && reply[0] == address;
}

}  // namespace bionic::firmware
