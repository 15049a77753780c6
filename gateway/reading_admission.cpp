#include "gateway/reading_admission.h"

#include <algorithm>
#include <cstdio>

namespace bionic::gateway {

std::string ReadingAdmission::ContentHash(const ::bionic::api::v1::MeasurementRequest& r) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer, "%.17g|%.17g|%.17g|%.17g|%lld|%.17g|%.17g|%.17g|%s|%s",
                r.value(), r.fix().lat_deg(), r.fix().lon_deg(), r.fix().accuracy_m(),
                static_cast<long long>(r.taken_unix_ms()),
                r.sensor().has_vwc_m3m3() ? r.sensor().vwc_m3m3() : -1e300,
                r.sensor().has_temperature_c() ? r.sensor().temperature_c() : -1e300,
                r.sensor().has_ec_us_cm() ? r.sensor().ec_us_cm() : -1e300,
                r.sensor().sensor_id().c_str(), r.source().c_str());
  return buffer;
}

StatusOr<std::optional<ReadingAdmission::Earlier>> ReadingAdmission::Check(
    const std::string& measurement_id, const std::string& reading_id,
    const std::string& hash) const {
  if (in_flight_.count(measurement_id)) {
    return Status::Unavailable("readingId " + reading_id +
                               " is being stored at this moment; send it again shortly");
  }
  auto existing = journaled_.find(measurement_id);
  if (existing == journaled_.end()) return std::optional<Earlier>();
  if (existing->second.content_hash != hash) {
    return Status::AlreadyExists("readingId " + reading_id + " was sent before with other content");
  }
  return std::optional<Earlier>(Earlier{existing->second.agent_seq});
}

uint32_t ReadingAdmission::Reserve(const std::string& measurement_id, const std::string& agent_id) {
  Sequence& seq = sequences_[agent_id];
  seq.reserved = std::max(seq.journaled, seq.reserved) + 1;
  in_flight_.insert(measurement_id);
  return seq.reserved;
}

void ReadingAdmission::Commit(const std::string& measurement_id, const std::string& agent_id,
                              const std::string& hash, uint32_t agent_seq) {
  in_flight_.erase(measurement_id);
  Restore(measurement_id, agent_id, hash, agent_seq);
}

void ReadingAdmission::Abort(const std::string& measurement_id, const std::string& agent_id,
                             uint32_t agent_seq) {
  in_flight_.erase(measurement_id);
  Sequence& seq = sequences_[agent_id];
  if (seq.reserved == agent_seq) seq.reserved = agent_seq - 1;
}

void ReadingAdmission::Restore(const std::string& measurement_id, const std::string& agent_id,
                               const std::string& hash, uint32_t agent_seq) {
  journaled_[measurement_id] = {hash, agent_seq};
  Sequence& seq = sequences_[agent_id];
  seq.journaled = std::max(seq.journaled, agent_seq);
}

uint32_t ReadingAdmission::readings_of(const std::string& agent_id) const {
  auto found = sequences_.find(agent_id);
  return found == sequences_.end() ? 0 : found->second.journaled;
}

}  // namespace bionic::gateway
