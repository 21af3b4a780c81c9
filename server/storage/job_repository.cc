#include "server/storage/job_repository.h"


namespace hevcal::storage {
namespace {

constexpr std::string_view kColumns =
    "id, type, status, progress, request, inputs, result, error, attempts, interruptions, "
    "cancel_requested, history, created_by, created_at, started_at, finished_at";

JobRecord ReadJob(const Statement& row) {
  JobRecord job;
  job.id = row.ColumnInt(0);
  job.type = row.ColumnString(1);
  job.status = ParseJobStatus(row.ColumnText(2)).value_or(JobStatus::kFailed);
  job.progress = row.ColumnDouble(3);
  job.request = row.ColumnString(4);
  job.inputs = row.ColumnString(5);
  job.result = row.ColumnString(6);
  job.error = row.ColumnString(7);
  job.attempts = static_cast<int>(row.ColumnInt(8));
  job.interruptions = static_cast<int>(row.ColumnInt(9));
  job.cancel_requested = row.ColumnInt(10) != 0;
  job.history = row.ColumnString(11);
  job.created_by = row.ColumnString(12);
  job.created_at = row.ColumnString(13);
  job.started_at = row.ColumnString(14);
  job.finished_at = row.ColumnString(15);
  return job;
}

// The ids a query returns; `param` is bound to ?1 when the query has it.
Result<std::vector<std::int64_t>> Ids(Database& db, std::string_view sql, std::int64_t param = 0) {
  HEVCAL_ASSIGN_OR_RETURN(Statement select, db.Prepare(sql));
  if (sql.find("?1") != std::string_view::npos) select.Bind(1, param);
  std::vector<std::int64_t> ids;
  while (true) {
    HEVCAL_ASSIGN_OR_RETURN(const bool row, select.Step());
    if (!row) break;
    ids.push_back(select.ColumnInt(0));
  }
  return ids;
}

}  // namespace

std::string_view JobStatusName(JobStatus status) {
  switch (status) {
    case JobStatus::kQueued: return "queued";
    case JobStatus::kRunning: return "running";
    case JobStatus::kSucceeded: return "succeeded";
    case JobStatus::kFailed: return "failed";
    case JobStatus::kCancelled: return "cancelled";
    case JobStatus::kInterrupted: return "interrupted";
  }
  return "failed";
}

std::optional<JobStatus> ParseJobStatus(std::string_view name) {
  for (const JobStatus status : kJobStatuses) {
    if (JobStatusName(status) == name) return status;
  }
  return std::nullopt;
}

bool IsFinishedJobStatus(JobStatus status) {
  return status == JobStatus::kSucceeded || status == JobStatus::kFailed || status == JobStatus::kCancelled;
}

Result<std::int64_t> InsertJob(Database& db, std::string_view type, std::string_view request_json,
                               std::string_view inputs_json, std::string_view created_by) {
  const std::string now = db.clock().NowRfc3339();
  HEVCAL_ASSIGN_OR_RETURN(
      Statement insert,
      db.Prepare("INSERT INTO jobs (type, status, request, inputs, history, created_by, created_at) "
                 "VALUES (?1, 'queued', ?2, ?3, json_array(json_object('status', 'queued', 'at', ?5)), ?4, ?5) "
                 "RETURNING id"));
  insert.BindAll(type, request_json, inputs_json, created_by, now);
  HEVCAL_ASSIGN_OR_RETURN(const bool row, insert.Step());
  if (!row) return Status::Internal("INSERT INTO jobs returned no id");
  return insert.ColumnInt(0);
}

Result<JobRecord> GetJob(Database& db, std::int64_t id) {
  HEVCAL_ASSIGN_OR_RETURN(Statement select,
                          db.Prepare("SELECT " + std::string(kColumns) + " FROM jobs WHERE id = ?1"));
  select.Bind(1, id);
  HEVCAL_ASSIGN_OR_RETURN(const bool row, select.Step());
  if (!row) return Status::NotFound("job " + std::to_string(id) + " not found");
  return ReadJob(select);
}

Result<std::vector<JobRecord>> ListJobs(Database& db, const JobFilter& filter) {
  HEVCAL_ASSIGN_OR_RETURN(
      Statement select,
      db.Prepare("SELECT " + std::string(kColumns) +
                 " FROM jobs WHERE (?1 = '' OR status = ?1) AND (?2 = '' OR type = ?2) "
                 "AND (?3 <= 0 OR id < ?3) ORDER BY id DESC LIMIT ?4"));
  const std::string_view status = filter.status ? JobStatusName(*filter.status) : std::string_view();
  select.BindAll(status, filter.type, filter.before_id, static_cast<std::int64_t>(filter.limit));
  std::vector<JobRecord> jobs;
  while (true) {
    HEVCAL_ASSIGN_OR_RETURN(const bool row, select.Step());
    if (!row) break;
    jobs.push_back(ReadJob(select));
  }
  return jobs;
}

Result<std::optional<int>> ClaimJob(Database& db, std::int64_t id) {
  HEVCAL_ASSIGN_OR_RETURN(
      Statement update,
      db.Prepare("UPDATE jobs SET status = 'running', attempts = attempts + 1, progress = 0, "
                 "started_at = ?2, cancel_requested = 0, "
                 "history = json_insert(history, '$[#]', "
                 "json_object('status', 'running', 'at', ?2, 'attempt', attempts + 1)) "
                 "WHERE id = ?1 AND status IN ('queued', 'interrupted') RETURNING attempts"));
  update.BindAll(id, db.clock().NowRfc3339());
  HEVCAL_ASSIGN_OR_RETURN(const bool row, update.Step());
  if (!row) return std::optional<int>();
  const int attempt = static_cast<int>(update.ColumnInt(0));
  HEVCAL_RETURN_IF_ERROR(update.Run());
  return std::optional<int>(attempt);
}

Status SetJobProgress(Database& db, std::int64_t id, double progress) {
  HEVCAL_ASSIGN_OR_RETURN(
      Statement update,
      db.Prepare("UPDATE jobs SET progress = max(0.0, min(1.0, ?2)) WHERE id = ?1 AND status = 'running'"));
  update.BindAll(id, progress);
  return update.Run();
}

Status FinishJob(Database& db, std::int64_t id, JobStatus status, std::string_view result_json,
                 std::string_view error_json) {
  if (!IsFinishedJobStatus(status)) return Status::Internal("FinishJob with status " + std::string(JobStatusName(status)));
  HEVCAL_ASSIGN_OR_RETURN(
      Statement update,
      db.Prepare("UPDATE jobs SET status = ?2, finished_at = ?3, "
                 "progress = CASE WHEN ?2 = 'succeeded' THEN 1.0 ELSE progress END, "
                 "result = nullif(?4, ''), error = nullif(?5, ''), "
                 "history = json_insert(history, '$[#]', json_object('status', ?2, 'at', ?3)) "
                 "WHERE id = ?1 AND status = 'running'"));
  update.BindAll(id, JobStatusName(status), db.clock().NowRfc3339(), result_json, error_json);
  return update.Run();
}

Status RequeueJob(Database& db, std::int64_t id) {
  HEVCAL_ASSIGN_OR_RETURN(
      Statement update,
      db.Prepare("UPDATE jobs SET status = 'queued', progress = 0, started_at = NULL, "
                 "history = json_insert(history, '$[#]', "
                 "json_object('status', 'queued', 'at', ?2, 'reason', 'server shutdown')) "
                 "WHERE id = ?1 AND status = 'running'"));
  update.BindAll(id, db.clock().NowRfc3339());
  return update.Run();
}

Result<bool> CancelWaitingJob(Database& db, std::int64_t id) {
  HEVCAL_ASSIGN_OR_RETURN(
      Statement update,
      db.Prepare("UPDATE jobs SET status = 'cancelled', finished_at = ?2, cancel_requested = 1, "
                 "history = json_insert(history, '$[#]', json_object('status', 'cancelled', 'at', ?2)) "
                 "WHERE id = ?1 AND status IN ('queued', 'interrupted') RETURNING id"));
  update.BindAll(id, db.clock().NowRfc3339());
  HEVCAL_ASSIGN_OR_RETURN(const bool row, update.Step());
  if (row) HEVCAL_RETURN_IF_ERROR(update.Run());
  return row;
}

Status MarkJobCancelRequested(Database& db, std::int64_t id) {
  HEVCAL_ASSIGN_OR_RETURN(Statement update,
                          db.Prepare("UPDATE jobs SET cancel_requested = 1 WHERE id = ?1 AND status = 'running'"));
  update.Bind(1, id);
  return update.Run();
}

Result<RecoveredJobs> RecoverJobs(Database& db, int max_interruptions) {
  HEVCAL_ASSIGN_OR_RETURN(Transaction transaction, Transaction::Begin(db));
  RecoveredJobs recovered;
  const std::string now = db.clock().NowRfc3339();
  HEVCAL_ASSIGN_OR_RETURN(
      recovered.failed,
      Ids(db, "SELECT id FROM jobs WHERE status = 'running' AND interruptions + 1 >= ?1 ORDER BY id",
          max_interruptions));
  for (const std::int64_t id : recovered.failed) {
    const std::string error =
        R"({"type":"urn:hevcal:problem:interrupted","title":"Interrupted","status":500,"detail":"the service stopped while the job ran, )" +
        std::to_string(max_interruptions) + R"( times; it is not tried again"})";
    HEVCAL_ASSIGN_OR_RETURN(
        Statement update,
        db.Prepare("UPDATE jobs SET status = 'failed', finished_at = ?2, error = ?3, "
                   "interruptions = interruptions + 1, "
                   "history = json_insert(json_insert(history, '$[#]', "
                   "json_object('status', 'interrupted', 'at', ?2)), '$[#]', "
                   "json_object('status', 'failed', 'at', ?2)) WHERE id = ?1"));
    update.BindAll(id, now, error);
    HEVCAL_RETURN_IF_ERROR(update.Run());
  }
  HEVCAL_ASSIGN_OR_RETURN(recovered.interrupted,
                          Ids(db, "SELECT id FROM jobs WHERE status = 'running' ORDER BY id"));
  {
    HEVCAL_ASSIGN_OR_RETURN(
        Statement update,
        db.Prepare("UPDATE jobs SET status = 'interrupted', interruptions = interruptions + 1, "
                   "history = json_insert(history, '$[#]', json_object('status', 'interrupted', 'at', ?1)) "
                   "WHERE status = 'running'"));
    update.Bind(1, now);
    HEVCAL_RETURN_IF_ERROR(update.Run());
  }
  HEVCAL_ASSIGN_OR_RETURN(
      recovered.waiting,
      Ids(db, "SELECT id FROM jobs WHERE status IN ('queued', 'interrupted') ORDER BY id"));
  HEVCAL_RETURN_IF_ERROR(transaction.Commit());
  return recovered;
}

}  // namespace hevcal::storage
