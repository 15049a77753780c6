// Which kriging instance publishes the maps of which session, decided by every instance alike
// from the heartbeats (ServiceStatus) they hear, with no coordinator. Free of DDS: the node
// feeds it heartbeats and applies what Decide returns to KrigingSessions.
//
// The rule: a session belongs to the live instance with the highest rendezvous score
// Score(instance id, session id). An instance is live while its heartbeat keeps arriving; one
// that falls silent for takeover_after_ms is gone, and the rule gives its sessions to the
// others (each to the survivor that scores highest), without moving any other session.
//
// Hand-over without two publishers: each heartbeat lists the instance's claims (the sessions it
// publishes, with the newest map version it knows). An instance releases a session as soon as
// the rule names someone else, but acquires one only when no live peer claims it any more, and
// publishes only while no live peer claims it: release comes before acquire, and the newest
// version travels with the release. An instance that hears no other service at all is cut off,
// not the last one standing: it takes nothing over and publishes nothing (what it receives at
// the reconnection comes before the peers' claims), and when it hears the others again it waits
// rejoin_hold_ms (their claims arrive meanwhile) before it publishes again. "Hears no other
// service" means no heartbeat from anyone for half of takeover_after_ms: at a cut, everything
// falls silent at once, so the instance finds itself cut off before any peer looks gone.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <bionic/msg/ServiceStatus.h>

namespace bionic::kriging {

struct OwnershipOptions {
  // This instance's --id. Scores use the id, not the process, so a restarted instance gets
  // the same sessions back.
  std::string instance_id = "kriging";
  // A peer whose heartbeat has not arrived for this long is gone; its sessions are taken
  // over. Several heartbeat periods: a busy or briefly delayed peer must not lose its
  // sessions. 0 means never: a peer once heard keeps its sessions (to show what takeover buys).
  int64_t takeover_after_ms = 5000;
  // After hearing other services again following a silence of takeover_after_ms, wait this
  // long before publishing, so that the peers' current claims have arrived.
  int64_t rejoin_hold_ms = 2000;

  bool IsValid(std::string* error) const;
};

// What a peer said about one session in its last heartbeat.
struct PeerSession {
  bool owned = false;
  uint64_t map_version = 0;
  uint32_t measurement_count = 0;
};

class SessionOwnership {
 public:
  explicit SessionOwnership(const OwnershipOptions& options);

  // Any service's heartbeat, `now_ms` being when it arrived here (our clock, not the sender's:
  // hosts' clocks differ). Kriging heartbeats of other instances make them peers; every other
  // heartbeat only shows this instance is not cut off.
  void OnHeartbeat(const msg::ServiceStatus& status, int64_t now_ms);

  struct Step {
    std::vector<std::string> acquire;  // take these over (rebuild, then publish)
    std::vector<std::string> release;  // stop publishing these
  };
  // What to change, given the sessions whose readings this instance keeps and those it owns.
  Step Decide(const std::vector<std::string>& known, const std::set<std::string>& owned,
              int64_t now_ms);
  // Whether this instance may publish a map of a session it owns.
  bool MayPublish(const std::string& session_id, int64_t now_ms);
  // The newest map version and reading count any peer reported for the session.
  void Floors(const std::string& session_id, uint64_t* version, uint32_t* count) const;

  // The live instance (this one included) that the rule gives the session to.
  std::string OwnerOf(const std::string& session_id, int64_t now_ms) const;
  std::vector<std::string> LivePeers(int64_t now_ms) const;  // instance ids, sorted
  // No heartbeat of any other service for takeover_after_ms / 2 (never, if takeover is off).
  bool Isolated(int64_t now_ms) const;

  // "kriging-0@laptop:1234" → "kriging-0" (dds::ServiceId's format).
  static std::string InstanceOf(const std::string& service_id);
  // Rendezvous (highest random weight) score of an instance for a session.
  static uint64_t Score(const std::string& instance_id, const std::string& session_id);

 private:
  struct Peer {
    std::string instance_id;
    int64_t heard_ms = 0;
    std::map<std::string, PeerSession> sessions;
  };
  bool Live(const Peer& peer, int64_t now_ms) const;
  // The live peer claiming the session with the highest score, or nullptr.
  const Peer* Claimant(const std::string& session_id, int64_t now_ms) const;
  void UpdateIsolation(int64_t now_ms);

  OwnershipOptions options_;
  std::map<std::string, Peer> peers_;  // by service id
  int64_t last_other_heard_ms_ = -1;   // any other service
  bool was_isolated_ = false;
  int64_t hold_until_ms_ = 0;
};

}  // namespace bionic::kriging
