// /api/v1/runs: the runs stored by simulate jobs: summary (the paper's Table 1 rows and
// more), time series as CSV or column JSON, and an SVG of the speed, gear and SOC traces.
#include <optional>
#include <cmath>
#include <limits>

#include "server/api/route_util.h"
#include "server/api/routes.h"
#include "server/export/svg_plots.h"
#include "server/storage/run_repository.h"

namespace hevcal::api {
namespace {

using http::RequestContext;
using http::Response;
using field = http::beast_http::field;

Json RunJson(const storage::RunRecord& run) {
  return Json{{"id", run.id},
              {"job_id", run.job_id},
              {"vehicle", {{"name", run.vehicle_name}, {"version", run.vehicle_version}}},
              {"calibration", {{"name", run.calibration_name}, {"version", run.calibration_version}}},
              {"cycle", run.cycle},
              {"cycle_inputs", Json::parse(run.cycle_inputs, nullptr, false)},
              {"initial_soc_pct", run.initial_soc_pct},
              {"created_by", run.created_by},
              {"created_at", run.created_at},
              {"summary", Json::parse(run.summary, nullptr, false)}};
}

Result<std::int64_t> IdParam(const RequestContext& context) {
  const std::optional<std::int64_t> id = PositiveIntegerParam(context, "id");
  if (!id) return Status::NotFound("no run '" + std::string(context.Param("id")) + "' (run ids are 1, 2, 3, ...)");
  return *id;
}

// The column of `name` from the stored {"signals", "data"} JSON as doubles (NaN for null).
std::vector<double> Column(const Json& series, std::string_view name) {
  std::vector<double> values;
  const Json& signals = series["signals"];
  for (std::size_t i = 0; i < signals.size(); ++i) {
    if (signals[i]["name"] != name) continue;
    for (const Json& v : series["data"][i]) {
      values.push_back(v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN());
    }
  }
  return values;
}

}  // namespace

void RegisterRunRoutes(http::Router& router, const ApiServices& services) {
  storage::DatabasePool* pool = services.db;
  const std::string base = "/api/v1/runs";

  Json list = openapi::Operation("listRuns", "List runs", "Newest first, each with its summary.",
                                 {{"200", openapi::JsonResponse("The runs", openapi::Ref("RunList"))},
                                  {"400", openapi::ProblemResponse("Bad filter")}});
  list["parameters"] = Json::array(
      {openapi::QueryParameter("limit", "at most this many (default 50, 1..1000)", Json{{"type", "integer"}}),
       openapi::QueryParameter("job_id", "only the runs of this job", Json{{"type", "integer"}}),
       openapi::QueryParameter("calibration", "only runs of this calibration name", Json{{"type", "string"}}),
       openapi::QueryParameter("before", "only ids below this (paging)", Json{{"type", "integer"}})});
  router.Add({http::Verb::get, base, auth::Access::kRead,
              [pool](const RequestContext& context) -> Result<Response> {
                storage::RunFilter filter;
                HEVCAL_ASSIGN_OR_RETURN(const std::int64_t limit, IntegerQuery(context, "limit", 50, 1, 1000));
                filter.limit = static_cast<int>(limit);
                HEVCAL_ASSIGN_OR_RETURN(filter.job_id,
                                        IntegerQuery(context, "job_id", 0, 1, std::numeric_limits<std::int64_t>::max()));
                HEVCAL_ASSIGN_OR_RETURN(filter.before_id,
                                        IntegerQuery(context, "before", 0, 1, std::numeric_limits<std::int64_t>::max()));
                filter.calibration = std::string(context.Query("calibration"));
                auto db = pool->Acquire();
                HEVCAL_ASSIGN_OR_RETURN(const auto runs, storage::ListRuns(*db, filter));
                Json items = Json::array();
                for (const storage::RunRecord& run : runs) items.push_back(RunJson(run));
                return http::JsonResponse(http::HttpStatus::ok, Json{{"runs", std::move(items)}});
              },
              std::move(list)});

  router.Add({http::Verb::get, base + "/{id}", auth::Access::kRead,
              [pool](const RequestContext& context) -> Result<Response> {
                HEVCAL_ASSIGN_OR_RETURN(const std::int64_t id, IdParam(context));
                auto db = pool->Acquire();
                HEVCAL_ASSIGN_OR_RETURN(const storage::RunRecord run, storage::GetRun(*db, id));
                return http::JsonResponse(http::HttpStatus::ok, RunJson(run));
              },
              openapi::Operation(
                  "getRun", "Get a run",
                  "What was simulated (vehicle, calibration and cycle versions, initial SOC) and the summary JSON: "
                  "every Table 1 metric under snake_case names with units; composites add segments and weighted.",
                  {{"200", openapi::JsonResponse("The run", openapi::Ref("Run"))},
                   {"404", openapi::ProblemResponse("No such run")}})});

  Json timeseries = openapi::Operation(
      "getRunTimeSeries", "Get a run's time series",
      "format=json (default): {signals: [{name, unit}], data: [[...], ...]}, one column array per signal "
      "(uPlot's layout). format=csv: a header of the signal names and one row per step.",
      {{"200", {{"description", "The time series"},
                {"content",
                 {{"application/json", {{"schema", openapi::Ref("TimeSeries")}}},
                  {"text/csv", {{"schema", {{"type", "string"}}}}}}}}},
       {"400", openapi::ProblemResponse("Unknown format")},
       {"404", openapi::ProblemResponse("No such run")}});
  timeseries["parameters"] =
      Json::array({openapi::QueryParameter("format", "json or csv", Json{{"enum", {"json", "csv"}}})});
  router.Add({http::Verb::get, base + "/{id}/timeseries", auth::Access::kRead,
              [pool](const RequestContext& context) -> Result<Response> {
                HEVCAL_ASSIGN_OR_RETURN(const std::int64_t id, IdParam(context));
                const std::string_view format = context.HasQuery("format") ? context.Query("format") : "json";
                if (format != "json" && format != "csv") return Status::FieldError("format", "must be json or csv");
                const bool csv = format == "csv";
                auto db = pool->Acquire();
                HEVCAL_RETURN_IF_ERROR(storage::GetRun(*db, id).status());
                HEVCAL_ASSIGN_OR_RETURN(
                    std::string bytes,
                    storage::GetRunTimeSeries(*db, id, csv ? storage::TimeSeriesFormat::kCsv : storage::TimeSeriesFormat::kJson));
                Response response = http::MakeResponse(http::HttpStatus::ok, std::move(bytes),
                                                       csv ? "text/csv; charset=utf-8" : "application/json");
                if (csv) {
                  response.set(field::content_disposition,
                               "attachment; filename=\"run-" + std::to_string(id) + "-timeseries.csv\"");
                }
                response.set(field::cache_control, "private, max-age=31536000, immutable");
                return response;
              },
              std::move(timeseries)});

  router.Add({http::Verb::get, base + "/{id}/plots/traces.svg", auth::Access::kRead,
              [pool](const RequestContext& context) -> Result<Response> {
                HEVCAL_ASSIGN_OR_RETURN(const std::int64_t id, IdParam(context));
                auto db = pool->Acquire();
                HEVCAL_ASSIGN_OR_RETURN(const storage::RunRecord run, storage::GetRun(*db, id));
                HEVCAL_ASSIGN_OR_RETURN(const std::string text,
                                        storage::GetRunTimeSeries(*db, id, storage::TimeSeriesFormat::kJson));
                const Json series = Json::parse(text, nullptr, false);
                if (!series.is_object() || !series.contains("signals")) {
                  return Status::DataLoss("run " + std::to_string(id) + ": stored time series is unreadable");
                }
                const std::vector<double> time_s = Column(series, "time_s");
                if (time_s.empty()) {
                  return Status::NotFound("run " + std::to_string(id) + " was stored without a time series");
                }
                std::vector<exports::TraceSignal> signals = {
                    {"target speed", "kph", Column(series, "target_speed_kph"), false},
                    {"speed", "kph", Column(series, "speed_kph"), false},
                    {"gear", "-", Column(series, "gear"), true},
                    {"SOC", "%", Column(series, "soc_pct"), false}};
                exports::TracePlotOptions options;
                char soc[32];
                std::snprintf(soc, sizeof soc, "%g", run.initial_soc_pct);
                options.title = run.calibration_name + " v" + std::to_string(run.calibration_version) + " on " +
                                run.cycle + ", initial SOC " + soc + " %";
                HEVCAL_ASSIGN_OR_RETURN(std::string svg, exports::TracesSvg(time_s, signals, options));
                Response response = http::MakeResponse(http::HttpStatus::ok, std::move(svg), "image/svg+xml");
                response.set(field::cache_control, "private, max-age=31536000, immutable");
                return response;
              },
              openapi::Operation("plotRunTraces", "Run traces plot", "Target and driven speed, gear and SOC over time (SVG).",
                                 {{"200", {{"description", "SVG"},
                                           {"content", {{"image/svg+xml", {{"schema", {{"type", "string"}}}}}}}}},
                                  {"404", openapi::ProblemResponse("No such run, or no time series")}})});
}

}  // namespace hevcal::api
