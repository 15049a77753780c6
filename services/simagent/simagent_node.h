// Simulated agents on DDS: waits for its session's SessionConfig, then publishes readings and
// AgentState exactly as the gateway would for phones, and follows GoalAssignment
// (the logic is SimAgentService).
#pragma once

#include <functional>

#include "dds/participant.h"
#include "simagent/simagent_service.h"

namespace bionic::simagent {

Status RunSimAgentNode(dds::Participant& participant, const SimAgentNodeOptions& options,
                       const std::function<bool()>& stop);

}  // namespace bionic::simagent
