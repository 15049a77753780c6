#include "recorder/recorder.h"

#include "core/log.h"
#include "core/options_check.h"
#include "dds/json_codec.h"
#include "dds/service_status.h"

namespace bionic::recorder {

bool RecorderOptions::IsValid(std::string* error) const {
  return OptionsCheck("RecorderOptions", error)
      .NonEmpty("store_path", store_path)
      .NonEmpty("instance_id", instance_id)
      .Positive("status_period_ms", status_period_ms)
      .ok();
}

msg::ServiceStatus Recorder::Heartbeat(const std::string& service_id,
                                       const std::string& store_path) const {
  std::map<std::string, uint64_t> counters = counters_;
  counters["store_failing"] = store_failing_ ? 1 : 0;
  return dds::MakeServiceStatus(service_id, "recorder", {}, counters,
                                store_path + (problem_.empty() ? "" : "; ") + problem_);
}
namespace {

// Per topic: its name in the samples table, the session and key of a sample, the typed row
// (a Put* of the store returning whether the row is new, and the counter of new rows), and
// whether a stored sample is mirrored.
template <typename T>
struct RecordRule;

template <>
struct RecordRule<msg::SessionConfig> {
  static constexpr const char* kTopic = "SessionConfig";
  static constexpr const char* kCounter = "sessions_stored";
  static std::string Session(const msg::SessionConfig& c) { return c.session_id(); }
  static std::string Key(const msg::SessionConfig& c) { return c.session_id(); }
  static StatusOr<bool> Put(store::SessionStore& db, const msg::SessionConfig& c,
                            const SampleOrigin&) {
    return db.PutSession(c);
  }
  // Mirrored when new: a late joiner gets it from here once the original writer is gone.
  static bool Mirror(bool is_new) { return is_new; }
};

template <>
struct RecordRule<msg::Measurement> {
  static constexpr const char* kTopic = "Measurement";
  static constexpr const char* kCounter = "readings_stored";
  static std::string Session(const msg::Measurement& m) { return m.session_id(); }
  static std::string Key(const msg::Measurement& m) {
    return m.session_id() + "/" + m.measurement_id();
  }
  static StatusOr<bool> Put(store::SessionStore& db, const msg::Measurement& m,
                            const SampleOrigin& origin) {
    return db.PutReading(m, origin.writer_guid, origin.reception_unix_ns / 1000000);
  }
  // Mirrored when new, and again when the store already had it: a gateway republishes only
  // readings it never heard back from here (a restart, an acknowledgment lost to a full
  // disk), and this answer is what confirms them.
  static bool Mirror(bool) { return true; }
};

template <>
struct RecordRule<msg::MapEstimate> {
  static constexpr const char* kTopic = "MapEstimate";
  static constexpr const char* kCounter = "map_versions_stored";
  static std::string Session(const msg::MapEstimate& m) { return m.session_id(); }
  static std::string Key(const msg::MapEstimate& m) { return m.session_id(); }
  static StatusOr<bool> Put(store::SessionStore& db, const msg::MapEstimate& m,
                            const SampleOrigin&) {
    return db.PutMap(m);
  }
  static bool Mirror(bool is_new) { return is_new; }
};

template <>
struct RecordRule<msg::GoalAssignment> {
  static constexpr const char* kTopic = "GoalAssignment";
  static constexpr const char* kCounter = "goals_stored";
  static std::string Session(const msg::GoalAssignment& g) { return g.session_id(); }
  static std::string Key(const msg::GoalAssignment& g) {
    return g.session_id() + "/" + g.agent_id();
  }
  static StatusOr<bool> Put(store::SessionStore& db, const msg::GoalAssignment& g,
                            const SampleOrigin&) {
    return db.PutGoal(g);
  }
  static bool Mirror(bool is_new) { return is_new; }
};

template <>
struct RecordRule<msg::AgentState> {
  static constexpr const char* kTopic = "AgentState";
  static constexpr const char* kCounter = "agent_states_stored";
  static std::string Session(const msg::AgentState& a) { return a.session_id(); }
  static std::string Key(const msg::AgentState& a) { return a.session_id() + "/" + a.agent_id(); }
  static StatusOr<bool> Put(store::SessionStore& db, const msg::AgentState& a,
                            const SampleOrigin&) {
    return db.PutAgent(a);
  }
  // Presence rides on the phones' own writers (liveliness): nothing to mirror.
  static bool Mirror(bool) { return false; }
};

template <>
struct RecordRule<msg::ServiceStatus> {
  static constexpr const char* kTopic = "ServiceStatus";
  static constexpr const char* kCounter = nullptr;  // only the raw sample is kept
  static std::string Session(const msg::ServiceStatus&) { return ""; }
  static std::string Key(const msg::ServiceStatus& s) { return s.service_id(); }
  static StatusOr<bool> Put(store::SessionStore&, const msg::ServiceStatus&, const SampleOrigin&) {
    return false;
  }
  static bool Mirror(bool) { return false; }
};

}  // namespace

template <typename T>
void Recorder::StoreRaw(const T& sample, const SampleOrigin& origin) {
  using Rule = RecordRule<T>;
  store::SampleRecord record;
  record.topic = Rule::kTopic;
  record.session_id = Rule::Session(sample);
  record.key = Rule::Key(sample);
  record.writer_guid = origin.writer_guid;
  record.source_unix_ns = origin.source_unix_ns;
  record.reception_unix_ns = origin.reception_unix_ns;
  record.json = dds::ToJson(sample).dump();
  const StatusOr<bool> stored = db_->PutSample(record);
  if (!stored.ok())
    return Failed("store_errors", std::string("storing a ") + Rule::kTopic, stored.status());
  if (*stored) ++counters_[std::string("samples_") + Rule::kTopic];
}

template <typename T>
bool Recorder::Record(const T& sample, const SampleOrigin& origin) {
  using Rule = RecordRule<T>;
  if (!in_transaction_) {
    if (const Status begun = db_->Begin(); !begun.ok()) {
      Failed("store_errors", std::string("storing a ") + Rule::kTopic, begun);
      return false;
    }
    in_transaction_ = true;
  }
  StoreRaw(sample, origin);
  if (Rule::kCounter == nullptr) return false;
  const StatusOr<bool> stored = Rule::Put(*db_, sample, origin);
  if (!stored.ok()) {
    Failed("store_errors", std::string("storing ") + Rule::kTopic + " " + Rule::Key(sample),
           stored.status());
    return false;
  }
  if (*stored) ++counters_[Rule::kCounter];
  return Rule::Mirror(*stored);
}

template bool Recorder::Record(const msg::SessionConfig&, const SampleOrigin&);
template bool Recorder::Record(const msg::Measurement&, const SampleOrigin&);
template bool Recorder::Record(const msg::MapEstimate&, const SampleOrigin&);
template bool Recorder::Record(const msg::GoalAssignment&, const SampleOrigin&);
template bool Recorder::Record(const msg::AgentState&, const SampleOrigin&);
template bool Recorder::Record(const msg::ServiceStatus&, const SampleOrigin&);

StatusOr<Recorder::StoredState> Recorder::ActiveSessions() {
  StoredState state;
  auto sessions = db_->Sessions();
  if (!sessions.ok()) return sessions.status();
  for (const msg::SessionConfig& config : *sessions) {
    if (!config.active()) continue;
    state.configs.push_back(config);
    auto rows = db_->Readings(config.session_id());
    if (!rows.ok()) return rows.status();
    for (const store::ReadingRow& row : *rows) state.readings.push_back(row.reading);
    auto goals = db_->LatestGoals(config.session_id());
    if (!goals.ok()) return goals.status();
    state.goals.insert(state.goals.end(), goals->begin(), goals->end());
    auto map = db_->LatestMap(config.session_id());
    if (!map.ok()) return map.status();
    if (map->has_value()) state.maps.push_back(**map);
    BIONIC_LOG(Info) << "republished session " << config.session_id() << ": " << rows->size()
                     << " readings, " << goals->size() << " goals";
  }
  counters_["republished_readings"] += state.readings.size();
  return state;
}

StatusOr<Recorder::Mirrored> Recorder::MirroredOf(const std::string& session_id) {
  Mirrored out;
  auto rows = db_->Readings(session_id);
  if (!rows.ok()) return rows.status();
  for (const store::ReadingRow& row : *rows) {
    out.measurement_ids.push_back(row.reading.measurement_id());
  }
  auto goals = db_->LatestGoals(session_id);
  if (!goals.ok()) return goals.status();
  for (const msg::GoalAssignment& g : *goals) out.goal_agents.push_back(g.agent_id());
  return out;
}

void Recorder::MirrorFailed(const char* topic, const Status& status) {
  Failed("mirror_errors", std::string("mirroring a ") + topic, status);
}

Status Recorder::Flush() {
  if (!in_transaction_) return Status::Ok();
  in_transaction_ = false;
  const Status committed = db_->Commit();
  if (!committed.ok()) {
    Failed("store_errors", "committing", committed);
  } else if (!failed_in_transaction_) {
    store_failing_ = false;  // a whole batch went in: the store takes writes again
  }
  failed_in_transaction_ = false;
  return committed;
}

void Recorder::Failed(const char* counter, const std::string& what, const Status& status) {
  ++counters_[counter];
  if (std::string(counter) == "store_errors") store_failing_ = failed_in_transaction_ = true;
  const std::string problem = what + ": " + status.ToString();
  // Once per kind of failure, not once per sample: a full disk fails every one of them.
  const bool news = status.ToString() != last_status_;
  problem_ = problem;
  last_status_ = status.ToString();
  if (news) BIONIC_LOG(Error) << problem_;
}

}  // namespace bionic::recorder
