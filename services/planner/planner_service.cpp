#include "planner/planner_service.h"

#include <algorithm>

#include "core/log.h"
#include "dds/service_status.h"

namespace bionic::planner {

StatusOr<std::unique_ptr<PlannerService>> PlannerService::Create(const PlannerNodeOptions& options,
                                                                 Clock::time_point start) {
  std::string error;
  if (!options.service.IsValid(&error)) return Status::InvalidArgument(error);
  if (options.settle_quiet_ms < 0 || options.settle_max_ms < options.settle_quiet_ms) {
    return Status::InvalidArgument("planner settle times must be 0 ≤ quiet ≤ max ms");
  }
  if (options.status_period_ms <= 0) {
    return Status::InvalidArgument("planner status period must be > 0 ms");
  }
  return std::unique_ptr<PlannerService>(new PlannerService(options, start));
}

PlannerService::PlannerService(const PlannerNodeOptions& options, Clock::time_point start)
    : sessions_(options.service),
      settle_(std::chrono::milliseconds(options.settle_quiet_ms),
              std::chrono::milliseconds(options.settle_max_ms), start) {}

void PlannerService::OnConfig(const msg::SessionConfig& config) {
  if (const Status s = sessions_.OnConfig(config); !s.ok()) BIONIC_LOG(Warning) << s.ToString();
}

std::vector<std::string> PlannerService::OnSessionGone(const std::string& session_id) {
  const auto of_session = [&](const auto& m) { return m.session_id() == session_id; };
  held_states_.erase(std::remove_if(held_states_.begin(), held_states_.end(), of_session),
                     held_states_.end());
  held_maps_.erase(std::remove_if(held_maps_.begin(), held_maps_.end(), of_session),
                   held_maps_.end());
  return sessions_.Forget(session_id);
}

void PlannerService::OnGoalSeen(const msg::GoalAssignment& goal, Clock::time_point now) {
  sessions_.OnGoalSeen(goal);
  settle_.Touch(now);
}

void PlannerService::OnAgentState(dds::Received<msg::AgentState>& sample) {
  if (sample.meta.valid_data) {
    agents_seen_.Seen(sample.meta, {sample.data.session_id(), sample.data.agent_id()});
    held_states_.push_back(std::move(sample.data));
  } else if (auto gone = agents_seen_.Of(sample.meta); gone && !sample.meta.instance_alive) {
    sessions_.OnAgentGone(gone->first, gone->second);  // disposed, or its writer died
  }
}

void PlannerService::OnMap(msg::MapEstimate map) { held_maps_.push_back(std::move(map)); }

void PlannerService::OnLostWriters(const std::vector<std::string>& writers) {
  for (const std::string& writer : writers) {
    for (const auto& [session, agent] : agents_seen_.TakeWriter(writer))
      sessions_.OnAgentGone(session, agent);
  }
}

std::vector<msg::GoalAssignment> PlannerService::Turn(Clock::time_point now, int64_t now_unix_ms) {
  std::vector<msg::GoalAssignment> goals;
  const auto add = [&goals](std::vector<msg::GoalAssignment> more) {
    for (msg::GoalAssignment& g : more) goals.push_back(std::move(g));
  };
  if (settle_.Done(true, now)) {
    for (const msg::AgentState& state : held_states_)
      add(sessions_.OnAgentState(state, now_unix_ms));
    for (const msg::MapEstimate& map : held_maps_) add(sessions_.OnMap(map, now_unix_ms));
    held_states_.clear();
    held_maps_.clear();
  }
  for (const std::string& gone : sessions_.ExpireSilent(now_unix_ms))
    BIONIC_LOG(Info) << "agent " << gone << " went silent and left the partition";
  return goals;
}

msg::ServiceStatus PlannerService::Heartbeat(const std::string& service_id) const {
  return dds::MakeServiceStatus(service_id, "planner", sessions_.sessions(),
                                sessions_.StatusCounters(), sessions_.LiveAgentsDetail());
}

}  // namespace bionic::planner
