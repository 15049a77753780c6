#include "gateway/json_check.h"

#include <cctype>

namespace bionic::gateway {
namespace {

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
  // A string's raw text between the quotes (escapes kept: keys are compared as written, and
  // "a" and "\u0061" count as different, which can only refuse more).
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
      std::string key;
      BIONIC_RETURN_IF_ERROR(String(&key));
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
