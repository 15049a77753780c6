#include "sensor_core/protocol.h"

#include <cassert>
#include <cctype>

#include "sensor_core/json_writer.h"
#include "sensor_core/printable.h"
#include "sensor_core/version.h"

namespace bionic::firmware {
namespace {

// Error messages are for people; capped so that every error line stays far below
// kMaxResponseLineBytes whatever the sensor sent.
constexpr size_t kMaxMessageChars = 160;
// Room for an unknown command word in its error message.
constexpr size_t kMaxEchoedWordChars = 16;

bool IsIdCharacter(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-';
}

bool IsValidId(std::string_view id) {
  if (id.empty() || id.size() > kMaxRequestIdBytes) return false;
  for (char c : id) {
    if (!IsIdCharacter(c)) return false;
  }
  return true;
}

bool IsSeparator(char c) { return c == ' ' || c == '\t'; }

// Splits on runs of spaces/tabs; returns at most `max_tokens` tokens and whether more followed.
size_t Tokenize(std::string_view line, std::string_view* tokens, size_t max_tokens, bool* more) {
  size_t count = 0;
  size_t pos = 0;
  *more = false;
  while (pos < line.size()) {
    while (pos < line.size() && IsSeparator(line[pos])) ++pos;
    if (pos == line.size()) break;
    size_t end = pos;
    while (end < line.size() && !IsSeparator(line[end])) ++end;
    if (count == max_tokens) {
      *more = true;
      break;
    }
    tokens[count++] = line.substr(pos, end - pos);
    pos = end;
  }
  return count;
}

std::optional<Verb> VerbFromWord(std::string_view word) {
  std::string upper;
  for (char c : word) upper += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (upper == "PING") return Verb::kPing;
  if (upper == "INFO") return Verb::kInfo;
  if (upper == "READ") return Verb::kRead;
  return std::nullopt;
}

void BeginResponse(JsonWriter& json, bool ok, const char* type, std::string_view id) {
  json.BeginObject().Key("ok").Bool(ok).Key("type").String(type);
  if (!id.empty()) json.Key("id").String(id);
}

std::string FinishLine(JsonWriter& json) {
  json.EndObject();
  std::string line = json.str();
  line += '\n';
  assert(line.size() <= kMaxResponseLineBytes);
  return line;
}

}  // namespace

const char* VerbName(Verb verb) {
  switch (verb) {
    case Verb::kPing:
      return "PING";
    case Verb::kInfo:
      return "INFO";
    case Verb::kRead:
      return "READ";
  }
  return "?";
}

ParsedRequest ParseRequest(std::string_view line) {
  ParsedRequest parsed;
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);

  std::string_view tokens[2];
  bool more = false;
  const size_t count = Tokenize(line, tokens, 2, &more);
  if (count == 0) {
    parsed.blank = true;
    return parsed;
  }
  if (count == 2 && IsValidId(tokens[1])) parsed.id = std::string(tokens[1]);

  parsed.verb = VerbFromWord(tokens[0]);
  if (!parsed.verb) {
    parsed.status =
        Status::Error(ErrorCode::kUnknownCommand,
                      "unknown command '" + PrintableExcerpt(tokens[0], kMaxEchoedWordChars) +
                          "'; the commands are PING, INFO and READ");
    return parsed;
  }
  if (count == 2 && parsed.id.empty()) {
    parsed.status = Status::Error(ErrorCode::kBadRequest,
                                  "the id must be 1 to 16 characters of A-Z a-z 0-9 _ -");
    return parsed;
  }
  if (more) {
    parsed.status =
        Status::Error(ErrorCode::kBadRequest, "a request is a command and at most one id");
  }
  return parsed;
}

std::string FormatPong(std::string_view id, const PongReport& report) {
  JsonWriter json;
  BeginResponse(json, true, "pong", id);
  json.Key("protocol").Int(kProtocolVersion);
  json.Key("firmware").String(kFirmwareVersion);
  json.Key("uptime_ms").Int(report.uptime_ms);
  return FinishLine(json);
}

std::string SensorId(const Identification& identification) {
  std::string sensor_id = identification.vendor + "-" + identification.model;
  if (!identification.serial.empty()) sensor_id += "-" + identification.serial;
  return sensor_id;
}

std::string FormatInfo(std::string_view id, char address, const Identification& identification,
                       const SensorProfile& profile) {
  JsonWriter json;
  BeginResponse(json, true, "info", id);
  json.Key("address").String(std::string_view(&address, 1));
  json.Key("sdi12_version").String(identification.sdi12_version);
  json.Key("vendor").String(identification.vendor);
  json.Key("model").String(identification.model);
  json.Key("model_version").String(identification.model_version);
  json.Key("serial").String(identification.serial);
  json.Key("sensor_id").String(SensorId(identification));
  json.Key("profile").String(profile.name());
  json.Key("channels").BeginArray();
  for (size_t i = 0; i < profile.channel_count(); ++i) {
    const ChannelSpec& spec = profile.channel(i);
    json.BeginObject();
    json.Key("name").String(spec.name);
    json.Key("unit").String(spec.unit);
    json.Key("min").Fixed(spec.min, spec.decimals);
    json.Key("max").Fixed(spec.max, spec.decimals);
    json.EndObject();
  }
  json.EndArray();
  return FinishLine(json);
}

std::string FormatReading(std::string_view id, const ReadingReport& report,
                          const SensorProfile& profile) {
  const ProfileReading& reading = report.reading;
  assert(reading.channel_count == profile.channel_count());
  JsonWriter json;
  BeginResponse(json, true, "reading", id);
  json.Key("seq").Int(report.seq);
  json.Key("sensor_id").String(report.sensor_id);
  json.Key("address").String(std::string_view(&report.address, 1));
  profile.WriteFieldsBeforeChannels(json, reading);
  json.Key("channels").BeginObject();
  for (size_t i = 0; i < reading.channel_count; ++i) {
    json.Key(profile.channel(i).name);
    if (reading.channels[i].status == ChannelStatus::kOk) {
      json.Fixed(reading.channels[i].value, profile.channel(i).decimals);
    } else {
      json.Null();
    }
  }
  json.EndObject();
  json.Key("status").BeginObject();
  for (size_t i = 0; i < reading.channel_count; ++i) {
    json.Key(profile.channel(i).name).String(ChannelStatusName(reading.channels[i].status));
  }
  json.EndObject();
  json.Key("raw").BeginObject();
  for (size_t i = 0; i < reading.raw_count; ++i) {
    json.Key(profile.raw_name(i)).Fixed(reading.raw[i].value, reading.raw[i].decimals);
  }
  json.EndObject();
  profile.WriteFieldsAfterRaw(json, reading);
  json.Key("crc").Bool(report.crc_checked);
  json.Key("retries").Int(report.retries);
  json.Key("duration_ms").Int(report.duration_ms);
  return FinishLine(json);
}

std::string FormatError(std::string_view id, std::optional<Verb> request, const Status& status) {
  assert(!status.ok());
  JsonWriter json;
  BeginResponse(json, false, "error", id);
  json.Key("request");
  if (request) {
    json.String(VerbName(*request));
  } else {
    json.Null();
  }
  json.Key("code").String(ErrorCodeName(status.code()));
  json.Key("message").String(PrintableExcerpt(status.message(), kMaxMessageChars));
  return FinishLine(json);
}

}  // namespace bionic::firmware
