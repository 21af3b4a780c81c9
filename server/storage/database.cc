#include "server/storage/database.h"

#include <fcntl.h>
#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <utility>

namespace hevcal::storage {

Status SqliteStatus(int extended_code, std::string_view message) {
  std::string text = "sqlite: ";
  text += message;
  text += " (";
  text += sqlite3_errstr(extended_code);
  text += ", code ";
  text += std::to_string(extended_code);
  text += ")";
  switch (extended_code) {
    case SQLITE_OK:
    case SQLITE_DONE:
    case SQLITE_ROW:
      return Status::Ok();
    case SQLITE_CONSTRAINT_UNIQUE:
    case SQLITE_CONSTRAINT_PRIMARYKEY:
      return Status::AlreadyExists(std::move(text));
    case SQLITE_CONSTRAINT_FOREIGNKEY:
      return Status::FailedPrecondition(std::move(text));
    default:
      break;
  }
  switch (extended_code & 0xFF) {
    case SQLITE_CONSTRAINT:
    case SQLITE_MISMATCH:
    case SQLITE_TOOBIG:
      return Status::InvalidArgument(std::move(text));
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
    case SQLITE_IOERR:
    case SQLITE_CANTOPEN:
    case SQLITE_PROTOCOL:
      return Status::Unavailable(std::move(text));
    case SQLITE_CORRUPT:
    case SQLITE_NOTADB:
      return Status::DataLoss(std::move(text));
    case SQLITE_FULL:
    case SQLITE_NOMEM:
      return Status::ResourceExhausted(std::move(text));
    case SQLITE_READONLY:
    case SQLITE_PERM:
    case SQLITE_AUTH:
      return Status::PermissionDenied(std::move(text));
    default:
      return Status::Internal(std::move(text));
  }
}

// ---- Statement ----

Statement::Statement(Database* db, sqlite3_stmt* stmt, bool owned, bool* in_use)
    : db_(db), stmt_(stmt), owned_(owned), in_use_(in_use) {}

Statement::Statement(Statement&& other) noexcept
    : db_(other.db_),
      stmt_(other.stmt_),
      owned_(other.owned_),
      in_use_(other.in_use_),
      bind_error_(other.bind_error_) {
  other.stmt_ = nullptr;
  other.in_use_ = nullptr;
}

Statement::~Statement() {
  if (stmt_ == nullptr) return;
  if (owned_) {
    sqlite3_finalize(stmt_);
    return;
  }
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
  if (in_use_ != nullptr) *in_use_ = false;
}

void Statement::RecordBindError(int rc) {
  if (rc != SQLITE_OK && bind_error_ == 0) bind_error_ = rc;
}

Statement& Statement::Bind(int index, std::int64_t value) {
  RecordBindError(sqlite3_bind_int64(stmt_, index, value));
  return *this;
}

Statement& Statement::Bind(int index, double value) {
  RecordBindError(sqlite3_bind_double(stmt_, index, value));
  return *this;
}

Statement& Statement::Bind(int index, std::string_view text) {
  // A default-constructed view has no data pointer, which SQLite would bind as NULL; text
  // binds are always text ('' for an empty view), so `?1 = ''` filters work.
  RecordBindError(sqlite3_bind_text64(stmt_, index, text.data() != nullptr ? text.data() : "", text.size(),
                                      SQLITE_TRANSIENT, SQLITE_UTF8));
  return *this;
}

Statement& Statement::BindBlob(int index, std::string_view bytes) {
  RecordBindError(sqlite3_bind_blob64(stmt_, index, bytes.data() != nullptr ? bytes.data() : "", bytes.size(),
                                      SQLITE_TRANSIENT));
  return *this;
}

Statement& Statement::BindNull(int index) {
  RecordBindError(sqlite3_bind_null(stmt_, index));
  return *this;
}

Result<bool> Statement::Step() {
  if (bind_error_ != 0) return db_->LastError(bind_error_, "bind");
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  return db_->LastError(rc, sqlite3_sql(stmt_));
}

Status Statement::Run() {
  while (true) {
    HEVCAL_ASSIGN_OR_RETURN(const bool row, Step());
    if (!row) return Status::Ok();
  }
}

std::int64_t Statement::ColumnInt(int column) const { return sqlite3_column_int64(stmt_, column); }

double Statement::ColumnDouble(int column) const { return sqlite3_column_double(stmt_, column); }

std::string_view Statement::ColumnText(int column) const {
  const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, column));
  if (text == nullptr) return {};
  return std::string_view(text, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column)));
}

bool Statement::ColumnIsNull(int column) const {
  return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
}

// ---- Database ----

Database::Database(sqlite3* handle, std::string path, const util::Clock* clock)
    : handle_(handle), path_(std::move(path)), clock_(clock != nullptr ? clock : &util::SystemClock()) {}

Database::~Database() {
  for (auto& [sql, entry] : cache_) sqlite3_finalize(entry->stmt);
  sqlite3_close_v2(handle_);
}

