#include "store/session_store.h"

#include "dds/cdr_codec.h"
#include "dds/json_codec.h"
#include "dds/strategy_field.h"

namespace bionic::store {
namespace {

const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS samples (
  id INTEGER PRIMARY KEY,
  topic TEXT NOT NULL, session_id TEXT, instance_key TEXT NOT NULL, writer_guid TEXT NOT NULL,
  source_unix_ns INTEGER NOT NULL, reception_unix_ns INTEGER NOT NULL, payload_json TEXT,
  UNIQUE (topic, writer_guid, instance_key, source_unix_ns));
CREATE TABLE IF NOT EXISTS sessions (
  session_id TEXT PRIMARY KEY, revision INTEGER NOT NULL, name TEXT, active INTEGER,
  origin_lat_deg REAL, origin_lon_deg REAL, cell_size_m REAL, width_cells INTEGER,
  height_cells INTEGER, variable TEXT, unit TEXT, strategy TEXT, created_unix_ms INTEGER,
  cdr BLOB NOT NULL);
CREATE TABLE IF NOT EXISTS readings (
  seq INTEGER PRIMARY KEY,
  session_id TEXT NOT NULL, measurement_id TEXT NOT NULL, agent_id TEXT, agent_seq INTEGER,
  taken_unix_ms INTEGER, published_unix_ms INTEGER, received_unix_ms INTEGER,
  lat_deg REAL, lon_deg REAL, accuracy_m REAL, east_m REAL, north_m REAL, col INTEGER,
  row INTEGER, value REAL, vwc_m3m3 REAL, temperature_c REAL, ec_us_cm REAL, sensor_id TEXT,
  source TEXT, writer_guid TEXT, cdr BLOB NOT NULL,
  UNIQUE (session_id, measurement_id));
CREATE TABLE IF NOT EXISTS goals (
  session_id TEXT NOT NULL, agent_id TEXT NOT NULL, seq INTEGER NOT NULL, map_version INTEGER,
  for_measurement_id TEXT, issued_unix_ms INTEGER, strategy TEXT, waypoint_col INTEGER,
  waypoint_row INTEGER, goal_col INTEGER, goal_row INTEGER, finished INTEGER, cdr BLOB NOT NULL,
  PRIMARY KEY (session_id, agent_id, seq));
CREATE TABLE IF NOT EXISTS map_versions (
  session_id TEXT NOT NULL, version INTEGER NOT NULL, measurement_count INTEGER,
  computed_unix_ms INTEGER, provisional INTEGER, model TEXT, nugget REAL, psill REAL,
  range_m REAL, fitted INTEGER, producer TEXT, PRIMARY KEY (session_id, version));
CREATE TABLE IF NOT EXISTS latest_maps (
  session_id TEXT PRIMARY KEY, version INTEGER NOT NULL, cdr BLOB NOT NULL);
CREATE TABLE IF NOT EXISTS agents (
  session_id TEXT NOT NULL, agent_id TEXT NOT NULL, stamp_unix_ms INTEGER, display_name TEXT,
  status TEXT, lat_deg REAL, lon_deg REAL, accuracy_m REAL, readings INTEGER, source TEXT,
  cdr BLOB NOT NULL, PRIMARY KEY (session_id, agent_id));
)sql";

// Rows changed by the last statement: 0 when INSERT OR IGNORE found the row already there.
bool Changed(const Database& db) { return sqlite3_changes(db.raw()) > 0; }

template <typename T>
StatusOr<std::vector<T>> DecodeRows(StatusOr<Statement> stmt, int column) {
  if (!stmt.ok()) return stmt.status();
  std::vector<T> out;
  Status status;
  while (stmt->Step(&status)) {
    StatusOr<T> message = dds::FromCdr<T>(stmt->Bytes(column));
    if (!message.ok()) return message.status();
    out.push_back(std::move(message).value());
  }
  if (!status.ok()) return status;
  return out;
}

}  // namespace

StatusOr<SessionStore> SessionStore::Open(const std::string& path, bool read_only) {
  // The store holds every person's trail: owner-only, like the gateway's.
  StatusOr<Database> db = read_only ? Database::Open(path, true) : Database::OpenOwnerOnly(path);
  if (!db.ok()) return db.status();
  SessionStore store(std::move(db).value());
  if (!read_only) BIONIC_RETURN_IF_ERROR(store.CreateSchema());
  return store;
}

Status SessionStore::CreateSchema() { return db_.Exec(kSchema); }

