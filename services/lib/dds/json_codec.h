// The DDS messages as JSON: what the recorder stores for every sample, what `bionic echo` and
// the exports print. Field names follow the IDL.
#pragma once

#include <nlohmann/json.hpp>

#include "dds/topics.h"

namespace bionic::dds {

nlohmann::json ToJson(const msg::SessionConfig& m);
nlohmann::json ToJson(const msg::Measurement& m);
nlohmann::json ToJson(const msg::AgentState& m);
// Without the two layers unless `with_layers` (160 kB of numbers on a 100 × 100 grid).
nlohmann::json ToJson(const msg::MapEstimate& m, bool with_layers = false);
nlohmann::json ToJson(const msg::GoalAssignment& m);
nlohmann::json ToJson(const msg::ServiceStatus& m);

}  // namespace bionic::dds
