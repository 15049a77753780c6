#include "sensor_core/sensor_node.h"

#include <cassert>

namespace bionic::firmware {
namespace {

// Bytes taken from the link per read; a BLE write is at most MTU − 3 = 514 bytes, and a
// smaller buffer only means more iterations.
constexpr size_t kReceiveChunkBytes = 64;

Sdi12Options ReaderOptions(const Sdi12Options& options, const SensorProfile& profile) {
  Sdi12Options reader_options = options;
  reader_options.expected_value_count = profile.value_count();
  return reader_options;
}

// The precondition checked before the profile is dereferenced in the member initialisers.
std::unique_ptr<SensorProfile> ProfileOf(const SensorNodeOptions& options) {
  assert(options.Validate().ok());
  return MakeSensorProfile(options.profile);
}

}  // namespace

Status SensorNodeOptions::Validate() const {
  if (Status status = sdi12.Validate(); !status.ok()) return status;
  if (Status status = profile.Validate(); !status.ok()) return status;
  if (max_pending_requests == 0) {
    return Status::Error(ErrorCode::kInvalidOptions,
                         "SensorNodeOptions: max_pending_requests must be at least 1");
  }
  if (max_queued_responses <= max_pending_requests) {
    return Status::Error(ErrorCode::kInvalidOptions,
                         "SensorNodeOptions: max_queued_responses must exceed "
                         "max_pending_requests");
  }
  return Status::Ok();
}

SensorNode::SensorNode(const SensorNodeOptions& options, Clock& clock, Sdi12Bus& bus,
                       PhoneLink& link)
    : options_(options),
      profile_(ProfileOf(options)),
      clock_(clock),
      link_(link),
      reader_(ReaderOptions(options.sdi12, *profile_), bus, clock),
      requests_(kMaxRequestLineBytes),
      framer_(options.max_queued_responses) {}

void SensorNode::Tick() {
  const uint32_t connection_id = link_.ConnectionId();
  if (connection_id != connection_id_) StartSession(connection_id);
  if (connection_id != 0) ReceiveFromPhone();

  Sdi12Outcome outcome;
  if (reader_.Poll(&outcome)) OnOutcome(outcome);
  StartReadyRequests();

  if (connection_id != 0) framer_.Pump(link_);
}

bool SensorNode::Idle() const {
  return pending_.empty() && step_ == Step::kNone && !reader_.busy() && framer_.empty();
}

void SensorNode::StartSession(uint32_t connection_id) {
  connection_id_ = connection_id;
  requests_.Clear();
  pending_.clear();
  framer_.Clear();
  if (step_ != Step::kNone) {
    discard_outcome_ = true;
    step_ = Step::kNone;
  }
}

void SensorNode::ReceiveFromPhone() {
  char buffer[kReceiveChunkBytes];
  size_t received;
  while ((received = link_.Receive(buffer, sizeof(buffer))) > 0) {
    for (size_t i = 0; i < received; ++i) {
      switch (requests_.Push(buffer[i])) {
        case LineAssembler::Event::kNone:
          break;
        case LineAssembler::Event::kLine:
          OnLine(requests_.line());
          break;
        case LineAssembler::Event::kTooLong:
          OnTooLongLine();
          break;
      }
    }
  }
}

void SensorNode::OnLine(std::string_view line) {
  ParsedRequest parsed = ParseRequest(line);
  if (parsed.blank) return;
  Pending pending;
  pending.verb = parsed.verb;
  pending.id = parsed.id;
  if (!parsed.status.ok()) pending.error_line = FormatError(parsed.id, parsed.verb, parsed.status);
  Queue(std::move(pending));
}

void SensorNode::OnTooLongLine() {
  Pending pending;
  pending.error_line =
      FormatError("", std::nullopt,
                  Status::Error(ErrorCode::kLineTooLong, "a request line holds at most " +
                                                             std::to_string(kMaxRequestLineBytes) +
                                                             " bytes before its LF"));
  Queue(std::move(pending));
}

void SensorNode::Queue(Pending pending) {
  if (pending_.size() < options_.max_pending_requests) {
    pending_.push_back(std::move(pending));
    // Started right away when nothing runs, so a burst of PINGs never fills the queue.
    StartReadyRequests();
    return;
  }
  // Answered at once, ahead of the queued requests: the one exception to response order.
  Respond(FormatError(pending.id, pending.verb,
                      Status::Error(ErrorCode::kBusy, std::to_string(pending_.size()) +
                                                          " requests are already waiting")));
}

void SensorNode::StartReadyRequests() {
  while (step_ == Step::kNone && !reader_.busy() && !pending_.empty()) StartNextRequest();
}

void SensorNode::StartNextRequest() {
  current_ = std::move(pending_.front());
  pending_.pop_front();
  if (!current_.error_line.empty()) {
    Respond(std::move(current_.error_line));
    return;
  }
  request_started_ms_ = clock_.NowMs();
  identify_retries_ = 0;
  switch (*current_.verb) {
    case Verb::kPing: {
      PongReport report;
      report.uptime_ms = clock_.NowMs();
      Respond(FormatPong(current_.id, report));
      return;
    }
    case Verb::kInfo:
      step_ = Step::kInfoIdentify;
      reader_.Start(Sdi12Job::kIdentify);
      return;
    case Verb::kRead:
      if (identification_) {
        step_ = Step::kReadMeasure;
        reader_.Start(Sdi12Job::kMeasure);
      } else {
        step_ = Step::kReadIdentify;
        reader_.Start(Sdi12Job::kIdentify);
      }
      return;
  }
}

void SensorNode::OnOutcome(const Sdi12Outcome& outcome) {
  if (discard_outcome_) {
    discard_outcome_ = false;
    if (!outcome.status.ok()) identification_.reset();
    return;
  }
  if (!outcome.status.ok()) {
    identification_.reset();
    RespondError(outcome.status);
    return;
  }
  switch (step_) {
    case Step::kInfoIdentify:
      identification_ = outcome.identification;
      step_ = Step::kNone;
      Respond(FormatInfo(current_.id, options_.sdi12.address, outcome.identification, *profile_));
      return;
    case Step::kReadIdentify:
      identification_ = outcome.identification;
      identify_retries_ = outcome.retries;
      step_ = Step::kReadMeasure;
      reader_.Start(Sdi12Job::kMeasure);
      return;
    case Step::kReadMeasure:
      FinishRead(outcome);
      return;
    case Step::kNone:
      return;
  }
}

void SensorNode::FinishRead(const Sdi12Outcome& outcome) {
  step_ = Step::kNone;
  // Sdi12Reader only reports success with the count the profile expects.
  assert(outcome.value_count == profile_->value_count());
  ReadingReport report;
  report.seq = ++reading_seq_;
  report.sensor_id = SensorId(*identification_);
  report.address = options_.sdi12.address;
  report.reading = profile_->Convert(outcome.values.data());
  report.crc_checked = outcome.crc_checked;
  report.retries = identify_retries_ + outcome.retries;
  report.duration_ms = clock_.NowMs() - request_started_ms_;
  Respond(FormatReading(current_.id, report, *profile_));
}

void SensorNode::Respond(std::string line) { framer_.Enqueue(std::move(line)); }

void SensorNode::RespondError(const Status& status) {
  step_ = Step::kNone;
  Respond(FormatError(current_.id, current_.verb, status));
}

}  // namespace bionic::firmware
