// The kriging service's state, free of DDS: one live kriging model per session it serves,
// the readings it accepted, and the maps it owes. The node (kriging_node.h) feeds it samples
// and publishes what Flush returns.
//
// Readings are queued as they arrive and incorporated together by Flush, so a burst becomes
// one map update; every map names each agent's newest reading in it (its triggers); nothing is
// queued beyond what DDS has already delivered, and the latest map always reflects every accepted
// reading.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include <bionic/msg/MapEstimate.h>
#include <bionic/msg/MapPatch.h>
#include <bionic/msg/Measurement.h>
#include <bionic/msg/SessionConfig.h>

#include "geostat/live_kriging.h"
#include "kriging/session_worker.h"
#include "session/session_spec.h"

namespace bionic::kriging {

// How an instance finds the sessions it krigs.
enum class Assignment {
  // Fixed: the sessions whose ShardOf(session_id, shards) == shard; nobody takes them over.
  kShard,
  // Given and taken away with Acquire and Release (the node decides with SessionOwnership).
  // Meanwhile the readings of every session are kept, not kriged, so that a takeover rebuilds
  // at once from memory.
  kRendezvous,
};

struct KrigingSessionsOptions {
  // Name in MapEstimate.producer and ServiceStatus, e.g. "kriging-0".
  std::string instance_id = "kriging";
  Assignment assignment = Assignment::kShard;
  // With kShard: this instance serves the sessions whose ShardOf(session_id, shards) == shard.
  uint32_t shard = 0;
  uint32_t shards = 1;
  // Kriging: refit after every reading, rebuild when the fit moves beyond this fraction.
  double rebuild_tolerance = 0.05;
  int min_readings = 3;  // the paper krigs after the first three readings
  int threads = 0;       // per map update; 0 = one per core
  // When a session is kriged in a moving neighbourhood (from 2,000 readings, or once the
  // global engine would hold 256 MB; 64 nearest).
  geostat::LocalKrigingSwitch local;
  // Each served session krigs on a thread of its own (SessionWorker), and Flush publishes a
  // session's map once its update is done: a long update holds up no other session. False
  // (the default, for tests): Flush krigs and publishes at once.
  bool background = false;
  // With `background`, readings handed to a session's update: this many, or half of those
  // waiting when more wait. An update of a few readings changes a few neighbourhoods and comes
  // out soon; a backlog is taken in halves, so that its updates grow with it but each leaves
  // the newest readings to a shorter next one.
  size_t max_batch_readings = 32;
  // With `background`, a session's maps go out at most this many MB (MiB) a second: a map of
  // B bytes (16 per cell: estimate and variance) waits until B / rate after the session's
  // previous one. The next update starts as late as lets it end then (by how long the
  // session's updates take), so that it takes every reading that came meanwhile: a reading
  // waits at most about one such slot and one update for its map. Every reader of the topic
  // (planner, gateway, recorder, this service) copies each map, so a big session kriged in
  // small batches would otherwise take their time with maps: at 16, a 500 × 500 map (4 MB)
  // comes at most every 239 ms, a 100 × 100 one every 10 ms, a 50 × 50 one every 3 ms.
  // 0: no pacing.
  double map_mb_per_s = 16.0;
  // When Flush is given somewhere to put patches: a new version that changes at most this
  // fraction of the cells goes out as a patch of them (MapPatch, 20 bytes a cell), paced by its
  // own bytes; a reading in a moving neighbourhood changes a few hundred cells. More, and the
  // version goes out whole.
  double patch_max_cell_fraction = 0.25;
  // The full map of the newest version follows its patches after at most this long (ms), for
  // late joiners and readers that missed a patch; it does not hold up the next patch. At 16
  // MiB/s a 500 × 500 map every 2 s takes an eighth of the pace.
  int64_t full_map_every_ms = 2000;
  // kRendezvous: a new owner of a session that already has maps skips this many versions, so
  // that a map the previous owner had in flight when its link went down (seen by some readers,
  // not by us) cannot share a version with ours. Readers only need versions to rise.
  uint64_t takeover_version_gap = 16;
  // Readings for a session whose configuration has not arrived yet wait this long (ms) and at
  // most this many per session, then count as rejected.
  int64_t pending_timeout_ms = 10000;
  size_t max_pending_per_session = 100000;

