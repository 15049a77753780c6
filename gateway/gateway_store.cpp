#include "gateway/gateway_store.h"

#include <cstring>

#include "dds/cdr_codec.h"

namespace bionic::gateway {
namespace {

const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS sessions (
  session_id TEXT PRIMARY KEY, join_token TEXT NOT NULL, created_unix_ms INTEGER,
  request_json TEXT, config_cdr BLOB);
CREATE TABLE IF NOT EXISTS agents (
  session_id TEXT NOT NULL, agent_id TEXT NOT NULL, token TEXT NOT NULL UNIQUE,
  display_name TEXT, joined_unix_ms INTEGER, PRIMARY KEY (session_id, agent_id));
CREATE TABLE IF NOT EXISTS journal (
  seq INTEGER PRIMARY KEY, session_id TEXT NOT NULL, measurement_id TEXT NOT NULL,
  agent_id TEXT NOT NULL, content_hash TEXT NOT NULL, acknowledged INTEGER NOT NULL DEFAULT 0,
  cdr BLOB NOT NULL, UNIQUE (session_id, measurement_id));
CREATE TABLE IF NOT EXISTS session_ends (session_id TEXT PRIMARY KEY, ended_unix_ms INTEGER);
CREATE INDEX IF NOT EXISTS journal_unconfirmed ON journal (seq) WHERE acknowledged = 0;
CREATE TABLE IF NOT EXISTS final_maps (session_id TEXT PRIMARY KEY, version INTEGER, cdr BLOB);
)sql";

}  // namespace

StatusOr<GatewayStore> GatewayStore::Open(const std::string& path) {
  // The file holds join tokens and the journal.
  auto db = store::Database::OpenOwnerOnly(path);
  if (!db.ok()) return db.status().WithContext(path);
  const Status schema = db->Exec(kSchema);
  if (!schema.ok()) return schema.WithContext(path);
  return GatewayStore(std::move(db).value());
}

Status GatewayStore::SetAgentToken(const std::string& session_id, const std::string& agent_id,
                                   const std::string& token) {
  MutexLock db(&sync_->db);
  auto stmt = db_.Prepare("UPDATE agents SET token = ? WHERE session_id = ? AND agent_id = ?");
  if (!stmt.ok()) return stmt.status();
  return stmt->Bind(1, token).Bind(2, session_id).Bind(3, agent_id).Run();
}

Status GatewayStore::SetJoinToken(const std::string& session_id, const std::string& join_token) {
  MutexLock db(&sync_->db);
  auto stmt = db_.Prepare("UPDATE sessions SET join_token = ? WHERE session_id = ?");
  if (!stmt.ok()) return stmt.status();
  return stmt->Bind(1, join_token).Bind(2, session_id).Run();
}

Status GatewayStore::PutSession(const StoredSession& s) {
  MutexLock db(&sync_->db);
  auto stmt = db_.Prepare(
      "INSERT INTO sessions (session_id, join_token, created_unix_ms, request_json, config_cdr) "
      "VALUES (?, ?, ?, ?, ?) ON CONFLICT (session_id) DO UPDATE SET config_cdr = "
      "excluded.config_cdr");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, s.session_id).Bind(2, s.join_token).Bind(3, s.created_unix_ms);
  stmt->Bind(4, s.request_json);
  if (s.config) {
    const std::vector<uint8_t> cdr = dds::ToCdr(*s.config);
    stmt->BindBlob(5, cdr.data(), cdr.size());
  } else {
    stmt->BindNull(5);
  }
  return stmt->Run();
}

Status GatewayStore::PutAgent(const StoredAgent& a) {
  MutexLock db(&sync_->db);
  auto stmt = db_.Prepare(
      "INSERT INTO agents (session_id, agent_id, token, display_name, joined_unix_ms) VALUES "
      "(?, ?, ?, ?, ?)");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, a.session_id).Bind(2, a.agent_id).Bind(3, a.token).Bind(4, a.display_name);
  stmt->Bind(5, a.joined_unix_ms);
  return stmt->Run();
}

