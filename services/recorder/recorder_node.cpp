#include "recorder/recorder_node.h"

#include <chrono>
#include <map>
#include <set>

#include "core/clock.h"
#include "core/log.h"
#include "dds/json_codec.h"
#include "dds/service_status.h"
#include "dds/wakeup.h"
#include "store/session_store.h"

namespace bionic::recorder {
namespace {

// Per topic: store the sample, then its typed row.
template <typename T>
Status Record(store::SessionStore& db, const char* topic, const dds::Received<T>& sample,
              const std::string& session_id, const std::string& key, const nlohmann::json& json,
              std::map<std::string, uint64_t>* counters) {
  store::SampleRecord record;
  record.topic = topic;
  record.session_id = session_id;
  record.key = key;
  record.writer_guid = sample.meta.writer_guid;
  record.source_unix_ns = sample.meta.source_unix_ns;
  record.reception_unix_ns = sample.meta.reception_unix_ns;
  record.json = json.dump();
  StatusOr<bool> stored = db.PutSample(record);
  if (!stored.ok()) return stored.status();
  if (*stored) ++(*counters)[std::string("samples_") + topic];
  return Status::Ok();
}

void Tally(const StatusOr<bool>& result, const char* name,
           std::map<std::string, uint64_t>* counters, Status* first_error) {
  if (!result.ok()) {
    if (first_error->ok()) *first_error = result.status();
    return;
  }
  if (*result) ++(*counters)[name];
}

}  // namespace

bool RecorderOptions::IsValid(std::string* error) const {
  if (store_path.empty()) {
    *error = "recorder store_path must be set (--store)";
    return false;
  }
  return true;
}

Status RunRecorderNode(dds::Participant& participant, const RecorderOptions& options,
                       const std::function<bool()>& stop) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument(error);
  StatusOr<store::SessionStore> db = store::SessionStore::Open(options.store_path);
  if (!db.ok()) return db.status();

  const auto archive = dds::ReaderRole::kArchive;
  auto configs = participant.CreateReader<msg::SessionConfig>(archive);
  auto readings = participant.CreateReader<msg::Measurement>(archive);
  auto agents = participant.CreateReader<msg::AgentState>(archive);
  auto maps = participant.CreateReader<msg::MapEstimate>(archive);
  auto goals = participant.CreateReader<msg::GoalAssignment>(archive);
  auto statuses = participant.CreateReader<msg::ServiceStatus>(archive);
  auto out_configs = participant.CreateWriter<msg::SessionConfig>();
  auto out_readings = participant.CreateWriter<msg::Measurement>();
  auto out_maps = participant.CreateWriter<msg::MapEstimate>();
  auto out_goals = participant.CreateWriter<msg::GoalAssignment>();
  auto status_writer = participant.CreateWriter<msg::ServiceStatus>();
  for (const Status& s :
       {configs.status(), readings.status(), agents.status(), maps.status(), goals.status(),
        statuses.status(), out_configs.status(), out_readings.status(), out_maps.status(),
        out_goals.status(), status_writer.status()}) {
    BIONIC_RETURN_IF_ERROR(s);
  }
  // Samples of our own writers are what we republished: already stored.
  const std::set<std::string> own = {(*out_configs)->guid(), (*out_readings)->guid(),
                                     (*out_maps)->guid(), (*out_goals)->guid(),
                                     (*status_writer)->guid()};
  std::map<std::string, uint64_t> counters;

  if (options.republish) {
    StatusOr<std::vector<msg::SessionConfig>> sessions = db->Sessions();
    if (!sessions.ok()) return sessions.status();
    for (const msg::SessionConfig& config : *sessions) {
      if (!config.active()) continue;
      BIONIC_RETURN_IF_ERROR((*out_configs)->Write(config));
      auto rows = db->Readings(config.session_id());
      if (!rows.ok()) return rows.status();
      for (const store::ReadingRow& row : *rows) {
        BIONIC_RETURN_IF_ERROR((*out_readings)->Write(row.reading));
      }
      auto latest_goals = db->LatestGoals(config.session_id());
      if (!latest_goals.ok()) return latest_goals.status();
      for (const msg::GoalAssignment& g : *latest_goals)
        BIONIC_RETURN_IF_ERROR((*out_goals)->Write(g));
      auto map = db->LatestMap(config.session_id());
      if (!map.ok()) return map.status();
      if (map->has_value()) BIONIC_RETURN_IF_ERROR((*out_maps)->Write(**map));
      counters["republished_readings"] += rows->size();
      BIONIC_LOG(Info) << "republished session " << config.session_id() << ": " << rows->size()
                       << " readings, " << latest_goals->size() << " goals";
    }
  }

