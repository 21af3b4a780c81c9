// /api/v1/maps/{kind}[/{name}[/versions/{version}]]: engine, motor and battery maps as
// JSON (CONTRACT.md) or multipart/form-data grid CSVs (server/codec/map_form.h).
#include "server/codec/map_form.h"
#include "server/api/route_util.h"
#include "server/api/routes.h"
#include "server/api/versioned_routes.h"
#include "server/http/multipart.h"
#include "server/storage/repositories.h"

namespace hevcal::api {

namespace {

Result<Json> MapBody(const http::RequestContext& context, std::string_view kind, std::string_view name) {
  const std::string media = http::MediaType(context.request());
  if (media == "multipart/form-data") {
    HEVCAL_ASSIGN_OR_RETURN(
        const auto parts,
        http::ParseMultipart(http::HeaderValue(context.request(), http::beast_http::field::content_type),
                             context.request().body()));
    return codec::MapJsonFromForm(kind, name, parts);
  }
  if (media == "application/json" || media.empty()) return ParseJsonBody(context);
  return Status::InvalidArgument("unsupported Content-Type '" + media +
                                 "' (use application/json or multipart/form-data)");
}

}  // namespace

void RegisterMapRoutes(http::Router& router, const ApiServices& services) {
  VersionedResource maps;
  maps.base = "/api/v1/maps/{kind}";
  maps.noun = "map";
  maps.list_key = "maps";
  maps.repository = &storage::MapRepository();
  maps.valid_kind = [](std::string_view kind) {
    return storage::IsMapKind(kind) ? Status::Ok()
                                    : Status::NotFound("no map kind '" + std::string(kind) +
                                                       "' (engine, motor, battery)");
  };
  service::Catalog* catalog = services.catalog;
  maps.store = [catalog](storage::Database& db, const http::RequestContext& context, std::string_view kind,
                         std::string_view name) -> Result<storage::PutOutcome> {
    HEVCAL_ASSIGN_OR_RETURN(const Json body, MapBody(context, kind, name));
    if (body.is_object() && body.contains("kind") && body["kind"] != kind) {
      return Status::FieldError("/kind", "must equal the kind in the URL ('" + std::string(kind) + "')");
    }
    return catalog->StoreMap(db, kind, name, body, context.CallerName());
  };
  maps.request_body = {
      {"required", true},
      {"description",
       "The map JSON of CONTRACT.md, or multipart/form-data: one grid CSV file part per table, "
       "named after the field it fills (fuel_gps, efficiency, max_torque_nm, ocv_v, ...), "
       "corner cell rowaxis\\colaxis (speed_rad_s\\torque_Nm; rad_s and rpm accepted), plus "
       "scalar form fields (idle_rpm, min_rpm, max_rpm, fuel.name, fuel.lhv_j_per_g, ...); "
       "columns.<field> picks a 1-D table's value column, temperature_c a battery grid's column."},
      {"content",
       {{"application/json", {{"schema", {{"$ref", "#/components/schemas/Map"}}}}},
        {"multipart/form-data", {{"schema", {{"type", "object"}}}}}}}};
  maps.content_schema = openapi::Ref("Map");
  RegisterVersionedRoutes(router, services, std::move(maps));
}

}  // namespace hevcal::api
