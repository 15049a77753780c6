#include "simagent/simagent_node.h"

#include <chrono>

#include "core/clock.h"
#include "core/log.h"
#include "dds/wakeup.h"

namespace bionic::simagent {

Status RunSimAgentNode(dds::Participant& participant, const SimAgentNodeOptions& options,
                       const std::function<bool()>& stop) {
  if (options.session_id.empty()) return Status::InvalidArgument("simagent needs --session");
  if (!(options.time_scale > 0)) return Status::InvalidArgument("--time-scale must be > 0");
  auto configs = participant.CreateReader<msg::SessionConfig>();
  auto goals = participant.CreateReader<msg::GoalAssignment>();
  auto readings = participant.CreateWriter<msg::Measurement>();
  auto states = participant.CreateWriter<msg::AgentState>();
  for (const Status& s : {configs.status(), goals.status(), readings.status(), states.status()}) {
    BIONIC_RETURN_IF_ERROR(s);
  }
  dds::Wakeup wakeup;
  (*configs)->SetDataCallback(wakeup.Callback());

  // The session first.
  std::unique_ptr<SimSwarm> swarm;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(options.session_timeout_ms);
  while (!swarm && !stop()) {
    if (std::chrono::steady_clock::now() > deadline) {
      return Status::DeadlineExceeded("session " + options.session_id + " did not appear");
    }
    wakeup.Wait(std::chrono::milliseconds(100));
    for (auto& s : (*configs)->Take()) {
      if (!s.meta.valid_data || s.data.session_id() != options.session_id) continue;
      StatusOr<session::SessionSpec> spec = session::SpecFromConfig(s.data);
      if (!spec.ok()) return spec.status();
      SimSwarmOptions swarm_options = options.swarm;
      // A run id from the start time, in base 36: unique per run of this simulator.
      if (swarm_options.run_id.empty()) {
        for (uint64_t t = static_cast<uint64_t>(NowUnixMs()); t > 0; t /= 36) {
          swarm_options.run_id.insert(swarm_options.run_id.begin(),
                                      "0123456789abcdefghijklmnopqrstuvwxyz"[t % 36]);
        }
      }
      auto created = SimSwarm::Create(*spec, swarm_options);
      if (!created.ok()) return created.status();
      swarm = std::move(created).value();
    }
  }
  if (!swarm) return Status::Ok();
  BIONIC_LOG(Info) << "simulating " << options.swarm.agents << " agents in session "
                   << options.session_id << " at " << options.time_scale << "× real time";

  using Clock = std::chrono::steady_clock;
  auto last = Clock::now();
  while (!stop()) {
    wakeup.Wait(std::chrono::milliseconds(options.tick_ms));
    for (auto& s : (*goals)->Take()) {
      if (s.meta.valid_data) swarm->OnGoal(s.data);
    }
    const auto now = Clock::now();
    const double dt = std::chrono::duration<double>(now - last).count() * options.time_scale;
    last = now;
    const SimOutput out = swarm->Step(dt, NowUnixMs());
    for (const msg::AgentState& state : out.states) {
      const Status s = (*states)->Write(state);
      if (!s.ok()) BIONIC_LOG(Error) << s.ToString();
    }
    for (const msg::Measurement& m : out.readings) {
      const Status s = (*readings)->Write(m);
      if (!s.ok()) BIONIC_LOG(Error) << s.ToString();
    }
    // The agents' presence lease (AgentState liveliness) is kept by this process being alive,
    // whatever the simulated pace.
    if (const Status alive = (*states)->AssertLiveliness(); !alive.ok()) {
      BIONIC_LOG(Warning) << "keeping the agents' presence: " << alive.ToString();
    }
  }
  // Say goodbye, so the planner drops the agents at once rather than at the lease's end.
  for (const std::string& id : swarm->agent_ids()) {
    msg::AgentState left;
    left.session_id(options.session_id);
    left.agent_id(id);
    left.stamp_unix_ms(NowUnixMs());
    left.status(msg::AGENT_LEFT);
    left.source("simagent");
    if (const Status s = (*states)->Write(left); !s.ok()) {
      BIONIC_LOG(Warning) << id << " leaves by its lease instead: " << s.ToString();
    }
  }
  // Best effort at the end: what is not acknowledged by then is lost with this process, and
  // said so.
  if (const Status s = (*states)->WaitForAcknowledgments(std::chrono::milliseconds(1000));
      !s.ok()) {
    BIONIC_LOG(Warning) << "the goodbyes were not all acknowledged: " << s.ToString();
  }
  if (const Status s = (*readings)->WaitForAcknowledgments(std::chrono::milliseconds(2000));
      !s.ok()) {
    BIONIC_LOG(Warning) << "the last readings were not all acknowledged: " << s.ToString();
  }
  return Status::Ok();
}

}  // namespace bionic::simagent
