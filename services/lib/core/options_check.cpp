#include "core/options_check.h"

#include <sstream>

namespace bionic {
namespace {

std::string Number(double v) {
  std::ostringstream out;
  out.precision(12);
  out << v;
  return out.str();
}

}  // namespace

OptionsCheck& OptionsCheck::Fail(const char* field, const std::string& rule, double got) {
  return That(false, field, rule + " (got " + Number(got) + ")");
}

OptionsCheck& OptionsCheck::Range(const char* field, double value, double lo, double hi) {
  if (!ok_ || (value >= lo && value <= hi)) return *this;
  return Fail(field, "must be between " + Number(lo) + " and " + Number(hi), value);
}

OptionsCheck& OptionsCheck::Positive(const char* field, double value) {
  if (!ok_ || value > 0) return *this;
  return Fail(field, "must be > 0", value);
}

OptionsCheck& OptionsCheck::AtLeast(const char* field, double value, double lo) {
  if (!ok_ || value >= lo) return *this;
  return Fail(field, "must be at least " + Number(lo), value);
}

OptionsCheck& OptionsCheck::NonEmpty(const char* field, const std::string& value) {
  return That(!value.empty(), field, "must not be empty");
}

OptionsCheck& OptionsCheck::That(bool holds, const char* field, const std::string& rule) {
  if (!ok_ || holds) return *this;
  ok_ = false;
  if (error_ != nullptr) *error_ = std::string(struct_name_) + "." + field + " " + rule;
  return *this;
}

}  // namespace bionic
