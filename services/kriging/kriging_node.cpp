#include "kriging/kriging_node.h"

#include <chrono>

#include "core/clock.h"
#include "core/log.h"
#include "dds/service_pump.h"
#include "dds/service_status.h"

namespace bionic::kriging {

Status RunKrigingNode(dds::Participant& participant, const KrigingServiceOptions& options,
                      const std::function<bool()>& stop) {
  // The pump before the service: the service's workers wake it until they are gone.
  dds::ServicePump pump(participant);
  // Each session krigs on a worker of its own, which wakes the loop when its map is ready.
  KrigingServiceOptions node_options = options;
  node_options.service.background = true;
  auto service = KrigingService::Create(node_options);
  if (!service.ok()) return service.status();
  KrigingService& kriging = **service;
  kriging.SetWake([&pump] { pump.Wake(); });
  // A writer per session (instance_writers.h): a session whose maps stopped would otherwise
  // make every reader walk all the later maps of the others in each GAP.
  auto* maps = pump.MakeInstanceWriters<msg::MapEstimate>(
      [](const msg::MapEstimate& m) { return m.session_id(); },
      static_cast<size_t>(dds::kMaxSessions));
  auto* patches =
      pump.MakeInstanceWriters<msg::MapPatch>([](const msg::MapPatch& p) { return p.session_id(); },
                                              static_cast<size_t>(dds::kMaxSessions));
  auto* status = pump.MakeWriter<msg::ServiceStatus>();
  if (!pump.status().ok()) return pump.status();
  const std::string service_id = dds::ServiceId(options.service.instance_id);
  // Peers first: their claims and newest versions come before this turn's samples.
  pump.On<msg::ServiceStatus>([&](auto& s) {
    if (s.meta.valid_data && !pump.FromOwnWriter(s.meta)) kriging.OnHeartbeat(s.data, NowUnixMs());
  });
  node::InstanceTracker<std::string> sessions_seen;
  pump.On<msg::SessionConfig>([&](auto& s) {
    if (s.meta.valid_data) {
      sessions_seen.Seen(s.meta, s.data.session_id());
      kriging.OnConfig(s.data, NowUnixMs());
    } else if (auto gone = node::SessionDisposed(sessions_seen, s.meta)) {
      kriging.OnSessionGone(*gone);
      msg::MapEstimate key;
      key.session_id(*gone);
      (void)maps->Unregister(key);  // refused when this instance never served it
      msg::MapPatch patch_key;
      patch_key.session_id(*gone);
      (void)patches->Unregister(patch_key);
    }
  });
  pump.On<msg::MapEstimate>([&](auto& s) {
    if (s.meta.valid_data && !pump.FromOwnWriter(s.meta)) kriging.OnMapSeen(s.data);
  });
  pump.On<msg::MapPatch>([&](auto& s) {
    if (s.meta.valid_data && !pump.FromOwnWriter(s.meta)) kriging.OnPatchSeen(s.data);
  });
  auto* readings = pump.On<msg::Measurement>([&](auto& s) {
    if (s.meta.valid_data) kriging.OnMeasurement(s.data, NowUnixMs());
  });
  const auto heartbeat = [&] {
    // A heartbeat DDS refuses is replaced by the next one, a period later.
    (void)status->Write(kriging.Heartbeat(service_id));
  };
  pump.EachTurn([&] {
    const int64_t now_ms = NowUnixMs();
    const auto now = std::chrono::steady_clock::now();
    std::vector<msg::MapPatch> turn_patches;
    // Patches first: a reader that holds the previous version has the new one at once, and
    // the full map of a version that went out as a patch is one it can skip.
    const auto turn_maps = kriging.Turn(readings->matched_writers(), now, now_ms, &turn_patches);
    for (const msg::MapPatch& patch : turn_patches) {
      if (const Status s = patches->Write(patch); !s.ok())
        BIONIC_LOG(Error) << "publishing map patch: " << s.ToString();
    }
    for (const msg::MapEstimate& map : turn_maps) {
      if (const Status s = maps->Write(map); !s.ok())
        BIONIC_LOG(Error) << "publishing map: " << s.ToString();
    }
    // A map or update held back for pacing goes on in time, not at the next sample or
    // heartbeat.
    if (const auto held = kriging.held_until_ms()) {
      pump.TurnBy(now + std::chrono::milliseconds(*held - now_ms));
    }
    // A changed claim goes out at once: a peer waiting to acquire a released session should
    // not wait for the next period.
    if (kriging.heartbeat_due()) heartbeat();
  });
  pump.Every(std::chrono::milliseconds(options.status_period_ms), heartbeat);
  BIONIC_LOG(Info) << service_id << " serving by " << kriging.assignment() << " on domain "
                   << participant.options().domain_id;
  BIONIC_RETURN_IF_ERROR(pump.Run(stop));
  BIONIC_LOG(Info) << service_id << " stopping";
  return Status::Ok();
}

}  // namespace bionic::kriging
