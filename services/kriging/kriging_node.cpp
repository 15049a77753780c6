#include "kriging/kriging_node.h"

#include <chrono>
#include <set>

#include "core/clock.h"
#include "core/log.h"
#include "dds/service_status.h"
#include "dds/wakeup.h"

namespace bionic::kriging {

Status RunKrigingNode(dds::Participant& participant, const KrigingNodeOptions& options,
                      const std::function<bool()>& stop) {
  std::string error;
  if (!options.service.IsValid(&error)) return Status::InvalidArgument(error);
  auto configs = participant.CreateReader<msg::SessionConfig>();
  auto readings = participant.CreateReader<msg::Measurement>();
  auto maps_seen = participant.CreateReader<msg::MapEstimate>();
  auto peers = participant.CreateReader<msg::ServiceStatus>();
  auto maps = participant.CreateWriter<msg::MapEstimate>();
  auto status = participant.CreateWriter<msg::ServiceStatus>();
  for (const Status& s : {configs.status(), readings.status(), maps_seen.status(), peers.status(),
                          maps.status(), status.status()}) {
    BIONIC_RETURN_IF_ERROR(s);
  }
  dds::Wakeup wakeup;
  (*configs)->SetDataCallback(wakeup.Callback());
  (*readings)->SetDataCallback(wakeup.Callback());
  (*maps_seen)->SetDataCallback(wakeup.Callback());
  (*peers)->SetDataCallback(wakeup.Callback());

  const bool rendezvous = options.service.assignment == Assignment::kRendezvous;
  KrigingSessions sessions(options.service);
  OwnershipOptions ownership_options = options.ownership;
  ownership_options.instance_id = options.service.instance_id;
  if (!ownership_options.IsValid(&error)) return Status::InvalidArgument(error);
  if (rendezvous && ownership_options.takeover_after_ms > 0 &&
      ownership_options.takeover_after_ms < 4 * options.status_period_ms) {
    // Half of it, the time after which an instance that hears nobody knows it is cut off,
    // must span two heartbeats of the others.
    return Status::InvalidArgument(
        "kriging takeover_after_ms must be 0 or at least four heartbeat periods (" +
        std::to_string(4 * options.status_period_ms) + " ms)");
  }
  SessionOwnership ownership(ownership_options);
  const std::string service_id = dds::ServiceId(options.service.instance_id);
  const std::string own_writer = (*maps)->guid();
  const std::string own_status = (*status)->guid();
  const std::string assignment = rendezvous ? "rendezvous"
                                            : "shard " + std::to_string(options.service.shard) +
                                                  "/" + std::to_string(options.service.shards);
  BIONIC_LOG(Info) << service_id << " serving by " << assignment << " on domain "
                   << participant.options().domain_id;

  using Clock = std::chrono::steady_clock;
  const auto started = Clock::now();
  auto settle_start = started;
  auto last_arrival = started;
  bool settled = false;
  int matched_writers = 0;
  auto last_status = started - std::chrono::hours(1);
  bool status_due = false;
  std::vector<std::string> live_peers;
  while (!stop()) {
    wakeup.Wait(std::chrono::milliseconds(100));
    const int64_t now_ms = NowUnixMs();
    bool arrived = false;
    for (auto& sample : (*peers)->Take()) {
      if (!sample.meta.valid_data || sample.meta.writer_guid == own_status) continue;
      ownership.OnHeartbeat(sample.data, now_ms);
      // A peer's newest versions, including that of a session it just released: the map it
      // published last may reach us after this heartbeat, and ours must come after it.
      for (const msg::SessionClaim& c : sample.data.claims()) {
        sessions.OnMapSeen(c.session_id(), c.map_version(), c.measurement_count());
      }
    }
    for (auto& sample : (*configs)->Take()) {
      if (!sample.meta.valid_data) continue;
      const Status s = sessions.OnConfig(sample.data, now_ms);
      if (!s.ok()) BIONIC_LOG(Warning) << s.ToString();
      arrived = true;
    }
    for (auto& sample : (*maps_seen)->Take()) {
      if (sample.meta.valid_data && sample.meta.writer_guid != own_writer) {
        sessions.OnMapSeen(sample.data.session_id(), sample.data.version(),
                           sample.data.measurement_count());
      }
    }
    for (auto& sample : (*readings)->Take()) {
      if (!sample.meta.valid_data) continue;
      sessions.OnMeasurement(sample.data, now_ms);
      arrived = true;
    }
    const auto now = Clock::now();
    // A newly matched writer (the recorder, a gateway) is about to send its history.
    const int writers = (*readings)->matched_writers();
    if (arrived || writers != matched_writers) last_arrival = now;
    // Reconnected after every writer of readings was lost (a cut link): what was missed is
    // about to arrive again, as at a start.
    if (settled && matched_writers == 0 && writers > 0) {
      settled = false;
      settle_start = now;
    }
    matched_writers = writers;
    if (!settled) {
      settled = (writers > 0 &&
                 now - last_arrival >= std::chrono::milliseconds(options.settle_quiet_ms)) ||
                now - settle_start >= std::chrono::milliseconds(options.settle_max_ms);
    }
    if (rendezvous && settled &&
        now - started >= std::chrono::milliseconds(options.peer_listen_ms)) {
      std::set<std::string> owned;
      for (const std::string& id : sessions.sessions()) owned.insert(id);
      const SessionOwnership::Step step =
          ownership.Decide(sessions.known_sessions(), owned, now_ms);
      for (const std::string& id : step.release) {
        sessions.Release(id);
        BIONIC_LOG(Info) << "handing session " << id << " to " << ownership.OwnerOf(id, now_ms);
      }
      for (const std::string& id : step.acquire) {
        uint64_t version = 0;
        uint32_t count = 0;
        ownership.Floors(id, &version, &count);
        sessions.Acquire(id, version, count);
        BIONIC_LOG(Info) << "serving session " << id << " after map version "
                         << sessions.map_version(id);
      }
      status_due |= !step.release.empty() || !step.acquire.empty();
      const std::vector<std::string> live = ownership.LivePeers(now_ms);
      if (live != live_peers) {
        std::string names;
        for (const std::string& p : live) names += " " + p;
        BIONIC_LOG(Info) << "kriging peers:" << (names.empty() ? " none" : names);
        live_peers = live;
      }
    }
    if (settled && sessions.has_work()) {
      std::function<bool(const std::string&)> may_publish;
      if (rendezvous) {
        may_publish = [&](const std::string& id) { return ownership.MayPublish(id, now_ms); };
      }
      for (const msg::MapEstimate& map : sessions.Flush(NowUnixMs(), may_publish)) {
        const Status s = (*maps)->Write(map);
        if (!s.ok()) BIONIC_LOG(Error) << "publishing map: " << s.ToString();
        BIONIC_LOG(Debug) << "session " << map.session_id() << " map v" << map.version() << " ("
                          << map.measurement_count() << " readings)";
      }
    }
    sessions.ExpirePending(now_ms);
    // A changed claim goes out at once: a peer waiting to acquire a released session should
    // not wait for the next period.
    if (status_due || now - last_status >= std::chrono::milliseconds(options.status_period_ms)) {
      msg::ServiceStatus heartbeat = dds::MakeServiceStatus(
          service_id, "kriging", sessions.sessions(), sessions.counters(), assignment);
      for (const KrigingSessions::Claim& c : sessions.Claims()) {
        msg::SessionClaim claim;
        claim.session_id(c.session_id);
        claim.owned(c.owned);
        claim.map_version(c.map_version);
        claim.measurement_count(c.measurement_count);
        heartbeat.claims().push_back(claim);
      }
      (*status)->Write(heartbeat);
      last_status = now;
      status_due = false;
    }
  }
  BIONIC_LOG(Info) << service_id << " stopping";
  return Status::Ok();
}

}  // namespace bionic::kriging
