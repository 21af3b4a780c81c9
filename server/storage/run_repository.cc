#include "server/storage/run_repository.h"


namespace hevcal::storage {
namespace {

constexpr std::string_view kColumns =
    "id, job_id, vehicle_name, vehicle_version, calibration_name, calibration_version, cycle, cycle_inputs, "
    "initial_soc_pct, summary, created_by, created_at, job_part, vehicle_mismatch";

RunRecord ReadRun(const Statement& row) {
  RunRecord run;
  run.id = row.ColumnInt(0);
  run.job_id = row.ColumnInt(1);
  run.vehicle_name = row.ColumnString(2);
  run.vehicle_version = row.ColumnInt(3);
  run.calibration_name = row.ColumnString(4);
  run.calibration_version = row.ColumnInt(5);
  run.cycle = row.ColumnString(6);
  run.cycle_inputs = row.ColumnString(7);
  run.initial_soc_pct = row.ColumnDouble(8);
  run.summary = row.ColumnString(9);
  run.created_by = row.ColumnString(10);
  run.created_at = row.ColumnString(11);
  run.job_part = row.ColumnInt(12);
  run.vehicle_mismatch = row.ColumnString(13);
  return run;
}

}  // namespace

Result<std::int64_t> InsertRun(Database& db, const RunRecord& run, std::string_view timeseries_csv,
                               std::string_view timeseries_json) {
  HEVCAL_ASSIGN_OR_RETURN(Transaction transaction, Transaction::Begin(db));
  std::int64_t id = 0;
  {
    // One run per job and part (migration 0006's unique index): a job run again after a
    // crash finds the run its first attempt stored, and that is its run.
    HEVCAL_ASSIGN_OR_RETURN(Statement existing,
                            db.Prepare("SELECT id FROM runs WHERE job_id = ?1 AND job_part = ?2"));
    existing.BindAll(run.job_id, run.job_part);
    HEVCAL_ASSIGN_OR_RETURN(const bool found, existing.Step());
    if (found) return existing.ColumnInt(0);  // the transaction rolls back: nothing written
  }
  {
    HEVCAL_ASSIGN_OR_RETURN(
        Statement insert,
        db.Prepare("INSERT INTO runs (job_id, vehicle_name, vehicle_version, calibration_name, calibration_version, "
                   "cycle, cycle_inputs, initial_soc_pct, summary, created_by, created_at, job_part, vehicle_mismatch) "
                   "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, NULLIF(?13, '')) RETURNING id"));
    insert.BindAll(run.job_id, run.vehicle_name, run.vehicle_version, run.calibration_name, run.calibration_version,
                   run.cycle, run.cycle_inputs, run.initial_soc_pct, run.summary, run.created_by,
                   db.clock().NowRfc3339(), run.job_part, run.vehicle_mismatch);
    HEVCAL_ASSIGN_OR_RETURN(const bool row, insert.Step());
    if (!row) return Status::Internal("INSERT INTO runs returned no id");
    id = insert.ColumnInt(0);
    HEVCAL_RETURN_IF_ERROR(insert.Run());
  }
  HEVCAL_ASSIGN_OR_RETURN(Statement series,
                          db.Prepare("INSERT INTO run_timeseries (run_id, csv, json) VALUES (?1, ?2, ?3)"));
  series.BindAll(id, timeseries_csv, timeseries_json);
  HEVCAL_RETURN_IF_ERROR(series.Run());
  HEVCAL_RETURN_IF_ERROR(transaction.Commit());
  return id;
}

Result<RunRecord> GetRun(Database& db, std::int64_t id) {
  HEVCAL_ASSIGN_OR_RETURN(Statement select,
                          db.Prepare("SELECT " + std::string(kColumns) + " FROM runs WHERE id = ?1"));
  select.Bind(1, id);
  HEVCAL_ASSIGN_OR_RETURN(const bool row, select.Step());
  if (!row) return Status::NotFound("run " + std::to_string(id) + " not found");
  return ReadRun(select);
}

Result<std::vector<RunRecord>> ListRuns(Database& db, const RunFilter& filter) {
  HEVCAL_ASSIGN_OR_RETURN(
      Statement select,
      db.Prepare("SELECT " + std::string(kColumns) +
                 " FROM runs WHERE (?1 <= 0 OR job_id = ?1) AND (?2 = '' OR calibration_name = ?2) "
                 "AND (?3 <= 0 OR id < ?3) ORDER BY id DESC LIMIT ?4"));
  select.BindAll(filter.job_id, filter.calibration, filter.before_id, static_cast<std::int64_t>(filter.limit));
  std::vector<RunRecord> runs;
  while (true) {
    HEVCAL_ASSIGN_OR_RETURN(const bool row, select.Step());
    if (!row) break;
    runs.push_back(ReadRun(select));
  }
  return runs;
}

namespace {

// The csv or json column of the row `id` of a time-series table (run_timeseries by run_id,
// dp_timeseries by job_id); kNotFound with `missing` when there is none.
Result<std::string> SeriesColumn(Database& db, const std::string& table, const std::string& key, std::int64_t id,
                                 TimeSeriesFormat format, const std::string& missing) {
  HEVCAL_ASSIGN_OR_RETURN(Statement select, db.Prepare(std::string("SELECT ") +
                                                       (format == TimeSeriesFormat::kCsv ? "csv" : "json") + " FROM " +
                                                       table + " WHERE " + key + " = ?1"));
  select.Bind(1, id);
  HEVCAL_ASSIGN_OR_RETURN(const bool row, select.Step());
  if (!row) return Status::NotFound(missing);
  return select.ColumnString(0);
}

}  // namespace

Result<std::string> GetRunTimeSeries(Database& db, std::int64_t run_id, TimeSeriesFormat format) {
  return SeriesColumn(db, "run_timeseries", "run_id", run_id, format, "run " + std::to_string(run_id) + " has no time series");
}

Status PutDpTimeSeries(Database& db, std::int64_t job_id, std::string_view csv, std::string_view json) {
  HEVCAL_ASSIGN_OR_RETURN(Statement insert,
                          db.Prepare("INSERT OR IGNORE INTO dp_timeseries (job_id, csv, json) VALUES (?1, ?2, ?3)"));
  insert.BindAll(job_id, csv, json);
  return insert.Run();
}

Result<std::string> GetDpTimeSeries(Database& db, std::int64_t job_id, TimeSeriesFormat format) {
  return SeriesColumn(db, "dp_timeseries", "job_id", job_id, format,
                      "job " + std::to_string(job_id) + " has no DP time series (not a finished dp job)");
}

}  // namespace hevcal::storage
