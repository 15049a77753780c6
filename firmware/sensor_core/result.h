#pragma once

#include <cassert>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

namespace bionic::firmware {

// Expected failures, each with the name it carries on the wire (docs/sensor-protocol.md).
enum class ErrorCode : uint8_t {
  kOk = 0,
  kUnknownCommand,
  kBadRequest,
  kLineTooLong,
  kBusy,
  kSensorAbsent,
  kSensorTimeout,
  kSensorGarbled,
  kSensorCrc,
  kInvalidOptions,
};

// "unknown_command", "sensor_crc", … ("ok" for kOk).
const char* ErrorCodeName(ErrorCode code);

// The core is built without exceptions; functions that can fail for reasons outside the
// program's control return a Status (or a Result) instead. Bugs are asserts.
class Status {
 public:
  Status() = default;  // ok
  static Status Ok() { return Status(); }
  static Status Error(ErrorCode code, std::string message) {
    assert(code != ErrorCode::kOk);
    return Status(code, std::move(message));
  }

  bool ok() const { return code_ == ErrorCode::kOk; }
  ErrorCode code() const { return code_; }
  const std::string& message() const { return message_; }
  // "sensor_crc: CRC mismatch …", or "ok".
  std::string ToString() const;

 private:
  Status(ErrorCode code, std::string message) : code_(code), message_(std::move(message)) {}

  ErrorCode code_ = ErrorCode::kOk;
  std::string message_;
};

// A value or the Status that explains why there is none.
template <typename T>
class Result {
 public:
  Result(T value) : value_(std::move(value)) {}  // NOLINT: implicit by design, like absl::StatusOr
  Result(Status status) : status_(std::move(status)) { assert(!status_.ok()); }  // NOLINT

  bool ok() const { return status_.ok(); }
  const Status& status() const { return status_; }
  const T& value() const {
    assert(ok());
    return *value_;
  }
  T& value() {
    assert(ok());
    return *value_;
  }

 private:
  Status status_;
  std::optional<T> value_;
};

}  // namespace bionic::firmware
