#include "kriging/kriging_service.h"

#include <set>

#include "core/log.h"
#include "dds/service_status.h"

namespace bionic::kriging {

bool KrigingServiceOptions::IsValid(std::string* error) const {
  if (!service.IsValid(error)) return false;
  OwnershipOptions o = ownership;
  o.instance_id = service.instance_id;
  if (!o.IsValid(error)) return false;
  if (service.assignment == Assignment::kRendezvous && o.takeover_after_ms > 0 &&
      o.takeover_after_ms < 4 * status_period_ms) {
    // Half of it, the time after which an instance that hears nobody knows it is cut off,
    // must span two heartbeats of the others.
    *error =
        "KrigingServiceOptions.ownership.takeover_after_ms must be 0 or at least four "
        "heartbeat periods (" +
        std::to_string(4 * status_period_ms) + " ms)";
    return false;
  }
  return true;
}

StatusOr<std::unique_ptr<KrigingService>> KrigingService::Create(
    const KrigingServiceOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument(error);
  return std::unique_ptr<KrigingService>(new KrigingService(options));
}

namespace {
OwnershipOptions WithInstance(OwnershipOptions o, const std::string& instance_id) {
  o.instance_id = instance_id;
  return o;
}
}  // namespace

KrigingService::KrigingService(const KrigingServiceOptions& options)
    : options_(options),
      rendezvous_(options.service.assignment == Assignment::kRendezvous),
      sessions_(options.service),
      ownership_(WithInstance(options.ownership, options.service.instance_id)),
      assignment_(rendezvous_ ? "rendezvous"
                              : "shard " + std::to_string(options.service.shard) + "/" +
                                    std::to_string(options.service.shards)),
      started_(Clock::now()),
      settle_(std::chrono::milliseconds(options.settle_quiet_ms),
              std::chrono::milliseconds(options.settle_max_ms), started_) {}

void KrigingService::OnHeartbeat(const msg::ServiceStatus& peer, int64_t now_ms) {
  ownership_.OnHeartbeat(peer, now_ms);
  // A peer's newest versions, including that of a session it just released: the map it
  // published last may reach us after this heartbeat, and ours must come after it.
  for (const msg::SessionClaim& c : peer.claims()) {
    sessions_.OnMapSeen(c.session_id(), c.map_version(), c.measurement_count());
  }
}

void KrigingService::OnConfig(const msg::SessionConfig& config, int64_t now_ms) {
  const Status s = sessions_.OnConfig(config, now_ms);
  if (!s.ok()) BIONIC_LOG(Warning) << s.ToString();
  arrived_ = true;
}

void KrigingService::OnMapSeen(const msg::MapEstimate& map) {
  sessions_.OnMapSeen(map.session_id(), map.version(), map.measurement_count());
}

void KrigingService::OnMeasurement(const msg::Measurement& m, int64_t now_ms) {
  sessions_.OnMeasurement(m, now_ms);
  arrived_ = true;
}

std::vector<msg::MapEstimate> KrigingService::Turn(int writers, Clock::time_point now,
                                                   int64_t now_ms,
                                                   std::vector<msg::MapPatch>* patches) {
  // A newly matched writer (the recorder, a gateway) is about to send its history.
  if (arrived_ || writers != matched_writers_) settle_.Touch(now);
  arrived_ = false;
  // Reconnected after every writer of readings was lost (a cut link): what was missed is
  // about to arrive again, as at a start.
  if (settle_.done() && matched_writers_ == 0 && writers > 0) settle_.Restart(now);
  matched_writers_ = writers;
  const bool settled = settle_.Done(writers > 0, now);
  if (rendezvous_ && settled &&
      now - started_ >= std::chrono::milliseconds(options_.peer_listen_ms)) {
    DecideOwnership(now_ms);
  }
  std::vector<msg::MapEstimate> maps;
  held_until_ms_.reset();
  if (settled && sessions_.has_work()) {
    std::function<bool(const std::string&)> may_publish;
    if (rendezvous_) {
      may_publish = [&](const std::string& id) { return ownership_.MayPublish(id, now_ms); };
    }
    maps = sessions_.Flush(now_ms, may_publish, patches);
    held_until_ms_ = sessions_.held_until_ms();
  }
  sessions_.ExpirePending(now_ms);
  return maps;
}

void KrigingService::DecideOwnership(int64_t now_ms) {
  std::set<std::string> owned;
  for (const std::string& id : sessions_.sessions()) owned.insert(id);
  const SessionOwnership::Step step = ownership_.Decide(sessions_.known_sessions(), owned, now_ms);
  for (const std::string& id : step.release) {
    sessions_.Release(id);
    BIONIC_LOG(Info) << "handing session " << id << " to " << ownership_.OwnerOf(id, now_ms);
  }
  for (const std::string& id : step.acquire) {
    uint64_t version = 0;
    uint32_t count = 0;
    ownership_.Floors(id, &version, &count);
    sessions_.Acquire(id, version, count);
    BIONIC_LOG(Info) << "serving session " << id << " after map version "
                     << sessions_.map_version(id);
  }
  heartbeat_due_ |= !step.release.empty() || !step.acquire.empty();
  const std::vector<std::string> live = ownership_.LivePeers(now_ms);
  if (live != live_peers_) {
    std::string names;
    for (const std::string& p : live) names += " " + p;
    BIONIC_LOG(Info) << "kriging peers:" << (names.empty() ? " none" : names);
    live_peers_ = live;
  }
}

msg::ServiceStatus KrigingService::Heartbeat(const std::string& service_id) {
  heartbeat_due_ = false;
  msg::ServiceStatus heartbeat = dds::MakeServiceStatus(service_id, "kriging", sessions_.sessions(),
                                                        sessions_.counters(), assignment_);
  for (const KrigingSessions::Claim& c : sessions_.Claims()) {
    msg::SessionClaim claim;
    claim.session_id(c.session_id);
    claim.owned(c.owned);
    claim.map_version(c.map_version);
    claim.measurement_count(c.measurement_count);
    heartbeat.claims().push_back(claim);
  }
  for (const KrigingSessions::Load& l : sessions_.Loads()) {
    msg::SessionLoad load;
    load.session_id(l.session_id);
    load.readings(static_cast<uint32_t>(l.readings));
    load.locations(static_cast<uint32_t>(l.locations));
    load.memory_bytes(l.memory_bytes);
    load.neighbourhood_nmax(static_cast<uint32_t>(l.neighbourhood_nmax));
    heartbeat.loads().push_back(load);
  }
  return heartbeat;
}

}  // namespace bionic::kriging
