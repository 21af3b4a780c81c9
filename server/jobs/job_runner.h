// What the job queue (server/jobs/job_queue.h) runs: one JobRunner per job type
// ("generate", "simulate", "sweep", "dp", "optimize", "calibrate", "compare", "testrun",
// "validate"), and the JobContext a running job sees.
//
// A job type has typed values at every seam: a request struct (read once from the POST
// body by one reader), an inputs struct (every reference resolved to a stored version) and
// a result struct, each declared once as a field list (codec/struct_json.h). The same list
// reads the value, writes its canonical JSON (the job's stored `request`, `inputs` and
// `result`) and gives its JSON Schema (the OpenAPI document's), so they cannot drift.
//
// A runner has two halves:
// - At submit, on an HTTP handler thread: ReadRequest() reads the body (every field error
//   at once) and Prepare() resolves every reference ("latest" becomes a number) and checks
//   what can be checked before running, so a bad request is answered 400 at once and a job
//   records exactly what it used.
// - Later, on a worker: Run() with the typed request and inputs (the queue hands over the
//   ones decoded at submit; after a restart it reads them back from the stored JSON). It
//   returns the job's result JSON or an error Status (kCancelled when the cancel flag
//   stopped it).
// Documents come from the service layer (server/service/catalog.h), decoded once per process.
//
// To add a job type: a file server/jobs/<type>_job.cc with its request, inputs and result
// structs, their StructCodecs and a TypedJobRunner; its Make...Runner() declared below and
// added to DefaultRunners() (generate_job.cc).
//
// JobRunner implementations are immutable; safe to share across threads. JobContext is
// thread-safe for ReportProgress() and cancelled(); db() belongs to the worker thread that
// runs the job.
#ifndef HEVCAL_SERVER_JOBS_JOB_RUNNER_H_
#define HEVCAL_SERVER_JOBS_JOB_RUNNER_H_

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/status.h"
#include "core/validation.h"
#include "server/codec/struct_json.h"
#include "server/service/catalog.h"
#include "server/storage/database.h"

namespace hevcal::jobs {

using Json = nlohmann::json;

// Bases of the per-type structs, so that the queue can hold them without knowing them.
struct JobRequest {
  virtual ~JobRequest() = default;
};
struct JobInputs {
  virtual ~JobInputs() = default;
};

class JobContext {
 public:
  JobContext(std::int64_t job_id, std::string created_by, storage::Database* db, service::Catalog* catalog,
             const std::atomic<bool>* cancel, std::atomic<double>* progress)
      : job_id_(job_id),
        created_by_(std::move(created_by)),
        db_(db),
        catalog_(catalog),
        cancel_(cancel),
        progress_(progress) {}

  std::int64_t job_id() const { return job_id_; }
  const std::string& created_by() const { return created_by_; }
  // The worker's own connection.
  storage::Database& db() const { return *db_; }
  service::Catalog& catalog() const { return *catalog_; }
  // For the core's GenerationControl / SimulationOptions / SweepSpec.
  const std::atomic<bool>* cancel_flag() const { return cancel_; }
  bool cancelled() const { return cancel_->load(std::memory_order_relaxed); }
  // The fraction done, 0..1; values below the last one are ignored. The queue writes it
  // to the database at most once per progress interval.
  void ReportProgress(double fraction) const;

 private:
  std::int64_t job_id_;
  std::string created_by_;
  storage::Database* db_;
  service::Catalog* catalog_;
  const std::atomic<bool>* cancel_;
  std::atomic<double>* progress_;
};

class JobRunner {
 public:
  virtual ~JobRunner() = default;
  virtual std::string_view type() const = 0;
  // One line for the OpenAPI document.
  virtual std::string_view summary() const = 0;
  // JSON Schemas: the request body ("type" included), the stored inputs and the result.
  virtual Json RequestSchema() const = 0;
  virtual Json InputsSchema() const = 0;
  virtual Json ResultSchema() const = 0;

