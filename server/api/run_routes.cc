// /api/v1/runs: the runs stored by simulate jobs: summary (the paper's Table 1 rows and
// more), time series as CSV, column JSON or MDF4, and an SVG of the speed, gear and SOC traces.
// Also /api/v1/jobs/{id}/timeseries and .../plots/operating-points.svg: a dp job's optimal
// trajectory, served as a run's series is.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "core/units.h"
#include "core/vehicle.h"
#include "server/api/route_util.h"
#include "server/api/routes.h"
#include "server/codec/timeseries_mdf4.h"
#include "server/export/svg_plots.h"
#include "server/service/catalog.h"
#include "server/storage/job_repository.h"
#include "server/storage/run_repository.h"

namespace hevcal::api {
namespace {

using http::RequestContext;
using http::Response;
using field = http::beast_http::field;

// `full`: the summary as stored; else without its per-segment and weighted parts (the
// list's default: the run's own metrics, a third of the bytes for a composite cycle).
Json RunJson(const storage::RunRecord& run, bool full = true) {
  Json summary = Json::parse(run.summary, nullptr, false);
  if (!full && summary.is_object()) {
    summary.erase("segments");
    summary.erase("weighted");
  }
  const std::string title = "Run " + std::to_string(run.id) + ": " + run.cycle + " from " +
                            FormatNumber(run.initial_soc_pct) + " %, " + run.calibration_name + " v" +
                            std::to_string(run.calibration_version) + " on " + run.vehicle_name + " v" +
                            std::to_string(run.vehicle_version);
  return Json{{"id", run.id},
              {"location", "/api/v1/runs/" + std::to_string(run.id)},
              {"title", title},
              {"job_id", run.job_id},
              {"job_part", run.job_part},
              {"vehicle_mismatch", run.vehicle_mismatch.empty() ? Json(nullptr) : Json(run.vehicle_mismatch)},
              {"vehicle", {{"name", run.vehicle_name}, {"version", run.vehicle_version}}},
              {"calibration", {{"name", run.calibration_name}, {"version", run.calibration_version}}},
              {"cycle", run.cycle},
              {"cycle_inputs", Json::parse(run.cycle_inputs, nullptr, false)},
              {"initial_soc_pct", run.initial_soc_pct},
              {"created_by", run.created_by},
              {"created_at", run.created_at},
              {"summary", std::move(summary)}};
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
      values.push_back(v.is_number()    ? v.get<double>()
                       : v.is_boolean() ? (v.get<bool>() ? 1.0 : 0.0)
                                        : std::numeric_limits<double>::quiet_NaN());
    }
  }
  return values;
}

// A stored time series (column JSON, or CSV when `format` is csv) as json, csv or mf4.
Result<Response> SeriesResponse(const RequestContext& context, std::string_view format, std::string bytes,
                                const std::string& file, const std::string& acquisition, const std::string& comment) {
  if (format == "mf4") {
    codec::TimeSeriesMdf4Options options;
    options.acquisition_name = acquisition;
    options.comment = comment;
    HEVCAL_ASSIGN_OR_RETURN(std::string mf4, codec::TimeSeriesColumnsToMdf4(Json::parse(bytes, nullptr, false), options));
    Response response = http::MakeResponse(http::HttpStatus::ok, std::move(mf4), "application/octet-stream");
    response.set(field::content_disposition, "attachment; filename=\"" + file + ".mf4\"");
    response.set(field::cache_control, "private, max-age=31536000, immutable");
    return response;
  }
  const bool csv = format == "csv";
  Response response =
      http::MakeResponse(http::HttpStatus::ok, std::move(bytes), csv ? "text/csv; charset=utf-8" : "application/json");
  if (!context.HasQuery("format")) response.set(field::vary, "Accept");
  if (csv) response.set(field::content_disposition, "attachment; filename=\"" + file + ".csv\"");
  response.set(field::cache_control, "private, max-age=31536000, immutable");
  return response;
}

// The ?format= of a time-series request (json, csv, mf4; without it Accept chooses).
Result<std::string> SeriesFormat(const RequestContext& context) {
  const std::string format(context.HasQuery("format") ? context.Query("format") : NegotiatedFormat(context, {"json", "csv"}));
  if (format != "json" && format != "csv" && format != "mf4") return Status::FieldError("format", "must be json, csv or mf4");
  return format;
}

