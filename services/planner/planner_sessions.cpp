#include "planner/planner_sessions.h"

#include <algorithm>
#include <cmath>

#include "core/log.h"
#include "core/random.h"
#include "dds/strategy_field.h"
#include "geostat/proxy_maps.h"

namespace bionic::planner {

bool PlannerSessionsOptions::IsValid(std::string* error) const {
  if (agent_timeout_ms < 100) {
    *error = "PlannerSessionsOptions.agent_timeout_ms must be at least 100";
    return false;
  }
  if (route_preview < 1) {
    *error = "PlannerSessionsOptions.route_preview must be at least 1";
    return false;
  }
  return true;
}

PlannerSessions::PlannerSessions(const PlannerSessionsOptions& options) : options_(options) {}

std::vector<std::string> PlannerSessions::sessions() const {
  std::vector<std::string> out;
  for (const auto& [id, s] : sessions_) out.push_back(id);
  return out;
}

std::vector<AgentView> PlannerSessions::Agents(const std::string& session_id) const {
  std::vector<AgentView> out;
  auto found = sessions_.find(session_id);
  if (found == sessions_.end()) return out;
  for (const auto& [id, a] : found->second.agents) {
    if (a.alive) out.push_back({id, a.cell, a.last_seen_ms, a.seq});
  }
  return out;
}

search::SbsWeights PlannerSessions::WeightsNow(const std::string& session_id) const {
  auto found = sessions_.find(session_id);
  if (found == sessions_.end()) return search::SbsWeights{};
  return found->second.spec.WeightsFor(static_cast<int>(Agents(session_id).size()));
}

Status PlannerSessions::OnConfig(const msg::SessionConfig& config) {
  StatusOr<session::SessionSpec> spec = session::SpecFromConfig(config);
  if (!spec.ok()) {
    Count("rejected_config");
    return spec.status().WithContext("session " + config.session_id());
  }
  if (search::FindStrategy(spec->strategy)->external) {
    // Planned by another DDS participant (docs/extending.md): this planner stays silent.
    planned_elsewhere_.insert(spec->session_id);
    sessions_.erase(spec->session_id);
    return Status::Ok();
  }
  planned_elsewhere_.erase(spec->session_id);
  Session& s = sessions_[spec->session_id];
  if (s.spec.session_id == spec->session_id && spec->revision < s.spec.revision) {
    return Status::Ok();
  }
  const bool geometry_changed = s.spec.grid.width != spec->grid.width ||
                                s.spec.grid.height != spec->grid.height ||
                                s.spec.obstacles.blocked != spec->obstacles.blocked;
  s.spec = *spec;
  s.planners.clear();
  s.start_spots.clear();
  if (const std::optional<search::StartRule> rule = s.spec.StartSpots()) {
    // Seeded by the session, so a restarted planner lays out the same spots.
    StatusOr<std::vector<search::Cell>> spots =
        search::StartCells(*rule, s.spec.obstacles, s.spec.start_team_size,
                           session::ShardOf(s.spec.session_id, 0xFFFFFFFFu));
    if (spots.ok()) s.start_spots = std::move(spots).value();
  }
  if (geometry_changed) {
    s.estimate.clear();
    s.variance.clear();
  }
  return Status::Ok();
}

std::vector<std::string> PlannerSessions::Forget(const std::string& session_id) {
  std::vector<std::string> agents;
  planned_elsewhere_.erase(session_id);
  auto found = sessions_.find(session_id);
  if (found == sessions_.end()) return agents;
  for (const auto& [id, agent] : found->second.agents) agents.push_back(id);
  sessions_.erase(found);
  return agents;
}

bool PlannerSessions::Place(const Session& s, double east_m, double north_m, Agent* agent) {
  int col, row;
  if (!std::isfinite(east_m) || !std::isfinite(north_m) ||
      !s.spec.grid.CellOf(east_m, north_m, &col, &row) || s.spec.obstacles.Blocked(col, row)) {
    return false;
  }
  agent->cell = {col, row};
  agent->x = (east_m - s.spec.grid.origin_x_m) / s.spec.grid.cell_size_m;
  agent->y = (north_m - s.spec.grid.origin_y_m) / s.spec.grid.cell_size_m;
  return true;
}

search::Planner* PlannerSessions::PlannerFor(Session* s, int live_agents) {
  const search::SbsWeights weights = s->spec.WeightsFor(live_agents);
  // One planner per current-goal weight for strategies that use it; one in all for the others,
  // which keep what they have laid out (a survey design) while the team changes.
  const search::StrategyInfo* info = search::FindStrategy(s->spec.strategy);
  auto& slot =
      s->planners[info != nullptr && info->uses_weights ? weights.prefer_current_goal : 0.0];
  if (!slot) {
    search::PlannerOptions options;
    options.obstacles = s->spec.obstacles;
    options.strategy = s->spec.strategy;
    options.weights = weights;
    options.spiral_steps = s->spec.reading_budget > 0 ? static_cast<int>(s->spec.reading_budget)
                                                      : static_cast<int>(s->spec.grid.cells() / 12);
    options.steps_per_agent = static_cast<int>(s->spec.reading_budget);
    options.team = options_.team;
    auto planner = search::Planner::Create(options);
    if (!planner.ok()) {
      BIONIC_LOG(Error) << "session " << s->spec.session_id << ": " << planner.status().ToString();
      return nullptr;
    }
    slot = std::move(planner).value();
  }
  return slot.get();
}

std::optional<search::Cell> PlannerSessions::FreeStartSpot(const Session& s,
                                                           const std::string& agent_id) const {
  for (const search::Cell& spot : s.start_spots) {
    bool given = false;
    for (const auto& [id, a] : s.agents) given |= id != agent_id && a.start_spot == spot;
    if (!given) return spot;
  }
  return std::nullopt;
}

StatusOr<msg::GoalAssignment> PlannerSessions::PlanFor(Session* s, const std::string& agent_id,
                                                       Agent* agent,
                                                       const std::string& for_measurement,
                                                       uint32_t for_seq, int64_t now_ms,
                                                       std::optional<search::Cell> start_spot) {
  // Live agents in a fixed order, each with what the planner last told it; the planned one
  // plans from its own latest position.
  search::Team team;
  size_t self = 0;
  for (const auto& [id, a] : s->agents) {
    if (!a.alive) continue;
    if (id == agent_id) self = team.size();
    search::TeamMember m;
    m.seed.cell = a.cell;
    m.seed.x = a.x;
    m.seed.y = a.y;
    m.seed.id = id;
    m.goal = a.memory.goal;
    if (a.next && *a.next != a.cell) m.next = a.next;
    m.route = a.route;
    team.push_back(std::move(m));
  }
  search::Planner* planner = PlannerFor(s, static_cast<int>(team.size()));
  if (planner == nullptr) return Status::Internal("no planner for session " + s->spec.session_id);
  std::vector<double> proxy_estimate, proxy_variance;
  search::MapView map{&s->estimate, &s->variance};
  if (s->estimate.size() != s->spec.grid.cells()) {
    // No map yet: plan as before the first reading, with distances as the uncertainty.
    geostat::ProxyMaps(s->spec.obstacles.width, s->spec.obstacles.height, {}, &proxy_estimate,
                       &proxy_variance);
    map = {&proxy_estimate, &proxy_variance};
  }
  StatusOr<search::AgentPlan> plan = search::AgentPlan{};
  if (start_spot) {
    // The start spot is the first measurement: the waypoint and the goal.
    plan->next = plan->goal = *start_spot;
    plan->route = {*start_spot};
    agent->memory.goal = *start_spot;
    agent->start_spot = *start_spot;
  } else {
    plan = planner->Plan(self, team, map, &agent->memory);
    if (!plan.ok()) return plan.status();
  }
  agent->next = plan->next;
  agent->route.assign(plan->route.begin() + (plan->route.empty() ? 0 : 1), plan->route.end());
  msg::GoalAssignment goal;
  goal.session_id(s->spec.session_id);
  goal.agent_id(agent_id);
  goal.seq(++agent->seq);
  goal.map_version(s->map_version);
  goal.for_measurement_id(for_measurement);
  goal.for_agent_seq(for_seq);
  goal.issued_unix_ms(now_ms);
  dds::SetStrategy(s->spec.strategy, &goal);
  const LatLon waypoint = s->spec.CellCentre(plan->next.col, plan->next.row);
  goal.waypoint().col(plan->next.col);
  goal.waypoint().row(plan->next.row);
  goal.waypoint_lat_deg(waypoint.lat_deg);
  goal.waypoint_lon_deg(waypoint.lon_deg);
  const LatLon target = s->spec.CellCentre(plan->goal.col, plan->goal.row);
  goal.goal().col(plan->goal.col);
  goal.goal().row(plan->goal.row);
  goal.goal_lat_deg(target.lat_deg);
  goal.goal_lon_deg(target.lon_deg);
  for (size_t i = 0; i < plan->route.size() && i < options_.route_preview; ++i) {
    msg::GridCell c;
    c.col(plan->route[i].col);
    c.row(plan->route[i].row);
    goal.route().push_back(c);
  }
  goal.finished(s->spec.reading_budget > 0 && for_seq >= s->spec.reading_budget);
  goal.start_spot(start_spot.has_value());
  Count("goals_issued");
  return goal;
}

std::vector<msg::GoalAssignment> PlannerSessions::OnAgentState(const msg::AgentState& state,
                                                               int64_t now_ms) {
  std::vector<msg::GoalAssignment> goals;
  auto found = sessions_.find(state.session_id());
  if (found == sessions_.end()) {
    if (!planned_elsewhere_.count(state.session_id())) Count("agent_state_unknown_session");
    return goals;
  }
  Session& s = found->second;
  if (state.status() == msg::AGENT_LEFT) {
    OnAgentGone(state.session_id(), state.agent_id());
    return goals;
  }
  // An ended session (the laptop closed it) gets no more goals.
  if (!s.spec.active) {
    Count("agent_state_ended_session");
    return goals;
  }
  Agent placed;
  if (!Place(s, state.position().east_m(), state.position().north_m(), &placed)) {
    Count("agent_state_outside_grid");
    return goals;
  }
  Agent& a = s.agents[state.agent_id()];
  const bool joining = !a.alive;
  a.alive = true;
  a.last_seen_ms = now_ms;
  a.cell = placed.cell;
  a.x = placed.x;
  a.y = placed.y;
  a.readings = std::max(a.readings, state.readings());
  if (a.memory.seed == 1)
    a.memory.seed = Random::Derive(std::hash<std::string>{}(state.agent_id()), 7);
  if (joining) {
    Count("agents_joined");
    BIONIC_LOG(Info) << "session " << s.spec.session_id << ": agent " << state.agent_id()
                     << " joined at (" << a.cell.col << ", " << a.cell.row << ")";
    // A first goal, so a new phone shows an arrow before its first reading: its start spot when
    // the session has them, else a plan from where it stands.
    if (a.seq == 0) {
      auto goal = PlanFor(&s, state.agent_id(), &a, "", 0, now_ms,
                          a.readings == 0 ? FreeStartSpot(s, state.agent_id()) : std::nullopt);
      if (goal.ok()) goals.push_back(*goal);
    }
  }
  return goals;
}

void PlannerSessions::OnAgentGone(const std::string& session_id, const std::string& agent_id) {
  auto found = sessions_.find(session_id);
  if (found == sessions_.end()) return;
  auto agent = found->second.agents.find(agent_id);
  if (agent == found->second.agents.end() || !agent->second.alive) return;
  agent->second.alive = false;
  agent->second.gone_at_seq = std::max(agent->second.answered_agent_seq, agent->second.readings);
  Count("agents_left");
  BIONIC_LOG(Info) << "session " << session_id << ": agent " << agent_id << " left the partition";
}

std::vector<std::string> PlannerSessions::ExpireSilent(int64_t now_ms) {
  std::vector<std::string> gone;
  for (auto& [sid, s] : sessions_) {
    for (auto& [aid, a] : s.agents) {
      if (a.alive && now_ms - a.last_seen_ms > options_.agent_timeout_ms) {
        a.alive = false;
        Count("agents_timed_out");
        gone.push_back(sid + "/" + aid);
      }
    }
  }
  return gone;
}

void PlannerSessions::OnGoalSeen(const msg::GoalAssignment& goal) {
  auto found = sessions_.find(goal.session_id());
  if (found == sessions_.end()) return;
  Agent& a = found->second.agents[goal.agent_id()];
  if (goal.seq() <= a.seq) return;
  a.seq = goal.seq();
  a.answered_agent_seq = std::max(a.answered_agent_seq, goal.for_agent_seq());
  a.memory.goal = search::Cell{goal.goal().col(), goal.goal().row()};
  if (goal.start_spot()) a.start_spot = a.memory.goal;
  a.memory.steps = static_cast<int>(goal.seq());
  a.next = search::Cell{goal.waypoint().col(), goal.waypoint().row()};
  a.route.clear();
  for (size_t i = 1; i < goal.route().size(); ++i) {
    a.route.push_back({goal.route()[i].col(), goal.route()[i].row()});
  }
}

std::vector<msg::GoalAssignment> PlannerSessions::OnMap(const msg::MapEstimate& map,
                                                        int64_t now_ms) {
  std::vector<msg::GoalAssignment> goals;
  auto found = sessions_.find(map.session_id());
  if (found == sessions_.end()) {
    if (!planned_elsewhere_.count(map.session_id())) Count("map_unknown_session");
    return goals;
  }
  Session& s = found->second;
  if (!s.spec.active) {
    Count("map_ended_session");
    return goals;
  }
  const size_t cells = s.spec.grid.cells();
  if (map.version() <= s.map_version) return goals;  // an older or repeated map
  if (map.width_cells() != static_cast<uint32_t>(s.spec.grid.width) ||
      map.height_cells() != static_cast<uint32_t>(s.spec.grid.height) ||
      map.estimate().size() != cells || map.variance().size() != cells) {
    Count("map_wrong_size");
    return goals;
  }
  s.map_version = map.version();
  s.estimate = map.estimate();
  s.variance = map.variance();
  // First every answered agent moves to where its reading was taken, then each is planned in
  // turn (agent-id order), so that every plan sees the others' newest positions and the goals
  // just given to the ones before it.
  std::vector<std::pair<std::string, const msg::MapTrigger*>> to_answer;
  for (const msg::MapTrigger& t : map.triggers()) {
    if (!s.spec.grid.Contains(t.col(), t.row()) || s.spec.obstacles.Blocked(t.col(), t.row()))
      continue;
    // The reading's position, where it agrees with its cell (maps stored before positions
    // were sent carry only the cell).
    Agent placed;
    if (!Place(s, t.east_m(), t.north_m(), &placed) || placed.cell.col != t.col() ||
        placed.cell.row != t.row()) {
      placed.cell = {t.col(), t.row()};
      placed.x = t.col() + 0.5;
      placed.y = t.row() + 0.5;
    }
    // Answered already (by this planner, or before a restart): neither news nor life.
    auto known = s.agents.find(t.agent_id());
    if (known != s.agents.end() && t.agent_seq() <= known->second.answered_agent_seq) continue;
    // A reading is a sign of life: an agent that sends one takes part, even if it was dropped
    // for silence or never announced itself (a replay, a phone that slept).
    Agent& a = s.agents[t.agent_id()];
    if (!a.alive) {
      // Readings it sent before leaving, still on their way, do not bring it back.
      if (t.agent_seq() <= a.gone_at_seq) {
        Count("trigger_for_absent_agent");
        continue;
      }
      a.alive = true;
      Count("agents_joined_by_reading");
      if (a.memory.seed == 1)
        a.memory.seed = Random::Derive(std::hash<std::string>{}(t.agent_id()), 7);
    }
    a.cell = placed.cell;
    a.x = placed.x;
    a.y = placed.y;
    a.answered_agent_seq = t.agent_seq();
    a.readings = std::max(a.readings, t.agent_seq());
    a.last_seen_ms = now_ms;
    to_answer.push_back({t.agent_id(), &t});
  }
  std::sort(to_answer.begin(), to_answer.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [agent_id, t] : to_answer) {
    auto goal =
        PlanFor(&s, agent_id, &s.agents[agent_id], t->measurement_id(), t->agent_seq(), now_ms);
    if (goal.ok()) {
      goals.push_back(*goal);
    } else {
      Count("planning_errors");
      BIONIC_LOG(Error) << "planning for " << agent_id << ": " << goal.status().ToString();
    }
  }
  return goals;
}

std::map<std::string, uint64_t> PlannerSessions::StatusCounters() const {
  std::map<std::string, uint64_t> counters = counters_;
  counters["live_agents"] = 0;
  for (const std::string& id : sessions()) counters["live_agents"] += Agents(id).size();
  return counters;
}

std::string PlannerSessions::LiveAgentsDetail() const {
  std::string detail;
  for (const std::string& id : sessions()) {
    detail += (detail.empty() ? "" : " ") + id + "=" + std::to_string(Agents(id).size());
  }
  return detail;
}

}  // namespace bionic::planner
