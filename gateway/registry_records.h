// What the registry holds of each session and each of its agents, in memory (the store keeps
// their durable part). Plain records: the registry's lock guards them, api_views.h shows them.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <api/v1/bionic_api.pb.h>
#include <bionic/msg/GoalAssignment.h>
#include <bionic/msg/MapEstimate.h>
#include <bionic/msg/Measurement.h>
#include <bionic/msg/SessionConfig.h>

#include "gateway/reading_admission.h"
#include "session/session_spec.h"

namespace bionic::gateway {

struct AgentRecord {
  std::string agent_id, token_hash, display_name;
  bool revoked = false;
  int64_t joined_ms = 0, last_seen_ms = 0;
  ::bionic::api::v1::Fix fix;
  bool has_fix = false;
  std::optional<msg::GoalAssignment> goal;
  bool left = false;
};

struct SessionRecord {
  std::string id, join_token, join_hash;
  std::string join_stored;  // the store's form of the join token (JoinTokens)
  int64_t created_ms = 0;
  ::bionic::api::v1::CreateSessionRequest request;
  std::optional<session::SessionSpec> spec;  // once the grid is defined
  msg::SessionConfig config;
  std::map<std::string, AgentRecord> agents;
  std::map<std::string, std::string> agent_of_token;  // by token hash
  std::optional<msg::MapEstimate> map;
  ::bionic::api::v1::MapSummary map_summary;  // of `map`, as the event streams announced it
  std::vector<msg::Measurement> readings;     // every reading of the session, arrival order
  std::map<std::string, size_t> reading_index;
  ReadingAdmission admission;   // phones' readings: journaled, in flight, sequence numbers
  int64_t ended_ms = 0;         // 0 while the session runs
  int64_t agents_event_ms = 0;  // when the last "agents" event went out
  bool agents_changed = false;  // since then
};

// An ended session past its residency (RegistryOptions::ended_resident_ms): only what the
// session list shows stays in memory, and everything else is read from the store when asked.
struct ArchivedSession {
  std::string id, join_hash;
  ::bionic::api::v1::Session view;  // as SessionView shows it, without obstacles or join URL
};

}  // namespace bionic::gateway
