#include "simagent/simagent_service.h"

#include "core/log.h"
#include "core/options_check.h"
#include "session/session_spec.h"

namespace bionic::simagent {
namespace {

// Base 36 of the start time: unique per run of this simulator, and short in agent ids.
std::string RunIdFrom(int64_t unix_ms) {
  std::string id;
  for (uint64_t t = static_cast<uint64_t>(unix_ms); t > 0; t /= 36) {
    id.insert(id.begin(), "0123456789abcdefghijklmnopqrstuvwxyz"[t % 36]);
  }
  return id;
}

}  // namespace

bool SimAgentNodeOptions::IsValid(std::string* error) const {
  return OptionsCheck("SimAgentNodeOptions", error)
             .NonEmpty("session_id", session_id)
             .Positive("time_scale", time_scale)
             .Positive("tick_ms", tick_ms)
             .AtLeast("session_timeout_ms", session_timeout_ms, 0)
             .ok() &&
         swarm.IsValid(error);
}

SimAgentService::SimAgentService(const SimAgentNodeOptions& options, Clock::time_point start)
    : options_(options), deadline_(start + std::chrono::milliseconds(options.session_timeout_ms)) {}

Status SimAgentService::OnConfig(const msg::SessionConfig& config, int64_t now_unix_ms) {
  if (swarm_ || config.session_id() != options_.session_id) return Status::Ok();
  StatusOr<session::SessionSpec> spec = session::SpecFromConfig(config);
  if (!spec.ok()) return spec.status();
  SimSwarmOptions swarm_options = options_.swarm;
  if (swarm_options.run_id.empty()) swarm_options.run_id = RunIdFrom(now_unix_ms);
  auto created = SimSwarm::Create(*spec, swarm_options);
  if (!created.ok()) return created.status();
  swarm_ = std::move(created).value();
  BIONIC_LOG(Info) << "simulating " << options_.swarm.agents << " agents in session "
                   << options_.session_id << " at " << options_.time_scale << "× real time";
  return Status::Ok();
}

void SimAgentService::OnGoal(const msg::GoalAssignment& goal) {
  if (swarm_) swarm_->OnGoal(goal);
}

Status SimAgentService::CheckStarted(Clock::time_point now) const {
  if (swarm_ || now <= deadline_) return Status::Ok();
  return Status::DeadlineExceeded("session " + options_.session_id + " did not appear");
}

SimOutput SimAgentService::Step(Clock::time_point now, int64_t now_unix_ms) {
  if (!swarm_) return {};
  // The first step starts the clock: the swarm walks from its first step, not from the start.
  const double dt =
      last_step_ ? std::chrono::duration<double>(now - *last_step_).count() * options_.time_scale
                 : 0.0;
  last_step_ = now;
  return swarm_->Step(dt, now_unix_ms);
}

std::vector<msg::AgentState> SimAgentService::Goodbyes(int64_t now_unix_ms) const {
  std::vector<msg::AgentState> goodbyes;
  if (!swarm_) return goodbyes;
  for (const std::string& id : swarm_->agent_ids()) {
    msg::AgentState left;
    left.session_id(options_.session_id);
    left.agent_id(id);
    left.stamp_unix_ms(now_unix_ms);
    left.status(msg::AGENT_LEFT);
    left.source("simagent");
    goodbyes.push_back(std::move(left));
  }
  return goodbyes;
}

}  // namespace bionic::simagent