// The engine's (efficiency or BSFC) or the motor's efficiency field on a 60 × 48 grid over
// its speed range and torque limits, NaN beyond the limits, and the limit curves.
void MachineField(const Vehicle& vehicle, bool engine, bool bsfc, exports::MapField& out,
                  std::vector<exports::LimitCurve>& limits) {
  constexpr std::size_t kSpeeds = 60;
  constexpr std::size_t kTorques = 48;
  const double w0 = engine ? vehicle.engine().min_radps() : 0.0;
  const double w1 = engine ? vehicle.engine().max_radps() : vehicle.motor().max_radps();
  const double t_max = engine ? vehicle.engine().peak_torque_nm() : vehicle.motor().peak_torque_nm();
  std::vector<double> w(kSpeeds);
  for (std::size_t i = 0; i < kSpeeds; ++i) w[i] = w0 + (w1 - w0) * static_cast<double>(i) / (kSpeeds - 1);
  exports::LimitCurve upper{engine ? "WOT torque" : "maximum torque", {}, {}};
  exports::LimitCurve lower{"minimum (regen) torque", {}, {}};
  double t_min = 0;
  for (const double wi : w) {
    const double rpm = units::RadpsToRpm(wi);
    out.speed_rpm.push_back(rpm);
    upper.speed_rpm.push_back(rpm);
    upper.torque_nm.push_back(engine ? vehicle.engine().MaxTorque(wi) : vehicle.motor().MaxTorque(wi));
    if (!engine) {
      lower.speed_rpm.push_back(rpm);
      lower.torque_nm.push_back(vehicle.motor().MinTorque(wi));
      t_min = std::min(t_min, lower.torque_nm.back());
    }
  }
  for (std::size_t j = 0; j < kTorques; ++j) {
    const double t = t_min + (t_max - t_min) * static_cast<double>(j) / (kTorques - 1);
    out.torque_nm.push_back(t);
    std::vector<double> row;
    for (std::size_t i = 0; i < kSpeeds; ++i) {
      double v = std::numeric_limits<double>::quiet_NaN();
      const bool inside = t <= upper.torque_nm[i] + 1e-9 && (engine ? t > 0 : t >= lower.torque_nm[i] - 1e-9);
      if (inside && engine) {
        const double efficiency = vehicle.engine().Efficiency(w[i], t);
        if (efficiency > 0) v = bsfc ? 3.6e6 / (efficiency * vehicle.engine().lhv_j_per_g()) : efficiency * 100;
      } else if (inside) {
        v = vehicle.motor().Efficiency(w[i], t) * 100;
      }
      row.push_back(v);
    }
    out.value.push_back(std::move(row));
  }
  out.label = bsfc ? "BSFC g/kWh" : "efficiency %";
  out.lower_is_better = bsfc;
  limits.push_back(std::move(upper));
  if (!engine) limits.push_back(std::move(lower));
}

