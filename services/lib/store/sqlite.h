// A thin RAII layer over the SQLite C API: a connection, prepared statements with typed
// binding, and errors as Status. Nothing else in the project talks to sqlite3_* directly.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"

namespace bionic::store {

class Statement {
 public:
  Statement(sqlite3* db, sqlite3_stmt* stmt) : db_(db), stmt_(stmt) {}
  ~Statement();
  Statement(Statement&& o) noexcept : db_(o.db_), stmt_(o.stmt_) { o.stmt_ = nullptr; }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Parameters are 1-based, as in SQL.
  Statement& Bind(int index, int64_t value);
  Statement& Bind(int index, double value);  // NaN becomes NULL
  Statement& Bind(int index, const std::string& text);
  Statement& BindBlob(int index, const void* data, size_t bytes);
  Statement& BindNull(int index);
  // True while a row is available; false when done. Errors become a Status through `status`.
  bool Step(Status* status);
  // Runs to completion.
  Status Run();
  void Reset();

  int64_t Int(int column) const { return sqlite3_column_int64(stmt_, column); }
  double Real(int column) const;  // NULL reads as NaN
  std::string Text(int column) const;
  std::vector<double> Doubles(int column) const;  // a BLOB of doubles
  std::vector<uint8_t> Bytes(int column) const;

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_;
};

class Database {
 public:
  // Opens (creating when missing) with WAL journaling; `busy_timeout_ms` lets several
  // processes (recorder, export, analyze) share the file.
  // Opened writable, created owner-only, and its WAL and shared-memory files tightened to 0600
  // if an older version left them readable by others: for files that hold tokens or people's
  // movement trails.
  static StatusOr<Database> OpenOwnerOnly(const std::string& path);
  static StatusOr<Database> Open(const std::string& path, bool read_only = false,
                                 int busy_timeout_ms = 5000);
  ~Database();
  Database(Database&& o) noexcept : db_(o.db_) { o.db_ = nullptr; }
  Database& operator=(Database&& o) noexcept;
  Database(const Database&) = delete;

  Status Exec(const std::string& sql);
  StatusOr<Statement> Prepare(const std::string& sql);
  sqlite3* raw() const { return db_; }

 private:
  explicit Database(sqlite3* db) : db_(db) {}
  sqlite3* db_ = nullptr;
};

}  // namespace bionic::store
