// The rows of the persistent job queue (table `jobs`, migrations/0002): insert, claim,
// progress, finish, cancel, list, and the start-up recovery of jobs a crash left running.
//
// States: queued -> running -> succeeded | failed | cancelled. A job found `running` when
// the service starts was cut short by a crash or kill: RecoverJobs() marks it
// `interrupted` (and queues it again) on its first interruption and `failed` on a later
// one. A graceful shutdown puts a running job back to `queued` (RequeueJob) without
// counting an interruption. Every transition appends {"status","at",...} to `history`.
//
// Free functions over a Database; thread-compatible. Writes that must be atomic run in a
// write transaction of their own (or the caller's).
#ifndef HEVCAL_SERVER_STORAGE_JOB_REPOSITORY_H_
#define HEVCAL_SERVER_STORAGE_JOB_REPOSITORY_H_

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"
#include "server/storage/database.h"

namespace hevcal::storage {

enum class JobStatus { kQueued, kRunning, kSucceeded, kFailed, kCancelled, kInterrupted };
inline constexpr JobStatus kJobStatuses[] = {JobStatus::kQueued,    JobStatus::kRunning,   JobStatus::kSucceeded,
                                             JobStatus::kFailed,    JobStatus::kCancelled, JobStatus::kInterrupted};
// The one string conversion: "queued", "running", "succeeded", "failed", "cancelled",
// "interrupted" (the column's values and the API's).
std::string_view JobStatusName(JobStatus status);
std::optional<JobStatus> ParseJobStatus(std::string_view name);
// True for succeeded, failed and cancelled.
bool IsFinishedJobStatus(JobStatus status);

struct JobRecord {
  std::int64_t id = 0;
  std::string type;
  JobStatus status = JobStatus::kQueued;
  double progress = 0.0;  // 0..1
  std::string request;    // JSON text
  std::string inputs;     // JSON text
  std::string result;     // JSON text; empty when none
  std::string error;      // problem JSON text; empty when none
  int attempts = 0;
  int interruptions = 0;
  bool cancel_requested = false;
  std::string history;  // JSON array text
  std::string created_by;
  std::string created_at;
  std::string started_at;   // empty until started
  std::string finished_at;  // empty until finished
};

// Inserts a queued job; returns its id.
Result<std::int64_t> InsertJob(Database& db, std::string_view type, std::string_view request_json,
                               std::string_view inputs_json, std::string_view created_by);
// kNotFound when there is no such job.
Result<JobRecord> GetJob(Database& db, std::int64_t id);

struct JobFilter {
  std::optional<JobStatus> status;  // empty: any
  std::string type;    // empty: any
  int limit = 50;
  std::int64_t before_id = 0;  // > 0: only ids below (paging)
};
// Newest first.
Result<std::vector<JobRecord>> ListJobs(Database& db, const JobFilter& filter);

// queued|interrupted -> running, attempts + 1; returns the attempt number, or nullopt when
// the job is no longer waiting (cancelled meanwhile).
Result<std::optional<int>> ClaimJob(Database& db, std::int64_t id);
Status SetJobProgress(Database& db, std::int64_t id, double progress);
// running -> succeeded (progress 1, `result_json`), failed (`error_json`) or cancelled.
Status FinishJob(Database& db, std::int64_t id, JobStatus status, std::string_view result_json,
                 std::string_view error_json);
// running -> queued, for a graceful shutdown.
Status RequeueJob(Database& db, std::int64_t id);
// queued|interrupted -> cancelled; true when it was waiting.
Result<bool> CancelWaitingJob(Database& db, std::int64_t id);
// Sets cancel_requested on a running job.
Status MarkJobCancelRequested(Database& db, std::int64_t id);

struct RecoveredJobs {
  std::vector<std::int64_t> interrupted;  // marked interrupted, to run again
  std::vector<std::int64_t> failed;       // interrupted before: failed
  std::vector<std::int64_t> waiting;      // every queued or interrupted job, oldest first
};
// At start-up, before any worker runs: jobs left `running` become `interrupted`, or
// `failed` when they had been interrupted `max_interruptions` times already.
Result<RecoveredJobs> RecoverJobs(Database& db, int max_interruptions);

}  // namespace hevcal::storage

#endif  // HEVCAL_SERVER_STORAGE_JOB_REPOSITORY_H_