Status GatewayStore::PutSessionEnd(const std::string& session_id, int64_t ended_unix_ms) {
  MutexLock db(&sync_->db);
  auto stmt =
      db_.Prepare("INSERT OR IGNORE INTO session_ends (session_id, ended_unix_ms) VALUES (?, ?)");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, session_id).Bind(2, ended_unix_ms);
  return stmt->Run();
}

StatusOr<std::vector<std::pair<std::string, int64_t>>> GatewayStore::SessionEnds() {
  MutexLock db(&sync_->db);
  auto stmt = db_.Prepare("SELECT session_id, ended_unix_ms FROM session_ends");
  if (!stmt.ok()) return stmt.status();
  std::vector<std::pair<std::string, int64_t>> out;
  Status status;
  while (stmt->Step(&status)) out.emplace_back(stmt->Text(0), stmt->Int(1));
  if (!status.ok()) return status;
  return out;
}

struct GatewayStore::Writer {
  const msg::Measurement* reading = nullptr;
  const std::string* content_hash = nullptr;
  StatusOr<bool> result = Status::Internal("not written");
  bool done = false;
  CondVar turn;
};

StatusOr<bool> GatewayStore::InsertJournal(const msg::Measurement& m, const std::string& hash) {
  auto stmt = db_.Prepare(
      "INSERT OR IGNORE INTO journal (session_id, measurement_id, agent_id, content_hash, cdr) "
      "VALUES (?, ?, ?, ?, ?)");
  if (!stmt.ok()) return stmt.status();
  const std::vector<uint8_t> cdr = dds::ToCdr(m);
  stmt->Bind(1, m.session_id()).Bind(2, m.measurement_id()).Bind(3, m.agent_id()).Bind(4, hash);
  stmt->BindBlob(5, cdr.data(), cdr.size());
  BIONIC_RETURN_IF_ERROR(stmt->Run());
  return sqlite3_changes(db_.raw()) > 0;
}

StatusOr<bool> GatewayStore::Journal(const msg::Measurement& m, const std::string& hash) {
  Writer self;
  self.reading = &m;
  self.content_hash = &hash;
  MutexLock queue(&sync_->queue);
  sync_->writers.push_back(&self);
  self.turn.Wait(
      queue, [&]() REQUIRES(sync_->queue) { return self.done || sync_->writers.front() == &self; });
  if (self.done) return self.result;  // a writer ahead of this one committed it

  // This one is first: it commits everything queued so far, itself included.
  const std::vector<Writer*> batch(sync_->writers.begin(), sync_->writers.end());
  queue.Unlock();
  {
    MutexLock db(&sync_->db);
    Status status = db_.Exec("BEGIN IMMEDIATE");
    for (Writer* w : batch) {
      w->result = status.ok() ? InsertJournal(*w->reading, *w->content_hash) : status;
    }
    if (status.ok()) status = db_.Exec("COMMIT");
    if (!status.ok()) {
      // SQLite may have rolled back by itself already (a full disk does): either way none of
      // them is on disk, which is what each writer is told.
      (void)db_.Exec("ROLLBACK");
      for (Writer* w : batch) w->result = status;
    }
  }
  queue.Lock();
  for (Writer* w : batch) {
    sync_->writers.pop_front();
    if (w != &self) {
      w->done = true;
      w->turn.Signal();
    }
  }
  if (!sync_->writers.empty()) sync_->writers.front()->turn.Signal();
  return self.result;
}

Status GatewayStore::MarkAcknowledged(
    const std::vector<std::pair<std::string, std::string>>& session_and_ids) {
  if (session_and_ids.empty()) return Status::Ok();
  MutexLock db(&sync_->db);
  BIONIC_RETURN_IF_ERROR(db_.Exec("BEGIN IMMEDIATE"));
  for (const auto& [session_id, id] : session_and_ids) {
    auto stmt = db_.Prepare(
        "UPDATE journal SET acknowledged = 1 WHERE session_id = ? AND measurement_id = ?");
    Status status = stmt.ok() ? stmt->Bind(1, session_id).Bind(2, id).Run() : stmt.status();
    if (!status.ok()) {
      // As above: rolled back either way; the entries stay unconfirmed and are republished.
      (void)db_.Exec("ROLLBACK");
      return status;
    }
  }
  return db_.Exec("COMMIT");
}

