// The gateway's state, free of HTTP and DDS: the façade the HTTP layer calls. It holds the
// sessions and agents (registry_records.h) under one lock and applies, in order, the parts that
// each own one rule: session_rules.h (what a session may be, its grid, what a reading must
// satisfy), reading_admission.h (duplicates, in-flight readings, sequence numbers),
// rate_limiter.h (per agent, and joins per session), tokens.h (join and agent tokens) and
// api_views.h (everything shown through the API). It journals accepted readings and keeps what
// the services sent back (maps, goals, every reading of the session). Handlers call it and then
// publish what it put in the Outbox; the DDS pump feeds it. Thread-safe.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <api/v1/bionic_api.pb.h>
#include <bionic/msg/AgentState.h>
#include <bionic/msg/GoalAssignment.h>
#include <bionic/msg/MapEstimate.h>
#include <bionic/msg/Measurement.h>
#include <bionic/msg/ServiceStatus.h>
#include <bionic/msg/SessionConfig.h>

#include "core/mutex.h"
#include "gateway/api_views.h"
#include "gateway/event_hub.h"
#include "gateway/gateway_store.h"
#include "gateway/rate_limiter.h"
#include "gateway/refusals.h"
#include "gateway/registry_records.h"
#include "gateway/tokens.h"
#include "session/kriging_capacity.h"
#include "session/session_spec.h"

namespace bionic::gateway {

namespace api = ::bionic::api::v1;

struct RegistryOptions {
  // "https://192.168.43.10:8443": the join URL's base, as phones reach the laptop.
  std::string public_base_url = "https://localhost:8443";
  std::string admin_token;  // Authorization for everything from off the laptop
  // Authorization for everything on the loopback listener only: what `bionic up` hands the
  // laptop's dashboard (secrets.h). Empty: the loopback listener has no admin but the token.
  std::string laptop_key;
  // Shown as a health warning (not a problem: the gateway works, phones may not reach it).
  std::string join_host_warning;
  // Every session's join token is derived from this key (secrets.h), so the store holds none.
  // Required.
  std::string join_key;
  double rate_per_s = 10.0;  // per agent
  double rate_burst = 20.0;
  // "active" on the dashboard: seen this recently; after it, "gone", when the planner drops it.
  int64_t agent_active_ms = session::kAgentSilenceTimeoutMs;
  int64_t max_reading_age_ms = 7LL * 24 * 3600 * 1000;
  int64_t max_reading_ahead_ms = 10LL * 60 * 1000;
  // An agent that has not posted for this long is announced as having left.
  int64_t agent_silence_ms = session::kAgentSilenceTimeoutMs;
  // The dashboard's "agents" event (every agent, so it grows with the team) is sent at most
  // this often per session for positions and readings; a join is sent at once.
  int64_t agents_event_interval_ms = 1000;

  // Bounds (docs/api.md, "Limits"). Each stays below the DDS history that carries it
  // (dds/qos.h), so that what the gateway accepted can always be published, also after a
  // restart, with room left for simulated sessions and agents on the same domain.
  // Active sessions; ended ones do not count. With max_resident_ended below, SessionConfig
  // holds dds::kMaxSessions (256).
  int max_sessions = 64;
  // An ended session stays whole (in memory and on DDS: readings taken before the end are
  // still taken, a service that starts late still hears of the end) for ended_resident_ms, and
  // for at most the newest max_resident_ended of them; then, once the recorder has all of its
  // readings, it is archived: it leaves DDS and memory, and stays listed, exported and
  // deletable from the store. A reading older than max_reading_age_ms is refused anyway.
  int max_resident_ended = 64;
  int64_t ended_resident_ms = 7LL * 24 * 3600 * 1000;
  int max_agents_per_session = 256;  // dds::kMaxAgentsPerSession
  int max_agents = 2048;             // AgentState holds dds::kMaxAgentInstances (4096)
  int max_readings_per_session = 20000;
  int max_readings = 400000;        // Measurement holds dds::kMaxReadingsPerEntity (500000)
  int64_t max_grid_cells = 250000;  // width × height: 500 × 500, or 1000 × 250
  // What the kriging service can hold (docs/geostatistics.md, "Capacity"): a session is
  // admitted only while every kept session, the running ones at max_readings_per_session and
  // the ended ones at what they hold, leaves room for it at its own bound.
  session::KrigingBudget kriging_budget;
  // Joins per session: a burst for a team scanning the QR code at once, then a steady rate.
  double join_rate_per_s = 2.0;
  double join_burst = 120.0;

