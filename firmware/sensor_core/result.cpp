#include "sensor_core/result.h"

namespace bionic::firmware {

const char* ErrorCodeName(ErrorCode code) {
  switch (code) {
    case ErrorCode::kOk:
      return "ok";
    case ErrorCode::kUnknownCommand:
      return "unknown_command";
    case ErrorCode::kBadRequest:
      return "bad_request";
    case ErrorCode::kLineTooLong:
      return "line_too_long";
    case ErrorCode::kBusy:
      return "busy";
    case ErrorCode::kSensorAbsent:
      return "sensor_absent";
    case ErrorCode::kSensorTimeout:
      return "sensor_timeout";
    case ErrorCode::kSensorGarbled:
      return "sensor_garbled";
    case ErrorCode::kSensorCrc:
      return "sensor_crc";
    case ErrorCode::kInvalidOptions:
      return "invalid_options";
  }
  return "unknown";
}

std::string Status::ToString() const {
  if (ok()) return "ok";
  std::string text = ErrorCodeName(code_);
  text += ": ";
  text += message_;
  return text;
}

}  // namespace bionic::firmware
