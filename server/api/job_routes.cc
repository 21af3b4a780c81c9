// /api/v1/jobs[/{id}]: submit (202), list, poll and cancel jobs of the persistent queue
// (server/jobs/job_queue.h). A full queue answers 429 with Retry-After.
#include <limits>
#include <optional>

#include "server/api/route_util.h"
#include "server/api/routes.h"
#include "server/http/problem.h"
#include "server/util/clock.h"
#include "server/jobs/job_queue.h"
#include "server/storage/job_repository.h"

namespace hevcal::api {
namespace {

using http::RequestContext;
using http::Response;

Json ParsedOrNull(const std::string& text) {
  if (text.empty()) return nullptr;
  return Json::parse(text, nullptr, false);
}

Json TextOrNull(const std::string& text) { return text.empty() ? Json(nullptr) : Json(text); }

Json JobJson(const storage::JobRecord& job, bool full) {
  Json j{{"id", job.id},
         {"location", "/api/v1/jobs/" + std::to_string(job.id)},
         {"type", job.type},
         {"status", storage::JobStatusName(job.status)},
         {"progress", job.progress},
         {"created_by", job.created_by},
         {"created_at", job.created_at},
         {"started_at", TextOrNull(job.started_at)},
         {"finished_at", TextOrNull(job.finished_at)},
         {"attempts", job.attempts},
         {"interruptions", job.interruptions},
         {"cancel_requested", job.cancel_requested},
         {"request", ParsedOrNull(job.request)},
         {"inputs", ParsedOrNull(job.inputs)},
         {"error", ParsedOrNull(job.error)}};
  const std::int64_t created = util::ParseRfc3339Millis(job.created_at);
  const std::int64_t started = util::ParseRfc3339Millis(job.started_at);
  j["wait_ms"] = job.attempts == 1 && created >= 0 && started >= 0 ? Json(started - created) : Json(nullptr);
  if (full) {
    j["result"] = ParsedOrNull(job.result);
    j["history"] = ParsedOrNull(job.history);
  }
  return j;
}

Result<std::int64_t> JobIdParam(const RequestContext& context) {
  const std::optional<std::int64_t> id = PositiveIntegerParam(context, "id");
  if (!id) return Status::NotFound("no job '" + std::string(context.Param("id")) + "' (job ids are 1, 2, 3, ...)");
  return *id;
}

Json StatusSchema() {
  Json names = Json::array();
  for (const storage::JobStatus status : storage::kJobStatuses) names.push_back(storage::JobStatusName(status));
  return Json{{"enum", std::move(names)}};
}

// One schema per job type, from the runners' field lists.
Json AnyOf(const jobs::JobQueue* queue, Json (jobs::JobRunner::*schema)() const) {
  Json any = Json::array();
  if (queue != nullptr) {
    for (const auto& runner : queue->runners()) any.push_back(((*runner).*schema)());
  }
  return any.empty() ? Json{{"type", "object"}} : Json{{"anyOf", std::move(any)}};
}

Json JobSchema(const jobs::JobQueue* queue, bool full) {
  Json types = Json::array();
  if (queue != nullptr) {
    for (const std::string& type : queue->types()) types.push_back(type);
  }
  Json result = AnyOf(queue, &jobs::JobRunner::ResultSchema);
  Json schema{{"type", "object"},
              {"required", {"id", "type", "status", "progress", "request", "inputs"}},
              {"properties",
               {{"id", {{"type", "integer"}}},
                {"location", {{"type", "string"}, {"description", "/api/v1/jobs/{id}: the job with its result"}}},
                {"type", {{"enum", std::move(types)}}},
                {"status", StatusSchema()},
                {"progress", {{"type", "number"}, {"minimum", 0}, {"maximum", 1}}},
                {"created_by", {{"type", "string"}}},
                {"created_at", {{"type", "string"}, {"format", "date-time"}}},
                {"started_at", {{"type", {"string", "null"}}}},
                {"finished_at", {{"type", {"string", "null"}}}},
                {"wait_ms", {{"type", {"integer", "null"}}, {"description", "submit to first start, ms"}}},
                {"attempts", {{"type", "integer"}}},
                {"interruptions", {{"type", "integer"}}},
                {"cancel_requested", {{"type", "boolean"}}},
                {"request", AnyOf(queue, &jobs::JobRunner::RequestSchema)},
                {"inputs", AnyOf(queue, &jobs::JobRunner::InputsSchema)},
                {"error", {{"oneOf", {openapi::Ref("Problem"), Json{{"type", "null"}}}}}}}}};
  if (full) {
    schema["properties"]["result"] = Json{{"oneOf", {std::move(result), Json{{"type", "null"}}}}};
    schema["properties"]["history"] =
        Json{{"oneOf",
              {Json{{"type", "array"},
                    {"description", "status transitions {status, at, attempt?, reason?}"},
                    {"items",
                     {{"type", "object"},
                      {"required", {"status", "at"}},
                      {"properties", {{"status", StatusSchema()}, {"at", {{"type", "string"}}}}}}}},
               Json{{"type", "null"}}}}};
  }
  return schema;
}

Json CancelSchema() {
  return Json{{"type", "object"},
              {"required", {"id", "status", "cancel_requested"}},
              {"properties",
               {{"id", {{"type", "integer"}}}, {"status", StatusSchema()}, {"cancel_requested", {{"type", "boolean"}}}}}};
}

}  // namespace

void RegisterJobRoutes(http::Router& router, const ApiServices& services) {
  storage::DatabasePool* pool = services.db;
  jobs::JobQueue* queue = services.jobs;

  Json submit = openapi::Operation(
      "submitJob", "Submit a job",
      "Validates the request and resolves every input to a stored version at once (400 names the "
      "field), then queues the job and answers 202. Types: generate {vehicle, calibration (name), "
      "soc_dependent, params, torque_split, shift_logic, note} -> result {calibration: {name, version}}; "
      "simulate {vehicle?, calibration, cycle (name, {name, version}, eec or eec2), initial_soc_pct, "
      "timeseries} -> result {run_id, summary}; sweep {vehicle?, calibrations[], cycles[], "
      "initial_soc_pct (number or array), reference} -> result {table, csv}; dp {vehicle?, cycle, "
      "initial_soc_pct, params (DP params: soc_step_pct, soc_window_pct, motor_torque_levels, "
      "shift_penalty_g, engine_start_penalty_g, final_soc_min_pct, min_engine_on_s, schedule), calibration? (its gap to the "
      "optimum), derived_calibration? (name: the DP-derived schedule stored as its next version), note} -> "
      "result {summary (fuel_g, initial_soc_pct, final_soc_pct, ..., dp), calibration?, derived?}; optimize "
      "{vehicle?, calibration (the start), cycles[], initial_soc_pct, options (algorithm, max_evaluations, "
      "max_abs_soc_change_pct, k_exp_values, parameters), target (name), gap_to_dp (default true), dp_params, "
      "note} -> result {calibration: {name, version}, soc_corrected_fuel_g, improvement_pct, gap_to_dp_pct, "
      "report}; the new versions record the gap to the DP optimum in their source. References are a name "
      "or {name, version}; a missing version means the latest (a calibration also takes \"released\").",
      {{"202", openapi::JsonResponse("Queued: {id, status}; Location is the job",
                                     Json{{"type", "object"},
                                          {"required", {"id", "status", "location"}},
                                          {"properties",
                                           {{"id", {{"type", "integer"}}},
                                            {"status", StatusSchema()},
                                            {"location", {{"type", "string"}}}}}})},
       {"400", openapi::ProblemResponse("Invalid request; `errors` names the field")},
       {"409", openapi::ProblemResponse("validate: the deployment's checklist names a cycle that is not stored, or "
                                        "an initial SOC outside the vehicle's battery window")},
       {"429", openapi::ProblemResponse("The queue is full; Retry-After says when to try again")}});
  Json requests = AnyOf(queue, &jobs::JobRunner::RequestSchema);
  submit["requestBody"] = {{"required", true}, {"content", {{"application/json", {{"schema", requests}}}}}};
  router.Add({http::Verb::post, "/api/v1/jobs", auth::Access::kWrite,
              [pool, queue](const RequestContext& context) -> Result<Response> {
                if (queue == nullptr) return Status::Unavailable("this server runs no job queue");
                HEVCAL_ASSIGN_OR_RETURN(const Json body, ParseJsonBody(context));
                auto db = pool->Acquire();
                Result<jobs::SubmittedJob> submitted = queue->Submit(*db, body, context.CallerName());
                if (!submitted.ok()) {
                  if (submitted.status().code() != StatusCode::kResourceExhausted) return submitted.status();
                  Response full = http::ProblemResponse(submitted.status(), http::HttpStatus::too_many_requests);
                  full.set(http::beast_http::field::retry_after, "1");
                  return full;
                }
                const std::string location = "/api/v1/jobs/" + std::to_string(submitted->id);
                Response response = http::JsonResponse(
                    http::HttpStatus::accepted,
                    Json{{"id", submitted->id}, {"status", storage::JobStatusName(submitted->status)}, {"location", location}});
                response.set(http::beast_http::field::location, location);
                return response;
              },
              std::move(submit)});

  Json list = openapi::Operation(
      "listJobs", "List jobs",
      "Newest first, without result and history: each job's `location` (GET it) has them. `next` is the "
      "URL of the next page (the same filters, before = the last id here), null on the last page.",
      {{"200", openapi::JsonResponse("The jobs", Json{{"type", "object"},
                                                     {"required", {"jobs", "next"}},
                                                     {"properties",
                                                      {{"jobs", {{"type", "array"}, {"items", JobSchema(queue, false)}}},
                                                       {"next", {{"type", {"string", "null"}}}}}}})},
                                  {"400", openapi::ProblemResponse("Bad filter")}});
  list["parameters"] = Json::array(
      {openapi::QueryParameter("status", "only jobs in this status", Json{{"type", "string"}}),
       openapi::QueryParameter("type", "only jobs of this type", Json{{"type", "string"}}),
       openapi::QueryParameter("limit", "at most this many (default 50, 1..1000)", Json{{"type", "integer"}}),
       openapi::QueryParameter("before", "only ids below this (paging)", Json{{"type", "integer"}})});
  router.Add({http::Verb::get, "/api/v1/jobs", auth::Access::kRead,
              [pool](const RequestContext& context) -> Result<Response> {
                storage::JobFilter filter;
                const std::string status(context.Query("status"));
                filter.type = std::string(context.Query("type"));
                if (!status.empty()) {
                  filter.status = storage::ParseJobStatus(status);
                  if (!filter.status) return Status::FieldError("status", "unknown status '" + status + "'");
                }
                HEVCAL_ASSIGN_OR_RETURN(const std::int64_t limit, IntegerQuery(context, "limit", 50, 1, 1000));
                filter.limit = static_cast<int>(limit);
                HEVCAL_ASSIGN_OR_RETURN(filter.before_id, IntegerQuery(context, "before", 0, 1,
                                                                        std::numeric_limits<std::int64_t>::max()));
                auto db = pool->Acquire();
                HEVCAL_ASSIGN_OR_RETURN(const auto records, storage::ListJobs(*db, filter));
                Json items = Json::array();
                for (const storage::JobRecord& job : records) items.push_back(JobJson(job, false));
                Json next = NextPage(context, "/api/v1/jobs", {"status", "type"}, records.size(), limit,
                                     records.empty() ? 0 : records.back().id);
                return http::JsonResponse(http::HttpStatus::ok, Json{{"jobs", std::move(items)}, {"next", std::move(next)}});
              },
              std::move(list)});

  router.Add({http::Verb::get, "/api/v1/jobs/{id}", auth::Access::kRead,
              [pool](const RequestContext& context) -> Result<Response> {
                HEVCAL_ASSIGN_OR_RETURN(const std::int64_t id, JobIdParam(context));
                auto db = pool->Acquire();
                HEVCAL_ASSIGN_OR_RETURN(const storage::JobRecord job, storage::GetJob(*db, id));
                return http::JsonResponse(http::HttpStatus::ok, JobJson(job, true));
              },
              openapi::Operation("getJob", "Get a job",
                                 "Status, progress (0..1, written at most 4 times a second while it runs), "
                                 "timings, the resolved inputs, and the result or the error.",
                                 {{"200", openapi::JsonResponse("The job", JobSchema(queue, true))},
                                  {"404", openapi::ProblemResponse("No such job")}})});

  router.Add({http::Verb::delete_, "/api/v1/jobs/{id}", auth::Access::kWrite,
              [pool, queue](const RequestContext& context) -> Result<Response> {
                if (queue == nullptr) return Status::Unavailable("this server runs no job queue");
                HEVCAL_ASSIGN_OR_RETURN(const std::int64_t id, JobIdParam(context));
                auto db = pool->Acquire();
                // Engineers cancel their own jobs; releasers and admins (who run the queue) any.
                HEVCAL_ASSIGN_OR_RETURN(const storage::JobRecord job, storage::GetJob(*db, id));
                const auth::Principal* caller = context.principal();
                const bool any = caller != nullptr &&
                                 (caller->role == auth::Role::kReleaser || caller->role == auth::Role::kAdmin);
                if (!any && job.created_by != context.CallerName()) {
                  return Status::PermissionDenied("job " + std::to_string(id) + " was submitted by '" + job.created_by +
                                                  "'; engineers cancel their own jobs (releasers and admins any)");
                }
                HEVCAL_ASSIGN_OR_RETURN(const jobs::CancelOutcome outcome, queue->Cancel(*db, id));
                return http::JsonResponse(
                    outcome.changed ? http::HttpStatus::accepted : http::HttpStatus::ok,
                    Json{{"id", id},
                         {"status", storage::JobStatusName(outcome.status)},
                         {"cancel_requested", outcome.cancel_requested}});
              },
              openapi::Operation(
                  "cancelJob", "Cancel a job",
                  "A queued job is cancelled at once (202, status cancelled); a running one has its cancel "
                  "flag set and ends cancelled within a second (202, status running, cancel_requested); a "
                  "finished job is left as it is (200 with its status). Engineers cancel the jobs they "
                  "submitted; releasers and admins any job (403 otherwise).",
                  {{"202", openapi::JsonResponse("Cancelled or cancelling: {id, status, cancel_requested}", CancelSchema())},
                   {"200", openapi::JsonResponse("Already finished: {id, status}", CancelSchema())},
                   {"403", openapi::ProblemResponse("An engineer cancelling another's job")},
                   {"404", openapi::ProblemResponse("No such job")}})});
}

}  // namespace hevcal::api
