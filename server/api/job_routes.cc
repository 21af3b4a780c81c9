// /api/v1/jobs[/{id}]: submit (202), list, poll and cancel jobs of the persistent queue
// (server/jobs/job_queue.h). A full queue answers 429 with Retry-After.
#include <algorithm>
#include <charconv>
#include <cstdlib>

#include "server/api/route_util.h"
#include "server/api/routes.h"
#include "server/http/problem.h"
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

// "2026-01-02T03:04:05.678Z" -> milliseconds since 1970; -1 when malformed.
std::int64_t Rfc3339Millis(std::string_view t) {
  if (t.size() < 24) return -1;
  auto number = [&](std::size_t at, std::size_t length) {
    int value = 0;
    const auto [end, ec] = std::from_chars(t.data() + at, t.data() + at + length, value);
    return ec == std::errc() && end == t.data() + at + length ? value : -1;
  };
  int y = number(0, 4);
  const int m = number(5, 2), d = number(8, 2), hh = number(11, 2), mm = number(14, 2), ss = number(17, 2),
            ms = number(20, 3);
  if (y < 0 || m < 1 || d < 1 || hh < 0 || mm < 0 || ss < 0 || ms < 0) return -1;
  // Days from the civil date (proleptic Gregorian calendar).
  y -= m <= 2;
  const int era = y / 400;
  const int yoe = y - era * 400;
  const int doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const int doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  const std::int64_t days = static_cast<std::int64_t>(era) * 146097 + doe - 719468;
  return ((days * 24 + hh) * 60 + mm) * 60'000 + ss * 1000 + ms;
}

Json JobJson(const storage::JobRecord& job, bool full) {
  Json j{{"id", job.id},
         {"type", job.type},
         {"status", job.status},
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
  const std::int64_t created = Rfc3339Millis(job.created_at);
  const std::int64_t started = Rfc3339Millis(job.started_at);
  j["wait_ms"] = job.attempts == 1 && created >= 0 && started >= 0 ? Json(started - created) : Json(nullptr);
  if (full) {
    j["result"] = ParsedOrNull(job.result);
    j["history"] = ParsedOrNull(job.history);
  }
  return j;
}

Result<std::int64_t> JobIdParam(const RequestContext& context) {
  const std::string_view text = context.Param("id");
  std::int64_t id = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), id);
  if (ec != std::errc() || end != text.data() + text.size() || id < 1) {
    return Status::NotFound("no job '" + std::string(text) + "' (job ids are 1, 2, 3, ...)");
  }
  return id;
}

Result<int> LimitParam(const RequestContext& context, int default_limit) {
  if (!context.HasQuery("limit")) return default_limit;
  const std::string_view text = context.Query("limit");
  int limit = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), limit);
  if (ec != std::errc() || end != text.data() + text.size() || limit < 1 || limit > 1000) {
    return Status::FieldError("limit", "expected an integer 1..1000");
  }
  return limit;
}

Json JobSchema() {
  return Json{{"type", "object"},
              {"required", {"id", "type", "status", "progress"}},
              {"properties",
               {{"id", {{"type", "integer"}}},
                {"type", {{"enum", {"generate", "simulate", "sweep", "dp", "optimize"}}}},
                {"status", {{"enum", {"queued", "running", "succeeded", "failed", "cancelled", "interrupted"}}}},
                {"progress", {{"type", "number"}, {"minimum", 0}, {"maximum", 1}}},
                {"created_by", {{"type", "string"}}},
                {"created_at", {{"type", "string"}, {"format", "date-time"}}},
                {"started_at", {{"type", {"string", "null"}}}},
                {"finished_at", {{"type", {"string", "null"}}}},
                {"wait_ms", {{"type", {"integer", "null"}}, {"description", "submit to first start, ms"}}},
                {"attempts", {{"type", "integer"}}},
                {"interruptions", {{"type", "integer"}}},
                {"cancel_requested", {{"type", "boolean"}}},
                {"request", {{"type", "object"}}},
                {"inputs", {{"type", "object"}, {"description", "every input resolved to a stored version"}}},
                {"result", {{"type", {"object", "null"}}}},
                {"error", {{"$ref", "#/components/schemas/Problem"}}},
                {"history", {{"type", "array"}, {"description", "status transitions {status, at, attempt?, reason?}"}}}}}};
}

}  // namespace

