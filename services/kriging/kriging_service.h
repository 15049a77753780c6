// The kriging service's logic turn by turn, free of DDS: KrigingSessions (the maps) and, with
// rendezvous assignment, SessionOwnership (which instance serves which session), plus the
// start-up settling that makes a restarted service's received history one map. The node feeds
// it samples and publishes what Turn returns.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/status.h"
#include "kriging/kriging_sessions.h"
#include "kriging/ownership.h"
#include "node/settle.h"

namespace bionic::kriging {

struct KrigingServiceOptions {
  // service.assignment kRendezvous: sessions are shared out by SessionOwnership over the
  // instances heard on ServiceStatus; kShard: the fixed --shard I/N.
  KrigingSessionsOptions service;
  // With kRendezvous (its instance_id is service.instance_id's).
  OwnershipOptions ownership;
  // With kRendezvous, a fresh instance listens this long for its peers' heartbeats before it
  // takes any session, so that it does not claim what a running peer already serves.
  int peer_listen_ms = 1500;
  // After start, maps wait until some writer of readings has matched and readings (and new
  // writers) stopped arriving for this long, or until settle_max_ms: the history a restarted
  // service receives becomes one map.
  int settle_quiet_ms = 300;
  int settle_max_ms = 3000;
  int status_period_ms = 1000;

  bool IsValid(std::string* error) const;
};

class KrigingService {
 public:
  using Clock = std::chrono::steady_clock;

  static StatusOr<std::unique_ptr<KrigingService>> Create(const KrigingServiceOptions& options);

  // A peer's heartbeat (not our own).
  void OnHeartbeat(const msg::ServiceStatus& peer, int64_t now_ms);
  void OnConfig(const msg::SessionConfig& config, int64_t now_ms);
  // A map or patch of another instance.
  void OnMapSeen(const msg::MapEstimate& map);
  void OnPatchSeen(const msg::MapPatch& patch) { OnMapSeen(patch.header()); }
  void OnMeasurement(const msg::Measurement& m, int64_t now_ms);
  // See KrigingSessions::SetWake.
  void SetWake(std::function<void()> wake) { sessions_.SetWake(std::move(wake)); }
  // The session left DDS (node::SessionDisposed): forgotten; the node unregisters its map.
  void OnSessionGone(const std::string& session_id) { sessions_.Forget(session_id); }

  // After a turn's samples, with the number of writers of readings matched now: settles,
  // takes and hands over sessions, and returns the maps to publish; the patches to publish go
  // to `patches` (KrigingSessions::Flush).
  std::vector<msg::MapEstimate> Turn(int matched_writers, Clock::time_point now, int64_t now_ms,
                                     std::vector<msg::MapPatch>* patches);
  // After a Turn that flushed: when a map or update it held back for pacing may go on
  // (KrigingSessions::held_until_ms), so the next Turn should come by then. Empty after a Turn
  // that did not flush (settling): its next Turn waits for samples as usual.
  std::optional<int64_t> held_until_ms() const { return held_until_ms_; }

  // A claim changed since the last Heartbeat: peers should hear it at once.
  bool heartbeat_due() const { return heartbeat_due_; }
  msg::ServiceStatus Heartbeat(const std::string& service_id);
  // "rendezvous" or "shard I/N", for the log and the heartbeat.
  const std::string& assignment() const { return assignment_; }

 private:
  explicit KrigingService(const KrigingServiceOptions& options);
  void DecideOwnership(int64_t now_ms);

  KrigingServiceOptions options_;
  bool rendezvous_;
  KrigingSessions sessions_;
  std::optional<int64_t> held_until_ms_;
  SessionOwnership ownership_;
  std::string assignment_;
  Clock::time_point started_;
  node::Settle settle_;
  bool arrived_ = false, heartbeat_due_ = false;
  int matched_writers_ = 0;
  std::vector<std::string> live_peers_;
};

}  // namespace bionic::kriging
