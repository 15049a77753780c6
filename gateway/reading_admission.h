// Which of a session's posted readings are taken, and with which sequence number: a phone
// retries a post it heard no answer to, so a reading id seen before with the same content is the
// same reading (answered again, stored once) and with other content is refused. The journal's
// index is kept here in memory, so a retry is recognised without a disk read, and the readings
// being journaled at this moment are held, so a retry racing its own first post is told to wait
// rather than stored twice. Not thread-safe: the registry's lock guards it.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>

#include <api/v1/bionic_api.pb.h>

#include "core/status.h"

namespace bionic::gateway {

class ReadingAdmission {
 public:
  // What identifies a reading's content: every field the phone sent but its id, each number in
  // full precision.
  static std::string ContentHash(const ::bionic::api::v1::MeasurementRequest& r);

  // A reading journaled before: the sequence number it was given.
  struct Earlier {
    uint32_t agent_seq = 0;
  };
  // For `measurement_id` with content `hash`: nothing (a new reading), Earlier (a retry of the
  // same reading), AlreadyExists (the id was used for other content) or Unavailable (it is
  // being journaled now). `reading_id` is how the phone named it, for the messages.
  StatusOr<std::optional<Earlier>> Check(const std::string& measurement_id,
                                         const std::string& reading_id,
                                         const std::string& hash) const;
  // The next sequence number of `agent_id`, held (as is `measurement_id`) until Commit or Abort,
  // so that readings journaled at once get distinct numbers.
  uint32_t Reserve(const std::string& measurement_id, const std::string& agent_id);
  // The reading is journaled: its id, content and number are known from now on.
  void Commit(const std::string& measurement_id, const std::string& agent_id,
              const std::string& hash, uint32_t agent_seq);
  // It was not journaled: not counted, so the agent's next reading gets `agent_seq` again (unless
  // a later one was reserved meanwhile).
  void Abort(const std::string& measurement_id, const std::string& agent_id, uint32_t agent_seq);
  // A journal entry read back after a restart.
  void Restore(const std::string& measurement_id, const std::string& agent_id,
               const std::string& hash, uint32_t agent_seq);

  // The newest sequence number journaled for `agent_id` (its count of readings), 0 for none.
  uint32_t readings_of(const std::string& agent_id) const;
  size_t journaled() const { return journaled_.size(); }
  size_t in_flight() const { return in_flight_.size(); }

 private:
  struct Journaled {
    std::string content_hash;
    uint32_t agent_seq = 0;
  };
  struct Sequence {
    uint32_t journaled = 0;  // the newest agent_seq journaled
    uint32_t reserved = 0;   // the newest agent_seq handed to a reading being journaled
  };
  std::set<std::string> in_flight_;                       // measurement ids being journaled
  std::unordered_map<std::string, Journaled> journaled_;  // by measurement id
  std::map<std::string, Sequence> sequences_;             // by agent id
};

}  // namespace bionic::gateway
