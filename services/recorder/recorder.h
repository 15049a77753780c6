// The recorder's logic, free of DDS: every sample of every topic goes into the session store
// (the raw sample and, for the typed topics, its row), and what is stored is mirrored onto the
// recorder's own writers (the node's part). One rule per topic (RecordRule below) says which
// typed row a sample makes and whether it is mirrored; every store and mirror result is
// checked, counted and kept as the newest problem, which the heartbeat reports.
#pragma once

#include <bionic/msg/AgentState.h>
#include <bionic/msg/GoalAssignment.h>
#include <bionic/msg/MapEstimate.h>
#include <bionic/msg/Measurement.h>
#include <bionic/msg/ServiceStatus.h>
#include <bionic/msg/SessionConfig.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/status.h"
#include "store/session_store.h"

namespace bionic::recorder {

struct RecorderOptions {
  std::string store_path;  // SQLite file, created when missing
  std::string instance_id = "recorder";
  int status_period_ms = 1000;  // heartbeats (ServiceStatus) every this many ms
  // Republish the stored state of active sessions at start (off for a read-only mirror).
  bool republish = true;

  // Whether the options can be used; otherwise false, with "RecorderOptions.<field> …" in *error.
  bool IsValid(std::string* error) const;
};

// Where a sample came from, as DDS reports it.
struct SampleOrigin {
  std::string writer_guid;
  int64_t source_unix_ns = 0;     // the writer's clock
  int64_t reception_unix_ns = 0;  // ours
};

class Recorder {
 public:
  explicit Recorder(store::SessionStore* db) : db_(db) {}

  // Stores `sample` (raw and typed); true when the node should mirror it onto its own writer
  // of that topic. A failure is counted ("store_errors") and kept as problem(), never thrown
  // away: the sample's raw record and typed row are independent, so one failing does not stop
  // the other.
  template <typename T>
  bool Record(const T& sample, const SampleOrigin& origin);

  // What the recorder republishes at start: every active session's configuration and
  // readings, each agent's latest goal and the newest map.
  struct StoredState {
    std::vector<msg::SessionConfig> configs;
    std::vector<msg::Measurement> readings;
    std::vector<msg::GoalAssignment> goals;
    std::vector<msg::MapEstimate> maps;
  };
  StatusOr<StoredState> ActiveSessions();
  // ActiveSessions through the recorder's writers (anything with `Status Write(const T&)`):
  // configurations first, then readings, goals and maps, the order a restarted service
  // rebuilds in.
  template <typename Configs, typename Readings, typename Goals, typename Maps>
  Status Republish(Configs& c, Readings& r, Goals& g, Maps& m) {
    StatusOr<StoredState> state = ActiveSessions();
    if (!state.ok()) return state.status();
    for (const auto& x : state->configs) BIONIC_RETURN_IF_ERROR(c.Write(x));
    for (const auto& x : state->readings) BIONIC_RETURN_IF_ERROR(r.Write(x));
    for (const auto& x : state->goals) BIONIC_RETURN_IF_ERROR(g.Write(x));
    for (const auto& x : state->maps) BIONIC_RETURN_IF_ERROR(m.Write(x));
    return Status::Ok();
  }

  // What the recorder's writers may hold of a session (its readings, its agents' goals), to
  // unregister once the session leaves DDS: the store keeps it, the writers need not.
  struct Mirrored {
    std::vector<std::string> measurement_ids;
    std::vector<std::string> goal_agents;
  };
  StatusOr<Mirrored> MirroredOf(const std::string& session_id);

  // The node could not mirror a stored sample: counted ("mirror_errors") and kept.
  void MirrorFailed(const char* topic, const Status& status);

  // The samples recorded since the last Flush are one transaction (Record opens it): a
  // burst of readings costs one fsync. A failed commit is returned (and counted).
  Status Flush();

  const std::map<std::string, uint64_t>& counters() const { return counters_; }
  // The newest failure ("" while there was none), for the heartbeat's detail.
  const std::string& problem() const { return problem_; }
  // The heartbeat: the counters, "store_failing" (1 from a failed store write until a commit
  // succeeds), and the store's path with the newest problem as its detail.
  msg::ServiceStatus Heartbeat(const std::string& service_id, const std::string& store_path) const;

 private:
  template <typename T>
  void StoreRaw(const T& sample, const SampleOrigin& origin);
  void Failed(const char* counter, const std::string& what, const Status& status);

  store::SessionStore* db_;
  bool in_transaction_ = false;
  std::map<std::string, uint64_t> counters_;
  std::string problem_;
  std::string last_status_;  // of problem_, to log each kind of failure once
  bool store_failing_ = false;
  bool failed_in_transaction_ = false;  // a store write of the open batch failed
};

}  // namespace bionic::recorder
