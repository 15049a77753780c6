#include "simagent/simagent_node.h"

#include <chrono>

#include "core/clock.h"
#include "core/log.h"
#include "dds/service_pump.h"

namespace bionic::simagent {

Status RunSimAgentNode(dds::Participant& participant, const SimAgentNodeOptions& options,
                       const std::function<bool()>& stop) {
  if (std::string error; !options.IsValid(&error)) return Status::InvalidArgument(error);
  using Clock = SimAgentService::Clock;
  SimAgentService sim(options, Clock::now());
  Status failed;  // a session that cannot be simulated, or that never appeared
  dds::ServicePump pump(participant);
  auto* readings = pump.MakeWriter<msg::Measurement>();
  auto* states = pump.MakeWriter<msg::AgentState>();
  pump.On<msg::SessionConfig>([&](auto& s) {
    if (s.meta.valid_data && failed.ok()) failed = sim.OnConfig(s.data, NowUnixMs());
  });
  pump.On<msg::GoalAssignment>([&](auto& s) {
    if (s.meta.valid_data) sim.OnGoal(s.data);
  });
  const auto logged = [](const Status& s, const char* what) {
    if (!s.ok()) BIONIC_LOG(Warning) << what << ": " << s.ToString();
  };
  pump.EachTurn([&] {
    if (!sim.started()) {
      if (failed.ok()) failed = sim.CheckStarted(Clock::now());
      return;
    }
    const SimOutput out = sim.Step(Clock::now(), NowUnixMs());
    for (const msg::AgentState& state : out.states) logged(states->Write(state), "state");
    for (const msg::Measurement& m : out.readings) logged(readings->Write(m), "reading");
    // The agents' presence lease (AgentState liveliness) is kept by this process being alive,
    // whatever the simulated pace.
    logged(states->AssertLiveliness(), "keeping the agents' presence");
  });
  BIONIC_RETURN_IF_ERROR(
      pump.Run([&] { return stop() || !failed.ok(); }, std::chrono::milliseconds(options.tick_ms)));
  BIONIC_RETURN_IF_ERROR(failed);
  for (const msg::AgentState& left : sim.Goodbyes(NowUnixMs())) {
    logged(states->Write(left), "a goodbye (the agent leaves by its lease instead)");
  }
  // Best effort at the end: what is not acknowledged by then is lost with this process, and
  // said so.
  logged(states->WaitForAcknowledgments(std::chrono::milliseconds(1000)), "the goodbyes");
  logged(readings->WaitForAcknowledgments(std::chrono::milliseconds(2000)), "the last readings");
  return Status::Ok();
}

}  // namespace bionic::simagent
