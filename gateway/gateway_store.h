// What the gateway must not forget across a restart, in its own SQLite file (WAL, synchronous
// writes; the file and its WAL readable by the owner only): the sessions it created with their join
// tokens, the agents that joined with their tokens, and the journal of every reading it
// acknowledged to a phone. Safe to use from many threads: calls take turns on the one connection.
#pragma once

#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <bionic/msg/MapEstimate.h>
#include <bionic/msg/Measurement.h>
#include <bionic/msg/SessionConfig.h>

#include "core/mutex.h"
#include "store/sqlite.h"

namespace bionic::gateway {

struct StoredSession {
  std::string session_id;
  std::string join_token;
  int64_t created_unix_ms = 0;
  std::string request_json;                  // the CreateSessionRequest, as JSON
  std::optional<msg::SessionConfig> config;  // once the grid is defined
};

struct StoredAgent {
  std::string session_id;
  std::string agent_id;
  std::string token;  // "sha256:<hex of the token>", or "revoked:…" (see Registry)
  std::string display_name;
  int64_t joined_unix_ms = 0;
};

struct JournalEntry {
  msg::Measurement reading;
  std::string content_hash;   // what a retry must match
  bool acknowledged = false;  // the recorder has it
};

// How much of a session the store holds, for listing an archived session without loading it.
struct StoredCounts {
  uint32_t readings = 0;
  uint32_t agents = 0;
};

class GatewayStore {
 public:
  static StatusOr<GatewayStore> Open(const std::string& path);

  Status PutSession(const StoredSession& s);
  Status PutAgent(const StoredAgent& a);
  // The laptop ended a session (kept apart from the session row: set once, never cleared).
  Status PutSessionEnd(const std::string& session_id, int64_t ended_unix_ms);
  StatusOr<std::vector<std::pair<std::string, int64_t>>> SessionEnds();
  // Replaces what the agents table keeps as the agent's token (its hash, or a revocation).
  Status SetAgentToken(const std::string& session_id, const std::string& agent_id,
                       const std::string& token);
  Status SetJoinToken(const std::string& session_id, const std::string& join_token);
  // Journals a reading before it is acknowledged; false if its id is already there. Returns
  // once the reading is on disk. Readings journaled by several threads at once are committed
  // together, in one transaction and one sync, by whichever of them came first (as LevelDB
  // batches its writers), so a crowd of phones is not held to one disk sync each.
  StatusOr<bool> Journal(const msg::Measurement& m, const std::string& content_hash);
  // The recorder has these readings (one transaction for all of them).
  Status MarkAcknowledged(const std::vector<std::pair<std::string, std::string>>& session_and_ids);

  StatusOr<std::vector<StoredSession>> Sessions();
  StatusOr<std::optional<StoredSession>> Session(const std::string& session_id);
  StatusOr<std::vector<StoredAgent>> Agents();
  StatusOr<std::vector<StoredAgent>> AgentsOf(const std::string& session_id);
  // The journal in the order it was written: all of it, one session's, or what the recorder
  // has not confirmed (indexed: a restart reads that and its resident sessions' only).
  StatusOr<std::vector<JournalEntry>> JournalEntries();
  StatusOr<std::vector<JournalEntry>> JournalOf(const std::string& session_id);
  StatusOr<std::vector<JournalEntry>> UnconfirmedJournal();
  StatusOr<std::map<std::string, StoredCounts>> CountsBySession();
  StatusOr<int64_t> PendingCount();
  StatusOr<int64_t> PendingCount(const std::string& session_id);

  // The newest map of an ended session, kept so that its GeoTIFF export outlives the services.
  Status PutFinalMap(const msg::MapEstimate& map);
  StatusOr<std::optional<msg::MapEstimate>> FinalMap(const std::string& session_id);
  // Everything the gateway keeps of the session: its row, agents, journal, end and map.
  Status DeleteSession(const std::string& session_id);

 private:
  struct Writer;  // a Journal call waiting for its batch
  struct Sync {
    Mutex db;  // one statement or transaction at a time on the connection
    Mutex queue;
    // The front one commits for everyone queued behind it.
    std::deque<Writer*> writers GUARDED_BY(queue);
  };
  explicit GatewayStore(store::Database db) : db_(std::move(db)), sync_(std::make_unique<Sync>()) {}
  StatusOr<bool> InsertJournal(const msg::Measurement& m, const std::string& content_hash)
      REQUIRES(sync_->db);
  StatusOr<std::vector<StoredSession>> SelectSessions(const std::string& where,
                                                      const std::string& session_id);
  StatusOr<std::vector<StoredAgent>> SelectAgents(const std::string& where,
                                                  const std::string& session_id);
  StatusOr<std::vector<JournalEntry>> SelectJournal(const std::string& where,
                                                    const std::string& session_id);

  store::Database db_ GUARDED_BY(sync_->db);
  std::unique_ptr<Sync> sync_;  // behind a pointer: the store stays movable
};

}  // namespace bionic::gateway
