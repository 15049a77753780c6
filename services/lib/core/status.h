// Status and StatusOr: the way every library in this project reports an expected failure
// (bad input, a missing file, a peer that is not there). Programming errors are asserts, and
// nothing here throws.
//
// A function that can fail returns a Status, or a StatusOr<T> when it also makes a value; the
// message is for people, written so that it says what to change ("the grid needs at least one
// row"), and the code is for programs (the gateway turns it into an HTTP status):
//
//   StatusOr<Grid> ReadGrid(const std::string& path) {
//     std::ifstream in(path);
//     if (!in) return Status::NotFound("no grid file " + path);
//     ...
//     return grid;
//   }
//
//   Status LoadField(const std::string& path) {
//     auto grid = ReadGrid(path);
//     if (!grid.ok()) return grid.status().WithContext("loading the field");
//     BIONIC_RETURN_IF_ERROR(Check(*grid));   // returns the failure as it is
//     ...
//   }
//
// Both are [[nodiscard]]: a failure cannot be dropped without a (void) that says so. A caller
// that must tell one failure from another of the same code compares a StatusTag, never the
// message text.
#pragma once

#include <cassert>
#include <optional>
#include <string>
#include <utility>

namespace bionic {

// A finer kind of failure than Status::Code, for a boundary that answers it differently (the
// gateway's 410 for a session that has ended, 413 for a body too large). A layer declares its
// tags as constants and tells them by identity, never by their text:
//
//   inline constexpr StatusTag kSessionEnded{"session ended"};
//   return Status::FailedPrecondition("this session has ended").WithTag(kSessionEnded);
//   if (status.Is(kSessionEnded)) ...
struct StatusTag {
  const char* name;  // for logs
};

class [[nodiscard]] Status {
 public:
  enum class Code {
    kOk,
    kInvalidArgument,  // the caller's input breaks a documented rule
    kNotFound,
    kAlreadyExists,
    kFailedPrecondition,  // the system is not in a state where this can be done
    kOutOfRange,          // a value past the end of what exists (an index, a time)
    kUnavailable,         // a peer or resource is not reachable; retrying may help
    kDeadlineExceeded,    // it did not finish within the time it was given
    kResourceExhausted,   // a limit was reached (rate, size, memory)
    kPermissionDenied,    // the caller is known but may not do this
    kUnauthenticated,     // the caller is not known (no token, a wrong one)
    kInternal,            // a fault of this program or a library under it, not of the input
    kDataLoss,            // something stored or sent is lost or corrupt
  };

  Status() = default;
  static Status Ok() { return Status(); }
  static Status InvalidArgument(std::string m) { return {Code::kInvalidArgument, std::move(m)}; }
  static Status NotFound(std::string m) { return {Code::kNotFound, std::move(m)}; }
  static Status AlreadyExists(std::string m) { return {Code::kAlreadyExists, std::move(m)}; }
  static Status FailedPrecondition(std::string m) {
    return {Code::kFailedPrecondition, std::move(m)};
  }
  static Status OutOfRange(std::string m) { return {Code::kOutOfRange, std::move(m)}; }
  static Status Unavailable(std::string m) { return {Code::kUnavailable, std::move(m)}; }
  static Status DeadlineExceeded(std::string m) { return {Code::kDeadlineExceeded, std::move(m)}; }
  static Status ResourceExhausted(std::string m) {
    return {Code::kResourceExhausted, std::move(m)};
  }
  static Status PermissionDenied(std::string m) { return {Code::kPermissionDenied, std::move(m)}; }
  static Status Unauthenticated(std::string m) { return {Code::kUnauthenticated, std::move(m)}; }
  static Status Internal(std::string m) { return {Code::kInternal, std::move(m)}; }
  static Status DataLoss(std::string m) { return {Code::kDataLoss, std::move(m)}; }

  bool ok() const { return code_ == Code::kOk; }
  Code code() const { return code_; }
  const std::string& message() const { return message_; }
  // "OK", or "<code name>: <message>".
  std::string ToString() const;
  // Adds context in front of the message: "reading points.csv: " + message. The tag stays.
  Status WithContext(const std::string& context) const;
  // The same failure, tagged (an OK status takes no tag).
  Status WithTag(const StatusTag& tag) const;
  // True when tagged with `tag` (the same constant, not one of the same name).
  bool Is(const StatusTag& tag) const { return tag_ == &tag; }
  const StatusTag* tag() const { return tag_; }

 private:
  Status(Code code, std::string message) : code_(code), message_(std::move(message)) {}
  Code code_ = Code::kOk;
  std::string message_;
  const StatusTag* tag_ = nullptr;
};

// "invalid argument", "not found", …: the code as ToString and logs spell it.
const char* CodeName(Status::Code code);

// A value or the Status that explains why there is none. Built implicitly from either, so a
// function returns `value` or `Status::…(…)` alike; value() and * require ok().
template <typename T>
class [[nodiscard]] StatusOr {
 public:
  StatusOr(T value) : value_(std::move(value)) {}         // NOLINT: implicit by design
  StatusOr(Status status) : status_(std::move(status)) {  // NOLINT: implicit by design
    assert(!status_.ok() && "StatusOr built from an OK status has no value");
  }

  bool ok() const { return value_.has_value(); }
  const Status& status() const { return status_; }
  T& value() & {
    assert(ok());
    return *value_;
  }
  const T& value() const& {
    assert(ok());
    return *value_;
  }
  T&& value() && {
    assert(ok());
    return std::move(*value_);
  }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

 private:
  Status status_;
  std::optional<T> value_;
};

}  // namespace bionic

// Returns early from the enclosing function when `expr` yields a failed Status.
#define BIONIC_RETURN_IF_ERROR(expr)                   \
  do {                                                 \
    ::bionic::Status bionic_status__ = (expr);         \
    if (!bionic_status__.ok()) return bionic_status__; \
  } while (0)
