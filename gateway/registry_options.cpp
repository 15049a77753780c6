// What the registry's options may be: the bounds of docs/api.md, "Limits", each below the DDS
// history that carries what it admits.
#include "core/options_check.h"
#include "dds/qos.h"
#include "gateway/registry.h"

namespace bionic::gateway {

bool RegistryOptions::IsValid(std::string* error) const {
  const bool web_url =
      public_base_url.rfind("https://", 0) == 0 || public_base_url.rfind("http://", 0) == 0;
  OptionsCheck check("RegistryOptions", error);
  check.That(web_url, "public_base_url", "must start with https:// or http://")
      .NonEmpty("join_key", join_key)
      .Positive("rate_per_s", rate_per_s)
      .AtLeast("rate_burst", rate_burst, 1)
      .Positive("agent_active_ms", static_cast<double>(agent_active_ms))
      .Positive("max_reading_age_ms", static_cast<double>(max_reading_age_ms))
      .AtLeast("max_reading_ahead_ms", static_cast<double>(max_reading_ahead_ms), 0)
      .Positive("agent_silence_ms", static_cast<double>(agent_silence_ms))
      .AtLeast("agents_event_interval_ms", static_cast<double>(agents_event_interval_ms), 0)
      // Each bound stays below the DDS history that carries what it admits.
      .Range("max_sessions", max_sessions, 1, dds::kMaxSessions)
      .Range("max_resident_ended", max_resident_ended, 0, dds::kMaxSessions - max_sessions)
      .AtLeast("ended_resident_ms", static_cast<double>(ended_resident_ms), 0)
      .Range("max_agents_per_session", max_agents_per_session, 1, dds::kMaxAgentsPerSession)
      .Range("max_agents", max_agents, 1, dds::kMaxAgentInstances)
      .Range("max_readings_per_session", max_readings_per_session, 1, dds::kMaxReadingsPerEntity)
      .Range("max_readings", max_readings, 1, dds::kMaxReadingsPerEntity)
      .Range("max_grid_cells", static_cast<double>(max_grid_cells), 1, 4096.0 * 4096.0)
      .Positive("join_rate_per_s", join_rate_per_s)
      .AtLeast("join_burst", join_burst, 1);
  return check.ok() && kriging_budget.IsValid(error);
}

}  // namespace bionic::gateway