// Where a stored series drove the engine (steps with the engine on) or the motor (steps
// with torque): ?machine=engine|motor, ?view=efficiency|bsfc, as the SVG of
// exports::OperatingPointsSvg. `subject` names the series in errors, `title` in the plot.
Result<Response> OperatingPointsResponse(const RequestContext& context, const Vehicle& vehicle, const std::string& text,
                                         const std::string& subject, const std::string& title) {
  const std::string_view machine = context.HasQuery("machine") ? context.Query("machine") : "engine";
  const std::string_view view = context.HasQuery("view") ? context.Query("view") : "efficiency";
  if (machine != "engine" && machine != "motor") return Status::FieldError("machine", "must be engine or motor");
  if (view != "efficiency" && !(view == "bsfc" && machine == "engine")) {
    return Status::FieldError("view", machine == "engine" ? "must be efficiency or bsfc" : "must be efficiency");
  }
  const bool engine = machine == "engine";
  const Json series = Json::parse(text, nullptr, false);
  if (!series.is_object() || !series.contains("signals")) {
    return Status::DataLoss(subject + ": stored time series is unreadable");
  }
  const std::vector<double> time_s = Column(series, "time_s");
  const std::vector<double> speed = Column(series, engine ? "engine_speed_rpm" : "motor_speed_rpm");
  const std::vector<double> torque = Column(series, engine ? "engine_torque_nm" : "motor_torque_nm");
  const std::vector<double> on = Column(series, "engine_on");
  if (time_s.empty() || speed.size() != time_s.size() || torque.size() != time_s.size()) {
    return Status::NotFound(subject + " was stored without a time series");
  }
  std::vector<exports::OperatingPoint> points;
  for (size_t k = 0; k < time_s.size(); ++k) {
    const double dt = k + 1 < time_s.size() ? time_s[k + 1] - time_s[k] : (k > 0 ? time_s[k] - time_s[k - 1] : 1.0);
    const bool turning = engine ? (k < on.size() && on[k] == 1.0) : std::abs(torque[k]) > 1e-6;
    if (!turning || !std::isfinite(speed[k]) || !std::isfinite(torque[k])) continue;
    points.push_back({speed[k], torque[k], dt});
  }
  exports::MapField map_field;
  std::vector<exports::LimitCurve> limits;
  MachineField(vehicle, engine, view == "bsfc", map_field, limits);
  exports::OperatingPointsOptions options;
  options.title = std::string(engine ? "Engine" : "Motor") + " operating points: " + title;
  HEVCAL_ASSIGN_OR_RETURN(std::string svg, exports::OperatingPointsSvg(map_field, limits, points, options));
  Response response = http::MakeResponse(http::HttpStatus::ok, std::move(svg), "image/svg+xml");
  response.set(field::cache_control, "private, max-age=31536000, immutable");
  return response;
}

// A dp job whose optimal trajectory is served: its id, vehicle version and plot title.
struct DpSeriesJob {
  std::int64_t id = 0;
  std::string vehicle_name;
  std::int64_t vehicle_version = 0;
  std::string title;  // "DP optimum, eec2 from 35 % (job 4)"
};

}  // namespace

