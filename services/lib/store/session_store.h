// The session store: everything the recorder saw, in SQLite (WAL).
//
//   samples       every sample of every topic: topic, session, key, writer identity, source and
//                 reception timestamps, and the message as JSON
//   sessions      the newest revision of each SessionConfig
//   readings      one row per measurement id published (the first to arrive wins), valid or
//                 not: the services decide what they accept
//   goals         one row per (session, agent, seq)
//   map_versions  one row per map version: count, variogram, producer
//   latest_maps   the newest map of each session, both layers
//   agents        the newest AgentState of each agent
//
// Each typed row keeps the message's CDR bytes too, so it can be republished unchanged.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dds/topics.h"
#include "store/sqlite.h"

namespace bionic::store {

struct SampleRecord {
  std::string topic;
  std::string session_id;
  std::string key;  // the instance key, e.g. "session/agent"
  std::string writer_guid;
  int64_t source_unix_ns = 0;
  int64_t reception_unix_ns = 0;
  std::string json;
};

struct MapVersionRow {
  uint64_t version;
  uint32_t measurement_count;
  int64_t computed_unix_ms;
  std::string model;
  double nugget, psill, range_m;
  bool fitted, provisional;
  std::string producer;
};

struct ReadingRow {
  msg::Measurement reading;
  std::string writer_guid;
  int64_t received_unix_ms;
};

class SessionStore {
 public:
  static StatusOr<SessionStore> Open(const std::string& path, bool read_only = false);

  // A transaction around a batch of writes (the recorder commits once per wake-up).
  Status Begin() { return db_.Exec("BEGIN"); }
  Status Commit() { return db_.Exec("COMMIT"); }

  // Each returns whether a new row was stored (false: already there).
  StatusOr<bool> PutSample(const SampleRecord& sample);
  StatusOr<bool> PutSession(const msg::SessionConfig& config);
  StatusOr<bool> PutReading(const msg::Measurement& reading, const std::string& writer_guid,
                            int64_t received_unix_ms);
  StatusOr<bool> PutGoal(const msg::GoalAssignment& goal);
  StatusOr<bool> PutMap(const msg::MapEstimate& map);
  StatusOr<bool> PutAgent(const msg::AgentState& state);

  StatusOr<std::vector<msg::SessionConfig>> Sessions();
  StatusOr<std::optional<msg::SessionConfig>> Session(const std::string& session_id);
  // In the order they were first stored.
  StatusOr<std::vector<ReadingRow>> Readings(const std::string& session_id);
  StatusOr<std::vector<msg::GoalAssignment>> Goals(const std::string& session_id);
  // The newest goal of each agent.
  StatusOr<std::vector<msg::GoalAssignment>> LatestGoals(const std::string& session_id);
  StatusOr<std::optional<msg::MapEstimate>> LatestMap(const std::string& session_id);
  StatusOr<std::vector<MapVersionRow>> MapVersions(const std::string& session_id);
  StatusOr<std::vector<msg::AgentState>> Agents(const std::string& session_id);
  StatusOr<int64_t> SampleCount(const std::string& topic);

 private:
  explicit SessionStore(Database db) : db_(std::move(db)) {}
  Status CreateSchema();
  Database db_;
};

}  // namespace bionic::store
