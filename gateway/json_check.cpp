#include "gateway/json_check.h"

#include <cctype>
#include <cstdint>
#include <cstdlib>

namespace bionic::gateway {
namespace {

void AppendUtf8(uint32_t c, std::string* out) {
  if (c < 0x80) {
    out->push_back(static_cast<char>(c));
  } else if (c < 0x800) {
    out->push_back(static_cast<char>(0xC0 | (c >> 6)));
    out->push_back(static_cast<char>(0x80 | (c & 0x3F)));
  } else if (c < 0x10000) {
    out->push_back(static_cast<char>(0xE0 | (c >> 12)));
    out->push_back(static_cast<char>(0x80 | ((c >> 6) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | (c & 0x3F)));
  } else {
    out->push_back(static_cast<char>(0xF0 | (c >> 18)));
    out->push_back(static_cast<char>(0x80 | ((c >> 12) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | ((c >> 6) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | (c & 0x3F)));
  }
}

// The name protobuf's JSON parser maps a key to: its escapes decoded, and a proto field name
// ("reading_id") in its JSON form ("readingId"), since the parser takes both. Two keys that
// map to one field are the same key: the later one would win unseen.
std::string FieldKey(const std::string& raw) {
  std::string decoded;
  for (size_t i = 0; i < raw.size(); ++i) {
    if (raw[i] != '\\' || i + 1 >= raw.size()) {
      decoded.push_back(raw[i]);
      continue;
    }
    const char e = raw[++i];
    if (e == 'u' && i + 4 < raw.size()) {
      uint32_t c = std::strtoul(raw.substr(i + 1, 4).c_str(), nullptr, 16);
      i += 4;
      if (c >= 0xD800 && c < 0xDC00 && i + 6 < raw.size() && raw.compare(i + 1, 2, "\\u") == 0) {
        const uint32_t low = std::strtoul(raw.substr(i + 3, 4).c_str(), nullptr, 16);
        if (low >= 0xDC00 && low < 0xE000) {
          c = 0x10000 + ((c - 0xD800) << 10) + (low - 0xDC00);
          i += 6;
        }
      }
      AppendUtf8(c, &decoded);
      continue;
    }
    const std::string from = "bfnrt", to = "\b\f\n\r\t";
    const size_t k = from.find(e);
    decoded.push_back(k == std::string::npos ? e : to[k]);
  }
  std::string key;
  bool upper = false;
  for (const char c : decoded) {
    if (c == '_') {
      upper = true;
      continue;
    }
    key.push_back(upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c);
    upper = false;
  }
  return key;
}

class Scanner {
 public:
  Scanner(const std::string& text, int max_depth, JsonShape* shape)
      : s_(text), max_depth_(max_depth), shape_(shape) {}

  Status Document() {
    bool is_null = false;
    BIONIC_RETURN_IF_ERROR(Value("", 0, &is_null));
    SkipSpace();
    if (i_ != s_.size()) return Error("text after the JSON value");
    return Status::Ok();
  }

 private:
  Status Error(const std::string& what) const {
    return Status::InvalidArgument("the body is not valid JSON: " + what + " at byte " +
                                   std::to_string(i_));
  }
  void SkipSpace() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r'))
      ++i_;
  }
  bool Literal(const char* word) {
    const std::string w = word;
    if (s_.compare(i_, w.size(), w) != 0) return false;
    i_ += w.size();
    return true;
  }
  // A string's raw text between the quotes (escapes kept; FieldKey decodes a key).
  Status String(std::string* out) {
    if (i_ >= s_.size() || s_[i_] != '"') return Error("expected a string");
    const size_t start = ++i_;
    while (i_ < s_.size() && s_[i_] != '"') {
      if (static_cast<unsigned char>(s_[i_]) < 0x20)
        return Error("a control character in a string");
      if (s_[i_] == '\\') ++i_;
      ++i_;
    }
    if (i_ >= s_.size()) return Error("an unterminated string");
    *out = s_.substr(start, i_ - start);
    ++i_;
    return Status::Ok();
  }
  Status Value(const std::string& path, int depth, bool* is_null) {
    SkipSpace();
    if (i_ >= s_.size()) return Error("unexpected end");
    const char c = s_[i_];
    *is_null = false;
    if (c == '{' || c == '[') {
      if (depth >= max_depth_) return Error("nesting deeper than " + std::to_string(max_depth_));
      return c == '{' ? Object(path, depth + 1) : Array(path, depth + 1);
    }
    if (c == '"') {
      std::string ignored;
      return String(&ignored);
    }
    if (Literal("null")) {
      *is_null = true;
      return Status::Ok();
    }
    if (Literal("true") || Literal("false")) return Status::Ok();
    const size_t start = i_;
    while (i_ < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[i_])) || s_[i_] == '-' ||
                              s_[i_] == '+' || s_[i_] == '.' || s_[i_] == 'e' || s_[i_] == 'E'))
      ++i_;
    if (i_ == start) return Error("unexpected character");
    return Status::Ok();
  }
  Status Object(const std::string& path, int depth) {
    ++i_;  // '{'
    std::set<std::string> keys;
    SkipSpace();
    if (i_ < s_.size() && s_[i_] == '}') {
      ++i_;
      return Status::Ok();
    }
    while (true) {
      SkipSpace();
      std::string raw;
      BIONIC_RETURN_IF_ERROR(String(&raw));
      const std::string key = FieldKey(raw);
      if (!keys.insert(key).second) {
        return Status::InvalidArgument("the body names \"" + (path.empty() ? "" : path + ".") +
                                       key + "\" twice");
      }
      SkipSpace();
      if (i_ >= s_.size() || s_[i_] != ':') return Error("expected ':'");
      ++i_;
      const std::string child = path.empty() ? key : path + "." + key;
      bool is_null = false;
      BIONIC_RETURN_IF_ERROR(Value(child, depth, &is_null));
      if (!is_null) shape_->present.insert(child);
      SkipSpace();
      if (i_ < s_.size() && s_[i_] == ',') {
        ++i_;
        continue;
      }
      if (i_ < s_.size() && s_[i_] == '}') {
        ++i_;
        return Status::Ok();
      }
      return Error("expected ',' or '}'");
    }
  }
  Status Array(const std::string& path, int depth) {
    ++i_;  // '['
    SkipSpace();
    if (i_ < s_.size() && s_[i_] == ']') {
      ++i_;
      return Status::Ok();
    }
    while (true) {
      bool is_null = false;
      // Elements share their array's path: keys inside them are checked per object only.
      BIONIC_RETURN_IF_ERROR(Value(path + "[]", depth, &is_null));
      SkipSpace();
      if (i_ < s_.size() && s_[i_] == ',') {
        ++i_;
        continue;
      }
      if (i_ < s_.size() && s_[i_] == ']') {
        ++i_;
        return Status::Ok();
      }
      return Error("expected ',' or ']'");
    }
  }

  const std::string& s_;
  size_t i_ = 0;
  int max_depth_;
  JsonShape* shape_;
};

}  // namespace

StatusOr<JsonShape> ScanJson(const std::string& body, int max_depth) {
  JsonShape shape;
  Scanner scanner(body, max_depth, &shape);
  BIONIC_RETURN_IF_ERROR(scanner.Document());
  return shape;
}

Status RequireFields(const JsonShape& shape, const std::vector<std::string>& required) {
  for (const std::string& field : required) {
    if (!shape.present.count(field)) {
      return Status::InvalidArgument(field + " is required (and may not be null)");
    }
  }
  return Status::Ok();
}

}  // namespace bionic::gateway
