// Storage guarantees the service's robustness rests on: one run per job (migration 0005
// and InsertRun), database files readable by their owner only, one server per database
// (InstanceLock), and the stored-document size limit.
#include <sys/stat.h>

#include <gtest/gtest.h>

#include "core/limits.h"
#include "server/storage/calibration_repository.h"
#include "server/storage/instance_lock.h"
#include "server/storage/job_repository.h"
#include "server/storage/migrator.h"
#include "server/storage/repositories.h"
#include "server/storage/run_repository.h"
#include "tests/server/temp_dir.h"

namespace hevcal::storage {
namespace {

using hevcal::testing::TempDir;

int Mode(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return -1;
  return static_cast<int>(st.st_mode & 0777);
}

// A job and a calibration for runs to refer to.
std::int64_t JobWithCalibration(Database& db) {
  auto job = InsertJob(db, "simulate", "{}", "{}", "tester");
  EXPECT_TRUE(job.ok()) << job.status().ToString();
  NewCalibration calibration;
  calibration.name = "cal";
  calibration.content = "{\"kind\":\"calibration\"}";
  calibration.source = "{}";
  calibration.created_by = "tester";
  if (GetCalibrationInfo(db, "cal", 1).status().code() == StatusCode::kNotFound) {
    EXPECT_TRUE(PutCalibration(db, calibration).ok());
  }
  return job.ok() ? *job : 0;
}

RunRecord MakeRun(std::int64_t job_id, std::string summary) {
  RunRecord run;
  run.job_id = job_id;
  run.vehicle_name = "v";
  run.vehicle_version = 1;
  run.calibration_name = "cal";
  run.calibration_version = 1;
  run.cycle = "udds";
  run.cycle_inputs = "{}";
  run.initial_soc_pct = 35;
  run.summary = std::move(summary);
  run.created_by = "tester";
  return run;
}

TEST(RunStorage, AJobRunAgainAfterACrashKeepsItsOneRun) {
  TempDir dir;
  auto db = Database::Open(dir.File("r.db"));
  ASSERT_TRUE(db.ok());
  ASSERT_TRUE(Migrate(**db).ok());
  const std::int64_t job = JobWithCalibration(**db);
  auto first = InsertRun(**db, MakeRun(job, "{\"attempt\":1}"), "csv1", "{}");
  ASSERT_TRUE(first.ok()) << first.status().ToString();
  // The second attempt (after a crash between storing the run and finishing the job).
  auto second = InsertRun(**db, MakeRun(job, "{\"attempt\":2}"), "csv2", "{}");
  ASSERT_TRUE(second.ok()) << second.status().ToString();
  EXPECT_EQ(*second, *first);
  EXPECT_EQ(*(*db)->QueryInt("SELECT COUNT(*) FROM runs"), 1);
  EXPECT_EQ(*(*db)->QueryInt("SELECT COUNT(*) FROM run_timeseries"), 1);
  EXPECT_EQ(GetRun(**db, *first)->summary, "{\"attempt\":1}");
  RunFilter filter;
  filter.job_id = job;
  EXPECT_EQ(ListRuns(**db, filter)->size(), 1u);
  // Another job has its own run.
  const std::int64_t other = JobWithCalibration(**db);
  auto third = InsertRun(**db, MakeRun(other, "{}"), "csv3", "{}");
  ASSERT_TRUE(third.ok());
  EXPECT_NE(*third, *first);
  // The database refuses a second row for a job, whoever writes it.
  EXPECT_EQ((*db)->Exec("INSERT INTO runs (job_id, vehicle_name, vehicle_version, calibration_name, "
                        "calibration_version, cycle, cycle_inputs, initial_soc_pct, summary, created_by, created_at) "
                        "SELECT job_id, vehicle_name, vehicle_version, calibration_name, calibration_version, cycle, "
                        "cycle_inputs, initial_soc_pct, summary, created_by, created_at FROM runs WHERE id = " +
                        std::to_string(*first))
                .code(),
            StatusCode::kAlreadyExists);
}

TEST(RunStorage, Migration4KeepsTheNewestOfDuplicatedRuns) {
  TempDir dir;
  auto db = Database::Open(dir.File("r.db"));
  ASSERT_TRUE(db.ok());
  ASSERT_GE(EmbeddedMigrations().size(), 4u);
  ASSERT_TRUE(Migrate(**db, EmbeddedMigrations().first(2)).ok());
  const std::int64_t job = JobWithCalibration(**db);
  const std::int64_t single = JobWithCalibration(**db);
  // What an older binary stored: two runs for `job` (a crash and a rerun), one for `single`.
  for (const auto& [job_id, csv] : {std::pair{job, "old"}, std::pair{single, "only"}, std::pair{job, "new"}}) {
    ASSERT_TRUE((*db)->Exec("INSERT INTO runs (job_id, vehicle_name, vehicle_version, calibration_name, "
                            "calibration_version, cycle, cycle_inputs, initial_soc_pct, summary, created_by, "
                            "created_at) VALUES (" +
                            std::to_string(job_id) + ", 'v', 1, 'cal', 1, 'udds', '{}', 35, '{}', 't', 'now')")
                    .ok());
    ASSERT_TRUE((*db)->Exec("INSERT INTO run_timeseries (run_id, csv, json) VALUES (last_insert_rowid(), '" +
                            std::string(csv) + "', '{}')")
                    .ok());
  }
  auto migrated = Migrate(**db);
  ASSERT_TRUE(migrated.ok()) << migrated.status().ToString();
  EXPECT_EQ(*(*db)->QueryInt("SELECT COUNT(*) FROM runs"), 2);
  EXPECT_EQ(*(*db)->QueryInt("SELECT COUNT(*) FROM runs WHERE job_id = " + std::to_string(job)), 1);
  EXPECT_EQ(*(*db)->QueryInt("SELECT COUNT(*) FROM run_timeseries"), 2);
  const std::int64_t kept = *(*db)->QueryInt("SELECT id FROM runs WHERE job_id = " + std::to_string(job));
  EXPECT_EQ(*GetRunTimeSeries(**db, kept, TimeSeriesFormat::kCsv), "new");
}

TEST(Database, CreatesItsFilesForTheOwnerOnly) {
  TempDir dir;
  const std::string path = dir.File("private.db");
  {
    auto db = Database::Open(path);
    ASSERT_TRUE(db.ok());
    ASSERT_TRUE(Migrate(**db).ok());
    EXPECT_EQ(Mode(path), 0600);
    EXPECT_EQ(Mode(path + "-wal"), 0600);
    EXPECT_EQ(Mode(path + "-shm"), 0600);
  }
  // An existing file keeps the mode its owner gave it.
  ASSERT_EQ(::chmod(path.c_str(), 0640), 0);
  auto again = Database::Open(path);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(Mode(path), 0640);
}

TEST(InstanceLock, OneHolderAtATimeAndFreeOnceReleased) {
  TempDir dir;
  const std::string db = dir.File("locked.db");
  {
    auto first = InstanceLock::Acquire(db);
    ASSERT_TRUE(first.ok()) << first.status().ToString();
    EXPECT_EQ(first->path(), db + ".lock");
    EXPECT_EQ(Mode(db + ".lock"), 0600);
    // A second holder (another open file description, as another process would have).
    auto second = InstanceLock::Acquire(db);
    ASSERT_FALSE(second.ok());
    EXPECT_EQ(second.status().code(), StatusCode::kFailedPrecondition);
    EXPECT_NE(second.status().message().find("in use by another hevcal serve (pid " + std::to_string(::getpid())),
              std::string::npos)
        << second.status().message();
    // A lock on another database is independent.
    EXPECT_TRUE(InstanceLock::Acquire(dir.File("other.db")).ok());
  }
  EXPECT_TRUE(InstanceLock::Acquire(db).ok());
}

TEST(DocumentLimit, StoredDocumentsAreBounded) {
  TempDir dir;
  auto db = Database::Open(dir.File("r.db"));
  ASSERT_TRUE(db.ok());
  ASSERT_TRUE(Migrate(**db).ok());
  Limits limits;
  limits.document_bytes = 100;
  ScopedLimits scoped(limits);
  auto transaction = Transaction::Begin(**db);
  ASSERT_TRUE(transaction.ok());
  const std::string big(101, 'x');
  const auto refused = CycleRepository().Put(**db, "", "big", big, "tester");
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), StatusCode::kResourceExhausted);
  EXPECT_NE(refused.status().message().find("101 bytes is over the limit document_bytes = 100"), std::string::npos)
      << refused.status().message();
  EXPECT_TRUE(CycleRepository().Put(**db, "", "small", std::string(100, 'x'), "tester").ok());
  NewCalibration calibration;
  calibration.name = "cal";
  calibration.content = big;
  calibration.source = "{}";
  calibration.created_by = "tester";
  EXPECT_EQ(PutCalibration(**db, calibration).status().code(), StatusCode::kResourceExhausted);
}

}  // namespace
}  // namespace hevcal::storage
