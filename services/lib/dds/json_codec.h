// The DDS messages as JSON, for people and SQL queries: the recorder stores one with every
// sample it sees (the session store's samples table, payload_json), beside the exact CDR bytes
// of the typed rows (cdr_codec.h). Field names follow the IDL.
//
//   record.json = dds::ToJson(sample).dump();
//
// It is a view, not a codec: nothing reads it back into a message. Where the JSON differs from
// the IDL: a non-finite number (an absent sensor channel) is null, since JSON has no NaN;
// `strategy` is the strategy's name, read from the legacy enum for a message stored before
// strategies had names (strategy_field.h); a session's obstacle mask is its count of blocked
// cells (obstacle_cells); an agent's status is "active" or "left".
#pragma once

#include <nlohmann/json.hpp>

#include "dds/topics.h"

namespace bionic::dds {

nlohmann::json ToJson(const msg::SessionConfig& m);
nlohmann::json ToJson(const msg::Measurement& m);
nlohmann::json ToJson(const msg::AgentState& m);
// Without the two layers (estimate and variance, one number per cell each) unless `with_layers`:
// on a 100 × 100 grid they are 20 000 numbers, most of the message.
nlohmann::json ToJson(const msg::MapEstimate& m, bool with_layers = false);
nlohmann::json ToJson(const msg::GoalAssignment& m);
nlohmann::json ToJson(const msg::ServiceStatus& m);

}  // namespace bionic::dds
