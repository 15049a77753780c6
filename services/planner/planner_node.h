// The planner service on DDS: SessionConfig, AgentState, MapEstimate (and earlier goals, to
// rebuild after a restart) in; GoalAssignment and ServiceStatus out. The logic is
// PlannerService.
#pragma once

#include <functional>

#include "dds/participant.h"
#include "planner/planner_service.h"

namespace bionic::planner {

Status RunPlannerNode(dds::Participant& participant, const PlannerServiceOptions& options,
                      const std::function<bool()>& stop);

}  // namespace bionic::planner
