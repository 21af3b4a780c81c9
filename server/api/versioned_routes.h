// Registers the four routes of a versioned resource (maps, vehicles, cycles; later
// calibrations can reuse it):
//   GET  {base}                          list of names with their latest version
//   POST {base}/{name}                   store a version: 201 new, 200 same content
//   GET  {base}/{name}                   latest version's info and content + all versions
//   GET  {base}/{name}/versions/{version} the version's canonical content (ETag = sha256)
// `base` may hold a {kind} parameter ("/api/v1/maps/{kind}"), checked by `valid_kind`.
//
// Free functions; thread-compatible (call at start-up, before serving).
#ifndef HEVCAL_SERVER_API_VERSIONED_ROUTES_H_
#define HEVCAL_SERVER_API_VERSIONED_ROUTES_H_

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/status.h"
#include "server/api/services.h"
#include "server/http/router.h"
#include "server/storage/versioned_repository.h"

namespace hevcal::api {

struct VersionedResource {
  std::string base;          // "/api/v1/maps/{kind}", "/api/v1/vehicles"
  std::string noun;          // "map", "vehicle", "cycle" (OpenAPI text and operationIds: listMaps, ...)
  std::string list_key;      // the array's key in the list answer: "maps"
  const storage::VersionedRepository* repository = nullptr;
  // Only for bases with {kind}: kNotFound for an unknown kind.
  std::function<Status(std::string_view kind)> valid_kind;
  // Stores the request body as a version of (kind, name).
  std::function<Result<storage::PutOutcome>(storage::Database& db, const http::RequestContext& context,
                                            std::string_view kind, std::string_view name)>
      store;
  // Optional: GET .../versions/{v}?resolve=true answers with this instead of the content.
  std::function<Result<nlohmann::json>(storage::Database& db, std::string_view name, std::int64_t version)> resolve;
  // Optional (maps: source and used_by): more fields for the list's items, by name, and for
  // GET {name}'s versions[], by version; the schemas list the fields' JSON Schemas.
  std::function<Result<std::map<std::string, nlohmann::json>>(storage::Database& db, std::string_view kind)>
      list_extras;
  std::function<Result<std::map<std::int64_t, nlohmann::json>>(storage::Database& db, std::string_view kind,
                                                               std::string_view name)>
      version_extras;
  nlohmann::json list_extras_schema = nlohmann::json::object();     // {"field": schema, ...}
  nlohmann::json version_extras_schema = nlohmann::json::object();  // {"field": schema, ...}
  nlohmann::json request_body;    // the OpenAPI requestBody of the POST
  nlohmann::json content_schema;  // the JSON Schema of a stored version's content
  nlohmann::json resolved_schema = nlohmann::json::object();  // of the ?resolve=true answer (with resolve)
};

void RegisterVersionedRoutes(http::Router& router, const ApiServices& services,
                             VersionedResource resource);

}  // namespace hevcal::api

#endif  // HEVCAL_SERVER_API_VERSIONED_ROUTES_H_