  // Whether the options can be used; otherwise false, with "RegistryOptions.<field> …" in *error.
  bool IsValid(std::string* error) const;
};

enum class Role { kAdmin, kJoin, kAgent };

// The hub event that wakes every stream of a session when who may follow it changed (an agent
// revoked, the join token replaced): each checks its token again. Never sent to a client.
inline constexpr const char* kAccessEvent = "access";

// What joins, positions and late readings of an ended session are told (HTTP 410).
inline constexpr const char* kSessionEndedMessage =
    "this session has ended: the laptop closed it (readings taken before the end are kept)";
inline Status SessionEnded() {
  return Status::FailedPrecondition(kSessionEndedMessage).WithTag(kSessionEnded);
}
inline bool IsSessionEnded(const Status& s) { return s.Is(kSessionEnded); }

struct Caller {
  Role role = Role::kJoin;
  std::string agent_id;  // for kAgent
};

// What a handler must publish on DDS after a call.
// A session leaving DDS: the instances the gateway's writers unregister.
struct RetiredSession {
  std::string session_id;
  std::vector<std::string> measurement_ids;
  std::vector<std::string> agent_ids;
};

struct Outbox {
  std::vector<msg::SessionConfig> configs;
  std::vector<msg::AgentState> states;
  std::vector<msg::Measurement> readings;
  std::vector<RetiredSession> retired;
};

struct MeasurementOutcome {
  api::MeasurementResponse response;
  bool created = false;  // false: a duplicate of an earlier post
};

class Registry {
 public:
  static StatusOr<std::unique_ptr<Registry>> Create(GatewayStore* store, EventHub* hub,
                                                    const RegistryOptions& options,
                                                    Outbox* recovered);

  // Who a token (or the loopback connection) is, for `session_id` (empty: no session).
  StatusOr<Caller> Authorize(const std::string& session_id, const std::string& token,
                             bool loopback) const;

  StatusOr<api::CreateSessionResponse> CreateSession(const api::CreateSessionRequest& request,
                                                     int64_t now_ms, Outbox* out);
  api::SessionList ListSessions() const;
  StatusOr<api::Session> GetSession(const std::string& session_id, bool admin) const;
  StatusOr<std::string> JoinUrl(const std::string& session_id) const;
  // Ends a session (once; ending it again answers the same): joins, positions and readings
  // taken after `now_ms` are refused from then on, the SessionConfig goes out inactive (the
  // planner stops, the recorder marks it), and the streams hear the ended session.
  StatusOr<api::Session> EndSession(const std::string& session_id, int64_t now_ms, Outbox* out);
  // Archives the ended sessions past their residency (RegistryOptions::max_resident_ended,
  // ended_resident_ms) whose readings the recorder has all; `out->retired` says what leaves
  // DDS. Call now and then; EndSession calls it too.
  void ArchiveEndedSessions(int64_t now_ms, Outbox* out);
  // Removes an ended session from the gateway: its store rows, and DDS if still there.
  // `confirm` must repeat the id. FailedPrecondition while it runs or while the recorder lacks
  // some of its readings (nothing the phones were told was accepted is dropped by a delete).
  Status DeleteSession(const std::string& session_id, const std::string& confirm, Outbox* out);
  // True while the session runs (NotFound for no such session).
  StatusOr<bool> IsActive(const std::string& session_id) const;
  // When the session ended, 0 while it runs (NotFound for no such session).
  StatusOr<int64_t> EndedAt(const std::string& session_id) const;
  // What the gateway knows of a session for exports: name, variable, unit, people's names.
  struct ExportInfo {
    std::string name, variable, unit;
    int64_t created_ms = 0;
    std::map<std::string, std::string> display_names;  // by agent id
    std::optional<session::SessionSpec> spec;
  };
  StatusOr<ExportInfo> ExportInfoOf(const std::string& session_id) const;
  StatusOr<api::JoinResponse> Join(const std::string& session_id, const api::JoinRequest& request,
                                   int64_t now_ms);
  StatusOr<api::AgentStateResponse> PostState(const std::string& session_id,
                                              const std::string& agent_id,
                                              const api::AgentStateRequest& request, int64_t now_ms,
                                              Outbox* out);
  // Journals an accepted reading (before the caller answers the phone) and puts it in `out`.
  StatusOr<MeasurementOutcome> PostMeasurement(const std::string& session_id,
                                               const std::string& agent_id,
                                               const api::MeasurementRequest& request,
                                               int64_t now_ms, Outbox* out);
  // Too many requests from one agent: ResourceExhausted.
  Status RateLimit(const std::string& session_id, const std::string& agent_id, int64_t now_ms);

