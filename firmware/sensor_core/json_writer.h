#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace bionic::firmware {

// Writes one compact JSON value (no spaces) into a string. Every byte it produces is printable
// ASCII: strings are escaped, and anything outside 0x20..0x7E becomes \u00XX. That keeps
// protocol lines free of multi-byte characters, so chunking a line at any byte boundary never
// splits a character.
class JsonWriter {
 public:
  JsonWriter& BeginObject();
  JsonWriter& EndObject();
  JsonWriter& BeginArray();
  JsonWriter& EndArray();
  JsonWriter& Key(std::string_view key);
  JsonWriter& String(std::string_view value);
  JsonWriter& Int(int64_t value);
  // `value` with exactly `decimals` (0..9) digits after the point, 0 giving an integer; −0 is
  // written as 0, and NaN, infinity or a magnitude of 1e15 or more as null.
  JsonWriter& Fixed(double value, int decimals);
  JsonWriter& Bool(bool value);
  JsonWriter& Null();

  const std::string& str() const { return out_; }

 private:
  // Nesting deeper than this is a bug in a formatter (responses nest three levels).
  static constexpr size_t kMaxDepth = 8;

  void BeforeValue();
  void AppendQuoted(std::string_view value);

  std::string out_;
  size_t depth_ = 0;
  bool has_member_[kMaxDepth] = {};
  bool is_array_[kMaxDepth] = {};
  bool after_key_ = false;
};

}  // namespace bionic::firmware