StatusOr<std::vector<StoredSession>> GatewayStore::SelectSessions(const std::string& where,
                                                                  const std::string& session_id) {
  MutexLock db(&sync_->db);
  auto stmt = db_.Prepare(
      "SELECT session_id, join_token, created_unix_ms, request_json, config_cdr FROM sessions " +
      where + " ORDER BY created_unix_ms");
  if (!stmt.ok()) return stmt.status();
  if (!session_id.empty()) stmt->Bind(1, session_id);
  std::vector<StoredSession> out;
  Status status;
  while (stmt->Step(&status)) {
    StoredSession s{stmt->Text(0), stmt->Text(1), stmt->Int(2), stmt->Text(3), std::nullopt};
    const std::vector<uint8_t> cdr = stmt->Bytes(4);
    if (!cdr.empty()) {
      auto config = dds::FromCdr<msg::SessionConfig>(cdr);
      if (!config.ok()) return config.status();
      s.config = *config;
    }
    out.push_back(std::move(s));
  }
  if (!status.ok()) return status;
  return out;
}

StatusOr<std::vector<StoredSession>> GatewayStore::Sessions() { return SelectSessions("", ""); }

StatusOr<std::optional<StoredSession>> GatewayStore::Session(const std::string& session_id) {
  auto found = SelectSessions("WHERE session_id = ?", session_id);
  if (!found.ok()) return found.status();
  if (found->empty()) return std::optional<StoredSession>();
  return std::optional<StoredSession>(std::move(found->front()));
}

StatusOr<std::vector<StoredAgent>> GatewayStore::SelectAgents(const std::string& where,
                                                              const std::string& session_id) {
  MutexLock db(&sync_->db);
  auto stmt =
      db_.Prepare("SELECT session_id, agent_id, token, display_name, joined_unix_ms FROM agents " +
                  where + " ORDER BY joined_unix_ms");
  if (!stmt.ok()) return stmt.status();
  if (!session_id.empty()) stmt->Bind(1, session_id);
  std::vector<StoredAgent> out;
  Status status;
  while (stmt->Step(&status)) {
    out.push_back({stmt->Text(0), stmt->Text(1), stmt->Text(2), stmt->Text(3), stmt->Int(4)});
  }
  if (!status.ok()) return status;
  return out;
}

StatusOr<std::vector<StoredAgent>> GatewayStore::Agents() { return SelectAgents("", ""); }

StatusOr<std::vector<StoredAgent>> GatewayStore::AgentsOf(const std::string& session_id) {
  return SelectAgents("WHERE session_id = ?", session_id);
}

StatusOr<std::vector<JournalEntry>> GatewayStore::SelectJournal(const std::string& where,
                                                                const std::string& session_id) {
  MutexLock db(&sync_->db);
  auto stmt =
      db_.Prepare("SELECT cdr, content_hash, acknowledged FROM journal " + where + " ORDER BY seq");
  if (!stmt.ok()) return stmt.status();
  if (!session_id.empty()) stmt->Bind(1, session_id);
  std::vector<JournalEntry> out;
  Status status;
  while (stmt->Step(&status)) {
    auto m = dds::FromCdr<msg::Measurement>(stmt->Bytes(0));
    if (!m.ok()) return m.status();
    out.push_back({*m, stmt->Text(1), stmt->Int(2) != 0});
  }
  if (!status.ok()) return status;
  return out;
}

StatusOr<std::vector<JournalEntry>> GatewayStore::JournalEntries() { return SelectJournal("", ""); }

