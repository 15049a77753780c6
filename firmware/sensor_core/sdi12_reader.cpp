#include "sensor_core/sdi12_reader.h"

#include <cassert>
#include <cstdio>

#include "sensor_core/printable.h"
#include "sensor_core/sdi12_command.h"

namespace bionic::firmware {
namespace {

// An SDI-12 reply is at most 81 characters with its CR LF (address, 75 value characters,
// CRC); the assembler holds everything before the LF.
constexpr size_t kMaxReplyBytes = 80;
// Stands in a reply for a character the bus reported as damaged. NUL is valid nowhere in a
// reply (unlike 0x7F, which a CRC character can be), so any reply containing it fails to parse.
constexpr char kDamagedStandIn = '\0';
// A bus that never stops producing characters must not hang the drain before a command.
constexpr int kMaxStaleCharacters = 512;
constexpr size_t kExcerptChars = 48;

Status OptionError(const char* message) {
  return Status::Error(ErrorCode::kInvalidOptions, std::string("Sdi12Options: ") + message);
}

Status Garbled(std::string message) {
  return Status::Error(ErrorCode::kSensorGarbled, std::move(message));
}

}  // namespace

Status Sdi12Options::Validate() const {
  if (!IsValidSdi12Address(address)) return OptionError("address must be 0-9, A-Z or a-z");
  if (reply_timeout_ms == 0) return OptionError("reply_timeout_ms must be positive");
  if (max_ready_s > 999) return OptionError("max_ready_s must be at most 999 (ttt has 3 digits)");
  if (max_attempts == 0) return OptionError("max_attempts must be at least 1");
  if (expected_value_count > kMaxSdi12Values) {
    return OptionError("expected_value_count must be at most 9");
  }
  return Status::Ok();
}

Sdi12Reader::Sdi12Reader(const Sdi12Options& options, Sdi12Bus& bus, Clock& clock)
    : options_(options), bus_(bus), clock_(clock), assembler_(kMaxReplyBytes) {
  assert(options_.Validate().ok());
}

void Sdi12Reader::Start(Sdi12Job job) {
  assert(!busy());
  outcome_ = Sdi12Outcome{};
  outcome_.job = job;
  job_started_ms_ = clock_.NowMs();
  first_command_ = true;
  if (job == Sdi12Job::kIdentify) {
    phase_ = Phase::kAwaitIdentification;
    SendCommand(IdentifyCommand(options_.address));
  } else {
    phase_ = Phase::kAwaitAck;
    SendCommand(MeasureCommand(options_.address, options_.use_crc));
  }
}

bool Sdi12Reader::Poll(Sdi12Outcome* outcome) {
  command_sent_this_poll_ = false;
  if (phase_ != Phase::kIdle) ReadCharacters();
  if (phase_ != Phase::kIdle && !command_sent_this_poll_) {
    if (phase_ == Phase::kAwaitReady) {
      if (ElapsedMs(ack_ms_) >= ready_in_s_ * 1000u + options_.ready_margin_ms) RequestData(0);
    } else if (ElapsedMs(command_sent_ms_) >= options_.reply_timeout_ms) {
      char within[64];
      std::snprintf(within, sizeof(within), " to %s within %u ms", command_.c_str(),
                    static_cast<unsigned>(options_.reply_timeout_ms));
      if (!got_characters_) {
        FailAttempt(
            Status::Error(first_command_ ? ErrorCode::kSensorAbsent : ErrorCode::kSensorTimeout,
                          std::string("no reply") + within));
      } else {
        FailAttempt(Garbled("incomplete reply '" +
                            PrintableExcerpt(assembler_.line(), kExcerptChars) + "'" + within));
      }
    }
  }
  if (!finished_) return false;
  finished_ = false;
  *outcome = outcome_;
  return true;
}

void Sdi12Reader::SendCommand(std::string command) {
  command_ = std::move(command);
  attempts_ = 0;
  Transmit();
}

void Sdi12Reader::Transmit() {
  for (int i = 0; i < kMaxStaleCharacters && bus_.ReadByte() >= 0; ++i) {
  }
  assembler_.Clear();
  got_characters_ = false;
  ++attempts_;
  bus_.SendCommand(command_);
  command_sent_ms_ = clock_.NowMs();
  command_sent_this_poll_ = true;
}

void Sdi12Reader::ReadCharacters() {
  while (phase_ != Phase::kIdle && !command_sent_this_poll_) {
    const int received = bus_.ReadByte();
    if (received < 0) return;
    const char c = (received > 0x7F) ? kDamagedStandIn : static_cast<char>(received);
    // Switching the line between sending and receiving can produce a stray character before
    // the reply starts; it is not part of the reply.
    if (assembler_.pending_bytes() == 0 && !IsPrintableAscii(c)) continue;
    got_characters_ = true;
    switch (assembler_.Push(c)) {
      case LineAssembler::Event::kNone:
        break;
      case LineAssembler::Event::kTooLong:
        FailAttempt(Garbled("reply to " + command_ + " longer than 80 characters"));
        break;
      case LineAssembler::Event::kLine:
        OnReply(assembler_.line());
        break;
    }
  }
}

void Sdi12Reader::OnReply(std::string_view line) {
  if (line.empty() || line.back() != '\r') {
    FailAttempt(Garbled("reply '" + PrintableExcerpt(line, kExcerptChars) + "' to " + command_ +
                        " ends in LF without CR"));
    return;
  }
  const std::string_view reply = line.substr(0, line.size() - 1);
  switch (phase_) {
    case Phase::kAwaitIdentification: {
      Result<Identification> identification = ParseIdentification(reply, options_.address);
      if (!identification.ok()) {
        FailAttempt(identification.status());
        return;
      }
      outcome_.identification = identification.value();
      Finish(Status::Ok());
      return;
    }
    case Phase::kAwaitAck:
      OnAck(reply);
      return;
    case Phase::kAwaitReady:
      // Anything but the service request (a power-up string, noise) is not for us.
      if (IsServiceRequest(reply, options_.address)) RequestData(0);
      return;
    case Phase::kAwaitData:
      OnData(reply);
      return;
    case Phase::kIdle:
      return;
  }
}

void Sdi12Reader::OnAck(std::string_view reply) {
  Result<MeasureAck> ack = ParseMeasureAck(reply, options_.address);
  if (!ack.ok()) {
    FailAttempt(ack.status());
    return;
  }
  char problem[96];
  if (ack.value().ready_in_s > options_.max_ready_s) {
    std::snprintf(problem, sizeof(problem), "sensor announced %u s to measure, more than %u s",
                  static_cast<unsigned>(ack.value().ready_in_s),
                  static_cast<unsigned>(options_.max_ready_s));
    FailAttempt(Garbled(problem));
    return;
  }
  if (ack.value().value_count == 0 || (options_.expected_value_count != 0 &&
                                       ack.value().value_count != options_.expected_value_count)) {
    std::snprintf(problem, sizeof(problem), "sensor announced %u values where %u were expected",
                  static_cast<unsigned>(ack.value().value_count),
                  static_cast<unsigned>(options_.expected_value_count));
    FailAttempt(Garbled(problem));
    return;
  }
  first_command_ = false;
  ack_ms_ = clock_.NowMs();
  ready_in_s_ = ack.value().ready_in_s;
  announced_values_ = ack.value().value_count;
  if (ready_in_s_ == 0) {
    RequestData(0);
  } else {
    phase_ = Phase::kAwaitReady;
  }
}

void Sdi12Reader::OnData(std::string_view reply) {
  Result<DataBlock> block = ParseDataBlock(reply, options_.address, options_.use_crc);
  if (!block.ok()) {
    FailAttempt(block.status());
    return;
  }
  const DataBlock& data = block.value();
  if (data.count == 0) {
    FailAttempt(Garbled("no values in reply to " + command_));
    return;
  }
  if (outcome_.value_count + data.count > announced_values_) {
    FailAttempt(Garbled("more values than the announced " + std::to_string(announced_values_) +
                        " in reply '" + PrintableExcerpt(reply, kExcerptChars) + "'"));
    return;
  }
  for (size_t i = 0; i < data.count; ++i) outcome_.values[outcome_.value_count++] = data.values[i];
  outcome_.crc_checked = options_.use_crc;
  if (outcome_.value_count == announced_values_) {
    Finish(Status::Ok());
  } else if (data_index_ == 9) {
    Finish(Garbled("only " + std::to_string(outcome_.value_count) + " of " +
                   std::to_string(announced_values_) + " announced values after aD9!"));
  } else {
    RequestData(data_index_ + 1);
  }
}

void Sdi12Reader::RequestData(int index) {
  phase_ = Phase::kAwaitData;
  data_index_ = index;
  SendCommand(DataCommand(options_.address, index));
}

void Sdi12Reader::FailAttempt(Status status) {
  if (attempts_ < options_.max_attempts) {
    ++outcome_.retries;
    Transmit();
    return;
  }
  Finish(Status::Error(status.code(),
                       status.message() + " (" + std::to_string(attempts_) + " attempts)"));
}

void Sdi12Reader::Finish(Status status) {
  outcome_.status = std::move(status);
  outcome_.duration_ms = ElapsedMs(job_started_ms_);
  phase_ = Phase::kIdle;
  finished_ = true;
  assembler_.Clear();
}

}  // namespace bionic::firmware