  bool IsValid(std::string* error) const;
};

enum class Outcome {
  kAccepted,
  kDuplicate,             // the same reading again (a retry or a replay): nothing to do
  kConflictingDuplicate,  // the same id with other content: the first one stands
  kPending,               // its session is not known yet
  kNotServed,             // another kriging instance serves its session
  kRejected,
};

class KrigingSessions {
 public:
  explicit KrigingSessions(const KrigingSessionsOptions& options);
  // With `background`: runs (on a worker's thread) whenever an update is done, so that the
  // caller's loop comes round to Flush.
  void SetWake(std::function<void()> wake) { wake_ = std::move(wake); }

  // Krigs the session and publishes its maps.
  bool Serves(const std::string& session_id) const;
  // Keeps the session's readings (all sessions with kRendezvous, the served ones with kShard).
  bool Keeps(const std::string& session_id) const;
  // A new session or a new revision of one. A changed grid re-krigs every reading.
  Status OnConfig(const msg::SessionConfig& config, int64_t now_ms);
  // `rejection` is set when the outcome is kRejected.
  Outcome OnMeasurement(const msg::Measurement& m, int64_t now_ms,
                        session::Rejection* rejection = nullptr);
  // A map seen on the topic (from an earlier incarnation, another instance, the recorder) or
  // held by a reader (the gateway's heartbeat claims), so that versions keep rising across
  // restarts and takeovers, and so that no map is published that counts no more readings than
  // one already out (`measurement_count`). A served session whose newest map was outnumbered
  // by one counting fewer readings publishes again.
  void OnMapSeen(const std::string& session_id, uint64_t version, uint32_t measurement_count = 0);
  // kRendezvous: start serving a kept session (false if it is not known yet). Every kept
  // reading is kriged at the next Flush; versions continue above `version_floor`, and a map is
  // published once it counts more readings than `count_floor` (what the previous owner said).
  bool Acquire(const std::string& session_id, uint64_t version_floor, uint32_t count_floor);
  // kRendezvous: stop serving it; its readings stay kept.
  void Release(const std::string& session_id);
  // Incorporates every queued reading of the served sessions; one map per session that holds
  // more readings than the newest map known of it (or whose grid changed). `may_publish`, when
  // set, can hold a session back: its readings stay queued for a later Flush. With
  // `background`, a session's readings go to its worker when it is free, and its map comes
  // out of the Flush after the update is done. With `patches`, a version that changed few
  // cells goes there instead (patch_max_cell_fraction), and its full map follows in a later
  // Flush (full_map_every_ms).
  std::vector<msg::MapEstimate> Flush(
      int64_t now_ms, const std::function<bool(const std::string&)>& may_publish = {},
      std::vector<msg::MapPatch>* patches = nullptr);

  struct Claim {
    std::string session_id;
    bool owned = false;
    uint64_t map_version = 0;  // newest version published or seen
    uint32_t measurement_count = 0;
  };
  // Every kept session, for the heartbeat.
  std::vector<Claim> Claims() const;
  struct Load {
    std::string session_id;
    size_t readings = 0, locations = 0, memory_bytes = 0;
    size_t neighbourhood_nmax = 0;  // 0: global kriging
  };
  // Every served session's cost, for the heartbeat.
  std::vector<Load> Loads() const;
  std::vector<std::string> known_sessions() const;
  // The session left DDS (archived or deleted): everything kept of it goes.
  void Forget(const std::string& session_id);
  // Pending readings whose session never appeared; call now and then.
  void ExpirePending(int64_t now_ms);

  // accepted, duplicate, rejected_<reason>, … for ServiceStatus.
  const std::map<std::string, uint64_t>& counters() const { return counters_; }
  // The served sessions.
  std::vector<std::string> sessions() const;
  size_t accepted_readings(const std::string& session_id) const;
  // Newest map version published or seen (0 for an unknown session).
  uint64_t map_version(const std::string& session_id) const;
  bool has_work() const;
  // When the earliest map or update held back by `map_mb_per_s` may go on (Unix ms, as
  // Flush's now_ms): the caller's next Flush should come by then. Empty when none is held.
  std::optional<int64_t> held_until_ms() const { return held_until_ms_; }