Result<std::unique_ptr<Database>> Database::Open(const std::string& path,
                                                 const DatabaseOptions& options) {
  sqlite3* handle = nullptr;
  int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX;
  if (!options.must_exist) {
    flags |= SQLITE_OPEN_CREATE;
    // A new database is readable by its owner only (SQLite would create it 0644); its -wal
    // and -shm files take the database file's mode.
    if (!path.empty() && path != ":memory:" && !path.starts_with("file:")) {
      const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
      if (fd >= 0) ::close(fd);
    }
  }
  const int rc = sqlite3_open_v2(path.c_str(), &handle, flags, nullptr);
  if (rc != SQLITE_OK) {
    std::string message = handle != nullptr ? sqlite3_errmsg(handle) : "out of memory";
    const int code = handle != nullptr ? sqlite3_extended_errcode(handle) : rc;
    sqlite3_close_v2(handle);
    return SqliteStatus(code, "cannot open " + path + ": " + message);
  }
  sqlite3_extended_result_codes(handle, 1);
  std::unique_ptr<Database> db(new Database(handle, path, options.clock));
  sqlite3_busy_timeout(handle, options.busy_timeout_ms);
  HEVCAL_ASSIGN_OR_RETURN(Statement journal, db->Prepare("PRAGMA journal_mode=WAL"));
  HEVCAL_ASSIGN_OR_RETURN(const bool row, journal.Step());
  if (!row || journal.ColumnText(0) != "wal") {
    return Status::Unavailable("sqlite: cannot switch " + path + " to WAL journaling");
  }
  HEVCAL_RETURN_IF_ERROR(db->Exec("PRAGMA synchronous=FULL; PRAGMA foreign_keys=ON;"));
  return db;
}

Status Database::LastError(int rc, std::string_view context) const {
  std::string message(context);
  message += ": ";
  message += sqlite3_errmsg(handle_);
  const int extended = sqlite3_extended_errcode(handle_);
  // sqlite3_errmsg describes the connection's last error; prefer its extended code when it
  // refines `rc`.
  return SqliteStatus((extended & 0xFF) == (rc & 0xFF) ? extended : rc, message);
}

Status Database::Exec(std::string_view sql) {
  const std::string text(sql);
  char* error = nullptr;
  const int rc = sqlite3_exec(handle_, text.c_str(), nullptr, nullptr, &error);
  if (rc == SQLITE_OK) return Status::Ok();
  std::string message = error != nullptr ? error : "exec failed";
  sqlite3_free(error);
  return SqliteStatus(sqlite3_extended_errcode(handle_), message);
}

Result<Statement> Database::Prepare(std::string_view sql) {
  auto it = cache_.find(std::string(sql));
  if (it != cache_.end() && !it->second->in_use) {
    it->second->in_use = true;
    return Statement(this, it->second->stmt, /*owned=*/false, &it->second->in_use);
  }
  sqlite3_stmt* stmt = nullptr;
  const int rc = sqlite3_prepare_v3(handle_, sql.data(), static_cast<int>(sql.size()),
                                    SQLITE_PREPARE_PERSISTENT, &stmt, nullptr);
  if (rc != SQLITE_OK) return LastError(rc, "prepare");
  if (it != cache_.end()) {
    // The cached copy is busy (a nested use of the same SQL): hand out a private one.
    return Statement(this, stmt, /*owned=*/true, nullptr);
  }
  auto entry = std::make_unique<CachedStatement>();
  entry->stmt = stmt;
  entry->in_use = true;
  bool* flag = &entry->in_use;
  cache_.emplace(std::string(sql), std::move(entry));
  return Statement(this, stmt, /*owned=*/false, flag);
}

Result<std::int64_t> Database::QueryInt(std::string_view sql) {
  HEVCAL_ASSIGN_OR_RETURN(Statement statement, Prepare(sql));
  HEVCAL_ASSIGN_OR_RETURN(const bool row, statement.Step());
  if (!row) return Status::NotFound("no row from: " + std::string(sql));
  return statement.ColumnInt(0);
}

std::int64_t Database::LastInsertRowId() const { return sqlite3_last_insert_rowid(handle_); }

bool Database::InTransaction() const { return sqlite3_get_autocommit(handle_) == 0; }

// ---- Transaction ----

Result<Transaction> Transaction::Begin(Database& db, Mode mode) {
  HEVCAL_RETURN_IF_ERROR(db.Exec(mode == Mode::kImmediate ? "BEGIN IMMEDIATE" : "BEGIN DEFERRED"));
  return Transaction(&db);
}

Transaction::Transaction(Transaction&& other) noexcept : db_(other.db_) { other.db_ = nullptr; }

Transaction::~Transaction() {
  if (db_ != nullptr && db_->InTransaction()) {
    // A failed rollback leaves nothing more to do: SQLite rolls back on close.
    (void)db_->Exec("ROLLBACK");
  }
}

Status Transaction::Commit() {
  if (db_ == nullptr) return Status::FailedPrecondition("transaction already finished");
  Status status = db_->Exec("COMMIT");
  if (status.ok()) db_ = nullptr;
  return status;
}

// ---- DatabasePool ----

Result<std::unique_ptr<DatabasePool>> DatabasePool::Open(const std::string& path, int size,
                                                         const DatabaseOptions& options) {
  std::unique_ptr<DatabasePool> pool(new DatabasePool(path));
  for (int i = 0; i < std::max(size, 1); ++i) {
    HEVCAL_ASSIGN_OR_RETURN(std::unique_ptr<Database> db, Database::Open(path, options));
    pool->Release(std::move(db));
  }
  return pool;
}

DatabasePool::Lease DatabasePool::Acquire() {
  MutexLock lock(&mutex_);
  available_.Wait(&mutex_, [this] {
    mutex_.AssertHeld();
    return !idle_.empty();
  });
  std::unique_ptr<Database> db = std::move(idle_.back());
  idle_.pop_back();
  return Lease(this, std::move(db));
}

void DatabasePool::Release(std::unique_ptr<Database> db) {
  {
    MutexLock lock(&mutex_);
    idle_.push_back(std::move(db));
  }
  available_.Signal();
}

DatabasePool::Lease::~Lease() {
  if (pool_ != nullptr && db_ != nullptr) pool_->Release(std::move(db_));
}

}  // namespace hevcal::storage
