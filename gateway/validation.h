// The rules every field from a phone is checked against (docs/api.md lists them). Each failure
// is a Status whose code decides the HTTP status: InvalidArgument → 400, OutOfRange → 422.
#pragma once

#include <cstdint>
#include <string>

#include <api/v1/bionic_api.pb.h>

#include "core/status.h"

namespace bionic::gateway {

inline constexpr size_t kMaxBodyBytes = 16 * 1024;
// A phone's own id for a reading; the gateway prefixes it with the agent id, which the session
// layer's kMaxMeasurementIdLength leaves room for.
inline constexpr size_t kMaxReadingIdLength = 128;
// Counted in characters (Unicode code points), so that "Zoë" and "Jürgen" are not penalised.
inline constexpr size_t kMaxDisplayNameChars = 32;

// 1–`max` printable characters (Unicode code points, so UTF-8 multi-byte letters count once) of
// valid UTF-8: no control characters, and none of the invisible or text-direction characters
// that let one name pass for another on the dashboard (IsInvisibleOrBidi).
Status CheckText(const std::string& value, const std::string& field, size_t max);
// Zero-width and joiner characters, bidi embeddings, overrides and isolates, BOM, tags.
bool IsInvisibleOrBidi(uint32_t code_point);
// A sensor's serial as the TEROS-12 reports it: at most 64 of A-Z a-z 0-9 . _ : - / and space,
// starting with a letter or digit (so a spreadsheet never reads it as a formula).
Status CheckSensorId(const std::string& value);
// An id of A–Z a–z 0–9 . _ : - , 1–`max` characters.
Status CheckId(const std::string& value, const std::string& field, size_t max);
// A GPS fix: lat/lon in range, accuracy 0–1000 m, heading (when given) 0–360.
Status CheckFix(const ::bionic::api::v1::Fix& fix);
// A reading's channels against the TEROS-12's ranges and error values.
Status CheckSensor(const ::bionic::api::v1::Sensor& sensor);
// A timestamp no more than `max_age_ms` old and `max_ahead_ms` ahead of `now_ms`.
Status CheckTimestamp(int64_t unix_ms, int64_t now_ms, int64_t max_age_ms, int64_t max_ahead_ms,
                      const std::string& field);

}  // namespace bionic::gateway