void RegisterJobRoutes(http::Router& router, const ApiServices& services) {
  storage::DatabasePool* pool = services.db;
  jobs::JobQueue* queue = services.jobs;

  Json submit = openapi::Operation(
      "Submit a job",
      "Validates the request and resolves every input to a stored version at once (400 names the "
      "field), then queues the job and answers 202. Types: generate {vehicle, calibration (name), "
      "soc_dependent, params, torque_split, shift_logic, note} -> result {calibration: {name, version}}; "
      "simulate {vehicle?, calibration, cycle (name, {name, version}, eec or eec2), initial_soc_pct, "
      "timeseries} -> result {run_id, summary}; sweep {vehicle?, calibrations[], cycles[], "
      "initial_soc_pct (number or array), reference} -> result {table, csv}; dp {vehicle?, cycle, "
      "initial_soc_pct, params (DP params: soc_step_pct, soc_window_pct, motor_torque_levels, "
      "shift_penalty_g, engine_start_penalty_g, final_soc_min_pct, schedule), calibration? (its gap to the "
      "optimum), derived_calibration? (name: the DP-derived schedule stored as its next version), note} -> "
      "result {summary (fuel_g, initial_soc_pct, final_soc_pct, ..., dp), calibration?, derived?}; optimize "
      "{vehicle?, calibration (the start), cycles[], initial_soc_pct, options (algorithm, max_evaluations, "
      "max_abs_soc_change_pct, k_exp_values, parameters), target (name), gap_to_dp (default true), dp_params, "
      "note} -> result {calibration: {name, version}, soc_corrected_fuel_g, improvement_pct, gap_to_dp_pct, "
      "report}; the new versions record the gap to the DP optimum in their source. References are a name "
      "or {name, version}; a missing version means the latest (a calibration also takes \"released\").",
      {{"202", openapi::JsonResponse("Queued: {id, status}; Location is the job")},
       {"400", openapi::ProblemResponse("Invalid request; `errors` names the field")},
       {"429", openapi::ProblemResponse("The queue is full; Retry-After says when to try again")}});
  submit["requestBody"] = {{"required", true},
                           {"content", {{"application/json", {{"schema", {{"type", "object"}, {"required", {"type"}}}}}}}}};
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
                    Json{{"id", submitted->id}, {"status", submitted->status}, {"location", location}});
                response.set(http::beast_http::field::location, location);
                return response;
              },
              std::move(submit)});

  Json list = openapi::Operation("List jobs", "Newest first, without result and history.",
                                 {{"200", openapi::JsonResponse("{jobs: [...]}")},
                                  {"400", openapi::ProblemResponse("Bad filter")}});
  list["parameters"] = Json::array(
      {openapi::QueryParameter("status", "only jobs in this status", Json{{"type", "string"}}),
       openapi::QueryParameter("type", "only jobs of this type", Json{{"type", "string"}}),
       openapi::QueryParameter("limit", "at most this many (default 50, 1..1000)", Json{{"type", "integer"}}),
       openapi::QueryParameter("before", "only ids below this (paging)", Json{{"type", "integer"}})});
  router.Add({http::Verb::get, "/api/v1/jobs", auth::Access::kRead,
              [pool](const RequestContext& context) -> Result<Response> {
                storage::JobFilter filter;
                filter.status = std::string(context.Query("status"));
                filter.type = std::string(context.Query("type"));
                if (!filter.status.empty() &&
                    std::find(std::begin(storage::kJobStatuses), std::end(storage::kJobStatuses), filter.status) ==
                        std::end(storage::kJobStatuses)) {
                  return Status::FieldError("status", "unknown status '" + filter.status + "'");
                }
                HEVCAL_ASSIGN_OR_RETURN(filter.limit, LimitParam(context, 50));
                if (context.HasQuery("before")) {
                  const std::string before(context.Query("before"));
                  filter.before_id = std::atoll(before.c_str());
                }
                auto db = pool->Acquire();
                HEVCAL_ASSIGN_OR_RETURN(const auto records, storage::ListJobs(*db, filter));
                Json items = Json::array();
                for (const storage::JobRecord& job : records) items.push_back(JobJson(job, false));
                return http::JsonResponse(http::HttpStatus::ok, Json{{"jobs", std::move(items)}});
              },
              std::move(list)});

  router.Add({http::Verb::get, "/api/v1/jobs/{id}", auth::Access::kRead,
              [pool](const RequestContext& context) -> Result<Response> {
                HEVCAL_ASSIGN_OR_RETURN(const std::int64_t id, JobIdParam(context));
                auto db = pool->Acquire();
                HEVCAL_ASSIGN_OR_RETURN(const storage::JobRecord job, storage::GetJob(*db, id));
                return http::JsonResponse(http::HttpStatus::ok, JobJson(job, true));
              },
              openapi::Operation("Get a job",
                                 "Status, progress (0..1, written at most 4 times a second while it runs), "
                                 "timings, the resolved inputs, and the result or the error.",
                                 {{"200", openapi::JsonResponse("The job", JobSchema())},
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
                    Json{{"id", id}, {"status", outcome.status}, {"cancel_requested", outcome.cancel_requested}});
              },
              openapi::Operation(
                  "Cancel a job",
                  "A queued job is cancelled at once (202, status cancelled); a running one has its cancel "
                  "flag set and ends cancelled within a second (202, status running, cancel_requested); a "
                  "finished job is left as it is (200 with its status). Engineers cancel the jobs they "
                  "submitted; releasers and admins any job (403 otherwise).",
                  {{"202", openapi::JsonResponse("Cancelled or cancelling: {id, status, cancel_requested}")},
                   {"200", openapi::JsonResponse("Already finished: {id, status}")},
                   {"403", openapi::ProblemResponse("An engineer cancelling another's job")},
                   {"404", openapi::ProblemResponse("No such job")}})});
}

}  // namespace hevcal::api