 private:
  struct Session {
    session::SessionSpec spec;
    std::unique_ptr<geostat::LiveKriging> kriging;
    std::vector<msg::Measurement> accepted;  // in arrival order
    // Each agent's newest reading (highest agent_seq) in `accepted`: the map's triggers.
    std::map<std::string, size_t> newest_of_agent;
    std::unordered_map<std::string, size_t> by_id;  // measurement id → index
    std::vector<size_t> queued;                     // indices not yet kriged
    uint64_t version = 0;
    bool dirty = false;
    bool served = false;
    // Readings in the newest map of this session known to be out (ours or another's).
    uint32_t known_count = 0;
    bool grid_changed = false;       // publish even without new readings
    uint64_t published_version = 0;  // of the newest map this instance published
    // A reader holds a map of a higher version but fewer readings than ours (numbered by an
    // earlier incarnation that no store kept): ours was dropped as older, so it goes out again,
    // numbered above that one.
    bool republish = false;
    // The readings handed to the kriging (the first `handed` accepted ones) and each agent's
    // newest among them: what the map being made counts and names.
    size_t handed = 0;
    std::map<std::string, size_t> handed_newest;
    bool map_due = false;  // an update was handed over and its map not yet made
    // With patches: the newest map made, whole (what the next patch is made against), whether
    // it went out whole too, and when the next full map may.
    msg::MapEstimate last_map;
    bool last_map_out = true;
    int64_t next_full_ms = 0;
    int64_t next_map_ms = 0;  // with map_mb_per_s: the earliest time of the next map
    // With `background`: when the update in progress was handed over, whether it was seen
    // finished, and how long the session's updates take (ms, a decaying maximum of the times
    // from hand-over to the first Flush that finds them done).
    int64_t handed_ms = 0;
    bool finish_seen = false;
    int64_t update_ms = 0;
    // Written by the update, read once it is collected.
    std::vector<std::string> errors;
    size_t update_memory_bytes = 0;
    size_t memory_bytes = 0;                // the kriging's, as of the last update collected
    std::unique_ptr<SessionWorker> worker;  // last: it finishes its job before the rest goes
  };
  struct Pending {
    std::vector<std::pair<int64_t, msg::Measurement>> readings;
  };

  Status Rebuild(Session* s);
  // Waits for the session's update in progress and drops its map.
  void Settle(Session* s);
  // Hands the session's queued readings (at most max_batch_readings with `background`) to its
  // update: on its worker, or at once.
  void HandOver(Session& s, int64_t now_ms);
  // With `background`: notes when the session's update in progress is first seen done.
  static void NoteFinish(Session& s, int64_t now_ms);
  // The map of the session's finished update, if there is one to publish.
  void CollectMap(const std::string& id, Session& s, int64_t now_ms,
                  const std::function<bool(const std::string&)>& may_publish,
                  std::vector<msg::MapEstimate>* maps, std::vector<msg::MapPatch>* patches);
  // Sends `map` whole or, with `patches` and few cells changed, as a patch; returns the bytes
  // of its layers that went out.
  double Send(Session& s, msg::MapEstimate map, int64_t now_ms, std::vector<msg::MapEstimate>* maps,
              std::vector<msg::MapPatch>* patches);
  // The full map of a version that went out as a patch, once full_map_every_ms allows.
  void SendFullMap(Session& s, int64_t now_ms, std::vector<msg::MapEstimate>* maps);
  // The update of a batch: the readings join the kriging together, and one at a time after
  // one the engine refuses. Returns the errors, for the loop to count.
  static std::vector<std::string> KrigeBatch(geostat::LiveKriging* kriging,
                                             const std::vector<geostat::Reading>& batch,
                                             const std::vector<std::string>& ids);
  Outcome Accept(Session* s, const msg::Measurement& m, session::Rejection* rejection);
  msg::MapEstimate MakeMap(Session* s, int64_t now_ms);
  void Count(const std::string& name) { ++counters_[name]; }

  KrigingSessionsOptions options_;
  std::function<void()> wake_;
  std::map<std::string, Session> sessions_;
  std::map<std::string, Pending> pending_;
  std::map<std::string, uint64_t> seen_versions_;
  std::map<std::string, uint32_t> seen_counts_;
  std::map<std::string, uint64_t> counters_;
  std::optional<int64_t> held_until_ms_;  // as of the last Flush
};

// Same content apart from when it was (re)published: a retry or a replay of the same reading.
bool SameReading(const msg::Measurement& a, const msg::Measurement& b);

}  // namespace bionic::kriging
