// Stored simulation runs (tables `runs` and `run_timeseries`, migrations/0002): what was
// simulated, with every input's version, the summary JSON, and the time series as CSV and
// as the column JSON of GET /api/v1/runs/{id}/timeseries. Runs are written once, by the
// simulate job that made them (one per job, migration 0005), and never change.
//
// Free functions over a Database; thread-compatible.
#ifndef HEVCAL_SERVER_STORAGE_RUN_REPOSITORY_H_
#define HEVCAL_SERVER_STORAGE_RUN_REPOSITORY_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"
#include "server/storage/database.h"

namespace hevcal::storage {

struct RunRecord {
  std::int64_t id = 0;  // set by InsertRun
  std::int64_t job_id = 0;
  std::int64_t job_part = 0;  // the run's number within its job (0 for a simulate job)
  std::string vehicle_name;
  std::int64_t vehicle_version = 0;
  std::string calibration_name;
  std::int64_t calibration_version = 0;
  std::string cycle;         // cycle or composite name
  std::string cycle_inputs;  // JSON: the stored cycle versions it was built from
  double initial_soc_pct = 0.0;
  std::string summary;  // summary JSON text
  // Empty when the run used the vehicle its calibration was made for; else a sentence
  // naming both ("made for p3-camaro-demo v1, run on p3-heavy v1").
  std::string vehicle_mismatch;
  std::string created_by;
  std::string created_at;  // set by InsertRun
};

// Stores the run and its time series in one write transaction; returns the run id. A job
// has one run per part: when (`run.job_id`, `run.job_part`) has one stored already (its
// earlier attempt stored it before a crash), nothing is written and that run's id is
// returned.
Result<std::int64_t> InsertRun(Database& db, const RunRecord& run, std::string_view timeseries_csv,
                               std::string_view timeseries_json);
// kNotFound when absent.
Result<RunRecord> GetRun(Database& db, std::int64_t id);

struct RunFilter {
  std::int64_t job_id = 0;  // > 0: only this job's runs
  std::string calibration;  // non-empty: only runs of this calibration name
  int limit = 50;
  std::int64_t before_id = 0;  // > 0: only ids below (paging)
};
// Newest first.
Result<std::vector<RunRecord>> ListRuns(Database& db, const RunFilter& filter);

enum class TimeSeriesFormat { kCsv, kJson };
Result<std::string> GetRunTimeSeries(Database& db, std::int64_t run_id, TimeSeriesFormat format);

// The optimal trajectory of a dp job (table dp_timeseries, migrations/0008), in the run
// time series' formats. Put keeps a job's first one (an attempt before a crash stored it).
Status PutDpTimeSeries(Database& db, std::int64_t job_id, std::string_view csv, std::string_view json);
// kNotFound when the job stored none (not a dp job, not finished, or before 0008).
Result<std::string> GetDpTimeSeries(Database& db, std::int64_t job_id, TimeSeriesFormat format);

}  // namespace hevcal::storage

#endif  // HEVCAL_SERVER_STORAGE_RUN_REPOSITORY_H_
