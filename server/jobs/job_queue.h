// The persistent job queue: jobs are rows in SQLite (server/storage/job_repository.h), run
// by a bounded pool of worker threads that is separate from the HTTP handler pool.
//
// - Submit() reads the request through its JobRunner (every field error at once), resolves
//   it (JobRunner::Prepare), inserts a queued row with the canonical request and the
//   inputs, keeps the typed request and inputs for the worker, appends the id to the
//   in-memory queue and wakes one worker through a condition variable (no polling: a free
//   worker starts a job within milliseconds). When `max_queued` jobs are already waiting it
//   answers kResourceExhausted (HTTP 429).
// - A worker claims the row (queued -> running, attempts + 1), runs the job with its own
//   database connection and the typed values from the submit (after a restart: read back
//   from the stored JSON), and writes the outcome: succeeded with the result, failed with
//   a problem object (codec/problem_json.h), or cancelled.
// - Progress: runners report into an atomic; one flusher thread writes the changed values
//   of all running jobs every `progress_interval` (so at most 1 s / interval writes per
//   second per job, default 4).
// - Cancel(): a waiting job becomes cancelled at once; a running job gets its cancel flag
//   set (the core polls it) and ends cancelled.
// - Start-up: RecoverJobs() marks jobs a crash left running as interrupted (failed on their
//   `max_interruptions`-th interruption) and every waiting job is queued again, oldest first.
// - Shutdown() (also the destructor) stops the workers; jobs still running are stopped
//   through their cancel flags and put back to queued, to run after the next start.
// Timestamps come from the connections' clock (JobQueueOptions::db_options.clock), the
// queue-wait metric from its steady time.
//
// Thread-safe.
#ifndef HEVCAL_SERVER_JOBS_JOB_QUEUE_H_
#define HEVCAL_SERVER_JOBS_JOB_QUEUE_H_

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <unordered_map>
#include <vector>

#include "core/mutex.h"
#include "core/status.h"
#include "server/jobs/job_runner.h"
#include "server/service/catalog.h"
#include "server/storage/database.h"
#include "server/storage/job_repository.h"
#include "server/util/clock.h"

namespace hevcal::jobs {

struct JobQueueOptions {
  std::string db_path;                      // the service's database (migrated)
  storage::DatabaseOptions db_options;      // for the workers' connections (and their clock)
  service::Catalog* catalog = nullptr;      // the documents; required, not owned
  int workers = 1;                          // worker threads, >= 1
  int max_queued = 1000;                    // waiting jobs at most; more -> kResourceExhausted
  std::chrono::milliseconds progress_interval{250};
  int max_interruptions = 2;                // the 2nd crash during a job fails it
};

struct SubmittedJob {
  std::int64_t id = 0;
  storage::JobStatus status = storage::JobStatus::kQueued;
};

struct CancelOutcome {
  storage::JobStatus status = storage::JobStatus::kQueued;  // the job's status after the call
  bool cancel_requested = false;  // a running job was asked to stop
  bool changed = false;           // the call cancelled or asked to cancel
};

class JobQueue {
 public:
  // Recovers interrupted jobs, opens one connection per worker and starts the threads.
  static Result<std::unique_ptr<JobQueue>> Start(JobQueueOptions options,
                                                 std::vector<std::unique_ptr<JobRunner>> runners);
  ~JobQueue();
  JobQueue(const JobQueue&) = delete;
  JobQueue& operator=(const JobQueue&) = delete;

  // `db` is the caller's connection (an HTTP handler's).
  Result<SubmittedJob> Submit(storage::Database& db, const Json& request, std::string_view created_by)
      EXCLUDES(mutex_);
  Result<CancelOutcome> Cancel(storage::Database& db, std::int64_t id) EXCLUDES(mutex_);
  void Shutdown() EXCLUDES(mutex_);

  // The registered types, sorted ("dp", "generate", ...).
  std::vector<std::string> types() const;
  // The runner of `type`, or nullptr.
  const JobRunner* FindRunner(std::string_view type) const;
  const std::vector<std::unique_ptr<JobRunner>>& runners() const { return runners_; }
  int waiting() const EXCLUDES(mutex_);
  int running() const EXCLUDES(mutex_);
  int workers() const { return options_.workers; }
  int max_queued() const { return options_.max_queued; }
  // Prometheus text: queue length, running jobs, finished jobs by status, queue wait.
  void AppendMetrics(std::string& out) const EXCLUDES(mutex_);

 private:
  struct RunningJob {
    std::atomic<bool> cancel{false};
    std::atomic<bool> user_cancelled{false};
    std::atomic<double> progress{0.0};
    double written_progress = 0.0;  // used by the flusher thread only
  };
  // A submitted job's typed values, kept for the worker that runs it.
  struct Prepared {
    std::shared_ptr<const JobRequest> request;
    std::shared_ptr<const JobInputs> inputs;
  };

  JobQueue(JobQueueOptions options, std::vector<std::unique_ptr<JobRunner>> runners);
  void WorkerLoop(storage::Database* db) EXCLUDES(mutex_);
  void RunOne(storage::Database& db, std::int64_t id, const std::shared_ptr<RunningJob>& job, Prepared prepared)
      EXCLUDES(mutex_);
  void FlusherLoop(storage::Database* db) EXCLUDES(mutex_);
  void FlushProgress(storage::Database& db) EXCLUDES(mutex_);
  void CountFinished(storage::JobStatus status) EXCLUDES(mutex_);
  const util::Clock& clock() const;

  const JobQueueOptions options_;
  const std::vector<std::unique_ptr<JobRunner>> runners_;
  std::vector<std::unique_ptr<storage::Database>> connections_;  // one per worker + the flusher
  std::vector<std::thread> threads_;

  mutable Mutex mutex_;
  CondVar wake_;        // workers wait here
  CondVar flush_wake_;  // the flusher waits here
  std::deque<std::int64_t> waiting_ GUARDED_BY(mutex_);
  // When each waiting job was queued in this process, for the queue-wait metric.
  std::unordered_map<std::int64_t, std::chrono::steady_clock::time_point> queued_at_ GUARDED_BY(mutex_);
  std::unordered_map<std::int64_t, Prepared> prepared_ GUARDED_BY(mutex_);
  int reserved_ GUARDED_BY(mutex_) = 0;
  std::unordered_map<std::int64_t, std::shared_ptr<RunningJob>> running_ GUARDED_BY(mutex_);
  bool stopping_ GUARDED_BY(mutex_) = false;
  std::uint64_t succeeded_ GUARDED_BY(mutex_) = 0;
  std::uint64_t failed_ GUARDED_BY(mutex_) = 0;
  std::uint64_t cancelled_ GUARDED_BY(mutex_) = 0;
  std::uint64_t started_ GUARDED_BY(mutex_) = 0;
  double wait_seconds_sum_ GUARDED_BY(mutex_) = 0.0;
};

}  // namespace hevcal::jobs

#endif  // HEVCAL_SERVER_JOBS_JOB_QUEUE_H_
