#include "sensor_core/json_writer.h"

#include <cassert>
#include <cinttypes>
#include <cmath>
#include <cstdio>

namespace bionic::firmware {

void JsonWriter::BeforeValue() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (depth_ > 0 && is_array_[depth_ - 1]) {
    if (has_member_[depth_ - 1]) out_ += ',';
    has_member_[depth_ - 1] = true;
    return;
  }
  // A value directly inside an object must follow a key; only the top level takes bare values.
  assert(depth_ == 0);
}

JsonWriter& JsonWriter::BeginObject() {
  BeforeValue();
  assert(depth_ < kMaxDepth);
  out_ += '{';
  is_array_[depth_] = false;
  has_member_[depth_++] = false;
  return *this;
}

JsonWriter& JsonWriter::EndObject() {
  assert(depth_ > 0 && !after_key_ && !is_array_[depth_ - 1]);
  --depth_;
  out_ += '}';
  return *this;
}

JsonWriter& JsonWriter::BeginArray() {
  BeforeValue();
  assert(depth_ < kMaxDepth);
  out_ += '[';
  is_array_[depth_] = true;
  has_member_[depth_++] = false;
  return *this;
}

JsonWriter& JsonWriter::EndArray() {
  assert(depth_ > 0 && is_array_[depth_ - 1]);
  --depth_;
  out_ += ']';
  return *this;
}

JsonWriter& JsonWriter::Key(std::string_view key) {
  assert(depth_ > 0 && !after_key_ && !is_array_[depth_ - 1]);
  if (has_member_[depth_ - 1]) out_ += ',';
  has_member_[depth_ - 1] = true;
  AppendQuoted(key);
  out_ += ':';
  after_key_ = true;
  return *this;
}

JsonWriter& JsonWriter::String(std::string_view value) {
  BeforeValue();
  AppendQuoted(value);
  return *this;
}

void JsonWriter::AppendQuoted(std::string_view value) {
  out_ += '"';
  for (char c : value) {
    const auto byte = static_cast<unsigned char>(c);
    switch (c) {
      case '"':
        out_ += "\\\"";
        break;
      case '\\':
        out_ += "\\\\";
        break;
      case '\n':
        out_ += "\\n";
        break;
      case '\r':
        out_ += "\\r";
        break;
      case '\t':
        out_ += "\\t";
        break;
      default:
        if (byte < 0x20 || byte > 0x7E) {
          char escaped[7];
          std::snprintf(escaped, sizeof(escaped), "\\u%04X", byte);
          out_ += escaped;
        } else {
          out_ += c;
        }
    }
  }
  out_ += '"';
}

JsonWriter& JsonWriter::Int(int64_t value) {
  BeforeValue();
  char text[24];
  std::snprintf(text, sizeof(text), "%" PRId64, value);
  out_ += text;
  return *this;
}

JsonWriter& JsonWriter::Fixed(double value, int decimals) {
  // Beyond 1e15 a double has no fractional digits left to show; no protocol value comes near.
  if (!std::isfinite(value) || std::fabs(value) >= 1e15) return Null();
  assert(decimals >= 0 && decimals <= 9);
  BeforeValue();
  char text[32];  // sign, 15 digits, point, 9 decimals, NUL
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  // "-0.000" is valid JSON but reads as a sign error; a value that rounds to zero is zero.
  bool all_zero = true;
  for (const char* p = text; *p != '\0'; ++p) {
    if (*p >= '1' && *p <= '9') all_zero = false;
  }
  out_ += (all_zero && text[0] == '-') ? text + 1 : text;
  return *this;
}

JsonWriter& JsonWriter::Bool(bool value) {
  BeforeValue();
  out_ += value ? "true" : "false";
  return *this;
}

JsonWriter& JsonWriter::Null() {
  BeforeValue();
  out_ += "null";
  return *this;
}

}  // namespace bionic::firmware
