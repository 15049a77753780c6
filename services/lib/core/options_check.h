// The rules an options struct's IsValid checks, one field at a time, with the message every
// IsValid in the project gives: "<Struct>.<field> <rule> (got <value>)". An options struct
// documents its defaults and checks them where it is used:
//
//   bool RateOptions::IsValid(std::string* error) const {
//     return OptionsCheck("RateOptions", error)
//         .Positive("rate_per_s", rate_per_s)
//         .AtLeast("burst", burst, 1.0)
//         .ok();
//   }
//
//   if (std::string error; !options.IsValid(&error)) return Status::InvalidArgument(error);
//
// The first rule that fails sets the message; the later ones are not looked at. NaN fails every
// numeric rule.
#pragma once

#include <cstdint>
#include <string>

namespace bionic {

class OptionsCheck {
 public:
  // `error` receives the first failure's message; it may be null.
  OptionsCheck(const char* struct_name, std::string* error)
      : struct_name_(struct_name), error_(error) {}

  // Whether every rule so far held.
  bool ok() const { return ok_; }

  // lo ≤ value ≤ hi.
  OptionsCheck& Range(const char* field, double value, double lo, double hi);
  // value > 0.
  OptionsCheck& Positive(const char* field, double value);
  // value ≥ lo.
  OptionsCheck& AtLeast(const char* field, double value, double lo);
  // A string that is not empty.
  OptionsCheck& NonEmpty(const char* field, const std::string& value);
  // Any other rule: `holds`, else "<Struct>.<field> <rule>".
  OptionsCheck& That(bool holds, const char* field, const std::string& rule);

 private:
  OptionsCheck& Fail(const char* field, const std::string& rule, double got);

  const char* struct_name_;
  std::string* error_;
  bool ok_ = true;
};

}  // namespace bionic