StatusOr<bool> SessionStore::PutSample(const SampleRecord& s) {
  auto stmt = db_.Prepare(
      "INSERT OR IGNORE INTO samples (topic, session_id, instance_key, writer_guid, "
      "source_unix_ns, reception_unix_ns, payload_json) VALUES (?, ?, ?, ?, ?, ?, ?)");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, s.topic).Bind(2, s.session_id).Bind(3, s.key).Bind(4, s.writer_guid);
  stmt->Bind(5, s.source_unix_ns).Bind(6, s.reception_unix_ns).Bind(7, s.json);
  BIONIC_RETURN_IF_ERROR(stmt->Run());
  return Changed(db_);
}

StatusOr<bool> SessionStore::PutSession(const msg::SessionConfig& c) {
  auto stmt = db_.Prepare(
      "INSERT INTO sessions (session_id, revision, name, active, origin_lat_deg, origin_lon_deg, "
      "cell_size_m, width_cells, height_cells, variable, unit, strategy, created_unix_ms, cdr) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?) "
      "ON CONFLICT (session_id) DO UPDATE SET revision = excluded.revision, name = excluded.name,"
      " active = excluded.active, origin_lat_deg = excluded.origin_lat_deg, origin_lon_deg = "
      "excluded.origin_lon_deg, cell_size_m = excluded.cell_size_m, width_cells = "
      "excluded.width_cells, height_cells = excluded.height_cells, variable = excluded.variable,"
      " unit = excluded.unit, strategy = excluded.strategy, cdr = excluded.cdr "
      "WHERE excluded.revision > sessions.revision");
  if (!stmt.ok()) return stmt.status();
  const std::vector<uint8_t> cdr = dds::ToCdr(c);
  stmt->Bind(1, c.session_id()).Bind(2, static_cast<int64_t>(c.revision())).Bind(3, c.name());
  stmt->Bind(4, static_cast<int64_t>(c.active())).Bind(5, c.origin_lat_deg());
  stmt->Bind(6, c.origin_lon_deg()).Bind(7, c.cell_size_m());
  stmt->Bind(8, static_cast<int64_t>(c.width_cells()));
  stmt->Bind(9, static_cast<int64_t>(c.height_cells())).Bind(10, c.variable()).Bind(11, c.unit());
  stmt->Bind(12, dds::StrategyOf(c));
  stmt->Bind(13, static_cast<int64_t>(c.created_unix_ms())).BindBlob(14, cdr.data(), cdr.size());
  BIONIC_RETURN_IF_ERROR(stmt->Run());
  return Changed(db_);
}

StatusOr<bool> SessionStore::PutReading(const msg::Measurement& m, const std::string& writer_guid,
                                        int64_t received_unix_ms) {
  auto stmt = db_.Prepare(
      "INSERT OR IGNORE INTO readings (session_id, measurement_id, agent_id, agent_seq, "
      "taken_unix_ms, published_unix_ms, received_unix_ms, lat_deg, lon_deg, accuracy_m, east_m,"
      " north_m, col, row, value, vwc_m3m3, temperature_c, ec_us_cm, sensor_id, source, "
      "writer_guid, cdr) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
      "?)");
  if (!stmt.ok()) return stmt.status();
  const std::vector<uint8_t> cdr = dds::ToCdr(m);
  stmt->Bind(1, m.session_id()).Bind(2, m.measurement_id()).Bind(3, m.agent_id());
  stmt->Bind(4, static_cast<int64_t>(m.agent_seq()))
      .Bind(5, static_cast<int64_t>(m.taken_unix_ms()));
  stmt->Bind(6, static_cast<int64_t>(m.published_unix_ms())).Bind(7, received_unix_ms);
  stmt->Bind(8, m.fix().lat_deg()).Bind(9, m.fix().lon_deg()).Bind(10, m.fix().accuracy_m());
  stmt->Bind(11, m.position().east_m()).Bind(12, m.position().north_m());
  stmt->Bind(13, static_cast<int64_t>(m.position().col()));
  stmt->Bind(14, static_cast<int64_t>(m.position().row())).Bind(15, m.value());
  stmt->Bind(16, m.vwc_m3m3()).Bind(17, m.temperature_c()).Bind(18, m.ec_us_cm());
  stmt->Bind(19, m.sensor_id()).Bind(20, m.source()).Bind(21, writer_guid);
  stmt->BindBlob(22, cdr.data(), cdr.size());
  BIONIC_RETURN_IF_ERROR(stmt->Run());
  return Changed(db_);
}

