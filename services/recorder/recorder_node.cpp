#include "recorder/recorder_node.h"

#include <chrono>
#include <set>
#include <type_traits>

#include "core/log.h"
#include "dds/service_pump.h"
#include "dds/service_status.h"
#include "recorder/recorder.h"
#include "store/session_store.h"

namespace bionic::recorder {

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
  Recorder recorder(&*db);
  dds::ServicePump pump(participant);
  auto* out_configs = pump.MakeWriter<msg::SessionConfig>();
  auto* out_readings = pump.MakeWriter<msg::Measurement>();
  auto* out_maps = pump.MakeWriter<msg::MapEstimate>();
  auto* out_goals = pump.MakeWriter<msg::GoalAssignment>();
  auto* status = pump.MakeWriter<msg::ServiceStatus>();
  if (!pump.status().ok()) return pump.status();
  // Samples of its own writers are what it republished: stored already.
  const std::set<std::string> own = {out_configs->guid(), out_readings->guid(), out_maps->guid(),
                                     out_goals->guid(), status->guid()};
  // Every topic: recorded, and mirrored onto `mirror` when the recorder says so (none: never).
  const auto record = [&]<typename T>(std::type_identity<T>,
                                      std::type_identity_t<dds::Writer<T>>* mirror) {
    pump.On<T>(
        [&, mirror](dds::Received<T>& s) {
          if (!s.meta.valid_data || own.count(s.meta.writer_guid)) return;
          const SampleOrigin origin{s.meta.writer_guid, s.meta.source_unix_ns,
                                    s.meta.reception_unix_ns};
          if (!recorder.Record(s.data, origin) || mirror == nullptr) return;
          if (const Status w = mirror->Write(s.data); !w.ok())
            recorder.MirrorFailed(dds::InfoFor(dds::TopicTraits<T>::kId).name, w);
        },
        dds::ReaderRole::kArchive);
  };
  record(std::type_identity<msg::SessionConfig>{}, out_configs);
  record(std::type_identity<msg::Measurement>{}, out_readings);
  record(std::type_identity<msg::AgentState>{}, nullptr);
  record(std::type_identity<msg::MapEstimate>{}, out_maps);
  record(std::type_identity<msg::GoalAssignment>{}, out_goals);
  record(std::type_identity<msg::ServiceStatus>{}, nullptr);
  if (!pump.status().ok()) return pump.status();
  if (options.republish) {
    auto stored = recorder.ActiveSessions();
    if (!stored.ok()) return stored.status();
    for (const auto& c : stored->configs) BIONIC_RETURN_IF_ERROR(out_configs->Write(c));
    for (const auto& r : stored->readings) BIONIC_RETURN_IF_ERROR(out_readings->Write(r));
    for (const auto& g : stored->goals) BIONIC_RETURN_IF_ERROR(out_goals->Write(g));
    for (const auto& m : stored->maps) BIONIC_RETURN_IF_ERROR(out_maps->Write(m));
  }
  // A failed commit loses the turn's batch: the process stops and, restarted, gets the
  // samples again from the writers' histories rather than running on without them.
  Status failed;
  pump.EachTurn([&] {
    if (failed.ok()) failed = recorder.Flush();
  });
  const std::string service_id = dds::ServiceId(options.instance_id);
  pump.Every(std::chrono::milliseconds(options.status_period_ms), [&] {
    const std::string& problem = recorder.problem();
    // A heartbeat DDS refuses is replaced by the next one, a period later.
    (void)status->Write(
        dds::MakeServiceStatus(service_id, "recorder", {}, recorder.counters(),
                               options.store_path + (problem.empty() ? "" : "; ") + problem));
  });
  BIONIC_LOG(Info) << service_id << " recording into " << options.store_path;
  BIONIC_RETURN_IF_ERROR(pump.Run([&] { return stop() || !failed.ok(); }));
  BIONIC_LOG(Info) << service_id << " stopping";
  return failed;
}

}  // namespace bionic::recorder
