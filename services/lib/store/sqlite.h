// A thin RAII layer over the SQLite C API: a connection, prepared statements with typed
// binding, and errors as Status. Nothing else in the project talks to sqlite3_* directly.
//
//   StatusOr<Database> db = Database::Open(path);
//   if (!db.ok()) return db.status();
//   BIONIC_RETURN_IF_ERROR(db->Exec("CREATE TABLE IF NOT EXISTS t (k TEXT PRIMARY KEY, v REAL)"));
//   StatusOr<Statement> put = db->Prepare("INSERT OR REPLACE INTO t (k, v) VALUES (?, ?)");
//   if (!put.ok()) return put.status();
//   put->Bind(1, key).Bind(2, value);
//   BIONIC_RETURN_IF_ERROR(put->Run());
//
//   StatusOr<Statement> get = db->Prepare("SELECT v FROM t WHERE k = ?");
//   if (!get.ok()) return get.status();
//   get->Bind(1, key);
//   Status status;
//   while (get->Step(&status)) Use(get->Real(0));
//   BIONIC_RETURN_IF_ERROR(status);
//
// Failures of SQLite at run time (a file that cannot be opened, a lock held too long, a full
// disk, a constraint) are kUnavailable with SQLite's message; an SQL text SQLite refuses to
// prepare is kInternal, as it is a fault of the program. The connection is opened in SQLite's
// serialized mode, but a Statement, and sqlite3_changes on raw(), belong to one thread at a
// time: a store shared by threads holds a lock around each use (as the gateway's store does).
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"

namespace bionic::store {

// A prepared statement, made by Database::Prepare; it finalizes itself. It must not outlive
// the Database that prepared it. Movable into place, not assignable.
class Statement {
 public:
  Statement(sqlite3* db, sqlite3_stmt* stmt) : db_(db), stmt_(stmt) {}
  ~Statement();
  Statement(Statement&& o) noexcept : db_(o.db_), stmt_(o.stmt_) { o.stmt_ = nullptr; }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Parameters are 1-based, as in SQL; each Bind returns the statement, so binds chain. The
  // values are copied. A bind reports nothing: an index past the statement's parameters is
  // ignored. Integers are bound as int64_t: an int or uint64_t argument is ambiguous between
  // the int64_t and double overloads, so cast it.
  Statement& Bind(int index, int64_t value);
  Statement& Bind(int index, double value);  // NaN becomes NULL
  Statement& Bind(int index, const std::string& text);
  // `bytes` bytes from `data` (CDR, a layer of doubles in this host's byte order).
  Statement& BindBlob(int index, const void* data, size_t bytes);
  Statement& BindNull(int index);
  // True while a row is available; false when done or on an error, which is then stored in
  // *status (kUnavailable) when `status` is not null. Reset before running it again.
  bool Step(Status* status);
  // Steps to completion, ignoring any rows, then Resets; the error that stopped it, else Ok.
  Status Run();
  // Rewinds the statement and clears its bindings (all parameters NULL again).
  void Reset();

  // The current row's columns, 0-based (unlike parameters); valid after Step returned true.
  int64_t Int(int column) const { return sqlite3_column_int64(stmt_, column); }  // NULL: 0
  double Real(int column) const;                                                 // NULL: NaN
  std::string Text(int column) const;                                            // NULL: ""
  // A BLOB of doubles in this host's byte order (a map layer); trailing bytes short of a double
  // are dropped, NULL reads as empty.
  std::vector<double> Doubles(int column) const;
  std::vector<uint8_t> Bytes(int column) const;  // a BLOB's bytes; NULL reads as empty

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_;
};

// One connection to a database file; closed when destroyed. Movable, not copyable.
class Database {
 public:
  // Open(path) writable, the file created owner-only, and it and its WAL and shared-memory
  // files tightened to 0600 if an older version left them readable by others: for files that
  // hold tokens or people's movement trails. kUnavailable when that cannot be done. The process
  // umask is 077 while the file is opened, for every thread.
  static StatusOr<Database> OpenOwnerOnly(const std::string& path);
  // Opens the file, creating it when missing unless `read_only`. A writable connection uses WAL
  // journaling (readers never block the writer) and synchronous=FULL (a commit survives a
  // power cut). `busy_timeout_ms` is how long a statement waits for another process's lock
  // (recorder, export, analyze share the file) before failing. kUnavailable when the file
  // cannot be opened or set up.
  static StatusOr<Database> Open(const std::string& path, bool read_only = false,
                                 int busy_timeout_ms = 5000);
  ~Database();
  Database(Database&& o) noexcept : db_(o.db_) { o.db_ = nullptr; }
  Database& operator=(Database&& o) noexcept;
  Database(const Database&) = delete;

  // Runs one or more `;`-separated statements without parameters or results (a schema, BEGIN,
  // COMMIT, a pragma). kUnavailable with SQLite's message on failure.
  Status Exec(const std::string& sql);
  // One statement with `?` parameters. kInternal, naming the SQL, when SQLite refuses it.
  StatusOr<Statement> Prepare(const std::string& sql);
  // The connection, for the few calls this layer does not wrap (sqlite3_changes).
  sqlite3* raw() const { return db_; }

 private:
  explicit Database(sqlite3* db) : db_(db) {}
  sqlite3* db_ = nullptr;
};

}  // namespace bionic::store
