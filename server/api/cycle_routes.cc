// /api/v1/cycles[/{name}[/versions/{version}]]: drive cycles as JSON, CSV or EPA text.
#include "server/api/route_util.h"
#include "server/api/routes.h"
#include "server/api/versioned_routes.h"
#include "server/storage/repositories.h"

namespace hevcal::api {

void RegisterCycleRoutes(http::Router& router, const ApiServices& services) {
  VersionedResource cycles;
  cycles.base = "/api/v1/cycles";
  cycles.noun = "cycle";
  cycles.list_key = "cycles";
  cycles.repository = &storage::CycleRepository();
  service::Catalog* catalog = services.catalog;
  cycles.store = [catalog](storage::Database& db, const http::RequestContext& context, std::string_view,
                           std::string_view name) -> Result<storage::PutOutcome> {
    const std::string media = http::MediaType(context.request());
    if (media == "application/json") {
      HEVCAL_ASSIGN_OR_RETURN(const Json body, ParseJsonBody(context));
      return catalog->StoreCycle(db, name, body, context.CallerName());
    }
    if (!media.empty() && media != "text/csv" && media != "text/plain" &&
        media != "application/octet-stream") {
      return Status::InvalidArgument("unsupported Content-Type '" + media +
                                     "' (use application/json, text/csv or text/plain)");
    }
    if (context.request().body().empty()) return Status::InvalidArgument("empty body");
    return catalog->StoreCycleText(db, name, context.request().body(), context.CallerName());
  };
  cycles.request_body = {
      {"required", true},
      {"description",
       "JSON {\"name\",\"time_s\":[..],\"speed_mps\":[..]} (speed_kph, speed_mph accepted); CSV "
       "with header time_s,speed_mps (or speed_kph, speed_mph); or the EPA two-line-header text "
       "(Test Time, secs / Target Speed, mph)."},
      {"content",
       {{"application/json", {{"schema", {{"$ref", "#/components/schemas/Cycle"}}}}},
        {"text/csv", {{"schema", {{"type", "string"}}}}},
        {"text/plain", {{"schema", {{"type", "string"}}}}}}}};
  cycles.content_schema = openapi::Ref("Cycle");
  RegisterVersionedRoutes(router, services, std::move(cycles));
}

}  // namespace hevcal::api
