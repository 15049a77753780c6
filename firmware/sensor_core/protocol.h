#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "sensor_core/result.h"
#include "sensor_core/sdi12_response.h"
#include "sensor_core/sensor_profile.h"

namespace bionic::firmware {

// The phone-side line protocol. docs/sensor-protocol.md is its definition; every limit and
// name here appears there.

// A request line holds at most this many bytes before its LF (an optional CR included).
constexpr size_t kMaxRequestLineBytes = 64;
// No response line is longer than this, its LF included.
constexpr size_t kMaxResponseLineBytes = 512;
// Request ids: 1 to 16 characters of [A-Za-z0-9_-].
constexpr size_t kMaxRequestIdBytes = 16;

enum class Verb : uint8_t { kPing, kInfo, kRead };
const char* VerbName(Verb verb);  // "PING", "INFO", "READ"

// What a request line amounts to. Exactly one of: a blank line (ignored, no response), a
// request, or an error to answer with. For errors, `verb` and `id` hold what could be
// recognised so the error response can echo them.
struct ParsedRequest {
  bool blank = false;
  Status status;
  std::optional<Verb> verb;
  std::string id;
};
// `line` without its LF; a trailing CR is ignored.
ParsedRequest ParseRequest(std::string_view line);

struct PongReport {
  uint32_t uptime_ms = 0;
};
std::string FormatPong(std::string_view id, const PongReport& report);

// "<vendor>-<model>-<serial>" (or "<vendor>-<model>" without a serial): what the web app
// stores as a reading's sensor_id.
std::string SensorId(const Identification& identification);

// The identification, then the profile's name and its channels (name, unit, range).
std::string FormatInfo(std::string_view id, char address, const Identification& identification,
                       const SensorProfile& profile);

struct ReadingReport {
  uint32_t seq = 0;
  std::string sensor_id;
  char address = '0';
  ProfileReading reading;  // converted by the profile FormatReading is given
  bool crc_checked = false;
  uint32_t retries = 0;
  uint32_t duration_ms = 0;
};
// `channels` (name → value, null unless ok) and `status` (name → status) for every profile,
// `raw` with the profile's names, and whatever fields the profile adds around them.
std::string FormatReading(std::string_view id, const ReadingReport& report,
                          const SensorProfile& profile);

// `request` is the verb when it was recognised; `status` must not be ok.
std::string FormatError(std::string_view id, std::optional<Verb> request, const Status& status);

}  // namespace bionic::firmware