void RegisterRunRoutes(http::Router& router, const ApiServices& services) {
  storage::DatabasePool* pool = services.db;
  const std::string base = "/api/v1/runs";

  Json list = openapi::Operation(
      "listRuns", "List runs",
      "Newest first, each with its summary's run metrics (without segments and weighted, which "
      "GET location or summary=full give). `next` is the URL of the next page (the same filters, "
      "before = the last id here), null on the last page.",
                                 {{"200", openapi::JsonResponse("The runs", openapi::Ref("RunList"))},
                                  {"400", openapi::ProblemResponse("Bad filter")}});
  list["parameters"] = Json::array(
      {openapi::QueryParameter("limit", "at most this many (default 50, 1..1000)", Json{{"type", "integer"}}),
       openapi::QueryParameter("job_id", "only the runs of this job", Json{{"type", "integer"}}),
       openapi::QueryParameter("calibration", "only runs of this calibration name", Json{{"type", "string"}}),
       openapi::QueryParameter("before", "only ids below this (paging)", Json{{"type", "integer"}}),
       openapi::QueryParameter("summary", "full: each run's whole summary (segments, weighted) as GET /runs/{id}",
                               Json{{"enum", {"full"}}})});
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
                const std::string_view summary = context.Query("summary");
                if (context.HasQuery("summary") && summary != "full") return Status::FieldError("summary", "must be full");
                auto db = pool->Acquire();
                HEVCAL_ASSIGN_OR_RETURN(const auto runs, storage::ListRuns(*db, filter));
                Json items = Json::array();
                for (const storage::RunRecord& run : runs) items.push_back(RunJson(run, summary == "full"));
                Json next = NextPage(context, "/api/v1/runs", {"job_id", "calibration", "summary"}, runs.size(), limit,
                                     runs.empty() ? 0 : runs.back().id);
                return http::JsonResponse(http::HttpStatus::ok, Json{{"runs", std::move(items)}, {"next", std::move(next)}});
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
      "format=json (default): {signals: [{name, unit}], data: [[...], ...]}, one array per signal "
      "(data[i] is the column of signals[i], uPlot's layout). format=csv: a header of the signal names and "
      "one row per step. format=mf4: an ASAM MDF 4.10 file (INCA, CANape, asammdf) with the time master and "
      "one FLOAT64 channel per signal (mode as its number 0 stop .. 6 brake), deflate-compressed. Without "
      "format, Accept chooses (text/csv ranked above application/json: CSV).",
      {{"200", openapi::TimeSeriesResponse()},
       {"400", openapi::ProblemResponse("Unknown format")},
       {"404", openapi::ProblemResponse("No such run")}});
  timeseries["parameters"] = Json::array({openapi::TimeSeriesFormatParameter()});
  router.Add({http::Verb::get, base + "/{id}/timeseries", auth::Access::kRead,
              [pool](const RequestContext& context) -> Result<Response> {
                HEVCAL_ASSIGN_OR_RETURN(const std::int64_t id, IdParam(context));
                HEVCAL_ASSIGN_OR_RETURN(const std::string format, SeriesFormat(context));
                const bool csv = format == "csv";
                auto db = pool->Acquire();
                HEVCAL_ASSIGN_OR_RETURN(const storage::RunRecord run, storage::GetRun(*db, id));
                HEVCAL_ASSIGN_OR_RETURN(
                    std::string bytes,
                    storage::GetRunTimeSeries(*db, id, csv ? storage::TimeSeriesFormat::kCsv : storage::TimeSeriesFormat::kJson));
                const std::string comment = "hevcal run " + std::to_string(id) + ": " + run.cycle + ", " +
                                            run.calibration_name + " v" + std::to_string(run.calibration_version) +
                                            ", " + run.vehicle_name + " v" + std::to_string(run.vehicle_version);
                return SeriesResponse(context, format, std::move(bytes), "run-" + std::to_string(id) + "-timeseries",
                                      "run " + std::to_string(id) + " time series", comment);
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

  Json points_operation = openapi::Operation(
      "plotRunOperatingPoints", "Run operating points on a map",
      "Where the run drove the engine (steps with the engine on) or the motor (steps with motor torque): "
      "the run's vehicle's map as a heat map (engine: efficiency or BSFC; motor: efficiency) with its "
      "torque limits, and the time-weighted operating points as circles (area = share of that time) (SVG).",
      {{"200", {{"description", "SVG"}, {"content", {{"image/svg+xml", {{"schema", {{"type", "string"}}}}}}}}},
       {"400", openapi::ProblemResponse("Bad machine or view")},
       {"404", openapi::ProblemResponse("No such run, or no time series")}});
  const Json points_parameters = Json::array(
      {openapi::QueryParameter("machine", "engine (default) or motor", Json{{"enum", {"engine", "motor"}}}),
       openapi::QueryParameter("view", "efficiency (default) or bsfc (engine only)", Json{{"enum", {"efficiency", "bsfc"}}})});
  points_operation["parameters"] = points_parameters;
  service::Catalog* catalog = services.catalog;
  router.Add({http::Verb::get, base + "/{id}/plots/operating-points.svg", auth::Access::kRead,
              [pool, catalog](const RequestContext& context) -> Result<Response> {
                HEVCAL_ASSIGN_OR_RETURN(const std::int64_t id, IdParam(context));
                auto db = pool->Acquire();
                HEVCAL_ASSIGN_OR_RETURN(const storage::RunRecord run, storage::GetRun(*db, id));
                HEVCAL_ASSIGN_OR_RETURN(const std::string text,
                                        storage::GetRunTimeSeries(*db, id, storage::TimeSeriesFormat::kJson));
                HEVCAL_ASSIGN_OR_RETURN(const auto vehicle, catalog->Vehicle(*db, run.vehicle_name, run.vehicle_version));
                return OperatingPointsResponse(context, *vehicle->model, text, "run " + std::to_string(id),
                                               "run " + std::to_string(id) + ", " + run.calibration_name + " v" +
                                                   std::to_string(run.calibration_version) + " on " + run.cycle);
              },
              std::move(points_operation)});

  // The DP optimum's trajectory (issue 17): a dp job keeps its time series (dp_timeseries),
  // served like a run's, and its operating points on the same maps.
  const auto dp_job = [](storage::Database& db, const RequestContext& context) -> Result<DpSeriesJob> {
    const std::optional<std::int64_t> id = PositiveIntegerParam(context, "id");
    if (!id) return Status::NotFound("no job '" + std::string(context.Param("id")) + "'");
    HEVCAL_ASSIGN_OR_RETURN(const storage::JobRecord job, storage::GetJob(db, *id));
    if (job.type != "dp") return Status::NotFound("job " + std::to_string(*id) + " is a " + job.type + " job, not a dp job");
    const Json inputs = Json::parse(job.inputs, nullptr, false);
    DpSeriesJob out;
    out.id = *id;
    out.vehicle_name = inputs.value("/vehicle/name"_json_pointer, std::string());
    out.vehicle_version = inputs.value("/vehicle/version"_json_pointer, std::int64_t{0});
    out.title = "DP optimum, " + inputs.value("/cycle/name"_json_pointer, std::string("?")) + " from " +
                FormatNumber(inputs.value("initial_soc_pct", 0.0)) + " % (job " + std::to_string(*id) + ")";
    return out;
  };
  Json dp_timeseries = openapi::Operation(
      "getDpTimeSeries", "Get a dp job's optimal trajectory",
      "The DP optimum's time series (one row per step: time, speeds, torques, gear, SOC, engine on, mode, ...) "
      "in a run's formats (json, csv, mf4; without format, Accept chooses). 404 for other jobs and for a "
      "dp job that has not finished.",
      {{"200", openapi::TimeSeriesResponse()},
       {"400", openapi::ProblemResponse("Unknown format")},
       {"404", openapi::ProblemResponse("No such dp job, or no trajectory stored (yet)")}});
  dp_timeseries["parameters"] = Json::array({openapi::TimeSeriesFormatParameter()});
  router.Add({http::Verb::get, "/api/v1/jobs/{id}/timeseries", auth::Access::kRead,
              [pool, dp_job](const RequestContext& context) -> Result<Response> {
                HEVCAL_ASSIGN_OR_RETURN(const std::string format, SeriesFormat(context));
                auto db = pool->Acquire();
                HEVCAL_ASSIGN_OR_RETURN(const DpSeriesJob job, dp_job(*db, context));
                HEVCAL_ASSIGN_OR_RETURN(
                    std::string bytes,
                    storage::GetDpTimeSeries(*db, job.id, format == "csv" ? storage::TimeSeriesFormat::kCsv
                                                                          : storage::TimeSeriesFormat::kJson));
                return SeriesResponse(context, format, std::move(bytes), "dp-job-" + std::to_string(job.id) + "-timeseries",
                                      "dp job " + std::to_string(job.id) + " optimal trajectory",
                                      "hevcal " + job.title + ", " + job.vehicle_name + " v" +
                                          std::to_string(job.vehicle_version));
              },
              std::move(dp_timeseries)});
  Json dp_points = openapi::Operation(
      "plotDpOperatingPoints", "DP optimum operating points on a map",
      "Where the DP optimum drove the engine or the motor, as for a run's operating points (SVG; "
      "machine and view as there), on the dp job's vehicle's map.",
      {{"200", {{"description", "SVG"}, {"content", {{"image/svg+xml", {{"schema", {{"type", "string"}}}}}}}}},
       {"400", openapi::ProblemResponse("Bad machine or view")},
       {"404", openapi::ProblemResponse("No such dp job, or no trajectory stored (yet)")}});
  dp_points["parameters"] = points_parameters;
  router.Add({http::Verb::get, "/api/v1/jobs/{id}/plots/operating-points.svg", auth::Access::kRead,
              [pool, catalog, dp_job](const RequestContext& context) -> Result<Response> {
                auto db = pool->Acquire();
                HEVCAL_ASSIGN_OR_RETURN(const DpSeriesJob job, dp_job(*db, context));
                HEVCAL_ASSIGN_OR_RETURN(const std::string text,
                                        storage::GetDpTimeSeries(*db, job.id, storage::TimeSeriesFormat::kJson));
                HEVCAL_ASSIGN_OR_RETURN(const auto vehicle, catalog->Vehicle(*db, job.vehicle_name, job.vehicle_version));
                return OperatingPointsResponse(context, *vehicle->model, text, "dp job " + std::to_string(job.id),
                                               job.title + ", " + job.vehicle_name + " v" +
                                                   std::to_string(job.vehicle_version));
              },
              std::move(dp_points)});
}

}  // namespace hevcal::api
