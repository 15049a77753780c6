// Which services are alive on a DDS domain, from their ServiceStatus heartbeats: what
// `bionic status` prints, and what the containers' health checks ask.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/status.h"
#include "dds/participant.h"

namespace bionic::launcher {

struct ServiceProbeOptions {
  // Only services of this kind ("kriging", "planner", "recorder"); empty: every kind.
  std::string kind;
  // Only instances whose id ("kriging-0" in "kriging-0@host:pid") is exactly this; empty: all.
  std::string instance;
  // How long to listen, seconds. With a kind or an instance the probe ends at the first fresh
  // heartbeat that matches; without, it collects for the whole time.
  double wait_s = 3.0;
  // A heartbeat whose stamp is older than this, seconds, does not count: the service stopped
  // (or its clock is that far off this host's).
  double max_age_s = 5.0;

  // Whether the options can be used; otherwise false, with "ServiceProbeOptions.<field> …" in
  // *error.
  bool IsValid(std::string* error) const;
};

struct ServiceSeen {
  std::string service_id;
  std::string kind;
  int64_t stamp_unix_ms = 0;
  std::vector<std::string> sessions;
  std::map<std::string, uint64_t> counters;
};

// The newest fresh heartbeat of each matching service heard within the wait, by service id.
StatusOr<std::vector<ServiceSeen>> ProbeServices(dds::Participant& participant,
                                                 const ServiceProbeOptions& options);

}  // namespace bionic::launcher
