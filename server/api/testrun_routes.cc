// /api/v1/testruns[/{name}[/versions/{version}[/file|/timeseries]]]: measured test-cell runs
// (issue 14) as versioned documents, uploaded as multipart/form-data (a `file` part: CSV,
// TSV or MDF4; a `meta` part: JSON) or as JSON {"meta": {...}, "columns": {...}}; stored
// through the catalog (service/catalog.h StoreTestRun), which binds them to their vehicle,
// calibration and cycle versions and computes the measured summary.
#include "server/api/route_util.h"
#include "server/api/routes.h"
#include "server/api/versioned_routes.h"
#include "server/codec/json_parse.h"
#include "server/codec/timeseries_mdf4.h"
#include "server/http/multipart.h"
#include "server/storage/repositories.h"
#include "server/testcell/testrun.h"

namespace hevcal::api {
namespace {

using http::RequestContext;
using http::Response;
using field = http::beast_http::field;

Result<service::TestRunUpload> UploadFromMultipart(const RequestContext& context) {
  HEVCAL_ASSIGN_OR_RETURN(const auto parts,
                          http::ParseMultipart(http::HeaderValue(context.request(), field::content_type),
                                               context.request().body()));
  service::TestRunUpload upload;
  bool have_file = false;
  bool have_meta = false;
  for (const http::FormPart& part : parts) {
    if (part.name == "file") {
      if (have_file) return Status::FieldError("/file", "more than one file part (send one run per request)");
      upload.file_name = part.filename.empty() ? "file" : part.filename;
      upload.bytes = part.body;
      have_file = true;
    } else if (part.name == "meta") {
      auto meta = codec::ParseJson(part.body);
      if (!meta.ok()) return Status::FieldError("/meta", "not valid JSON: " + meta.status().message());
      upload.meta = std::move(meta).value();
      have_meta = true;
    } else {
      return Status::FieldError("/" + part.name, "unknown form part (expected file and meta)");
    }
  }
  if (!have_file) return Status::FieldError("/file", "missing: the measured run (CSV, TSV or MDF4) as a file part");
  if (!have_meta) return Status::FieldError("/meta", "missing: a JSON part with at least the vehicle and the cycle");
  return upload;
}

Result<service::TestRunUpload> UploadFromJson(const RequestContext& context) {
  HEVCAL_ASSIGN_OR_RETURN(const Json body, ParseJsonBody(context));
  if (!body.is_object()) return Status::InvalidArgument("expected a JSON object {\"meta\", \"columns\"}");
  for (auto it = body.begin(); it != body.end(); ++it) {
    if (it.key() != "meta" && it.key() != "columns") {
      return Status::FieldError("/" + it.key(), "unknown field (expected meta and columns)");
    }
  }
  if (!body.contains("meta")) return Status::FieldError("/meta", "is required");
  if (!body.contains("columns")) return Status::FieldError("/columns", "is required");
  service::TestRunUpload upload;
  upload.meta = body["meta"];
  HEVCAL_ASSIGN_OR_RETURN(upload.bytes, testcell::MeasuredColumnsToCsv(body["columns"]));
  upload.file_name = "columns.csv";
  return upload;
}

Json TestRunSchema() {
  const Json object{{"type", "object"}};
  return Json{{"type", "object"},
              {"required", {"name", "vehicle", "calibration", "cycle", "file", "channels", "meta", "measured"}},
              {"properties",
               {{"name", {{"type", "string"}}},
                {"vehicle", codec::ResolvedVersionSchema()},
                {"calibration", {{"anyOf", {codec::ResolvedVersionSchema(), Json{{"type", "null"}}}}}},
                {"cycle", codec::ResolvedCycleSchema()},
                {"file",
                 {{"type", "object"},
                  {"required", {"name", "format", "sha256", "bytes"}},
                  {"properties",
                   {{"name", {{"type", "string"}}},
                    {"format", {{"enum", {"csv", "mf4"}}}},
                    {"sha256", {{"type", "string"}}},
                    {"bytes", {{"type", "integer"}}}}}}},
                {"channels", {{"type", "array"}, {"items", object}}},
                {"meta", object},
                {"measured", object}}}};
}

struct VersionKey {
  std::string name;
  std::int64_t version = 0;
};

Result<VersionKey> Key(const RequestContext& context) {
  HEVCAL_ASSIGN_OR_RETURN(const std::int64_t version, VersionParam(context));
  return VersionKey{std::string(context.Param("name")), version};
}

}  // namespace

void RegisterTestRunRoutes(http::Router& router, const ApiServices& services) {
  service::Catalog* catalog = services.catalog;
  storage::DatabasePool* pool = services.db;
  VersionedResource testruns;
  testruns.base = "/api/v1/testruns";
  testruns.noun = "testRun";
  testruns.list_key = "testruns";
  testruns.repository = &storage::TestRunRepository();
  testruns.store = [catalog](storage::Database& db, const RequestContext& context, std::string_view,
                             std::string_view name) -> Result<storage::PutOutcome> {
    const std::string media = http::MediaType(context.request());
    service::TestRunUpload upload;
    if (media == "multipart/form-data") {
      HEVCAL_ASSIGN_OR_RETURN(upload, UploadFromMultipart(context));
    } else if (media == "application/json" || media.empty()) {
      HEVCAL_ASSIGN_OR_RETURN(upload, UploadFromJson(context));
    } else {
      return Status::InvalidArgument("unsupported Content-Type '" + media +
                                     "' (use multipart/form-data with file and meta parts, or application/json)");
    }
    return catalog->StoreTestRun(db, name, upload, context.CallerName());
  };
  const Json upload_schema{
      {"type", "object"},
      {"required", {"file", "meta"}},
      {"properties",
       {{"file", {{"type", "string"}, {"format", "binary"}, {"description", "CSV, TSV or ASAM MDF 4.1/4.2"}}},
        {"meta", {{"type", "string"}, {"description", "JSON: vehicle, cycle, calibration, channels, units, ..."}}}}}};
  testruns.request_body = {
      {"required", true},
      {"description",
       "A measured run: multipart/form-data with a `file` part (CSV/TSV with units in the header or a units "
       "row, comma or semicolon separated, decimal commas, BOM; or ASAM MDF 4.1/4.2 with sorted data groups, "
       "DT/DZ/DL/HL blocks, integer and float channels, linear conversions) and a `meta` part (JSON: the "
       "vehicle and cycle the car drove, the calibration it ran, initial_soc_pct when SOC is not logged, "
       "channels mapping signals to the file's channel names, units overrides, emissions_g bag totals, "
       "test_cell, date, driver, ambient, notes). Or JSON {\"meta\": {...}, \"columns\": {\"time_s\": [...], "
       "\"speed [km/h]\": [...], ...}}. Errors name the part: /meta/... for the meta and its channel "
       "mapping, /file for the file (its line or MDF block, and the channel)."},
      {"content",
       {{"multipart/form-data", {{"schema", upload_schema}}},
        {"application/json",
         {{"schema",
           {{"type", "object"},
            {"required", {"meta", "columns"}},
            {"properties", {{"meta", {{"type", "object"}}}, {"columns", {{"type", "object"}}}}}}}}}}}};
  testruns.content_schema = TestRunSchema();
  RegisterVersionedRoutes(router, services, std::move(testruns));

  router.Add({http::Verb::get, "/api/v1/testruns/{name}/versions/{version}/file", auth::Access::kRead,
              [pool, catalog](const RequestContext& context) -> Result<Response> {
                HEVCAL_ASSIGN_OR_RETURN(const VersionKey key, Key(context));
                auto db = pool->Acquire();
                HEVCAL_ASSIGN_OR_RETURN(const auto run, catalog->TestRun(*db, key.name, key.version));
                Response response = http::MakeResponse(http::HttpStatus::ok, *run->file, "application/octet-stream");
                response.set(field::content_disposition, "attachment; filename=\"" + run->file_name + "\"");
                response.set(field::cache_control, "private, max-age=31536000, immutable");
                return response;
              },
              openapi::Operation("getTestRunFile", "Get a test run's file",
                                 "The uploaded file's bytes, as uploaded (CSV, TSV or MDF4).",
                                 {{"200", {{"description", "The file"},
                                           {"content", {{"application/octet-stream",
                                                         {{"schema", {{"type", "string"}, {"format", "binary"}}}}}}}}},
                                  {"404", openapi::ProblemResponse("No such test run or version")}})});

  Json timeseries = openapi::Operation(
      "getTestRunTimeSeries", "Get a test run's measured time series",
      "The measurement on the cycle's points (time on the cycle's clock): time_s, target_speed_kph, speed_kph, "
      "app_pct, gear, engine_on, soc_pct (logged, else integrated from the current); null where not measured. "
      "format=json (default) as a run's time series, csv, or mf4 (ASAM MDF 4.10).",
      {{"200", openapi::TimeSeriesResponse()},
       {"400", openapi::ProblemResponse("Unknown format")},
       {"404", openapi::ProblemResponse("No such test run or version")}});
  timeseries["parameters"] = Json::array({openapi::TimeSeriesFormatParameter()});
  router.Add({http::Verb::get, "/api/v1/testruns/{name}/versions/{version}/timeseries", auth::Access::kRead,
              [pool, catalog](const RequestContext& context) -> Result<Response> {
                HEVCAL_ASSIGN_OR_RETURN(const VersionKey key, Key(context));
                const std::string_view format = context.HasQuery("format") ? context.Query("format") : "json";
                if (format != "json" && format != "csv" && format != "mf4") {
                  return Status::FieldError("format", "must be json, csv or mf4");
                }
                auto db = pool->Acquire();
                HEVCAL_ASSIGN_OR_RETURN(const auto run, catalog->TestRun(*db, key.name, key.version));
                HEVCAL_ASSIGN_OR_RETURN(const testcell::TestRunInputs inputs, catalog->TestRunInputsFor(*db, *run));
                HEVCAL_ASSIGN_OR_RETURN(const testcell::TestRunReport report, testcell::EvaluateTestRun(*run->file, inputs));
                const Json series = testcell::MeasuredTraceColumnsJson(report.measured.trace);
                const std::string file = "testrun-" + key.name + "-v" + std::to_string(key.version);
                Response response;
                if (format == "json") {
                  response = http::JsonResponse(http::HttpStatus::ok, series);
                } else if (format == "csv") {
                  response = http::MakeResponse(http::HttpStatus::ok, testcell::ColumnsJsonToCsv(series),
                                                "text/csv; charset=utf-8");
                  response.set(field::content_disposition, "attachment; filename=\"" + file + ".csv\"");
                } else {
                  codec::TimeSeriesMdf4Options options;
                  options.acquisition_name = "test run " + key.name + " v" + std::to_string(key.version);
                  options.comment = "hevcal test run " + key.name + " v" + std::to_string(key.version) + ": " +
                                    inputs.cycle.name + ", measured on the cycle's points";
                  HEVCAL_ASSIGN_OR_RETURN(std::string mf4, codec::TimeSeriesColumnsToMdf4(series, options));
                  response = http::MakeResponse(http::HttpStatus::ok, std::move(mf4), "application/octet-stream");
                  response.set(field::content_disposition, "attachment; filename=\"" + file + ".mf4\"");
                }
                response.set(field::cache_control, "private, max-age=31536000, immutable");
                return response;
              },
              std::move(timeseries)});
}

}  // namespace hevcal::api
