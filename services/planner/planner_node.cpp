#include "planner/planner_node.h"

#include <chrono>

#include "core/clock.h"
#include "core/log.h"
#include "dds/service_pump.h"
#include "dds/service_status.h"
#include "session/map_subscription.h"

namespace bionic::planner {

Status RunPlannerNode(dds::Participant& participant, const PlannerServiceOptions& options,
                      const std::function<bool()>& stop) {
  using Clock = PlannerService::Clock;
  // The pump before the service: the service's lanes wake it until they are gone.
  dds::ServicePump pump(participant);
  // Each session is planned on a lane of its own, which wakes the loop when it has goals.
  PlannerServiceOptions node_options = options;
  node_options.background = true;
  auto service = PlannerService::Create(node_options, Clock::now());
  if (!service.ok()) return service.status();
  PlannerService& planner = **service;
  planner.SetWake([&pump] { pump.Wake(); });
  auto* goals = pump.MakeWriter<msg::GoalAssignment>();
  auto* status = pump.MakeWriter<msg::ServiceStatus>();
  if (!pump.status().ok()) return pump.status();
  const std::string service_id = dds::ServiceId(options.instance_id);
  node::InstanceTracker<std::string> sessions_seen;
  pump.On<msg::SessionConfig>([&](auto& s) {
    if (s.meta.valid_data) {
      sessions_seen.Seen(s.meta, s.data.session_id());
      planner.OnConfig(s.data);
    } else if (auto gone = node::SessionDisposed(sessions_seen, s.meta)) {
      msg::GoalAssignment key;
      key.session_id(*gone);
      for (const std::string& agent : planner.OnSessionGone(*gone)) {
        key.agent_id(agent);
        (void)goals->Unregister(key);  // refused for an agent this planner never sent a goal
      }
    }
  });
  pump.On<msg::GoalAssignment>([&](auto& s) {
    if (s.meta.valid_data && !pump.FromOwnWriter(s.meta)) planner.OnGoalSeen(s.data, Clock::now());
  });
  auto* agents = pump.On<msg::AgentState>([&](auto& s) { planner.OnAgentState(s); });
  session::MapAssembler maps;
  session::OnMaps(pump, &maps, [&](const msg::MapEstimate& map, const node::SampleMeta&) {
    planner.OnMap(map);
  });
  pump.EachTurn([&] {
    planner.OnLostWriters(agents->TakeLostWriters());
    for (const msg::GoalAssignment& g : planner.Turn(Clock::now(), NowUnixMs())) {
      if (const Status s = goals->Write(g); !s.ok()) BIONIC_LOG(Error) << "goal: " << s.ToString();
    }
  });
  pump.Every(std::chrono::milliseconds(options.status_period_ms), [&] {
    // A heartbeat DDS refuses is replaced by the next one, a period later.
    (void)status->Write(planner.Heartbeat(service_id));
  });
  BIONIC_LOG(Info) << service_id << " on domain " << participant.options().domain_id;
  BIONIC_RETURN_IF_ERROR(pump.Run(stop));
  BIONIC_LOG(Info) << service_id << " stopping";
  return Status::Ok();
}

}  // namespace bionic::planner