  StatusOr<api::Goal> GetGoal(const std::string& session_id, const std::string& agent_id) const;
  StatusOr<msg::MapEstimate> LatestMap(const std::string& session_id) const;
  StatusOr<api::AgentList> Agents(const std::string& session_id, int64_t now_ms) const;
  // The agent's token stops working at once (and after a restart); it is announced as left.
  Status RevokeAgent(const std::string& session_id, const std::string& agent_id, int64_t now_ms,
                     Outbox* out);
  // A new join token; the old one stops working. Returns the new join URL.
  StatusOr<api::CreateSessionResponse> RotateJoinToken(const std::string& session_id);
  StatusOr<api::ReadingList> Readings(const std::string& session_id, uint64_t after,
                                      size_t limit) const;
  StatusOr<std::vector<msg::Measurement>> AllReadings(const std::string& session_id) const;
  // The events a new stream starts with: session, the agent's goal, the map, the agents.
  std::vector<Event> Snapshot(const std::string& session_id, const std::string& agent_id,
                              int64_t now_ms) const;
  // `extra`: limits the caller enforces (connections, event streams), reported alongside.
  api::Health Health(int64_t now_ms, const std::vector<api::Limit>& extra = {}) const;
  // After a restart, republishing what was accepted failed: /healthz says so until it works.
  void set_recovery_problem(const std::string& problem);

  // From DDS.
  void OnMap(const msg::MapEstimate& map);
  void OnGoal(const msg::GoalAssignment& goal);
  // Any reading of a served session (phones', simulated agents', the recorder's mirror).
  // `from_recorder`: the recorder has stored it, so the journal entry is acknowledged.
  void OnReading(const msg::Measurement& m, bool from_recorder);
  // Marks the journal entries the recorder has confirmed since the last call, in one write.
  void FlushAcknowledgments();
  // A service's heartbeat: it is alive, and a recorder that cannot write its store is a
  // problem of the system's health until it can again.
  void OnServiceSeen(const msg::ServiceStatus& status, int64_t now_ms);
  // The newest map held of each resident session (not owned: the gateway publishes no maps),
  // for the heartbeat, so that a kriging service restarted after its store missed maps
  // numbers above what the gateway holds (KrigingSessions::OnMapSeen).
  std::vector<msg::SessionClaim> MapClaims() const;
  // Agents silent for too long: AgentState LEFT to publish.
  void ExpireSilentAgents(int64_t now_ms, Outbox* out);
  // Sends the "agents" events that were held back by agents_event_interval_ms; call often.
  void FlushAgentEvents(int64_t now_ms);

  void set_certificate_sha256(const std::string& fingerprint) EXCLUDES(mutex_) {
    MutexLock lock(&mutex_);
    certificate_sha256_ = fingerprint;
  }
  int64_t started_unix_ms() const { return started_ms_; }

