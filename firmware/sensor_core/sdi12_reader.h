#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "sensor_core/clock.h"
#include "sensor_core/line_assembler.h"
#include "sensor_core/result.h"
#include "sensor_core/sdi12_bus.h"
#include "sensor_core/sdi12_response.h"

namespace bionic::firmware {

struct Sdi12Options {
  // Address of the sensor; TEROS-12 ships with '0'.
  char address = '0';
  // aMC! instead of aM!: the data reply then carries a CRC, so a digit flipped on a long cable
  // is retried instead of relayed as a plausible reading. TEROS-12 supports it.
  bool use_crc = true;
  // From the end of a command to the LF of its reply. SDI-12 gives the sensor 15 ms to start;
  // the longest reply the firmware asks for (41 characters, a data reply with CRC) then takes
  // 342 ms at 1200 baud. 500 ms leaves room; a longer wait only delays the absent-sensor error.
  uint32_t reply_timeout_ms = 500;
  // Added to the ttt seconds of "atttn" before data is requested without a service request,
  // to absorb the difference between the sensor's clock and ours.
  uint32_t ready_margin_ms = 100;
  // A sensor announcing a longer wait is treated as garbled: a flipped digit in "atttn" (which
  // carries no CRC) would otherwise stall the phone for up to 999 s. TEROS-12 announces 1 s.
  uint16_t max_ready_s = 10;
  // Tries per command. Retries ride over a collision with the sensor's power-up string or a
  // glitch on the line; SDI-12 recorders conventionally try three times.
  uint8_t max_attempts = 3;
  // Values the measurement must announce; 0 accepts any count. A SensorNode sets it from its
  // sensor profile (TEROS-12: 3).
  uint8_t expected_value_count = 3;

  // kInvalidOptions naming the field when a value is out of its range.
  Status Validate() const;
};

enum class Sdi12Job : uint8_t { kIdentify, kMeasure };

struct Sdi12Outcome {
  Sdi12Job job = Sdi12Job::kIdentify;
  Status status;
  Identification identification;                     // kIdentify, when status is ok
  std::array<Sdi12Value, kMaxSdi12Values> values{};  // kMeasure, when status is ok
  size_t value_count = 0;
  bool crc_checked = false;  // the data carried a CRC that matched
  uint32_t retries = 0;      // commands re-sent after a failed attempt
  uint32_t duration_ms = 0;  // from the first command to the outcome
};

// One SDI-12 transaction at a time, driven by Poll() from the main loop, never blocking:
//
//   identify:  aI!  → identification
//   measure:   aM! (or aMC!) → "atttn" → wait for the service request "a", or ttt s + margin
//              → aD0!, aD1!, … until n values arrived
//
// Each command is tried up to max_attempts times; a try fails on timeout, on a reply that is
// not valid SDI-12 and on a CRC mismatch. Before every command, characters still buffered
// (a late reply, a power-up string) are discarded so they cannot be taken for its reply.
class Sdi12Reader {
 public:
  Sdi12Reader(const Sdi12Options& options, Sdi12Bus& bus, Clock& clock);

  // Starts `job` and sends its first command. Requires !busy().
  void Start(Sdi12Job job);
  // True from Start() until Poll() has handed out the outcome.
  bool busy() const { return phase_ != Phase::kIdle || finished_; }
  // Advances the transaction. Returns true exactly once per job, with `*outcome` filled in.
  bool Poll(Sdi12Outcome* outcome);

 private:
  enum class Phase { kIdle, kAwaitIdentification, kAwaitAck, kAwaitReady, kAwaitData };

  // A new command (first attempt); Transmit() sends the current one again.
  void SendCommand(std::string command);
  void Transmit();
  void ReadCharacters();
  void OnReply(std::string_view reply);
  void OnAck(std::string_view reply);
  void OnData(std::string_view reply);
  void RequestData(int index);
  void FailAttempt(Status status);
  void Finish(Status status);
  uint32_t ElapsedMs(uint32_t since) const { return clock_.NowMs() - since; }

  Sdi12Options options_;
  Sdi12Bus& bus_;
  Clock& clock_;
  LineAssembler assembler_;

  Phase phase_ = Phase::kIdle;
  bool finished_ = false;
  Sdi12Outcome outcome_;
  uint32_t job_started_ms_ = 0;

  std::string command_;         // the command of the current attempt, for retries and messages
  bool first_command_ = false;  // a silent sensor here is absent; later, it timed out
  uint32_t command_sent_ms_ = 0;
  uint8_t attempts_ = 0;
  bool got_characters_ = false;  // in the current attempt
  bool command_sent_this_poll_ = false;

  uint32_t ack_ms_ = 0;
  uint16_t ready_in_s_ = 0;
  uint8_t announced_values_ = 0;
  int data_index_ = 0;
};

}  // namespace bionic::firmware
