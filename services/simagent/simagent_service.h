// The simulated agents' side of the loop, free of DDS: it waits for its session's
// configuration, then steps the swarm on the wall clock scaled to simulated time, so that its
// readings and AgentState come out exactly as the gateway's do for phones, and it follows the
// goals it is given. The node (simagent_node.cpp) only carries samples in and out.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <bionic/msg/AgentState.h>
#include <bionic/msg/GoalAssignment.h>
#include <bionic/msg/SessionConfig.h>

#include "core/status.h"
#include "simagent/sim_swarm.h"

namespace bionic::simagent {

struct SimAgentNodeOptions {
  std::string session_id;
  SimSwarmOptions swarm;
  // Simulated seconds per wall second: 1 walks in real time; tests and demos run faster.
  double time_scale = 1.0;
  // The longest wait between two steps of the swarm, ms (a goal arriving wakes it sooner).
  int tick_ms = 50;
  // Give up when the session's configuration has not arrived after this long, ms.
  int session_timeout_ms = 30000;

  // Whether the options can be used; otherwise false, with "SimAgentNodeOptions.<field> …" (or
  // the swarm's own message) in *error.
  bool IsValid(std::string* error) const;
};

class SimAgentService {
 public:
  using Clock = std::chrono::steady_clock;

  // `start` begins the wait for the session's configuration.
  SimAgentService(const SimAgentNodeOptions& options, Clock::time_point start);

  // The first configuration of the session starts the swarm (a run id from `now_unix_ms`
  // unless the options give one); later ones and other sessions' change nothing. An error
  // when the configuration cannot be simulated.
  Status OnConfig(const msg::SessionConfig& config, int64_t now_unix_ms);
  void OnGoal(const msg::GoalAssignment& goal);

  bool started() const { return swarm_ != nullptr; }
  // DeadlineExceeded once the session has not appeared within the timeout.
  Status CheckStarted(Clock::time_point now) const;
  // What the agents did since the last step (nothing before the start).
  SimOutput Step(Clock::time_point now, int64_t now_unix_ms);
  // One AGENT_LEFT per agent, so the planner drops them at once rather than at the lease's end.
  std::vector<msg::AgentState> Goodbyes(int64_t now_unix_ms) const;

 private:
  SimAgentNodeOptions options_;
  Clock::time_point deadline_;
  std::optional<Clock::time_point> last_step_;
  std::unique_ptr<SimSwarm> swarm_;
};

}  // namespace bionic::simagent