  // Reads the whole POST body ("type" included); every field error at once, with pointers
  // into the body ("/vehicle/version: ...").
  virtual Result<std::shared_ptr<const JobRequest>> ReadRequest(const Json& body) const = 0;
  // The canonical request JSON stored with the job ("type" included); reads back equal.
  virtual Json RequestJson(const JobRequest& request) const = 0;
  // Resolves and checks, at submit.
  virtual Result<std::shared_ptr<const JobInputs>> Prepare(service::Catalog& catalog, storage::Database& db,
                                                           const JobRequest& request) const = 0;
  virtual Json InputsJson(const JobInputs& inputs) const = 0;
  virtual Result<std::shared_ptr<const JobInputs>> ReadInputs(const Json& stored) const = 0;
  virtual Result<Json> Run(const JobContext& context, const JobRequest& request, const JobInputs& inputs) const = 0;
};

// The type erasure of JobRunner for a job with structs Request, Inputs and ResultT: a job
// supplies the three codecs and the typed Prepare/Run.
template <typename Request, typename Inputs, typename ResultT>
class TypedJobRunner : public JobRunner {
  static_assert(std::is_base_of_v<JobRequest, Request> && std::is_base_of_v<JobInputs, Inputs>);

 public:
  Json RequestSchema() const final {
    return RequestCodec().Schema(Json{{"type", {{"const", std::string(type())}, {"description", "the job type"}}}},
                                 {"type"});
  }
  Json InputsSchema() const final { return InputsCodec().Schema(); }
  Json ResultSchema() const final { return ResultCodec().Schema(); }

  Result<std::shared_ptr<const JobRequest>> ReadRequest(const Json& body) const final {
    Json fields = body;
    if (fields.is_object()) fields.erase("type");
    HEVCAL_ASSIGN_OR_RETURN(Request request, RequestCodec().Read(fields));
    return std::shared_ptr<const JobRequest>(std::make_shared<const Request>(std::move(request)));
  }
  Json RequestJson(const JobRequest& request) const final {
    Json j = RequestCodec().Write(static_cast<const Request&>(request));
    j["type"] = std::string(type());
    return j;
  }
  Result<std::shared_ptr<const JobInputs>> Prepare(service::Catalog& catalog, storage::Database& db,
                                                   const JobRequest& request) const final {
    HEVCAL_ASSIGN_OR_RETURN(Inputs inputs, PrepareTyped(catalog, db, static_cast<const Request&>(request)));
    return std::shared_ptr<const JobInputs>(std::make_shared<const Inputs>(std::move(inputs)));
  }
  Json InputsJson(const JobInputs& inputs) const final {
    return InputsCodec().Write(static_cast<const Inputs&>(inputs));
  }
  Result<std::shared_ptr<const JobInputs>> ReadInputs(const Json& stored) const final {
    HEVCAL_ASSIGN_OR_RETURN(Inputs inputs, InputsCodec().Read(stored));
    return std::shared_ptr<const JobInputs>(std::make_shared<const Inputs>(std::move(inputs)));
  }
  Result<Json> Run(const JobContext& context, const JobRequest& request, const JobInputs& inputs) const final {
    HEVCAL_ASSIGN_OR_RETURN(ResultT result, RunTyped(context, static_cast<const Request&>(request),
                                                     static_cast<const Inputs&>(inputs)));
    return ResultCodec().Write(result);
  }

 protected:
  virtual const codec::StructCodec<Request>& RequestCodec() const = 0;
  virtual const codec::StructCodec<Inputs>& InputsCodec() const = 0;
  virtual const codec::StructCodec<ResultT>& ResultCodec() const = 0;
  virtual Result<Inputs> PrepareTyped(service::Catalog& catalog, storage::Database& db,
                                      const Request& request) const = 0;
  virtual Result<ResultT> RunTyped(const JobContext& context, const Request& request, const Inputs& inputs) const = 0;
};

// generate, simulate, sweep, dp, optimize, testrun and validate (server/jobs/*_job.cc).
std::unique_ptr<JobRunner> MakeGenerateRunner();
std::unique_ptr<JobRunner> MakeSimulateRunner();
std::unique_ptr<JobRunner> MakeSweepRunner();
std::unique_ptr<JobRunner> MakeDpRunner();
std::unique_ptr<JobRunner> MakeOptimizeRunner();
std::unique_ptr<JobRunner> MakeCalibrateRunner();
std::unique_ptr<JobRunner> MakeCompareRunner();
std::unique_ptr<JobRunner> MakeTestRunRunner();
// `params`: the deployment's checklist and limits (the server config's "validation").
std::unique_ptr<JobRunner> MakeValidateRunner(ValidationParams params);

// What the deployment configures about the job types.
struct RunnerOptions {
  ValidationParams validation;  // every validate job's checklist and limits
};
std::vector<std::unique_ptr<JobRunner>> DefaultRunners(const RunnerOptions& options = {});

}  // namespace hevcal::jobs

#endif  // HEVCAL_SERVER_JOBS_JOB_RUNNER_H_