 private:
  Registry(GatewayStore* store, EventHub* hub, const RegistryOptions& options);
  Status Load(Outbox* recovered) REQUIRES(mutex_);
  // Uses the grid and publishes it (the caller stored it first).
  void CommitGrid(SessionRecord* s, const msg::SessionConfig& config, Outbox* out) REQUIRES(mutex_);
  // A centred session's grid from its first fix, stored before anything uses it: a grid that
  // is not on disk would be replaced by another one after a restart.
  Status DefineCentredGrid(SessionRecord* s, double lat_deg, double lon_deg, Outbox* out)
      REQUIRES(mutex_);
  // NotFound for an unknown id; the ended-session refusal for an archived one.
  Status Missing(const std::string& id) const REQUIRES(mutex_);
  const ArchivedSession* FindArchived(const std::string& id) const REQUIRES(mutex_);
  ArchivedSession ArchiveOf(const SessionRecord& s, const StoredCounts& counts) const;
  StatusOr<ArchivedSession> ArchiveOfStored(const StoredSession& stored, int64_t ended_ms,
                                            const StoredCounts& counts) const;
  // Which stored ended sessions start archived: all but the newest resident ones.
  std::set<std::string> ArchivedAtStart(
      const std::vector<std::pair<std::string, int64_t>>& ends) const;
  // What an archived session's exports read.
  StatusOr<std::vector<msg::Measurement>> StoredReadings(const std::string& id) const;
  StatusOr<ExportInfo> StoredExportInfo(const std::string& id) const;
  void ArchiveLocked(int64_t now_ms, Outbox* out) REQUIRES(mutex_);
  // Takes a resident session out of memory; `out->retired` takes it off DDS.
  void Retire(const std::string& id, Outbox* out) REQUIRES(mutex_);
  size_t ActiveCount() const REQUIRES(mutex_);
  size_t AgentCount() const REQUIRES(mutex_);
  size_t ReadingCount() const REQUIRES(mutex_);
  // The most a session's kriging can hold: a running one up to its reading bound, an ended one
  // at what it holds (bytes).
  size_t KrigingBytesOf(const SessionRecord& s) const;
  size_t KrigingBytesCommitted() const REQUIRES(mutex_);
  // Ok when the kriging budget has room for a session of the checked request `r` at its bound.
  Status AdmitKriging(const api::CreateSessionRequest& r) const REQUIRES(mutex_);
  api::Session SessionView(const SessionRecord& s, bool admin) const;
  api::AgentList AgentList(const SessionRecord& s, int64_t now_ms) const;
  // The dashboard's "agents" event: every agent of `s` as AgentView shows it, now if `at_once`
  // or the interval has passed, else at the next FlushAgentEvents after it.
  void PublishAgents(SessionRecord& s, int64_t now_ms, bool at_once) REQUIRES(mutex_);
  void PublishEvent(const std::string& session, const std::string& type, const std::string& agent,
                    bool dashboard_only, const google::protobuf::Message& data);
  SessionRecord* Find(const std::string& id) REQUIRES(mutex_);
  const SessionRecord* Find(const std::string& id) const REQUIRES(mutex_);
  // Session `id` and its agent `agent_id`, or NotFound naming the one that is missing.
  Status FindAgent(const std::string& id, const std::string& agent_id, SessionRecord** session,
                   AgentRecord** agent) REQUIRES(mutex_);

  GatewayStore* store_;
  EventHub* hub_;
  RegistryOptions options_;
  mutable Mutex mutex_;
  // Active, and ended but resident.
  std::map<std::string, SessionRecord> sessions_ GUARDED_BY(mutex_);
  std::map<std::string, ArchivedSession> archived_ GUARDED_BY(mutex_);
  // By "<session>/<agent>", for agents that exist.
  RateLimiter agent_requests_ GUARDED_BY(mutex_);
  // By session: its one join token is shared by the team.
  RateLimiter joins_ GUARDED_BY(mutex_);
  std::map<std::string, int64_t> services_seen_ GUARDED_BY(mutex_);
  // By service id.
  std::map<std::string, std::string> service_problems_ GUARDED_BY(mutex_);
  // (session, measurement id) pairs.
  std::vector<std::pair<std::string, std::string>> acknowledged_ GUARDED_BY(mutex_);
  std::string certificate_sha256_ GUARDED_BY(mutex_);
  std::string admin_hash_ GUARDED_BY(mutex_);
  std::string laptop_hash_ GUARDED_BY(mutex_);
  // The last journal write failed (cleared by the next success).
  std::string journal_problem_ GUARDED_BY(mutex_);
  std::string recovery_problem_ GUARDED_BY(mutex_);
  // DDS readings past a session's bound, not kept.
  uint64_t readings_dropped_ GUARDED_BY(mutex_) = 0;
  int64_t started_ms_;
};

}  // namespace bionic::gateway
