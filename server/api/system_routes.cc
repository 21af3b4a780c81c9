// GET /healthz, GET /metrics, GET /api/v1/openapi.json, and the static files of web/.
#include "server/api/openapi.h"
#include "server/api/route_util.h"
#include "server/api/routes.h"
#include "server/codec/run_json.h"

namespace hevcal::api {

void RegisterSystemRoutes(http::Router& router, const ApiServices& services) {
  storage::DatabasePool* pool = services.db;
  router.Add({http::Verb::get, "/healthz", auth::Access::kPublic,
              [pool](const http::RequestContext&) -> Result<http::Response> {
                auto db = pool->Acquire();
                HEVCAL_ASSIGN_OR_RETURN(const std::int64_t version, db->QueryInt("PRAGMA user_version"));
                return http::JsonResponse(http::HttpStatus::ok, Json{{"status", "ok"}, {"schema_version", version}});
              },
              openapi::Operation("health", "Health", "200 when the server runs and its database answers.",
                                 {{"200", openapi::JsonResponse("Healthy", openapi::Ref("Health"))},
                                  {"503", openapi::ProblemResponse("The database does not answer")}})});

  http::Metrics* metrics = services.metrics;
  router.Add({http::Verb::get, "/metrics", auth::Access::kPublic,
              [metrics](const http::RequestContext&) -> Result<http::Response> {
                if (metrics == nullptr) return Status::Unavailable("metrics are off");
                return http::MakeResponse(http::HttpStatus::ok, metrics->PrometheusText(),
                                          "text/plain; version=0.0.4; charset=utf-8");
              },
              openapi::Operation("metrics", "Metrics",
                                 "Prometheus text: hevcal_http_requests_total{method,route,status} and "
                                 "the hevcal_http_request_duration_seconds histogram by route template.",
                                 {{"200", Json{{"description", "Prometheus exposition format"},
                                               {"content", {{"text/plain", {{"schema", {{"type", "string"}}}}}}}}}})});

  const http::Router* self = &router;
  router.Add({http::Verb::get, "/api/v1/openapi.json", auth::Access::kPublic,
              [self](const http::RequestContext& context) -> Result<http::Response> {
                const std::string_view host = http::HeaderValue(context.request(), http::beast_http::field::host);
                return http::JsonResponse(http::HttpStatus::ok, BuildOpenApiDocument(*self, host));
              },
              openapi::Operation("getOpenApi", "OpenAPI document", "This document (OpenAPI 3.1).",
                                 {{"200", openapi::JsonResponse("The document",
                                                                Json{{"type", "object"},
                                                                     {"required", {"openapi", "info", "paths"}}})}})});

  // The time-series signals of a run, the one list the web page's charts read.
  router.Add({http::Verb::get, "/api/v1/signals", auth::Access::kRead,
              [](const http::RequestContext&) -> Result<http::Response> {
                return http::JsonResponse(http::HttpStatus::ok, codec::TimeSeriesSignalsJson());
              },
              openapi::Operation("listSignals", "Time-series signals",
                                 "Every signal of a run's time series in column order: name, unit, the label and "
                                 "chart the web page draws it in (chart empty: not drawn), stepped lines; and the "
                                 "charts, top to bottom.",
                                 {{"200", openapi::JsonResponse("The signals", openapi::Ref("Signals"))}})});
}

void RegisterStaticFiles(http::Router& router, const ApiServices& services) {
  const http::StaticFiles* files = services.static_files;
  if (files == nullptr) return;
  router.SetFallback(
      [files](const http::RequestContext& context) -> Result<http::Response> {
        return files->Serve(context.request(), context.path());
      },
      "(static)");
}

}  // namespace hevcal::api
