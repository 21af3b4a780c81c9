#include "server/storage/database.h"

#include <thread>

#include <gtest/gtest.h>

#include "tests/server/temp_dir.h"

namespace hevcal::storage {
namespace {

using hevcal::testing::TempDir;

std::unique_ptr<Database> OpenOrDie(const std::string& path) {
  auto db = Database::Open(path);
  EXPECT_TRUE(db.ok()) << db.status().ToString();
  return std::move(db).value();
}

TEST(Database, OpensWithWalFullSyncAndForeignKeys) {
  TempDir dir;
  auto db = OpenOrDie(dir.File("a.db"));
  auto journal = db->Prepare("PRAGMA journal_mode");
  ASSERT_TRUE(journal.ok());
  ASSERT_TRUE(*journal->Step());
  EXPECT_EQ(journal->ColumnText(0), "wal");
  EXPECT_EQ(*db->QueryInt("PRAGMA synchronous"), 2);  // FULL
  EXPECT_EQ(*db->QueryInt("PRAGMA foreign_keys"), 1);
  EXPECT_EQ(*db->QueryInt("PRAGMA busy_timeout"), 5000);
}

TEST(Database, BindsParametersAndReadsColumns) {
  TempDir dir;
  auto db = OpenOrDie(dir.File("a.db"));
  ASSERT_TRUE(db->Exec("CREATE TABLE t (i INTEGER, d REAL, s TEXT, n TEXT)").ok());
  {
    auto insert = db->Prepare("INSERT INTO t VALUES (?1, ?2, ?3, ?4)");
    ASSERT_TRUE(insert.ok());
    insert->BindAll(std::int64_t{42}, 2.5, std::string("it's ' \"quoted\"; DROP TABLE t"));
    insert->BindNull(4);
    ASSERT_TRUE(insert->Run().ok());
  }
  auto select = db->Prepare("SELECT i, d, s, n FROM t WHERE s LIKE ?1");
  ASSERT_TRUE(select.ok());
  select->Bind(1, "it's%");
  ASSERT_TRUE(*select->Step());
  EXPECT_EQ(select->ColumnInt(0), 42);
  EXPECT_EQ(select->ColumnDouble(1), 2.5);
  EXPECT_EQ(select->ColumnText(2), "it's ' \"quoted\"; DROP TABLE t");
  EXPECT_TRUE(select->ColumnIsNull(3));
  EXPECT_FALSE(*select->Step());
}

TEST(Database, AnEmptyTextViewBindsAsEmptyTextNotNull) {
  TempDir dir;
  auto db = OpenOrDie(dir.File("a.db"));
  auto select = db->Prepare("SELECT ?1 = '', ?1 IS NULL");
  ASSERT_TRUE(select.ok());
  select->Bind(1, std::string_view());
  ASSERT_TRUE(*select->Step());
  EXPECT_EQ(select->ColumnInt(0), 1);
  EXPECT_EQ(select->ColumnInt(1), 0);
}

TEST(Database, BindErrorsAreReportedByStep) {
  TempDir dir;
  auto db = OpenOrDie(dir.File("a.db"));
  auto select = db->Prepare("SELECT ?1");
  ASSERT_TRUE(select.ok());
  select->Bind(5, 1);
  EXPECT_FALSE(select->Step().ok());
}

TEST(Database, ConstraintViolationsHaveTypedCodes) {
  TempDir dir;
  auto db = OpenOrDie(dir.File("a.db"));
  ASSERT_TRUE(db->Exec("CREATE TABLE p (id INTEGER PRIMARY KEY, u TEXT UNIQUE, c INTEGER CHECK (c > 0));"
                       "CREATE TABLE k (p INTEGER REFERENCES p(id));"
                       "INSERT INTO p VALUES (1, 'a', 1);")
                  .ok());
  EXPECT_EQ(db->Exec("INSERT INTO p VALUES (2, 'a', 1)").code(), StatusCode::kAlreadyExists);
  EXPECT_EQ(db->Exec("INSERT INTO p VALUES (1, 'b', 1)").code(), StatusCode::kAlreadyExists);
  EXPECT_EQ(db->Exec("INSERT INTO k VALUES (7)").code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(db->Exec("INSERT INTO p VALUES (3, 'c', 0)").code(), StatusCode::kInvalidArgument);
  auto insert = db->Prepare("INSERT INTO p (id, u, c) VALUES (?1, ?2, 1)");
  ASSERT_TRUE(insert.ok());
  insert->BindAll(std::int64_t{9}, "a");
  const Status status = insert->Run();
  EXPECT_EQ(status.code(), StatusCode::kAlreadyExists) << status.ToString();
  EXPECT_NE(status.message().find("UNIQUE"), std::string::npos);
  EXPECT_EQ(db->Exec("SELEC nonsense").code(), StatusCode::kInternal);
}

TEST(Database, SqliteStatusMapsCodes) {
  EXPECT_EQ(SqliteStatus(5 /* SQLITE_BUSY */, "x").code(), StatusCode::kUnavailable);
  EXPECT_EQ(SqliteStatus(11 /* SQLITE_CORRUPT */, "x").code(), StatusCode::kDataLoss);
  EXPECT_EQ(SqliteStatus(2067 /* SQLITE_CONSTRAINT_UNIQUE */, "x").code(), StatusCode::kAlreadyExists);
  EXPECT_EQ(SqliteStatus(787 /* SQLITE_CONSTRAINT_FOREIGNKEY */, "x").code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(SqliteStatus(13 /* SQLITE_FULL */, "x").code(), StatusCode::kResourceExhausted);
  EXPECT_TRUE(SqliteStatus(0, "x").ok());
}

TEST(Database, PreparedStatementsAreCachedAndNestedUseGetsItsOwn) {
  TempDir dir;
  auto db = OpenOrDie(dir.File("a.db"));
  ASSERT_TRUE(db->Exec("CREATE TABLE t (i INTEGER); INSERT INTO t VALUES (1), (2);").ok());
  constexpr char kSql[] = "SELECT i FROM t ORDER BY i";
  auto outer = db->Prepare(kSql);
  ASSERT_TRUE(outer.ok());
  ASSERT_TRUE(*outer->Step());
  {
    auto inner = db->Prepare(kSql);  // the cached one is busy: a private copy
    ASSERT_TRUE(inner.ok());
    ASSERT_TRUE(*inner->Step());
    EXPECT_EQ(inner->ColumnInt(0), 1);
  }
  ASSERT_TRUE(*outer->Step());
  EXPECT_EQ(outer->ColumnInt(0), 2);
  for (int i = 0; i < 3; ++i) {  // reused after reset
    auto again = db->Prepare("SELECT COUNT(*) FROM t");
    ASSERT_TRUE(again.ok());
    ASSERT_TRUE(*again->Step());
    EXPECT_EQ(again->ColumnInt(0), 2);
  }
}

TEST(Transaction, RollsBackUnlessCommitted) {
  TempDir dir;
  auto db = OpenOrDie(dir.File("a.db"));
  ASSERT_TRUE(db->Exec("CREATE TABLE t (i INTEGER)").ok());
  {
    auto transaction = Transaction::Begin(*db);
    ASSERT_TRUE(transaction.ok());
    EXPECT_TRUE(db->InTransaction());
    ASSERT_TRUE(db->Exec("INSERT INTO t VALUES (1)").ok());
  }
  EXPECT_FALSE(db->InTransaction());
  EXPECT_EQ(*db->QueryInt("SELECT COUNT(*) FROM t"), 0);
  {
    auto transaction = Transaction::Begin(*db);
    ASSERT_TRUE(transaction.ok());
    ASSERT_TRUE(db->Exec("INSERT INTO t VALUES (1)").ok());
    ASSERT_TRUE(transaction->Commit().ok());
    EXPECT_FALSE(transaction->Commit().ok());
  }
  EXPECT_EQ(*db->QueryInt("SELECT COUNT(*) FROM t"), 1);
}

TEST(Transaction, ImmediateWritersSerialiseThroughTheBusyTimeout) {
  TempDir dir;
  auto a = OpenOrDie(dir.File("a.db"));
  auto b = OpenOrDie(dir.File("a.db"));
  ASSERT_TRUE(a->Exec("CREATE TABLE t (i INTEGER)").ok());
  auto first = Transaction::Begin(*a);
  ASSERT_TRUE(first.ok());
  std::thread release([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ASSERT_TRUE(a->Exec("INSERT INTO t VALUES (1)").ok());
    ASSERT_TRUE(first->Commit().ok());
  });
  auto second = Transaction::Begin(*b);  // waits for the first writer
  release.join();
  ASSERT_TRUE(second.ok()) << second.status().ToString();
  ASSERT_TRUE(b->Exec("INSERT INTO t VALUES (2)").ok());
  ASSERT_TRUE(second->Commit().ok());
  EXPECT_EQ(*b->QueryInt("SELECT COUNT(*) FROM t"), 2);
}

TEST(Transaction, BusyBeyondTheTimeoutIsUnavailable) {
  TempDir dir;
  DatabaseOptions quick;
  quick.busy_timeout_ms = 50;
  auto a = OpenOrDie(dir.File("a.db"));
  auto b = Database::Open(dir.File("a.db"), quick);
  ASSERT_TRUE(b.ok());
  auto first = Transaction::Begin(*a);
  ASSERT_TRUE(first.ok());
  auto second = Transaction::Begin(**b);
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.status().code(), StatusCode::kUnavailable);
}

TEST(DatabasePool, LendsEachConnectionToOneUserAtATime) {
  TempDir dir;
  auto pool = DatabasePool::Open(dir.File("a.db"), 2);
  ASSERT_TRUE(pool.ok());
  {
    auto lease = (*pool)->Acquire();
    ASSERT_TRUE(lease->Exec("CREATE TABLE t (i INTEGER)").ok());
  }
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&pool] {
      for (int i = 0; i < 25; ++i) {
        auto lease = (*pool)->Acquire();
        auto transaction = Transaction::Begin(*lease);
        ASSERT_TRUE(transaction.ok());
        ASSERT_TRUE(lease->Exec("INSERT INTO t VALUES (1)").ok());
        ASSERT_TRUE(transaction->Commit().ok());
      }
    });
  }
  for (auto& thread : threads) thread.join();
  EXPECT_EQ(*(*pool)->Acquire()->QueryInt("SELECT COUNT(*) FROM t"), 100);
}

TEST(Database, MustExistRefusesAMissingFile) {
  TempDir dir;
  DatabaseOptions options;
  options.must_exist = true;
  EXPECT_FALSE(Database::Open(dir.File("missing.db"), options).ok());
}

}  // namespace
}  // namespace hevcal::storage
