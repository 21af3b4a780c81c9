// /api/v1/profiles[/{name}[/versions/{version}]]: label profiles (issue 15), versioned like
// maps and vehicles; the exports of calibration versions go through one with ?profile=NAME,
// and a release records the one its signed files were made with.
#include "server/api/route_util.h"
#include "server/api/routes.h"
#include "server/api/versioned_routes.h"
#include "server/storage/repositories.h"

namespace hevcal::api {

void RegisterProfileRoutes(http::Router& router, const ApiServices& services) {
  VersionedResource profiles;
  profiles.base = "/api/v1/profiles";
  profiles.noun = "profile";
  profiles.list_key = "profiles";
  profiles.repository = &storage::LabelProfileRepository();
  service::Catalog* catalog = services.catalog;
  profiles.store = [catalog](storage::Database& db, const http::RequestContext& context, std::string_view,
                             std::string_view name) -> Result<storage::PutOutcome> {
    const std::string media = http::MediaType(context.request());
    if (media != "application/json" && !media.empty()) {
      return Status::InvalidArgument("unsupported Content-Type '" + media + "' (use application/json)");
    }
    HEVCAL_ASSIGN_OR_RETURN(const Json body, ParseJsonBody(context));
    return catalog->StoreLabelProfile(db, name, body, context.CallerName());
  };
  profiles.content_schema = openapi::Ref("LabelProfile");
  profiles.request_body = {
      {"required", true},
      {"description",
       "A label profile: {\"kind\": \"label_profile\", ...}; every other field is optional and defaults to the "
       "built-in profile's (README \"Label profiles\"). Stored canonical, with every field written out. The "
       "name \"default\" belongs to the built-in profile and cannot be stored."},
      {"content", {{"application/json", {{"schema", {{"$ref", "#/components/schemas/LabelProfile"}}}}}}}};
  RegisterVersionedRoutes(router, services, std::move(profiles));
}

}  // namespace hevcal::api
