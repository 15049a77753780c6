// The planner service's turn, between the node and PlannerSessions: after a restart, agent
// states and maps are held (in arrival order) until the earlier goals have stopped arriving, so
// no reading is answered twice; agents whose instance or writer went away leave at once; silent
// ones leave after the timeout. Free of DDS endpoints: the node hands it samples' metadata.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <bionic/msg/ServiceStatus.h>

#include "node/instance_tracker.h"
#include "node/sample_meta.h"
#include "node/settle.h"
#include "planner/planner_lanes.h"

namespace bionic::planner {

struct PlannerServiceOptions {
  PlannerSessionsOptions service;
  std::string instance_id = "planner";
  // At start, maps are held until the earlier goals (from the recorder) have stopped arriving
  // for this long, ms, and at most for settle_max_ms, so no reading is answered twice.
  int settle_quiet_ms = 300;
  int settle_max_ms = 3000;
  // Heartbeats (ServiceStatus) every this many ms.
  int status_period_ms = 1000;
  // Each session is planned on a thread of its own (PlannerLanes), and Turn hands out the goals
  // its lanes have made since. False (the default, for tests): Turn plans at once.
  bool background = false;

  bool IsValid(std::string* error) const;
};

class PlannerService {
 public:
  using Clock = std::chrono::steady_clock;
  // `start` begins the settle after a (re)start.
  static StatusOr<std::unique_ptr<PlannerService>> Create(const PlannerServiceOptions& options,
                                                          Clock::time_point start);

  void OnConfig(const msg::SessionConfig& config);
  // A goal another planner (or the recorder's mirror) published: taken up, and the settle
  // waits on.
  void OnGoalSeen(const msg::GoalAssignment& goal, Clock::time_point now);
  // A state (held until settled), or a notification without data: the agent's instance was
  // disposed or its writer died, and it leaves the partition.
  void OnAgentState(node::Received<msg::AgentState>& sample);
  void OnMap(msg::MapEstimate map);
  // The session left DDS (node::SessionDisposed): forgotten, with what was held for it.
  // Returns its agents, whose goal instances the node unregisters.
  std::vector<std::string> OnSessionGone(const std::string& session_id);
  // Writers of AgentState whose liveliness lapsed: every agent they spoke for leaves.
  void OnLostWriters(const std::vector<std::string>& writers);
  // Once settled, answers what was held, in arrival order; expires silent agents.
  std::vector<msg::GoalAssignment> Turn(Clock::time_point now, int64_t now_unix_ms);
  msg::ServiceStatus Heartbeat(const std::string& service_id) const;
  const PlannerLanes& lanes() const { return lanes_; }
  // With `background`: runs on a lane's thread when it has goals, so that the caller's loop
  // comes round to Turn. Set before the first configuration.
  void SetWake(std::function<void()> wake) { wake_ = std::move(wake); }

 private:
  PlannerService(const PlannerServiceOptions& options, Clock::time_point start);

  std::function<void()> wake_;
  PlannerLanes lanes_;
  node::Settle settle_;
  std::vector<msg::AgentState> held_states_;
  std::vector<msg::MapEstimate> held_maps_;
  node::InstanceTracker<std::pair<std::string, std::string>> agents_seen_;  // (session, agent)
};

}  // namespace bionic::planner
