#include "server/jobs/job_queue.h"

#include <algorithm>
#include <cstdio>
#include <exception>

#include "server/codec/problem_json.h"
#include "server/storage/job_repository.h"
#include "server/util/log.h"

namespace hevcal::jobs {
namespace {

using storage::JobStatus;

// A write that failed because another connection held the lock long past the busy
// timeout is tried again a few times before the job's outcome is given up on.
template <typename Fn>
Status WithRetries(Fn fn) {
  Status status;
  for (int attempt = 0; attempt < 5; ++attempt) {
    status = fn();
    if (status.code() != StatusCode::kUnavailable) return status;
    std::this_thread::sleep_for(std::chrono::milliseconds(100 * (attempt + 1)));
  }
  return status;
}

std::string Id(std::int64_t id) { return "job " + std::to_string(id); }

// A request over a limit (core/limits.h, kResourceExhausted) is a bad request at submit:
// the 429 that kResourceExhausted becomes there means a full queue, which trying again fixes.
Status AsBadRequest(const Status& status) {
  if (status.code() != StatusCode::kResourceExhausted) return status;
  if (status.issues().empty()) return Status::InvalidArgument(status.message());
  return Status::FieldErrors(status.issues(), StatusCode::kInvalidArgument);
}

}  // namespace

void JobContext::ReportProgress(double fraction) const {
  fraction = std::clamp(fraction, 0.0, 1.0);
  double current = progress_->load(std::memory_order_relaxed);
  while (fraction > current &&
         !progress_->compare_exchange_weak(current, fraction, std::memory_order_relaxed)) {
  }
}

JobQueue::JobQueue(JobQueueOptions options, std::vector<std::unique_ptr<JobRunner>> runners)
    : options_(std::move(options)), runners_(std::move(runners)) {}

const util::Clock& JobQueue::clock() const {
  return options_.db_options.clock != nullptr ? *options_.db_options.clock : util::SystemClock();
}

Result<std::unique_ptr<JobQueue>> JobQueue::Start(JobQueueOptions options,
                                                  std::vector<std::unique_ptr<JobRunner>> runners) {
  if (options.workers < 1) return Status::InvalidArgument("job queue: workers must be >= 1");
  if (options.max_queued < 1) return Status::InvalidArgument("job queue: max_queued must be >= 1");
  if (options.catalog == nullptr) return Status::InvalidArgument("job queue: no catalog");
  std::unique_ptr<JobQueue> queue(new JobQueue(std::move(options), std::move(runners)));
  for (int i = 0; i < queue->options_.workers + 1; ++i) {
    HEVCAL_ASSIGN_OR_RETURN(std::unique_ptr<storage::Database> db,
                            storage::Database::Open(queue->options_.db_path, queue->options_.db_options));
    queue->connections_.push_back(std::move(db));
  }
  HEVCAL_ASSIGN_OR_RETURN(const storage::RecoveredJobs recovered,
                          storage::RecoverJobs(*queue->connections_.front(), queue->options_.max_interruptions));
  for (const std::int64_t id : recovered.interrupted) {
    util::LogWarning(Id(id) + " was interrupted (the service stopped while it ran); it runs again");
  }
  for (const std::int64_t id : recovered.failed) {
    util::LogWarning(Id(id) + " was interrupted again; marked failed");
  }
  {
    MutexLock lock(&queue->mutex_);
    const auto now = queue->clock().SteadyNow();
    for (const std::int64_t id : recovered.waiting) {
      queue->waiting_.push_back(id);
      queue->queued_at_[id] = now;
    }
  }
  for (int i = 0; i < queue->options_.workers; ++i) {
    storage::Database* db = queue->connections_[static_cast<std::size_t>(i)].get();
    queue->threads_.emplace_back([q = queue.get(), db] { q->WorkerLoop(db); });
  }
  storage::Database* flusher_db = queue->connections_.back().get();
  queue->threads_.emplace_back([q = queue.get(), flusher_db] { q->FlusherLoop(flusher_db); });
  return queue;
}

JobQueue::~JobQueue() { Shutdown(); }

void JobQueue::Shutdown() {
  {
    MutexLock lock(&mutex_);
    stopping_ = true;
    for (auto& [id, job] : running_) job->cancel.store(true);
  }
  wake_.SignalAll();
  flush_wake_.SignalAll();
  for (std::thread& thread : threads_) {
    if (thread.joinable()) thread.join();
  }
  threads_.clear();
}

const JobRunner* JobQueue::FindRunner(std::string_view type) const {
  for (const auto& runner : runners_) {
    if (runner->type() == type) return runner.get();
  }
  return nullptr;
}

std::vector<std::string> JobQueue::types() const {
  std::vector<std::string> names;
  for (const auto& runner : runners_) names.emplace_back(runner->type());
  std::sort(names.begin(), names.end());
  return names;
}

int JobQueue::waiting() const {
  MutexLock lock(&mutex_);
  return static_cast<int>(waiting_.size());
}

int JobQueue::running() const {
  MutexLock lock(&mutex_);
  return static_cast<int>(running_.size());
}

Result<SubmittedJob> JobQueue::Submit(storage::Database& db, const Json& request, std::string_view created_by) {
  if (!request.is_object()) return Status::InvalidArgument("expected a JSON object with a \"type\"");
  const auto type_it = request.find("type");
  const JobRunner* runner =
      type_it != request.end() && type_it->is_string() ? FindRunner(type_it->get<std::string>()) : nullptr;
  if (runner == nullptr) {
    std::string known;
    for (const std::string& name : types()) known += (known.empty() ? "" : ", ") + name;
    return Status::FieldError("/type", "must be one of " + known);
  }
  Prepared prepared;
  Result<std::shared_ptr<const JobRequest>> read = runner->ReadRequest(request);
  if (!read.ok()) return AsBadRequest(read.status());
  prepared.request = std::move(read).value();
  Result<std::shared_ptr<const JobInputs>> inputs = runner->Prepare(*options_.catalog, db, *prepared.request);
  if (!inputs.ok()) return AsBadRequest(inputs.status());
  prepared.inputs = std::move(inputs).value();
  {
    MutexLock lock(&mutex_);
    if (stopping_) return Status::Unavailable("the service is shutting down");
    if (static_cast<int>(waiting_.size()) + reserved_ >= options_.max_queued) {
      return Status::ResourceExhausted("the job queue is full (" + std::to_string(options_.max_queued) +
                                       " jobs waiting); try again later");
    }
    ++reserved_;
  }
  Result<std::int64_t> id = storage::InsertJob(db, runner->type(), runner->RequestJson(*prepared.request).dump(),
                                               runner->InputsJson(*prepared.inputs).dump(), created_by);
  {
    MutexLock lock(&mutex_);
    --reserved_;
    if (id.ok()) {
      waiting_.push_back(*id);
      queued_at_[*id] = clock().SteadyNow();
      prepared_[*id] = std::move(prepared);
    }
  }
  if (!id.ok()) return id.status();
  wake_.Signal();
  return SubmittedJob{*id, JobStatus::kQueued};
}

Result<CancelOutcome> JobQueue::Cancel(storage::Database& db, std::int64_t id) {
  CancelOutcome outcome;
  {
    MutexLock lock(&mutex_);
    const auto it = running_.find(id);
    if (it != running_.end()) {
      it->second->user_cancelled.store(true);
      it->second->cancel.store(true);
      outcome.cancel_requested = true;
      outcome.changed = true;
    }
  }
  HEVCAL_ASSIGN_OR_RETURN(const bool was_waiting, storage::CancelWaitingJob(db, id));
  if (was_waiting) {
    MutexLock lock(&mutex_);
    waiting_.erase(std::remove(waiting_.begin(), waiting_.end(), id), waiting_.end());
    queued_at_.erase(id);
    prepared_.erase(id);
    ++cancelled_;
    outcome.changed = true;
    outcome.cancel_requested = false;
  } else if (outcome.cancel_requested) {
    HEVCAL_RETURN_IF_ERROR(storage::MarkJobCancelRequested(db, id));
  }
  HEVCAL_ASSIGN_OR_RETURN(const storage::JobRecord job, storage::GetJob(db, id));
  outcome.status = job.status;
  return outcome;
}

void JobQueue::WorkerLoop(storage::Database* db) {
  while (true) {
    std::int64_t id = 0;
    std::shared_ptr<RunningJob> job;
    Prepared prepared;
    {
      MutexLock lock(&mutex_);
      wake_.Wait(&mutex_, [this] {
        mutex_.AssertHeld();
        return stopping_ || !waiting_.empty();
      });
      if (stopping_) return;
      id = waiting_.front();
      waiting_.pop_front();
      const auto queued = queued_at_.find(id);
      if (queued != queued_at_.end()) {
        wait_seconds_sum_ += std::chrono::duration<double>(clock().SteadyNow() - queued->second).count();
        queued_at_.erase(queued);
      }
      if (const auto it = prepared_.find(id); it != prepared_.end()) {
        prepared = std::move(it->second);
        prepared_.erase(it);
      }
      ++started_;
      // Registered before the claim, so that a Cancel() from now on finds the flag.
      job = std::make_shared<RunningJob>();
      running_[id] = job;
    }
    RunOne(*db, id, job, std::move(prepared));
    {
      MutexLock lock(&mutex_);
      running_.erase(id);
    }
  }
}

void JobQueue::RunOne(storage::Database& db, std::int64_t id, const std::shared_ptr<RunningJob>& job,
                      Prepared prepared) {
  Result<std::optional<int>> claimed = storage::ClaimJob(db, id);
  if (!claimed.ok()) {
    util::LogError(Id(id) + ": cannot start: " + claimed.status().ToString());
    return;
  }
  if (!claimed->has_value()) return;  // cancelled while it waited
  Result<storage::JobRecord> record = storage::GetJob(db, id);
  if (!record.ok()) {
    util::LogError(Id(id) + ": cannot read: " + record.status().ToString());
    return;
  }
  const JobRunner* runner = FindRunner(record->type);
  Result<Json> result = Status::Internal("no runner for job type '" + record->type + "'");
  if (runner != nullptr) {
    try {
      // Queued before this process started: the typed values come back from the stored JSON.
      if (!prepared.request) {
        auto request = runner->ReadRequest(Json::parse(record->request));
        auto inputs = request.ok() ? runner->ReadInputs(Json::parse(record->inputs))
                                   : Result<std::shared_ptr<const JobInputs>>(request.status());
        if (request.ok() && inputs.ok()) {
          prepared.request = *request;
          prepared.inputs = *inputs;
        } else {
          result = Status::Internal("the stored job cannot be read: " + inputs.status().message());
        }
      }
      if (prepared.request) {
        JobContext context(id, record->created_by, &db, options_.catalog, &job->cancel, &job->progress);
        result = job->cancel.load() ? Result<Json>(Status::Cancelled("cancelled before it started"))
                                    : runner->Run(context, *prepared.request, *prepared.inputs);
      }
    } catch (const std::exception& e) {
      result = Status::Internal(std::string("job failed unexpectedly: ") + e.what());
    }
  }
  JobStatus status = JobStatus::kSucceeded;
  std::string result_json;
  std::string error_json;
  if (result.ok()) {
    result_json = result->dump();
  } else if (result.status().code() == StatusCode::kCancelled) {
    if (!job->user_cancelled.load()) {
      // Stopped by Shutdown(): it runs again after the next start.
      const Status requeued = WithRetries([&] { return storage::RequeueJob(db, id); });
      if (!requeued.ok()) util::LogError(Id(id) + ": cannot put back in the queue: " + requeued.ToString());
      return;
    }
    status = JobStatus::kCancelled;
    error_json = codec::ProblemJson(result.status()).dump(-1, ' ', false, Json::error_handler_t::replace);
  } else {
    status = JobStatus::kFailed;
    error_json = codec::ProblemJson(result.status()).dump(-1, ' ', false, Json::error_handler_t::replace);
    util::LogInfo(Id(id) + " (" + record->type + ") failed: " + result.status().ToString());
  }
  const Status finished = WithRetries([&] { return storage::FinishJob(db, id, status, result_json, error_json); });
  if (!finished.ok()) {
    util::LogError(Id(id) + ": cannot record its outcome (" + std::string(storage::JobStatusName(status)) +
                   "): " + finished.ToString());
    return;
  }
  CountFinished(status);
}

void JobQueue::CountFinished(JobStatus status) {
  MutexLock lock(&mutex_);
  if (status == JobStatus::kSucceeded) ++succeeded_;
  if (status == JobStatus::kFailed) ++failed_;
  if (status == JobStatus::kCancelled) ++cancelled_;
}

void JobQueue::FlusherLoop(storage::Database* db) {
  while (true) {
    {
      MutexLock lock(&mutex_);
      flush_wake_.WaitFor(&mutex_, options_.progress_interval, [this] {
        mutex_.AssertHeld();
        return stopping_;
      });
      if (stopping_) return;
    }
    FlushProgress(*db);
  }
}

void JobQueue::FlushProgress(storage::Database& db) {
  std::vector<std::pair<std::int64_t, std::shared_ptr<RunningJob>>> jobs;
  {
    MutexLock lock(&mutex_);
    jobs.assign(running_.begin(), running_.end());
  }
  for (const auto& [id, job] : jobs) {
    const double progress = job->progress.load(std::memory_order_relaxed);
    if (progress <= job->written_progress) continue;
    const Status status = storage::SetJobProgress(db, id, progress);
    if (status.ok()) {
      job->written_progress = progress;
    } else {
      util::LogWarning(Id(id) + ": progress not written: " + status.ToString());
    }
  }
}

void JobQueue::AppendMetrics(std::string& out) const {
  MutexLock lock(&mutex_);
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6f", wait_seconds_sum_);
  out += "# HELP hevcal_jobs_waiting Jobs queued and not yet started.\n# TYPE hevcal_jobs_waiting gauge\n";
  out += "hevcal_jobs_waiting " + std::to_string(waiting_.size()) + "\n";
  out += "# HELP hevcal_jobs_running Jobs running on the workers.\n# TYPE hevcal_jobs_running gauge\n";
  out += "hevcal_jobs_running " + std::to_string(running_.size()) + "\n";
  out += "# HELP hevcal_jobs_workers Job worker threads.\n# TYPE hevcal_jobs_workers gauge\n";
  out += "hevcal_jobs_workers " + std::to_string(options_.workers) + "\n";
  out += "# HELP hevcal_jobs_finished_total Jobs finished since start, by status.\n"
         "# TYPE hevcal_jobs_finished_total counter\n";
  out += "hevcal_jobs_finished_total{status=\"succeeded\"} " + std::to_string(succeeded_) + "\n";
  out += "hevcal_jobs_finished_total{status=\"failed\"} " + std::to_string(failed_) + "\n";
  out += "hevcal_jobs_finished_total{status=\"cancelled\"} " + std::to_string(cancelled_) + "\n";
  out += "# HELP hevcal_jobs_queue_wait_seconds Time from submit to a worker taking the job.\n"
         "# TYPE hevcal_jobs_queue_wait_seconds summary\n";
  out += "hevcal_jobs_queue_wait_seconds_sum " + std::string(buffer) + "\n";
  out += "hevcal_jobs_queue_wait_seconds_count " + std::to_string(started_) + "\n";
}

}  // namespace hevcal::jobs
