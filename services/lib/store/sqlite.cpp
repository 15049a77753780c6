#include "store/sqlite.h"

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstring>

namespace bionic::store {

Statement::~Statement() {
  if (stmt_ != nullptr) sqlite3_finalize(stmt_);
}

Statement& Statement::Bind(int index, int64_t value) {
  sqlite3_bind_int64(stmt_, index, value);
  return *this;
}

Statement& Statement::Bind(int index, double value) {
  if (std::isnan(value)) {
    sqlite3_bind_null(stmt_, index);
  } else {
    sqlite3_bind_double(stmt_, index, value);
  }
  return *this;
}

Statement& Statement::Bind(int index, const std::string& text) {
  sqlite3_bind_text(stmt_, index, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT);
  return *this;
}

Statement& Statement::BindBlob(int index, const void* data, size_t bytes) {
  sqlite3_bind_blob(stmt_, index, data, static_cast<int>(bytes), SQLITE_TRANSIENT);
  return *this;
}

Statement& Statement::BindNull(int index) {
  sqlite3_bind_null(stmt_, index);
  return *this;
}

bool Statement::Step(Status* status) {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc != SQLITE_DONE && status != nullptr) {
    *status = Status::Unavailable(std::string("sqlite: ") + sqlite3_errmsg(db_));
  }
  return false;
}

Status Statement::Run() {
  Status status;
  while (Step(&status)) {
  }
  Reset();
  return status;
}

void Statement::Reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

double Statement::Real(int column) const {
  if (sqlite3_column_type(stmt_, column) == SQLITE_NULL) return std::nan("");
  return sqlite3_column_double(stmt_, column);
}

std::string Statement::Text(int column) const {
  const unsigned char* text = sqlite3_column_text(stmt_, column);
  return text == nullptr ? std::string() : std::string(reinterpret_cast<const char*>(text));
}

std::vector<double> Statement::Doubles(int column) const {
  const void* blob = sqlite3_column_blob(stmt_, column);
  const int bytes = sqlite3_column_bytes(stmt_, column);
  std::vector<double> out(static_cast<size_t>(bytes) / sizeof(double));
  if (blob != nullptr && !out.empty()) std::memcpy(out.data(), blob, out.size() * sizeof(double));
  return out;
}

std::vector<uint8_t> Statement::Bytes(int column) const {
  const auto* blob = static_cast<const uint8_t*>(sqlite3_column_blob(stmt_, column));
  const int bytes = sqlite3_column_bytes(stmt_, column);
  return blob == nullptr ? std::vector<uint8_t>() : std::vector<uint8_t>(blob, blob + bytes);
}

StatusOr<Database> Database::OpenOwnerOnly(const std::string& path) {
  const mode_t previous = ::umask(077);
  auto db = Open(path);
  ::umask(previous);
  if (!db.ok()) return db.status();
  for (const std::string& file : {path, path + "-wal", path + "-shm"}) {
    if (::chmod(file.c_str(), 0600) != 0 && errno != ENOENT) {
      return Status::Unavailable("cannot make " + file + " owner-only: " + std::strerror(errno));
    }
  }
  return db;
}

StatusOr<Database> Database::Open(const std::string& path, bool read_only, int busy_timeout_ms) {
  sqlite3* db = nullptr;
  const int flags = read_only ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  if (sqlite3_open_v2(path.c_str(), &db, flags | SQLITE_OPEN_FULLMUTEX, nullptr) != SQLITE_OK) {
    const std::string message = db != nullptr ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    return Status::Unavailable("cannot open store " + path + ": " + message);
  }
  sqlite3_busy_timeout(db, busy_timeout_ms);
  Database database(db);
  if (!read_only) {
    // WAL: readers (export, analyze) never block the recorder. synchronous=FULL: a reading the
    // recorder has committed survives a power cut.
    BIONIC_RETURN_IF_ERROR(database.Exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL;"));
  }
  return database;
}

Database::~Database() {
  if (db_ != nullptr) sqlite3_close(db_);
}

Database& Database::operator=(Database&& o) noexcept {
  if (this != &o) {
    if (db_ != nullptr) sqlite3_close(db_);
    db_ = o.db_;
    o.db_ = nullptr;
  }
  return *this;
}

Status Database::Exec(const std::string& sql) {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string message = error != nullptr ? error : "unknown error";
    sqlite3_free(error);
    return Status::Unavailable("sqlite: " + message);
  }
  return Status::Ok();
}

StatusOr<Statement> Database::Prepare(const std::string& sql) {
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK) {
    return Status::Internal(std::string("sqlite: ") + sqlite3_errmsg(db_) + " in: " + sql);
  }
  return Statement(db_, stmt);
}

}  // namespace bionic::store
