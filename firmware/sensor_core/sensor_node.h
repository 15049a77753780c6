#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "sensor_core/clock.h"
#include "sensor_core/line_assembler.h"
#include "sensor_core/notification_framer.h"
#include "sensor_core/phone_link.h"
#include "sensor_core/protocol.h"
#include "sensor_core/result.h"
#include "sensor_core/sdi12_bus.h"
#include "sensor_core/sdi12_reader.h"
#include "sensor_core/sensor_profiles.h"

namespace bionic::firmware {

struct SensorNodeOptions {
  // sdi12.expected_value_count is ignored: the node expects the count its profile delivers.
  Sdi12Options sdi12;
  // The probe on the SDI-12 bus; the TEROS-12 unless the board says otherwise.
  SensorProfileOptions profile;
  // Requests that may wait behind the one in progress before further ones get `busy`. A READ
  // takes about a second, so four absorb a phone that sends a few requests at once.
  size_t max_pending_requests = 4;
  // Response lines waiting to be notified. Bounded so a phone that writes much faster than it
  // reads cannot exhaust the heap; past it, `busy` responses are dropped (nothing else can
  // overflow it: every other response has a slot among the pending requests).
  size_t max_queued_responses = 16;

  // The first failing check of this struct and its members, naming the field.
  Status Validate() const;
};

// The firmware's application: request lines from the phone in, SDI-12 transactions with the
// probe its profile describes, one JSON response line per request out, in request order
// (docs/sensor-protocol.md).
// Tick() does a slice of work and returns; the board calls it from loop(), the simulator from
// its virtual-time loop.
class SensorNode {
 public:
  // `options` must be valid (see SensorNodeOptions::Validate).
  SensorNode(const SensorNodeOptions& options, Clock& clock, Sdi12Bus& bus, PhoneLink& link);

  void Tick();
  // Nothing received is waiting, no transaction runs and every response has been notified.
  bool Idle() const;

 private:
  // A request line waiting its turn: a request to carry out, or the error line that answers it.
  struct Pending {
    std::optional<Verb> verb;
    std::string id;
    std::string error_line;
  };
  // What the current transaction is for.
  enum class Step { kNone, kInfoIdentify, kReadIdentify, kReadMeasure };

  void StartSession(uint32_t connection_id);
  void ReceiveFromPhone();
  void OnLine(std::string_view line);
  void OnTooLongLine();
  void Queue(Pending pending);
  void StartReadyRequests();
  void StartNextRequest();
  void OnOutcome(const Sdi12Outcome& outcome);
  void FinishRead(const Sdi12Outcome& outcome);
  void Respond(std::string line);
  void RespondError(const Status& status);

  SensorNodeOptions options_;
  std::unique_ptr<SensorProfile> profile_;  // before reader_, whose options come from it
  Clock& clock_;
  PhoneLink& link_;
  Sdi12Reader reader_;
  LineAssembler requests_;
  NotificationFramer framer_;
  std::deque<Pending> pending_;

  uint32_t connection_id_ = 0;
  Step step_ = Step::kNone;
  Pending current_;
  // A phone that disconnects mid-transaction does not abort it (the sensor would still answer
  // and its reply would meet the next command), but its outcome is not for the next phone.
  bool discard_outcome_ = false;
  uint32_t request_started_ms_ = 0;
  uint32_t identify_retries_ = 0;
  // From the last successful aI!; forgotten after any failed transaction, since a failure is
  // how an unplugged or swapped sensor shows.
  std::optional<Identification> identification_;
  uint32_t reading_seq_ = 0;
};

}  // namespace bionic::firmware
