#include "server/api/versioned_routes.h"

#include <cctype>
#include <memory>

#include "server/api/route_util.h"
#include "server/service/catalog.h"

namespace hevcal::api {
namespace {

using http::RequestContext;
using http::Response;

std::string Location(const RequestContext& context, const storage::VersionInfo& info) {
  std::string location(context.path());
  location += "/versions/";
  location += std::to_string(info.version);
  return location;
}

// "map" -> "Map" (operationIds: listMaps, storeMap, getMap, getMapVersion).
std::string Capitalized(const std::string& noun) {
  std::string out = noun;
  if (!out.empty()) out[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(out[0])));
  return out;
}

Json NameListSchema(const std::string& list_key, bool has_kind, const Json& extras) {
  Json item{{"type", "object"},
            {"required", {"name", "latest_version", "versions", "sha256", "updated_at"}},
            {"properties",
             {{"name", {{"type", "string"}}},
              {"latest_version", {{"type", "integer"}, {"minimum", 1}}},
              {"versions", {{"type", "integer"}, {"minimum", 1}}},
              {"sha256", {{"type", "string"}}},
              {"updated_at", {{"type", "string"}, {"format", "date-time"}}}}}};
  if (has_kind) item["properties"]["kind"] = Json{{"enum", {"engine", "motor", "battery"}}};
  for (const auto& [field, field_schema] : extras.items()) item["properties"][field] = field_schema;
  Json schema{{"type", "object"},
              {"required", {list_key}},
              {"properties", {{list_key, {{"type", "array"}, {"items", std::move(item)}}}}}};
  if (has_kind) schema["properties"]["kind"] = Json{{"enum", {"engine", "motor", "battery"}}};
  return schema;
}

Json LatestSchema(const Json& content_schema, const Json& version_extras) {
  Json schema = openapi::Ref("VersionInfo");
  Json version_item = openapi::Ref("VersionInfo");
  if (!version_extras.empty()) {
    version_item = Json{{"allOf", {version_item, Json{{"type", "object"}, {"properties", version_extras}}}}};
  }
  return Json{{"allOf",
               {schema,
                Json{{"type", "object"},
                     {"required", {"content", "versions"}},
                     {"properties",
                      {{"content", content_schema},
                       {"versions", {{"type", "array"}, {"items", std::move(version_item)}}}}}}}}};
}

}  // namespace