StatusOr<bool> SessionStore::PutGoal(const msg::GoalAssignment& g) {
  auto stmt = db_.Prepare(
      "INSERT OR IGNORE INTO goals (session_id, agent_id, seq, map_version, for_measurement_id, "
      "issued_unix_ms, strategy, waypoint_col, waypoint_row, goal_col, goal_row, finished, cdr) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  if (!stmt.ok()) return stmt.status();
  const std::vector<uint8_t> cdr = dds::ToCdr(g);
  stmt->Bind(1, g.session_id()).Bind(2, g.agent_id()).Bind(3, static_cast<int64_t>(g.seq()));
  stmt->Bind(4, static_cast<int64_t>(g.map_version())).Bind(5, g.for_measurement_id());
  stmt->Bind(6, static_cast<int64_t>(g.issued_unix_ms()));
  stmt->Bind(7, dds::StrategyOf(g));
  stmt->Bind(8, static_cast<int64_t>(g.waypoint().col()));
  stmt->Bind(9, static_cast<int64_t>(g.waypoint().row()));
  stmt->Bind(10, static_cast<int64_t>(g.goal().col()));
  stmt->Bind(11, static_cast<int64_t>(g.goal().row()));
  stmt->Bind(12, static_cast<int64_t>(g.finished())).BindBlob(13, cdr.data(), cdr.size());
  BIONIC_RETURN_IF_ERROR(stmt->Run());
  return Changed(db_);
}

StatusOr<bool> SessionStore::PutMap(const msg::MapEstimate& m) {
  auto version = db_.Prepare(
      "INSERT OR IGNORE INTO map_versions (session_id, version, measurement_count, "
      "computed_unix_ms, provisional, model, nugget, psill, range_m, fitted, producer) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  if (!version.ok()) return version.status();
  version->Bind(1, m.session_id()).Bind(2, static_cast<int64_t>(m.version()));
  version->Bind(3, static_cast<int64_t>(m.measurement_count()));
  version->Bind(4, static_cast<int64_t>(m.computed_unix_ms()));
  version->Bind(5, static_cast<int64_t>(m.provisional())).Bind(6, m.variogram().model());
  version->Bind(7, m.variogram().nugget()).Bind(8, m.variogram().psill());
  version->Bind(9, m.variogram().range_m()).Bind(10, static_cast<int64_t>(m.variogram_fitted()));
  version->Bind(11, m.producer());
  BIONIC_RETURN_IF_ERROR(version->Run());
  const bool inserted = Changed(db_);
  auto latest = db_.Prepare(
      "INSERT INTO latest_maps (session_id, version, cdr) VALUES (?, ?, ?) "
      "ON CONFLICT (session_id) DO UPDATE SET version = excluded.version, cdr = excluded.cdr "
      "WHERE excluded.version > latest_maps.version");
  if (!latest.ok()) return latest.status();
  const std::vector<uint8_t> cdr = dds::ToCdr(m);
  latest->Bind(1, m.session_id()).Bind(2, static_cast<int64_t>(m.version()));
  latest->BindBlob(3, cdr.data(), cdr.size());
  BIONIC_RETURN_IF_ERROR(latest->Run());
  return inserted;
}

StatusOr<bool> SessionStore::PutAgent(const msg::AgentState& a) {
  auto stmt = db_.Prepare(
      "INSERT INTO agents (session_id, agent_id, stamp_unix_ms, display_name, status, lat_deg, "
      "lon_deg, accuracy_m, readings, source, cdr) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?) "
      "ON CONFLICT (session_id, agent_id) DO UPDATE SET stamp_unix_ms = excluded.stamp_unix_ms,"
      " display_name = excluded.display_name, status = excluded.status, lat_deg = "
      "excluded.lat_deg, lon_deg = excluded.lon_deg, accuracy_m = excluded.accuracy_m, "
      "readings = excluded.readings, source = excluded.source, cdr = excluded.cdr "
      "WHERE excluded.stamp_unix_ms >= agents.stamp_unix_ms");
  if (!stmt.ok()) return stmt.status();
  const std::vector<uint8_t> cdr = dds::ToCdr(a);
  stmt->Bind(1, a.session_id())
      .Bind(2, a.agent_id())
      .Bind(3, static_cast<int64_t>(a.stamp_unix_ms()));
  stmt->Bind(4, a.display_name())
      .Bind(5, std::string(a.status() == msg::AGENT_ACTIVE ? "active" : "left"));
  stmt->Bind(6, a.fix().lat_deg()).Bind(7, a.fix().lon_deg()).Bind(8, a.fix().accuracy_m());
  stmt->Bind(9, static_cast<int64_t>(a.readings())).Bind(10, a.source());
  stmt->BindBlob(11, cdr.data(), cdr.size());
  BIONIC_RETURN_IF_ERROR(stmt->Run());
  return Changed(db_);
}

StatusOr<std::vector<msg::SessionConfig>> SessionStore::Sessions() {
  return DecodeRows<msg::SessionConfig>(
      db_.Prepare("SELECT cdr FROM sessions ORDER BY created_unix_ms, session_id"), 0);
}

StatusOr<std::optional<msg::SessionConfig>> SessionStore::Session(const std::string& id) {
  auto stmt = db_.Prepare("SELECT cdr FROM sessions WHERE session_id = ?");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, id);
  auto rows = DecodeRows<msg::SessionConfig>(std::move(stmt), 0);
  if (!rows.ok()) return rows.status();
  if (rows->empty()) return std::optional<msg::SessionConfig>();
  return std::optional<msg::SessionConfig>(rows->front());
}

StatusOr<std::vector<ReadingRow>> SessionStore::Readings(const std::string& id) {
  auto stmt = db_.Prepare(
      "SELECT cdr, writer_guid, received_unix_ms FROM readings WHERE session_id = ? ORDER BY seq");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, id);
  std::vector<ReadingRow> rows;
  Status status;
  while (stmt->Step(&status)) {
    StatusOr<msg::Measurement> m = dds::FromCdr<msg::Measurement>(stmt->Bytes(0));
    if (!m.ok()) return m.status();
    rows.push_back({std::move(m).value(), stmt->Text(1), stmt->Int(2)});
  }
  if (!status.ok()) return status;
  return rows;
}

