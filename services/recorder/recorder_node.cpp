#include "recorder/recorder_node.h"

#include <chrono>
#include <type_traits>

#include "core/log.h"
#include "dds/service_pump.h"
#include "dds/service_status.h"

namespace bionic::recorder {

Status RunRecorderNode(dds::Participant& participant, const RecorderOptions& options,
                       const std::function<bool()>& stop) {
  if (std::string error; !options.IsValid(&error)) return Status::InvalidArgument(error);
  StatusOr<store::SessionStore> db = store::SessionStore::Open(options.store_path);
  if (!db.ok()) return db.status();
  Recorder recorder(&*db);
  dds::ServicePump pump(participant);
  auto* status = pump.MakeWriter<msg::ServiceStatus>();
  dds::Writer<msg::SessionConfig>* configs = nullptr;
  dds::Writer<msg::Measurement>* readings = nullptr;
  dds::InstanceWriters<msg::MapEstimate>* maps = nullptr;
  dds::Writer<msg::GoalAssignment>* goals = nullptr;
  node::InstanceTracker<std::string> sessions_seen;
  // A session that left DDS leaves the mirrors too; the store keeps it.
  const auto unmirror = [&](const std::string& session_id) {
    auto mirrored = recorder.MirroredOf(session_id);
    if (!mirrored.ok()) {
      recorder.MirrorFailed("SessionConfig", mirrored.status());
      return;
    }
    msg::SessionConfig config;
    config.session_id(session_id);
    (void)configs->Unregister(config);  // each refused when it was never mirrored
    msg::MapEstimate map;
    map.session_id(session_id);
    (void)maps->Unregister(map);
    msg::Measurement reading;
    reading.session_id(session_id);
    for (const std::string& id : mirrored->measurement_ids) {
      reading.measurement_id(id);
      (void)readings->Unregister(reading);
    }
    msg::GoalAssignment goal;
    goal.session_id(session_id);
    for (const std::string& agent : mirrored->goal_agents) {
      goal.agent_id(agent);
      (void)goals->Unregister(goal);
    }
  };
  // A topic: recorded, and mirrored (when the recorder says so) onto a writer of its own;
  // maps onto a writer per session, as the kriging service publishes them (instance_writers.h).
  const auto record = [&]<typename T>(std::type_identity<T>, bool mirrored) {
    auto* mirror = [&] {
      if constexpr (std::is_same_v<T, msg::MapEstimate>) {
        return mirrored ? pump.MakeInstanceWriters<T>([](const T& m) { return m.session_id(); },
                                                      static_cast<size_t>(dds::kMaxSessions))
                        : nullptr;
      } else {
        return mirrored ? pump.MakeWriter<T>() : nullptr;
      }
    }();
    pump.On<T>(
        [&, mirror](dds::Received<T>& s) {
          if constexpr (std::is_same_v<T, msg::SessionConfig>) {
            if (s.meta.valid_data) sessions_seen.Seen(s.meta, s.data.session_id());
            if (auto gone = node::SessionDisposed(sessions_seen, s.meta)) unmirror(*gone);
          }
          // Its own writers' samples were republished or mirrored: stored already.
          if (!s.meta.valid_data || pump.FromOwnWriter(s.meta)) return;
          const SampleOrigin from{s.meta.writer_guid, s.meta.source_unix_ns,
                                  s.meta.reception_unix_ns};
          if (!recorder.Record(s.data, from) || mirror == nullptr) return;
          if (const Status w = mirror->Write(s.data); !w.ok())
            recorder.MirrorFailed(dds::InfoFor(dds::TopicTraits<T>::kId).name, w);
        },
        dds::ReaderRole::kArchive);
    return mirror;
  };
  configs = record(std::type_identity<msg::SessionConfig>{}, true);
  readings = record(std::type_identity<msg::Measurement>{}, true);
  record(std::type_identity<msg::AgentState>{}, false);
  maps = record(std::type_identity<msg::MapEstimate>{}, true);
  goals = record(std::type_identity<msg::GoalAssignment>{}, true);
  record(std::type_identity<msg::ServiceStatus>{}, false);
  if (!pump.status().ok()) return pump.status();
  if (options.republish)
    BIONIC_RETURN_IF_ERROR(recorder.Republish(*configs, *readings, *goals, *maps));
  // A failed commit loses the turn's batch: the process stops and, restarted, gets the
  // samples again from the writers' histories rather than running on without them.
  Status failed;
  pump.EachTurn([&] { failed = failed.ok() ? recorder.Flush() : failed; });
  const std::string service_id = dds::ServiceId(options.instance_id);
  pump.Every(std::chrono::milliseconds(options.status_period_ms), [&] {
    // A heartbeat DDS refuses is replaced by the next one, a period later.
    (void)status->Write(recorder.Heartbeat(service_id, options.store_path));
  });
  BIONIC_LOG(Info) << service_id << " recording into " << options.store_path;
  BIONIC_RETURN_IF_ERROR(pump.Run([&] { return stop() || !failed.ok(); }));
  BIONIC_LOG(Info) << service_id << " stopping";
  return failed;
}

}  // namespace bionic::recorder
