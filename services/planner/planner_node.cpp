#include "planner/planner_node.h"

#include <chrono>
#include <map>

#include "core/clock.h"
#include "core/log.h"
#include "dds/service_pump.h"
#include "dds/service_status.h"

namespace bionic::planner {

Status RunPlannerNode(dds::Participant& participant, const PlannerNodeOptions& options,
                      const std::function<bool()>& stop) {
  std::string error;
  if (!options.service.IsValid(&error)) return Status::InvalidArgument(error);
  PlannerSessions sessions(options.service);
  dds::ServicePump pump(participant);
  auto* goals = pump.MakeWriter<msg::GoalAssignment>();
  auto* status = pump.MakeWriter<msg::ServiceStatus>();
  if (!pump.status().ok()) return pump.status();
  const std::string own_writer = goals->guid(), service_id = dds::ServiceId(options.instance_id);
  // Until the goals of an earlier planner are heard, states and maps wait in arrival order.
  dds::Settle settle(std::chrono::milliseconds(options.settle_quiet_ms),
                     std::chrono::milliseconds(options.settle_max_ms));
  std::vector<msg::AgentState> held_states;
  std::vector<msg::MapEstimate> held_maps;
  dds::InstanceTracker<std::pair<std::string, std::string>> agents_seen;  // (session, agent)
  const auto publish = [&](const std::vector<msg::GoalAssignment>& list) {
    for (const msg::GoalAssignment& g : list) {
      if (const Status s = goals->Write(g); !s.ok()) BIONIC_LOG(Error) << "goal: " << s.ToString();
    }
  };
  pump.On<msg::SessionConfig>([&](auto& s) {
    if (!s.meta.valid_data) return;
    if (const Status st = sessions.OnConfig(s.data); !st.ok()) BIONIC_LOG(Warning) << st.ToString();
  });
  pump.On<msg::GoalAssignment>([&](auto& s) {
    if (!s.meta.valid_data || s.meta.writer_guid == own_writer) return;
    sessions.OnGoalSeen(s.data);
    settle.Touch();
  });
  auto* agents = pump.On<msg::AgentState>([&](auto& s) {
    if (s.meta.valid_data) {
      agents_seen.Seen(s.meta, {s.data.session_id(), s.data.agent_id()});
      held_states.push_back(std::move(s.data));
    } else if (auto gone = agents_seen.Of(s.meta); gone && !s.meta.instance_alive) {
      sessions.OnAgentGone(gone->first, gone->second);  // disposed, or its writer died
    }
  });
  pump.On<msg::MapEstimate>([&](auto& s) {
    if (s.meta.valid_data) held_maps.push_back(std::move(s.data));
  });
  pump.EachTurn([&] {
    const int64_t now_ms = NowUnixMs();
    for (const std::string& writer : agents->TakeLostWriters()) {
      for (const auto& [session, agent] : agents_seen.TakeWriter(writer))
        sessions.OnAgentGone(session, agent);
    }
    if (settle.Done()) {
      for (const msg::AgentState& state : held_states)
        publish(sessions.OnAgentState(state, now_ms));
      for (const msg::MapEstimate& map : held_maps) publish(sessions.OnMap(map, now_ms));
      held_states.clear();
      held_maps.clear();
    }
    for (const std::string& gone : sessions.ExpireSilent(now_ms))
      BIONIC_LOG(Info) << "agent " << gone << " went silent and left the partition";
  });
  pump.Every(std::chrono::milliseconds(options.status_period_ms), [&] {
    // A heartbeat DDS refuses is replaced by the next one, a period later.
    (void)status->Write(dds::MakeServiceStatus(service_id, "planner", sessions.sessions(),
                                               sessions.StatusCounters(),
                                               sessions.LiveAgentsDetail()));
  });
  BIONIC_LOG(Info) << service_id << " on domain " << participant.options().domain_id;
  BIONIC_RETURN_IF_ERROR(pump.Run(stop));
  BIONIC_LOG(Info) << service_id << " stopping";
  return Status::Ok();
}

}  // namespace bionic::planner
