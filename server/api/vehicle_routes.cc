// /api/v1/vehicles[/{name}[/versions/{version}]]: vehicles with their maps inline or as
// references; stored with pinned map versions; ?resolve=true inlines them again.
#include "server/api/route_util.h"
#include "server/api/routes.h"
#include "server/api/versioned_routes.h"
#include "server/storage/repositories.h"

namespace hevcal::api {

void RegisterVehicleRoutes(http::Router& router, const ApiServices& services) {
  VersionedResource vehicles;
  vehicles.base = "/api/v1/vehicles";
  vehicles.noun = "vehicle";
  vehicles.list_key = "vehicles";
  vehicles.repository = &storage::VehicleRepository();
  service::Catalog* catalog = services.catalog;
  vehicles.store = [catalog](storage::Database& db, const http::RequestContext& context, std::string_view,
                             std::string_view name) -> Result<storage::PutOutcome> {
    const std::string media = http::MediaType(context.request());
    if (media != "application/json" && !media.empty()) {
      return Status::InvalidArgument("unsupported Content-Type '" + media + "' (use application/json)");
    }
    HEVCAL_ASSIGN_OR_RETURN(const Json body, ParseJsonBody(context));
    return catalog->StoreVehicle(db, name, body, context.CallerName());
  };
  vehicles.resolve = [catalog](storage::Database& db, std::string_view name, std::int64_t version) {
    return catalog->ResolvedVehicleJson(db, name, version);
  };
  vehicles.content_schema = openapi::Ref("StoredVehicle");
  vehicles.resolved_schema = openapi::Ref("Vehicle");
  vehicles.request_body = {
      {"required", true},
      {"description",
       "The vehicle JSON of CONTRACT.md. engine, motor and battery are inline maps (stored as "
       "map versions of their own) or references {\"name\": .., \"version\": N}; a reference "
       "without version pins the latest. The stored vehicle holds pinned references."},
      {"content", {{"application/json", {{"schema", {{"$ref", "#/components/schemas/Vehicle"}}}}}}}};
  RegisterVersionedRoutes(router, services, std::move(vehicles));
}

}  // namespace hevcal::api
