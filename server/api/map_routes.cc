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

// The map JSON of an upload, and where it came from (map_sources): "JSON upload" or
// "grid CSV upload (fuel_gps: fuel_rate_g_per_s.csv, ...)".
Result<Json> MapBody(const http::RequestContext& context, std::string_view kind, std::string_view name,
                     std::string* source) {
  const std::string media = http::MediaType(context.request());
  if (media == "multipart/form-data") {
    HEVCAL_ASSIGN_OR_RETURN(
        const auto parts,
        http::ParseMultipart(http::HeaderValue(context.request(), http::beast_http::field::content_type),
                             context.request().body()));
    std::string files;
    for (const codec::FormPart& part : parts) {
      if (part.filename.empty()) continue;
      files += (files.empty() ? "" : ", ") + part.name + ": " + part.filename;
    }
    *source = "grid CSV upload by " + context.CallerName() + (files.empty() ? "" : " (" + files + ")");
    return codec::MapJsonFromForm(kind, name, parts);
  }
  *source = "JSON upload by " + context.CallerName();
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
    std::string source;
    HEVCAL_ASSIGN_OR_RETURN(const Json body, MapBody(context, kind, name, &source));
    if (body.is_object() && body.contains("kind") && body["kind"] != kind) {
      return Status::FieldError("/kind", "must equal the kind in the URL ('" + std::string(kind) + "')");
    }
    return catalog->StoreMap(db, kind, name, body, context.CallerName(), source);
  };
  // Which is which: each version's source and the vehicle versions that pin it.
  maps.list_extras = [](storage::Database& db, std::string_view kind) -> Result<std::map<std::string, Json>> {
    HEVCAL_ASSIGN_OR_RETURN(const auto uses, storage::MapVersionUses(db, kind));
    std::map<std::string, Json> extras;
    for (const storage::MapVersionUse& use : uses) {
      Json& item = extras[use.name];
      if (!item.contains("used_by")) item["used_by"] = Json::array();
      for (const auto& [vehicle, version] : use.vehicles) {
        item["used_by"].push_back({{"name", vehicle}, {"version", version}, {"map_version", use.version}});
      }
      item["sources"][std::to_string(use.version)] = use.source.empty() ? Json(nullptr) : Json(use.source);
    }
    return extras;
  };
  maps.version_extras = [](storage::Database& db, std::string_view kind,
                           std::string_view name) -> Result<std::map<std::int64_t, Json>> {
    HEVCAL_ASSIGN_OR_RETURN(const auto uses, storage::MapVersionUses(db, kind));
    std::map<std::int64_t, Json> extras;
    for (const storage::MapVersionUse& use : uses) {
      if (use.name != name) continue;
      Json used_by = Json::array();
      for (const auto& [vehicle, version] : use.vehicles) used_by.push_back({{"name", vehicle}, {"version", version}});
      extras[use.version] = {{"source", use.source.empty() ? Json(nullptr) : Json(use.source)},
                             {"used_by", std::move(used_by)}};
    }
    return extras;
  };
  const Json vehicle_ref{{"type", "object"},
                         {"required", {"name", "version"}},
                         {"properties", {{"name", {{"type", "string"}}}, {"version", {{"type", "integer"}}}}}};
  const Json source_schema{{"type", {"string", "null"}},
                           {"description", "Where the version came from (upload, import, inline in a vehicle); "
                                           "null when stored before sources were recorded"}};
  Json list_vehicle_ref = vehicle_ref;
  list_vehicle_ref["required"].push_back("map_version");
  list_vehicle_ref["properties"]["map_version"] = {{"type", "integer"}};
  maps.list_extras_schema = {
      {"used_by", {{"type", "array"},
                   {"description", "The vehicle versions that pin a version of this map, with the map version"},
                   {"items", list_vehicle_ref}}},
      {"sources", {{"type", "object"},
                   {"description", "Each recorded version's source, by version number"},
                   {"additionalProperties", source_schema}}}};
  maps.version_extras_schema = {
      {"source", source_schema},
      {"used_by", {{"type", "array"}, {"description", "The vehicle versions that pin this version"}, {"items", vehicle_ref}}}};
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
