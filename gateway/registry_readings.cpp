// The registry's readings and what the services send back: admitting and journaling a phone's
// reading, the readings list, the recorder's confirmations, maps, goals, the streams' first
// events and the gateway's health.
#include <algorithm>
#include <cmath>

#include "core/log.h"
#include "gateway/registry.h"
#include "gateway/session_rules.h"

namespace bionic::gateway {

StatusOr<MeasurementOutcome> Registry::PostMeasurement(const std::string& id,
                                                       const std::string& agent_id,
                                                       const api::MeasurementRequest& r,
                                                       int64_t now_ms, Outbox* out) {
  BIONIC_RETURN_IF_ERROR(
      CheckReadingRequest(r, now_ms, {options_.max_reading_age_ms, options_.max_reading_ahead_ms}));
  MutexLock lock(&mutex_);
  SessionRecord* s = nullptr;
  AgentRecord* agent = nullptr;
  BIONIC_RETURN_IF_ERROR(FindAgent(id, agent_id, &s, &agent));
  const std::string measurement_id = agent_id + ":" + r.reading_id();
  const std::string hash = ReadingAdmission::ContentHash(r);
  auto earlier = s->admission.Check(measurement_id, r.reading_id(), hash);
  if (!earlier.ok()) return earlier.status();
  if (*earlier) {
    MeasurementOutcome outcome;
    outcome.response.set_accepted(true);
    outcome.response.set_duplicate(true);
    outcome.response.set_reading_id(r.reading_id());
    outcome.response.set_agent_seq((*earlier)->agent_seq);
    if (agent->goal) *outcome.response.mutable_goal() = GoalView(*agent->goal);
    return outcome;
  }
  // A reading taken before the end (waiting in an outbox) is still taken; a later one is not.
  if (s->ended_ms != 0 && (r.taken_unix_ms() > s->ended_ms || !s->spec)) {
    return SessionEnded();
  }
  BIONIC_RETURN_IF_ERROR(BelowBound(s->readings.size(), options_.max_readings_per_session,
                                    &Status::FailedPrecondition,
                                    "this session holds the most readings it can"));
  BIONIC_RETURN_IF_ERROR(BelowBound(ReadingCount(), options_.max_readings,
                                    &Status::FailedPrecondition,
                                    "the gateway holds the most readings it can"));
  // A reading with a coarse fix is refused before it could place a centred grid.
  BIONIC_RETURN_IF_ERROR(CheckAccuracy(r.fix(), s->request.max_gps_accuracy_m()));
  if (!s->spec) {
    BIONIC_RETURN_IF_ERROR(DefineCentredGrid(s, r.fix().lat_deg(), r.fix().lon_deg(), out));
  }
  session::SessionSpec spec = *s->spec;
  spec.active = true;  // checked above: an ended session still takes what was taken before
  // Numbered once it is taken (Reserve below).
  msg::Measurement m = MeasurementMessage(id, agent_id, r, /*agent_seq=*/0, now_ms, spec);
  int col = -1, row = -1;
  BIONIC_RETURN_IF_ERROR(
      RejectionStatus(session::CheckReading(spec, m, &col, &row), spec, s->request.unit()));
  m.position().col(col);
  m.position().row(row);
  m.agent_seq(s->admission.Reserve(measurement_id, agent_id));
  // Journal first: once the phone hears "accepted", the reading survives anything. Without the
  // lock, so that phones posting at the same moment share one disk sync.
  lock.Unlock();
  auto journaled = store_->Journal(m, hash);
  lock.Lock();
  // An ended session can be archived (or deleted) meanwhile: find it again.
  s = Find(id);
  agent = nullptr;
  if (s != nullptr) {
    auto found = s->agents.find(agent_id);
    if (found != s->agents.end()) agent = &found->second;
  }
  if (!journaled.ok()) {
    if (s != nullptr) s->admission.Abort(measurement_id, agent_id, m.agent_seq());
    journal_problem_ = "the journal cannot be written: " + journaled.status().message();
    return Status::Unavailable("journal: " + journaled.status().message());
  }
  journal_problem_.clear();
  if (agent == nullptr) {
    // On disk, so accepted; it goes to the recorder, and the archive has it from the journal.
    out->readings.push_back(m);
    MeasurementOutcome outcome;
    outcome.created = true;
    outcome.response.set_accepted(true);
    outcome.response.set_reading_id(r.reading_id());
    outcome.response.set_agent_seq(m.agent_seq());
    return outcome;
  }
  AgentRecord& a = *agent;
  s->admission.Commit(measurement_id, agent_id, hash, m.agent_seq());
  a.last_seen_ms = now_ms;
  a.fix = r.fix();
  a.has_fix = true;
  s->reading_index[measurement_id] = s->readings.size();
  s->readings.push_back(m);
  out->readings.push_back(m);
  out->states.push_back(StateMessage(*s, a, now_ms));
  MeasurementOutcome outcome;
  outcome.created = true;
  outcome.response.set_accepted(true);
  outcome.response.set_reading_id(r.reading_id());
  outcome.response.set_agent_seq(m.agent_seq());
  if (a.goal) *outcome.response.mutable_goal() = GoalView(*a.goal);
  // The phone's own fix and channels, as it sent them (the sample holds NaN for a missing one).
  api::Reading reading = ReadingView(m, s->readings.size());
  *reading.mutable_fix() = r.fix();
  *reading.mutable_sensor() = r.sensor();
  PublishEvent(id, "reading", "", true, reading);
  PublishAgents(*s, now_ms, /*at_once=*/false);
  return outcome;
}

StatusOr<api::ReadingList> Registry::Readings(const std::string& id, uint64_t after,
                                              size_t limit) const {
  MutexLock lock(&mutex_);
  const SessionRecord* s = Find(id);
  std::vector<msg::Measurement> stored;
  if (s == nullptr) {
    if (FindArchived(id) == nullptr) return Missing(id);
    auto readings = StoredReadings(id);
    if (!readings.ok()) return readings.status();
    stored = std::move(readings).value();
  }
  const std::vector<msg::Measurement>& readings = s == nullptr ? stored : s->readings;
  api::ReadingList list;
  uint64_t index = after;
  for (size_t i = after; i < readings.size() && static_cast<size_t>(list.readings_size()) < limit;
       ++i) {
    *list.add_readings() = ReadingView(readings[i], i + 1);
    index = i + 1;
  }
  list.set_next_after(index);
  return list;
}

StatusOr<std::vector<msg::Measurement>> Registry::AllReadings(const std::string& id) const {
  MutexLock lock(&mutex_);
  const SessionRecord* s = Find(id);
  if (s == nullptr) {
    if (FindArchived(id) != nullptr) return StoredReadings(id);
    return Missing(id);
  }
  return s->readings;
}

void Registry::OnReading(const msg::Measurement& m, bool from_recorder) {
  MutexLock lock(&mutex_);
  SessionRecord* s = Find(m.session_id());
  if (s == nullptr) {
    // A journaled reading of an archived session, republished at the start, has now arrived.
    if (from_recorder && FindArchived(m.session_id()) != nullptr) {
      acknowledged_.emplace_back(m.session_id(), m.measurement_id());
    }
    return;
  }
  if (from_recorder && s->agents.count(m.agent_id())) {
    acknowledged_.emplace_back(m.session_id(), m.measurement_id());
  }
  if (s->reading_index.count(m.measurement_id())) return;
  if (s->readings.size() >= static_cast<size_t>(options_.max_readings_per_session)) {
    ++readings_dropped_;
    return;
  }
  s->reading_index[m.measurement_id()] = s->readings.size();
  s->readings.push_back(m);
}

void Registry::FlushAcknowledgments() {
  std::vector<std::pair<std::string, std::string>> batch;
  {
    MutexLock lock(&mutex_);
    batch.swap(acknowledged_);
  }
  // Outside the lock: phones' posts need not wait for this write. Should it fail, the entries
  // stay unacknowledged and are only published once more after a restart.
  const Status marked = store_->MarkAcknowledged(batch);
  if (!marked.ok()) BIONIC_LOG(Warning) << "journal: " << marked.ToString();
}

void Registry::OnMap(const msg::MapEstimate& map) {
  MutexLock lock(&mutex_);
  SessionRecord* s = Find(map.session_id());
  if (s == nullptr || !s->spec) return;
  if (s->map && map.version() <= s->map->version()) return;
  if (map.estimate().size() != s->spec->grid.cells()) return;
  s->map = map;
  s->map_summary = MapSummaryOf(*s->spec, map, s->readings);
  if (s->ended_ms != 0) {
    // A reading taken before the end arrived late: the export keeps the newest map.
    const Status kept = store_->PutFinalMap(map);
    if (!kept.ok())
      BIONIC_LOG(Warning) << "storing session " << s->id << "'s map: " << kept.ToString();
  }
  PublishEvent(s->id, "map", "", false, s->map_summary);
}

void Registry::OnGoal(const msg::GoalAssignment& goal) {
  MutexLock lock(&mutex_);
  SessionRecord* s = Find(goal.session_id());
  if (s == nullptr) return;
  auto a = s->agents.find(goal.agent_id());
  if (a == s->agents.end() || !s->spec) return;
  if (a->second.goal && goal.seq() <= a->second.goal->seq()) return;
  // Goals may come from a planner outside the project (docs/extending.md): one that sends a
  // phone off the grid is dropped, and a cell without its WGS84 centre gets it here.
  const session::SessionSpec& spec = *s->spec;
  const auto inside = [&](const msg::GridCell& c) {
    return c.col() >= 0 && c.row() >= 0 && c.col() < spec.grid.width && c.row() < spec.grid.height;
  };
  if (!inside(goal.waypoint()) || !inside(goal.goal())) {
    BIONIC_LOG(Warning) << "session " << s->id << ": a goal for " << goal.agent_id()
                        << " outside the grid was dropped";
    return;
  }
  msg::GoalAssignment kept = goal;
  const auto centre = [&](const msg::GridCell& c, double* lat, double* lon) {
    if (std::isfinite(*lat) && std::isfinite(*lon) && !(*lat == 0.0 && *lon == 0.0)) return;
    const LatLon at = spec.CellCentre(c.col(), c.row());
    *lat = at.lat_deg;
    *lon = at.lon_deg;
  };
  centre(kept.waypoint(), &kept.waypoint_lat_deg(), &kept.waypoint_lon_deg());
  centre(kept.goal(), &kept.goal_lat_deg(), &kept.goal_lon_deg());
  auto& route = kept.route();
  route.erase(std::remove_if(route.begin(), route.end(),
                             [&](const msg::GridCell& c) { return !inside(c); }),
              route.end());
  a->second.goal = kept;
  PublishEvent(s->id, "goal", goal.agent_id(), false, GoalView(kept));
}

StatusOr<api::Goal> Registry::GetGoal(const std::string& id, const std::string& agent_id) const {
  MutexLock lock(&mutex_);
  const SessionRecord* s = Find(id);
  if (s == nullptr) return Missing(id);
  auto a = s->agents.find(agent_id);
  if (a == s->agents.end()) return Status::NotFound("no agent '" + agent_id + "'");
  if (!a->second.goal) return Status::NotFound("no goal yet");
  return GoalView(*a->second.goal);
}

StatusOr<msg::MapEstimate> Registry::LatestMap(const std::string& id) const {
  MutexLock lock(&mutex_);
  const SessionRecord* s = Find(id);
  if (s == nullptr && FindArchived(id) == nullptr) return Missing(id);
  if (s != nullptr && s->map) return *s->map;
  if (s != nullptr && s->ended_ms == 0) return Status::NotFound("no map yet");
  // An ended session's map outlives the services' memory of it.
  auto kept = store_->FinalMap(id);
  if (!kept.ok()) return kept.status();
  if (!kept->has_value()) return Status::NotFound("no map yet");
  return **kept;
}

std::vector<Event> Registry::Snapshot(const std::string& id, const std::string& agent_id,
                                      int64_t now_ms) const {
  MutexLock lock(&mutex_);
  std::vector<Event> events;
  const SessionRecord* s = Find(id);
  if (s == nullptr) return events;
  events.push_back({0, id, "session", "", false, ToApiJson(SessionView(*s, false))});
  if (!agent_id.empty()) {
    auto a = s->agents.find(agent_id);
    if (a != s->agents.end() && a->second.goal) {
      events.push_back({0, id, "goal", agent_id, false, ToApiJson(GoalView(*a->second.goal))});
    }
  }
  if (s->map) events.push_back({0, id, "map", "", false, ToApiJson(s->map_summary)});
  if (agent_id.empty()) {
    events.push_back({0, id, "agents", "", true, ToApiJson(AgentList(*s, now_ms))});
  }
  return events;
}

std::vector<msg::SessionClaim> Registry::MapClaims() const {
  MutexLock lock(&mutex_);
  std::vector<msg::SessionClaim> claims;
  for (const auto& [id, s] : sessions_) {
    if (!s.map) continue;
    msg::SessionClaim c;
    c.session_id(id);
    c.owned(false);
    c.map_version(s.map->version());
    c.measurement_count(s.map->measurement_count());
    claims.push_back(c);
  }
  return claims;
}

void Registry::OnServiceSeen(const msg::ServiceStatus& status, int64_t now_ms) {
  MutexLock lock(&mutex_);
  services_seen_[status.kind()] = now_ms;
  bool failing = false;
  for (const msg::Counter& c : status.counters()) {
    failing = failing || (c.name() == "store_failing" && c.value() != 0);
  }
  if (failing) {
    service_problems_[status.service_id()] =
        status.service_id() + " cannot write its store (" + status.detail() +
        "): readings are kept in the gateway's journal until it can";
  } else {
    service_problems_.erase(status.service_id());
  }
  // Sessions the gateway did not admit (published on DDS by others) can still fill the kriging
  // service: what it reports holding is checked against the same budget.
  uint64_t held = 0;
  for (const msg::SessionLoad& load : status.loads()) held += load.memory_bytes();
  const std::string memory_key = status.service_id() + " memory";
  if (held > options_.kriging_budget.memory_bytes()) {
    service_problems_[memory_key] = status.service_id() + " holds " +
                                    std::to_string(session::MibOf(held)) +
                                    " MiB for its sessions, more than the kriging budget of " +
                                    std::to_string(options_.kriging_budget.memory_mib) + " MiB";
  } else {
    service_problems_.erase(memory_key);
  }
}

void Registry::set_recovery_problem(const std::string& problem) {
  MutexLock lock(&mutex_);
  recovery_problem_ = problem;
}

api::Health Registry::Health(int64_t now_ms, const std::vector<api::Limit>& extra) const {
  MutexLock lock(&mutex_);
  api::Health h;
  h.set_version("0.1.0");
  h.set_uptime_s((now_ms - started_ms_) / 1000);
  h.set_sessions(static_cast<uint32_t>(ActiveCount()));
  auto limit = [&h](const std::string& name, uint64_t used, uint64_t max) {
    api::Limit* l = h.add_limits();
    l->set_name(name);
    l->set_used(static_cast<uint32_t>(used));
    l->set_max(static_cast<uint32_t>(max));
  };
  limit("sessions", ActiveCount(), options_.max_sessions);
  limit("agents", AgentCount(), options_.max_agents);
  limit("readings", ReadingCount(), options_.max_readings);
  size_t fullest = 0;
  for (const auto& [id, s] : sessions_) fullest = std::max(fullest, s.readings.size());
  limit("readingsInOneSession", fullest, options_.max_readings_per_session);
  limit("krigingMemoryMb", session::MibOf(KrigingBytesCommitted()),
        options_.kriging_budget.memory_mib);
  for (const api::Limit& l : extra) *h.add_limits() = l;
  for (const api::Limit& l : h.limits()) {
    if (l.max() > 0 && l.used() >= l.max()) {
      h.add_problems(l.name() + ": the limit of " + std::to_string(l.max()) +
                     " is reached; more are refused");
    }
  }
  if (!journal_problem_.empty()) h.add_problems(journal_problem_);
  if (!recovery_problem_.empty()) h.add_problems(recovery_problem_);
  for (const auto& [id, problem] : service_problems_) h.add_problems(problem);
  if (readings_dropped_ > 0) {
    h.add_problems(std::to_string(readings_dropped_) +
                   " readings from DDS were not kept: their session had the most readings it "
                   "can hold");
  }
  for (const char* kind : {"kriging", "planner", "recorder"}) {
    auto seen = services_seen_.find(kind);
    if (seen == services_seen_.end() || now_ms - seen->second > 5000) {
      h.add_problems(std::string("no ") + kind + " service heard from on DDS in the last 5 s");
    }
  }
  auto pending = store_->PendingCount();
  if (pending.ok()) h.set_journal_pending(static_cast<uint32_t>(*pending));
  h.set_status(h.problems_size() == 0 ? "ok" : "degraded");
  if (!options_.join_host_warning.empty()) h.add_warnings(options_.join_host_warning);
  h.set_certificate_sha256(certificate_sha256_);
  return h;
}

}  // namespace bionic::gateway
