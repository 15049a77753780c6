// The registry's records and the services' DDS samples as the API shows them (docs/api.md),
// and a phone's reading as the DDS sample it becomes: every conversion between the API's
// protobuf messages and the rest, in one place. No state, no locks.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <api/v1/bionic_api.pb.h>
#include <bionic/msg/AgentState.h>
#include <bionic/msg/GoalAssignment.h>
#include <bionic/msg/MapEstimate.h>
#include <bionic/msg/Measurement.h>

#include "core/status.h"
#include "gateway/registry_records.h"
#include "session/session_spec.h"

namespace bionic::gateway {

namespace api = ::bionic::api::v1;

// JSON of a message in the API's conventions (proto3 JSON, primitives always printed).
std::string ToApiJson(const google::protobuf::Message& message);
// Parses a request body; unknown fields are an error.
Status FromApiJson(const std::string& body, google::protobuf::Message* message);

api::Cell CellOf(int col, int row);
// The phone's own reading id: measurement ids of phone readings are "<agent id>:<reading id>";
// those of simulated agents or replays, published straight to DDS, are shown as they are.
std::string ReadingIdOf(const std::string& measurement_id, const std::string& agent_id);
// What phones open to join: `base` is RegistryOptions::public_base_url.
std::string JoinUrlOf(const std::string& base, const std::string& session_id,
                      const std::string& join_token);

api::Goal GoalView(const msg::GoalAssignment& g);
// Every registered strategy (search/strategy.h), in the registry's order.
api::StrategyList StrategyListView();
// `admin` adds the join URL (under `base`).
api::Session SessionView(const SessionRecord& s, bool admin, const std::string& base);
// `active_ms`: an agent seen this recently (and not gone) is shown active.
api::AgentInfo AgentView(const SessionRecord& s, const AgentRecord& a, int64_t now_ms,
                         int64_t active_ms);
api::AgentList AgentListView(const SessionRecord& s, int64_t now_ms, int64_t active_ms);
// A reading of the session as listed, `index` its 1-based place in arrival order. Channels the
// sensor did not give (NaN) are left out.
api::Reading ReadingView(const msg::Measurement& m, uint64_t index);
// What the event streams announce of a new map: its model, version and how much of the field
// it covers, given the session's readings.
api::MapSummary MapSummaryOf(const session::SessionSpec& spec, const msg::MapEstimate& map,
                             const std::vector<msg::Measurement>& readings);

// The agent as the planner and the recorder hear it (cell -1/-1 when off the grid or no fix).
msg::AgentState StateMessage(const SessionRecord& s, const AgentRecord& a, int64_t now_ms);
// A phone's reading as the DDS sample it becomes, its position in `spec`'s frame (the cell is
// set by session::CheckReading). Channels not given are NaN; the source defaults to "phone".
msg::Measurement MeasurementMessage(const std::string& session_id, const std::string& agent_id,
                                    const api::MeasurementRequest& r, uint32_t agent_seq,
                                    int64_t now_ms, const session::SessionSpec& spec);

}  // namespace bionic::gateway
