// The planner service's state, free of DDS: per session, the search library, the agents that
// take part and what the planner remembers of each (goal, next cell, route, plans made, the
// last reading it answered), and the newest map. Agents are asynchronous: a map answers every
// agent whose newest reading in it has not been answered yet, each planned from where that
// reading was taken, one after another in agent-id order, each plan seeing the goals, next
// cells and routes just given to the others, so that no two hold the same goal. A session with
// a start rule sends each person who joins to the next free spot of the rule first.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <bionic/msg/AgentState.h>
#include <bionic/msg/GoalAssignment.h>
#include <bionic/msg/MapEstimate.h>
#include <bionic/msg/SessionConfig.h>

#include "search/planner.h"
#include "session/session_spec.h"

namespace bionic::planner {

struct PlannerSessionsOptions {
  // An agent with no news for this long leaves the partition, ms. Simulated agents report
  // every second and phones every few; a process that dies is noticed sooner, by DDS
  // liveliness.
  int64_t agent_timeout_ms = session::kAgentSilenceTimeoutMs;
  // Route cells sent to the agent (for display), the waypoint first.
  size_t route_preview = 64;
  // How agents are kept apart (the study uses the same rules).
  search::TeamRules team;

  bool IsValid(std::string* error) const;
};

struct AgentView {
  std::string agent_id;
  search::Cell cell;
  int64_t last_seen_ms = 0;
  uint64_t goals = 0;
};

class PlannerSessions {
 public:
  explicit PlannerSessions(const PlannerSessionsOptions& options);

  Status OnConfig(const msg::SessionConfig& config);
  // An agent's position and status. Returns a first goal for an agent that joins with none.
  std::vector<msg::GoalAssignment> OnAgentState(const msg::AgentState& state, int64_t now_ms);
  // The agent's DDS writer went away, or it said it left.
  void OnAgentGone(const std::string& session_id, const std::string& agent_id);
  // Answers the map's triggers with one goal each.
  std::vector<msg::GoalAssignment> OnMap(const msg::MapEstimate& map, int64_t now_ms);
  // A goal issued earlier (by this planner before a restart, via the recorder): restores the
  // agent's memory so plans continue where they stopped.
  void OnGoalSeen(const msg::GoalAssignment& goal);
  // Agents silent for longer than the timeout leave; returns "session/agent" of each.
  std::vector<std::string> ExpireSilent(int64_t now_ms);

  // The session left DDS (archived or deleted): forgotten. Returns its agents, whose goal
  // instances the node unregisters.
  std::vector<std::string> Forget(const std::string& session_id);

  std::vector<AgentView> Agents(const std::string& session_id) const;
  // The weights the session's next plan uses: the current-goal weight follows the agents that
  // take part now (SessionSpec::WeightsFor). Unknown session: the defaults.
  search::SbsWeights WeightsNow(const std::string& session_id) const;
  std::vector<std::string> sessions() const;
  const std::map<std::string, uint64_t>& counters() const { return counters_; }
  // counters() and "live_agents" (over all sessions), for the heartbeat.
  std::map<std::string, uint64_t> StatusCounters() const;
  // "s-1=3 s-2=1": each session's live agents, for the heartbeat's detail.
  std::string LiveAgentsDetail() const;

 private:
  struct Agent {
    search::Cell cell;
    // Where it stands, in cell units (col + 0.5, row + 0.5 is the centre of `cell`).
    double x = 0.5, y = 0.5;
    std::optional<search::Cell> next;  // the waypoint it was last sent to
    std::vector<search::Cell> route;   // the rest of that route, after the waypoint
    int64_t last_seen_ms = 0;
    bool alive = false;
    search::AgentMemory memory;
    uint64_t seq = 0;                 // goals issued
    uint32_t answered_agent_seq = 0;  // the newest reading answered
    uint32_t readings = 0;
    uint32_t gone_at_seq = 0;                // its newest reading when it left
    std::optional<search::Cell> start_spot;  // the start spot it was given (SessionConfig.start)
  };
  struct Session {
    session::SessionSpec spec;
    std::map<double, std::unique_ptr<search::Planner>> planners;  // by current-goal weight
    std::map<std::string, Agent> agents;
    std::vector<double> estimate, variance;
    uint64_t map_version = 0;
    // The start rule's spots (SessionConfig.start), laid out once per configuration: each costs
    // a pass over the grid.
    std::vector<search::Cell> start_spots;
  };

  // The first of the session's start spots that no other agent was given, if the session has
  // start spots and one is left.
  std::optional<search::Cell> FreeStartSpot(const Session& s, const std::string& agent_id) const;
  // Moves the agent to a position in metres (local frame); false when it is off the free cells.
  bool Place(const Session& s, double east_m, double north_m, Agent* agent);
  // Plans the agent's next goal, or sends it to `start_spot` (its first goal) when given.
  StatusOr<msg::GoalAssignment> PlanFor(Session* s, const std::string& agent_id, Agent* agent,
                                        const std::string& for_measurement, uint32_t for_seq,
                                        int64_t now_ms,
                                        std::optional<search::Cell> start_spot = std::nullopt);
  search::Planner* PlannerFor(Session* s, int live_agents);
  void Count(const std::string& name) { ++counters_[name]; }

  PlannerSessionsOptions options_;
  std::map<std::string, Session> sessions_;
  // Sessions whose strategy is external: another participant plans them.
  std::set<std::string> planned_elsewhere_;
  std::map<std::string, uint64_t> counters_;
};

}  // namespace bionic::planner
