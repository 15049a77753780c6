// Every session planned on a lane of its own, so that a session whose plans take long (a big
// grid, a flood of readings from many agents) does not hold up the goals of the others: each is
// served in its own time. A lane is a PlannerSessions that holds only its session, fed in the
// order the service hands it work; with `background` it runs that work on a thread of its own,
// and a map still waiting when a newer map of the same session arrives is passed over (the
// newer one answers each agent's newest reading); while the session is heavy (HeavyWork,
// core/thread_priority.h: a piece of work of kHeavySessionWork or more, or many plans back to
// back) its work runs on a second thread of the lowest priority and yields to the others, until
// its plans are short again. Without it (tests) the work runs at once.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <bionic/msg/AgentState.h>
#include <bionic/msg/GoalAssignment.h>
#include <bionic/msg/MapEstimate.h>
#include <bionic/msg/SessionConfig.h>

#include "planner/planner_sessions.h"

namespace bionic::planner {

class PlannerLanes {
 public:
  // `wake` runs on a lane's thread whenever it has goals to take (to wake the service's loop).
  PlannerLanes(const PlannerSessionsOptions& options, bool background, std::function<void()> wake);
  // Finishes the work handed over, then ends the lanes' threads.
  ~PlannerLanes();
  PlannerLanes(const PlannerLanes&) = delete;
  PlannerLanes& operator=(const PlannerLanes&) = delete;

  // As PlannerSessions's, each on the session's lane. A session's first configuration opens
  // its lane; work for a session without one is PlannerSessions's "unknown session".
  void OnConfig(const msg::SessionConfig& config);
  void OnAgentState(const msg::AgentState& state, int64_t now_ms);
  void OnAgentGone(const std::string& session_id, const std::string& agent_id);
  void OnMap(msg::MapEstimate map, int64_t now_ms);
  void OnGoalSeen(const msg::GoalAssignment& goal);
  // Agents silent for longer than the timeout leave (logged by their lane).
  void ExpireSilent(int64_t now_ms);
  // Waits for the session's lane to finish what it was handed, then closes it. Returns the
  // session's agents, whose goal instances the node unregisters.
  std::vector<std::string> Forget(const std::string& session_id);

  // The goals the lanes have made since the last call, each lane's in the order it made them.
  std::vector<msg::GoalAssignment> TakeGoals();
  // Until every lane has done the work handed to it.
  void Drain();

  // As of each lane's last finished piece of work, for the heartbeat and tests.
  std::vector<std::string> sessions() const;
  std::map<std::string, uint64_t> StatusCounters() const;
  std::string LiveAgentsDetail() const;
  std::vector<AgentView> Agents(const std::string& session_id) const;

 private:
  class Lane;
  // A piece of a session's work, and the goals it makes.
  using Work = std::function<std::vector<msg::GoalAssignment>(PlannerSessions&)>;
  static constexpr int64_t kExpiryPeriodMs = 250;
  Lane* LaneOf(const std::string& session_id) const;
  // Runs `work` on the session's lane, or on the lane of sessions without one.
  void Post(const std::string& session_id, Work work, uint64_t map_version = 0);

  PlannerSessionsOptions options_;
  bool background_;
  std::function<void()> wake_;
  // Sessions never configured: their work is counted, nothing more, on the service's thread.
  std::unique_ptr<Lane> unknown_;
  std::map<std::string, std::unique_ptr<Lane>> lanes_;
  int64_t last_expiry_ms_ = 0;
  // What the lanes of forgotten sessions counted, so that the counters only rise.
  std::map<std::string, uint64_t> retired_counters_;
};

}  // namespace bionic::planner