StatusOr<std::vector<JournalEntry>> GatewayStore::JournalOf(const std::string& session_id) {
  return SelectJournal("WHERE session_id = ?", session_id);
}

StatusOr<std::vector<JournalEntry>> GatewayStore::UnconfirmedJournal() {
  return SelectJournal("WHERE acknowledged = 0", "");
}

StatusOr<std::map<std::string, StoredCounts>> GatewayStore::CountsBySession() {
  MutexLock db(&sync_->db);
  std::map<std::string, StoredCounts> out;
  for (const bool readings : {true, false}) {
    auto stmt =
        db_.Prepare(readings ? "SELECT session_id, COUNT(*) FROM journal GROUP BY session_id"
                             : "SELECT session_id, COUNT(*) FROM agents GROUP BY session_id");
    if (!stmt.ok()) return stmt.status();
    Status status;
    while (stmt->Step(&status)) {
      StoredCounts& c = out[stmt->Text(0)];
      (readings ? c.readings : c.agents) = static_cast<uint32_t>(stmt->Int(1));
    }
    if (!status.ok()) return status;
  }
  return out;
}

StatusOr<int64_t> GatewayStore::PendingCount() {
  MutexLock db(&sync_->db);
  auto stmt = db_.Prepare("SELECT COUNT(*) FROM journal WHERE acknowledged = 0");
  if (!stmt.ok()) return stmt.status();
  Status status;
  int64_t n = 0;
  if (stmt->Step(&status)) n = stmt->Int(0);
  if (!status.ok()) return status;
  return n;
}

StatusOr<int64_t> GatewayStore::PendingCount(const std::string& session_id) {
  MutexLock db(&sync_->db);
  auto stmt = db_.Prepare("SELECT COUNT(*) FROM journal WHERE session_id = ? AND acknowledged = 0");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, session_id);
  Status status;
  int64_t n = 0;
  if (stmt->Step(&status)) n = stmt->Int(0);
  if (!status.ok()) return status;
  return n;
}

Status GatewayStore::PutFinalMap(const msg::MapEstimate& map) {
  MutexLock db(&sync_->db);
  auto stmt = db_.Prepare(
      "INSERT INTO final_maps (session_id, version, cdr) VALUES (?, ?, ?) ON CONFLICT "
      "(session_id) DO UPDATE SET version = excluded.version, cdr = excluded.cdr WHERE "
      "excluded.version > final_maps.version");
  if (!stmt.ok()) return stmt.status();
  const std::vector<uint8_t> cdr = dds::ToCdr(map);
  stmt->Bind(1, map.session_id()).Bind(2, static_cast<int64_t>(map.version()));
  stmt->BindBlob(3, cdr.data(), cdr.size());
  return stmt->Run();
}

StatusOr<std::optional<msg::MapEstimate>> GatewayStore::FinalMap(const std::string& session_id) {
  MutexLock db(&sync_->db);
  auto stmt = db_.Prepare("SELECT cdr FROM final_maps WHERE session_id = ?");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, session_id);
  Status status;
  std::optional<msg::MapEstimate> out;
  if (stmt->Step(&status)) {
    auto map = dds::FromCdr<msg::MapEstimate>(stmt->Bytes(0));
    if (!map.ok()) return map.status();
    out = *map;
  }
  if (!status.ok()) return status;
  return out;
}

Status GatewayStore::DeleteSession(const std::string& session_id) {
  MutexLock db(&sync_->db);
  BIONIC_RETURN_IF_ERROR(db_.Exec("BEGIN IMMEDIATE"));
  for (const char* table : {"journal", "agents", "session_ends", "final_maps", "sessions"}) {
    auto stmt = db_.Prepare(std::string("DELETE FROM ") + table + " WHERE session_id = ?");
    Status status = stmt.ok() ? stmt->Bind(1, session_id).Run() : stmt.status();
    if (!status.ok()) {
      (void)db_.Exec("ROLLBACK");
      return status;
    }
  }
  return db_.Exec("COMMIT");
}

}  // namespace bionic::gateway