void RegisterVersionedRoutes(http::Router& router, const ApiServices& services, VersionedResource resource_in) {
  auto resource = std::make_shared<const VersionedResource>(std::move(resource_in));
  storage::DatabasePool* pool = services.db;
  service::Catalog* catalog = services.catalog;
  const bool has_kind = resource->base.find("{kind}") != std::string::npos;
  const std::string& noun = resource->noun;
  const std::string Noun = Capitalized(noun);

  auto kind_of = [resource, has_kind](const RequestContext& context) -> Result<std::string> {
    if (!has_kind) return std::string();
    const std::string kind(context.Param("kind"));
    if (resource->valid_kind) HEVCAL_RETURN_IF_ERROR(resource->valid_kind(kind));
    return kind;
  };

  router.Add({http::Verb::get, resource->base, auth::Access::kRead,
              [resource, pool, kind_of](const RequestContext& context) -> Result<Response> {
                HEVCAL_ASSIGN_OR_RETURN(const std::string kind, kind_of(context));
                auto db = pool->Acquire();
                HEVCAL_ASSIGN_OR_RETURN(const auto names, resource->repository->List(*db, kind));
                std::map<std::string, Json> extras;
                if (resource->list_extras) {
                  HEVCAL_ASSIGN_OR_RETURN(extras, resource->list_extras(*db, kind));
                }
                Json items = Json::array();
                for (const storage::NameSummary& n : names) {
                  Json item{{"name", n.name},
                            {"latest_version", n.latest_version},
                            {"versions", n.version_count},
                            {"sha256", n.latest_sha256},
                            {"updated_at", n.updated_at}};
                  if (!kind.empty()) item["kind"] = kind;
                  if (const auto it = extras.find(n.name); it != extras.end()) item.update(it->second);
                  items.push_back(std::move(item));
                }
                Json body{{resource->list_key, std::move(items)}};
                if (!kind.empty()) body["kind"] = kind;
                return http::JsonResponse(http::HttpStatus::ok, body);
              },
              openapi::Operation("list" + Noun + "s", "List " + noun + "s", "Every " + noun + " name with its latest version.",
                                 {{"200", openapi::JsonResponse("The names", NameListSchema(resource->list_key, has_kind, resource->list_extras_schema))},
                                  {"404", openapi::ProblemResponse("Unknown kind")}})});

  Json post = openapi::Operation(
      "store" + Noun, "Store a " + noun + " version",
      "Validates the body and stores it as an immutable version. The same canonical content "
      "as an existing version of this name answers 200 with that version; other content "
      "becomes the next version (201). Nothing is stored when validation fails.",
      {{"201", openapi::JsonResponse("A new version", openapi::Ref("VersionInfo"))},
       {"200", openapi::JsonResponse("The same content was already stored", openapi::Ref("VersionInfo"))},
       {"400", openapi::ProblemResponse("Invalid body; `errors` names the fields")},
       {"404", openapi::ProblemResponse("Unknown kind, or a referenced map does not exist")},
       {"413", openapi::ProblemResponse("Body over the size limit")}});
  post["requestBody"] = resource->request_body;
  router.Add({http::Verb::post, resource->base + "/{name}", auth::Access::kWrite,
              [resource, pool, kind_of](const RequestContext& context) -> Result<Response> {
                HEVCAL_ASSIGN_OR_RETURN(const std::string kind, kind_of(context));
                const std::string_view name = context.Param("name");
                HEVCAL_RETURN_IF_ERROR(storage::ValidateResourceName(name));
                auto db = pool->Acquire();
                HEVCAL_ASSIGN_OR_RETURN(const storage::PutOutcome outcome, resource->store(*db, context, kind, name));
                return PutResponse(outcome, Location(context, outcome.info));
              },
              std::move(post)});

  router.Add({http::Verb::get, resource->base + "/{name}", auth::Access::kRead,
              [resource, pool, kind_of](const RequestContext& context) -> Result<Response> {
                HEVCAL_ASSIGN_OR_RETURN(const std::string kind, kind_of(context));
                const std::string_view name = context.Param("name");
                auto db = pool->Acquire();
                HEVCAL_ASSIGN_OR_RETURN(const auto versions, resource->repository->Versions(*db, kind, name));
                HEVCAL_ASSIGN_OR_RETURN(const auto latest, resource->repository->Latest(*db, kind, name));
                // The stored content goes in as the bytes it is (no decoding).
                std::map<std::int64_t, Json> extras;
                if (resource->version_extras) {
                  HEVCAL_ASSIGN_OR_RETURN(extras, resource->version_extras(*db, kind, name));
                }
                Json list = Json::array();
                for (const storage::VersionInfo& info : versions) {
                  Json item = service::VersionInfoJson(info);
                  if (const auto it = extras.find(info.version); it != extras.end()) item.update(it->second);
                  list.push_back(std::move(item));
                }
                Json head = service::VersionInfoJson(latest.info);
                head["versions"] = std::move(list);
                std::string body = head.dump();
                body.pop_back();
                body += ",\"content\":";
                body += latest.content;
                body.push_back('}');
                return http::RawJsonResponse(http::HttpStatus::ok, std::move(body));
              },
              openapi::Operation("get" + Noun, "Get a " + noun,
                                 "The latest version (info and `content`) and the info of every version.",
                                 {{"200", openapi::JsonResponse("The latest version and the version list",
                                                                LatestSchema(resource->content_schema, resource->version_extras_schema))},
                                  {"404", openapi::ProblemResponse("No such name")}})});

  Json get_version = openapi::Operation(
      "get" + Noun + "Version", "Get a " + noun + " version",
      "The version's canonical content. ETag is its SHA-256 (If-None-Match answers 304); "
      "X-Hevcal-Version, X-Hevcal-Created-By and X-Hevcal-Created-At carry its info.",
      {{"200", openapi::JsonResponse("The content", resource->resolve
                                                        ? Json{{"anyOf", {resource->content_schema, resource->resolved_schema}}}
                                                        : resource->content_schema)},
       {"304", Json{{"description", "Not modified"}}},
       {"404", openapi::ProblemResponse("No such name or version")}});
  if (resource->resolve) {
    get_version["parameters"] = Json::array(
        {openapi::QueryParameter("resolve", "true: maps referenced by the vehicle are inlined", Json{{"type", "boolean"}})});
  }
  router.Add({http::Verb::get, resource->base + "/{name}/versions/{version}", auth::Access::kRead,
              [resource, pool, catalog, kind_of](const RequestContext& context) -> Result<Response> {
                HEVCAL_ASSIGN_OR_RETURN(const std::string kind, kind_of(context));
                HEVCAL_ASSIGN_OR_RETURN(const std::int64_t version, VersionParam(context));
                const std::string_view name = context.Param("name");
                const bool resolve = resource->resolve && context.QueryFlag("resolve");
                // The hot path: cached bytes, no database connection.
                if (!resolve) {
                  if (const auto hit = catalog->CachedContent(*resource->repository, kind, name, version)) {
                    return VersionContentResponse(context, hit->info, hit->content);
                  }
                }
                auto db = pool->Acquire();
                if (resolve) {
                  HEVCAL_ASSIGN_OR_RETURN(const Json resolved, resource->resolve(*db, name, version));
                  return http::JsonResponse(http::HttpStatus::ok, resolved);
                }
                HEVCAL_ASSIGN_OR_RETURN(const auto record, catalog->Content(*db, *resource->repository, kind, name, version));
                return VersionContentResponse(context, record->info, record->content);
              },
              std::move(get_version)});
}

}  // namespace hevcal::api