  dds::Wakeup wakeup;
  (*configs)->SetDataCallback(wakeup.Callback());
  (*readings)->SetDataCallback(wakeup.Callback());
  (*agents)->SetDataCallback(wakeup.Callback());
  (*maps)->SetDataCallback(wakeup.Callback());
  (*goals)->SetDataCallback(wakeup.Callback());
  (*statuses)->SetDataCallback(wakeup.Callback());
  const std::string service_id = dds::ServiceId(options.instance_id);
  BIONIC_LOG(Info) << service_id << " recording into " << options.store_path;
  auto last_status = std::chrono::steady_clock::now() - std::chrono::hours(1);

  while (!stop()) {
    wakeup.Wait(std::chrono::milliseconds(100));
    Status failure;
    // One transaction per wake-up: a burst of readings costs one fsync.
    BIONIC_RETURN_IF_ERROR(db->Begin());
    for (auto& s : (*configs)->Take()) {
      if (!s.meta.valid_data || own.count(s.meta.writer_guid)) continue;
      const Status r = Record(*db, "SessionConfig", s, s.data.session_id(), s.data.session_id(),
                              dds::ToJson(s.data), &counters);
      if (!r.ok() && failure.ok()) failure = r;
      const StatusOr<bool> stored = db->PutSession(s.data);
      Tally(stored, "sessions_stored", &counters, &failure);
      // Mirror what is new onto the persistence writers: when the original writer is gone
      // (the gateway restarted, an agent finished), a late joiner still gets it from here.
      if (stored.ok() && *stored) (*out_configs)->Write(s.data);
    }
    for (auto& s : (*readings)->Take()) {
      if (!s.meta.valid_data || own.count(s.meta.writer_guid)) continue;
      const Status r = Record(*db, "Measurement", s, s.data.session_id(),
                              s.data.session_id() + "/" + s.data.measurement_id(),
                              dds::ToJson(s.data), &counters);
      if (!r.ok() && failure.ok()) failure = r;
      const StatusOr<bool> stored =
          db->PutReading(s.data, s.meta.writer_guid, s.meta.reception_unix_ns / 1000000);
      Tally(stored, "readings_stored", &counters, &failure);
      // Mirrored when new, and again when the store already had it: a gateway republishes
      // only readings it never heard back from here (a restart, an acknowledgment lost to a
      // full disk), and this answer is what confirms them.
      if (stored.ok()) (*out_readings)->Write(s.data);
    }
    for (auto& s : (*agents)->Take()) {
      if (!s.meta.valid_data) continue;
      const Status r =
          Record(*db, "AgentState", s, s.data.session_id(),
                 s.data.session_id() + "/" + s.data.agent_id(), dds::ToJson(s.data), &counters);
      if (!r.ok() && failure.ok()) failure = r;
      Tally(db->PutAgent(s.data), "agent_states_stored", &counters, &failure);
    }
    for (auto& s : (*maps)->Take()) {
      if (!s.meta.valid_data || own.count(s.meta.writer_guid)) continue;
      const Status r = Record(*db, "MapEstimate", s, s.data.session_id(), s.data.session_id(),
                              dds::ToJson(s.data), &counters);
      if (!r.ok() && failure.ok()) failure = r;
      const StatusOr<bool> stored = db->PutMap(s.data);
      Tally(stored, "map_versions_stored", &counters, &failure);
      if (stored.ok() && *stored) (*out_maps)->Write(s.data);
    }
    for (auto& s : (*goals)->Take()) {
      if (!s.meta.valid_data || own.count(s.meta.writer_guid)) continue;
      const Status r =
          Record(*db, "GoalAssignment", s, s.data.session_id(),
                 s.data.session_id() + "/" + s.data.agent_id(), dds::ToJson(s.data), &counters);
      if (!r.ok() && failure.ok()) failure = r;
      const StatusOr<bool> stored = db->PutGoal(s.data);
      Tally(stored, "goals_stored", &counters, &failure);
      if (stored.ok() && *stored) (*out_goals)->Write(s.data);
    }
    for (auto& s : (*statuses)->Take()) {
      if (!s.meta.valid_data || own.count(s.meta.writer_guid)) continue;
      const Status r =
          Record(*db, "ServiceStatus", s, "", s.data.service_id(), dds::ToJson(s.data), &counters);
      if (!r.ok() && failure.ok()) failure = r;
    }
    BIONIC_RETURN_IF_ERROR(db->Commit());
    if (!failure.ok()) {
      ++counters["store_errors"];
      BIONIC_LOG(Error) << "storing samples: " << failure.ToString();
    }
    const auto now = std::chrono::steady_clock::now();
    if (now - last_status >= std::chrono::milliseconds(options.status_period_ms)) {
      (*status_writer)
          ->Write(dds::MakeServiceStatus(service_id, "recorder", {}, counters, options.store_path));
      last_status = now;
    }
  }
  BIONIC_LOG(Info) << service_id << " stopping";
  return Status::Ok();
}

}  // namespace bionic::recorder
