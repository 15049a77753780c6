#include "planner/planner_service.h"

#include <algorithm>

#include "core/log.h"
#include "dds/service_status.h"

namespace bionic::planner {

StatusOr<std::unique_ptr<PlannerService>> PlannerService::Create(
    const PlannerServiceOptions& options, Clock::time_point start) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument(error);
  return std::unique_ptr<PlannerService>(new PlannerService(options, start));
}

bool PlannerServiceOptions::IsValid(std::string* error) const {
  if (!service.IsValid(error)) return false;
  if (settle_quiet_ms < 0 || settle_max_ms < settle_quiet_ms) {
    *error = "PlannerServiceOptions.settle_quiet_ms and settle_max_ms must be 0 ≤ quiet ≤ max";
    return false;
  }
  if (status_period_ms <= 0) {
    *error = "PlannerServiceOptions.status_period_ms must be > 0";
    return false;
  }
  return true;
}

PlannerService::PlannerService(const PlannerServiceOptions& options, Clock::time_point start)
    : lanes_(options.service, options.background,
             [this] {
               if (wake_) wake_();
             }),
      settle_(std::chrono::milliseconds(options.settle_quiet_ms),
              std::chrono::milliseconds(options.settle_max_ms), start) {}

void PlannerService::OnConfig(const msg::SessionConfig& config) { lanes_.OnConfig(config); }

std::vector<std::string> PlannerService::OnSessionGone(const std::string& session_id) {
  const auto of_session = [&](const auto& m) { return m.session_id() == session_id; };
  held_states_.erase(std::remove_if(held_states_.begin(), held_states_.end(), of_session),
                     held_states_.end());
  held_maps_.erase(std::remove_if(held_maps_.begin(), held_maps_.end(), of_session),
                   held_maps_.end());
  return lanes_.Forget(session_id);
}

void PlannerService::OnGoalSeen(const msg::GoalAssignment& goal, Clock::time_point now) {
  lanes_.OnGoalSeen(goal);
  settle_.Touch(now);
}

void PlannerService::OnAgentState(node::Received<msg::AgentState>& sample) {
  if (sample.meta.valid_data) {
    agents_seen_.Seen(sample.meta, {sample.data.session_id(), sample.data.agent_id()});
    held_states_.push_back(std::move(sample.data));
  } else if (auto gone = agents_seen_.Of(sample.meta); gone && !sample.meta.instance_alive) {
    lanes_.OnAgentGone(gone->first, gone->second);  // disposed, or its writer died
  }
}

void PlannerService::OnMap(msg::MapEstimate map) { held_maps_.push_back(std::move(map)); }

void PlannerService::OnLostWriters(const std::vector<std::string>& writers) {
  for (const std::string& writer : writers) {
    for (const auto& [session, agent] : agents_seen_.TakeWriter(writer))
      lanes_.OnAgentGone(session, agent);
  }
}

std::vector<msg::GoalAssignment> PlannerService::Turn(Clock::time_point now, int64_t now_unix_ms) {
  if (settle_.Done(true, now)) {
    for (const msg::AgentState& state : held_states_) lanes_.OnAgentState(state, now_unix_ms);
    for (msg::MapEstimate& map : held_maps_) lanes_.OnMap(std::move(map), now_unix_ms);
    held_states_.clear();
    held_maps_.clear();
  }
  lanes_.ExpireSilent(now_unix_ms);
  return lanes_.TakeGoals();
}

msg::ServiceStatus PlannerService::Heartbeat(const std::string& service_id) const {
  return dds::MakeServiceStatus(service_id, "planner", lanes_.sessions(), lanes_.StatusCounters(),
                                lanes_.LiveAgentsDetail());
}

}  // namespace bionic::planner