StatusOr<std::vector<msg::GoalAssignment>> SessionStore::Goals(const std::string& id) {
  auto stmt = db_.Prepare(
      "SELECT cdr FROM goals WHERE session_id = ? ORDER BY issued_unix_ms, "
      "agent_id, seq");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, id);
  return DecodeRows<msg::GoalAssignment>(std::move(stmt), 0);
}

StatusOr<std::vector<msg::GoalAssignment>> SessionStore::LatestGoals(const std::string& id) {
  auto stmt = db_.Prepare(
      "SELECT g.cdr FROM goals g JOIN (SELECT agent_id, MAX(seq) AS seq FROM goals WHERE "
      "session_id = ? GROUP BY agent_id) m ON g.agent_id = m.agent_id AND g.seq = m.seq "
      "WHERE g.session_id = ? ORDER BY g.agent_id");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, id).Bind(2, id);
  return DecodeRows<msg::GoalAssignment>(std::move(stmt), 0);
}

StatusOr<std::optional<msg::MapEstimate>> SessionStore::LatestMap(const std::string& id) {
  auto stmt = db_.Prepare("SELECT cdr FROM latest_maps WHERE session_id = ?");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, id);
  auto rows = DecodeRows<msg::MapEstimate>(std::move(stmt), 0);
  if (!rows.ok()) return rows.status();
  if (rows->empty()) return std::optional<msg::MapEstimate>();
  return std::optional<msg::MapEstimate>(rows->front());
}

StatusOr<std::vector<MapVersionRow>> SessionStore::MapVersions(const std::string& id) {
  auto stmt = db_.Prepare(
      "SELECT version, measurement_count, computed_unix_ms, model, nugget, psill, range_m, "
      "fitted, provisional, producer FROM map_versions WHERE session_id = ? ORDER BY version");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, id);
  std::vector<MapVersionRow> rows;
  Status status;
  while (stmt->Step(&status)) {
    rows.push_back({static_cast<uint64_t>(stmt->Int(0)), static_cast<uint32_t>(stmt->Int(1)),
                    stmt->Int(2), stmt->Text(3), stmt->Real(4), stmt->Real(5), stmt->Real(6),
                    stmt->Int(7) != 0, stmt->Int(8) != 0, stmt->Text(9)});
  }
  if (!status.ok()) return status;
  return rows;
}

StatusOr<std::vector<msg::AgentState>> SessionStore::Agents(const std::string& id) {
  auto stmt = db_.Prepare("SELECT cdr FROM agents WHERE session_id = ? ORDER BY agent_id");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, id);
  return DecodeRows<msg::AgentState>(std::move(stmt), 0);
}

StatusOr<int64_t> SessionStore::SampleCount(const std::string& topic) {
  auto stmt = db_.Prepare("SELECT COUNT(*) FROM samples WHERE topic = ?");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, topic);
  Status status;
  int64_t count = 0;
  if (stmt->Step(&status)) count = stmt->Int(0);
  if (!status.ok()) return status;
  return count;
}

}  // namespace bionic::store
