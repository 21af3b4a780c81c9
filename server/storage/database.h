// A small RAII layer over SQLite: Database (one connection), Statement (a prepared
// statement with bound parameters), Transaction (BEGIN IMMEDIATE ... COMMIT, rolled back
// when not committed) and DatabasePool (a fixed set of connections for the handler pool).
//
// Every connection is opened with WAL journaling, synchronous=FULL, foreign_keys=ON,
// a busy timeout and extended result codes; a database file it creates is mode 0600 (and
// so are its -wal and -shm files, which SQLite creates with the database file's mode). SqliteStatus() is the one place where SQLite
// result codes become a Status: a UNIQUE or PRIMARY KEY violation is kAlreadyExists, a
// foreign-key violation kFailedPrecondition, SQLITE_BUSY/LOCKED kUnavailable, corruption
// kDataLoss. Values always go through Bind(); SQL text is never built from input.
#ifndef HEVCAL_SERVER_STORAGE_DATABASE_H_
#define HEVCAL_SERVER_STORAGE_DATABASE_H_

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "core/mutex.h"
#include "core/status.h"
#include "server/util/clock.h"

struct sqlite3;
struct sqlite3_stmt;

namespace hevcal::storage {

// Maps an (extended) SQLite result code and its message to a Status.
Status SqliteStatus(int extended_code, std::string_view message);

struct DatabaseOptions {
  // How long a statement waits for another connection's write lock, in ms. Default 5000.
  int busy_timeout_ms = 5000;
  // Open an existing database only (no create). Default false.
  bool must_exist = false;
  // What stamps stored rows (created_at, ...); null = util::SystemClock(). Not owned; it
  // must outlive the connection.
  const util::Clock* clock = nullptr;
};

class Database;

// A prepared statement borrowed from its Database's cache (or owned, when the cached one is
// in use). Destruction resets it and clears its bindings. Parameter indexes start at 1,
// column indexes at 0.
//
// Thread-compatible; use it on the thread that uses its Database.
class Statement {
 public:
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&&) = delete;
  Statement(const Statement&) = delete;
  ~Statement();

  Statement& Bind(int index, std::int64_t value);
  Statement& Bind(int index, int value) { return Bind(index, static_cast<std::int64_t>(value)); }
  Statement& Bind(int index, double value);
  Statement& Bind(int index, std::string_view text);
  Statement& Bind(int index, const char* text) { return Bind(index, std::string_view(text)); }
  Statement& Bind(int index, const std::string& text) { return Bind(index, std::string_view(text)); }
  Statement& BindNull(int index);
  // Binary bytes (a BLOB column); read back with ColumnText().
  Statement& BindBlob(int index, std::string_view bytes);

  // Binds all arguments in order from index 1.
  template <typename... Args>
  Statement& BindAll(const Args&... args) {
    int index = 1;
    (Bind(index++, args), ...);
    return *this;
  }

  // Advances: true when a row is available, false when done. The first bind error (for
  // example an index out of range) is reported here.
  Result<bool> Step();
  // Steps until done; for statements that return no rows.
  Status Run();

  std::int64_t ColumnInt(int column) const;
  double ColumnDouble(int column) const;
  // Valid until the next Step() or destruction.
  std::string_view ColumnText(int column) const;
  std::string ColumnString(int column) const { return std::string(ColumnText(column)); }
  bool ColumnIsNull(int column) const;

 private:
  friend class Database;
  Statement(Database* db, sqlite3_stmt* stmt, bool owned, bool* in_use);

  void RecordBindError(int rc);

  Database* db_;
  sqlite3_stmt* stmt_;
  bool owned_;
  bool* in_use_;  // the cache entry's flag, or nullptr when owned
  int bind_error_ = 0;
};

// One SQLite connection with a cache of prepared statements.
//
// Thread-compatible: use it from one thread at a time (DatabasePool hands connections to
// one handler thread at a time).
class Database {
 public:
  static Result<std::unique_ptr<Database>> Open(const std::string& path,
                                                const DatabaseOptions& options = {});
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  // Runs SQL text that may hold several statements and takes no parameters (migrations,
  // pragmas).
  Status Exec(std::string_view sql);
  // Prepares (or takes from the cache) one statement.
  Result<Statement> Prepare(std::string_view sql);
  // Runs one statement that returns a single integer (e.g. "PRAGMA user_version").
  Result<std::int64_t> QueryInt(std::string_view sql);

  std::int64_t LastInsertRowId() const;
  // The clock of DatabaseOptions::clock: the repositories stamp rows with it.
  const util::Clock& clock() const { return *clock_; }
  // True inside BEGIN ... COMMIT.
  bool InTransaction() const;
  const std::string& path() const { return path_; }

  // The Status for the connection's last error, with `context` in front.
  Status LastError(int rc, std::string_view context) const;

 private:
  struct CachedStatement {
    sqlite3_stmt* stmt = nullptr;
    bool in_use = false;
  };
  Database(sqlite3* handle, std::string path, const util::Clock* clock);

  sqlite3* handle_;
  std::string path_;
  const util::Clock* clock_;
  std::unordered_map<std::string, std::unique_ptr<CachedStatement>> cache_;
};

// A write (BEGIN IMMEDIATE) or read (BEGIN DEFERRED) transaction; rolled back on
// destruction unless Commit() succeeded.
//
// Thread-compatible.
class Transaction {
 public:
  enum class Mode { kDeferred, kImmediate };
  static Result<Transaction> Begin(Database& db, Mode mode = Mode::kImmediate);
  Transaction(Transaction&& other) noexcept;
  Transaction& operator=(Transaction&&) = delete;
  ~Transaction();

  Status Commit();

 private:
  explicit Transaction(Database* db) : db_(db) {}
  Database* db_;  // nullptr once committed or rolled back
};

// A fixed set of connections to one database file. Acquire() blocks until one is free.
//
// Thread-safe.
class DatabasePool {
 public:
  // A borrowed connection, returned to the pool on destruction.
  class Lease {
   public:
    Lease(Lease&& other) noexcept : pool_(other.pool_), db_(std::move(other.db_)) {
      other.pool_ = nullptr;
    }
    ~Lease();
    Database& operator*() const { return *db_; }
    Database* operator->() const { return db_.get(); }

   private:
    friend class DatabasePool;
    Lease(DatabasePool* pool, std::unique_ptr<Database> db) : pool_(pool), db_(std::move(db)) {}
    DatabasePool* pool_;
    std::unique_ptr<Database> db_;
  };

  static Result<std::unique_ptr<DatabasePool>> Open(const std::string& path, int size,
                                                    const DatabaseOptions& options = {});
  Lease Acquire();
  const std::string& path() const { return path_; }

 private:
  explicit DatabasePool(std::string path) : path_(std::move(path)) {}
  void Release(std::unique_ptr<Database> db);

  std::string path_;
  Mutex mutex_;
  CondVar available_;
  std::vector<std::unique_ptr<Database>> idle_ GUARDED_BY(mutex_);
};

}  // namespace hevcal::storage

#endif  // HEVCAL_SERVER_STORAGE_DATABASE_H_
