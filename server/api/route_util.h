// Helpers shared by the route files: body parsing, path parameters, standard responses and
// the small OpenAPI vocabulary the routes describe themselves with.
//
// Free functions; thread-safe.
#ifndef HEVCAL_SERVER_API_ROUTE_UTIL_H_
#define HEVCAL_SERVER_API_ROUTE_UTIL_H_

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/status.h"
#include "server/http/router.h"
#include "server/storage/versioned_repository.h"

namespace hevcal::api {

using Json = nlohmann::json;

// The request body as JSON (codec::ParseJson: strict, errors carry the JSON pointer).
Result<Json> ParseJsonBody(const http::RequestContext& context);
// The {version} path parameter: a positive integer, else kNotFound.
Result<std::int64_t> VersionParam(const http::RequestContext& context);
// A path parameter that is a positive integer (an id), or nullopt.
std::optional<std::int64_t> PositiveIntegerParam(const http::RequestContext& context, std::string_view name);

// The one reader of numeric query parameters: absent -> `fallback` (nullopt: required);
// anything but an integer (a number) in lo..hi is a 400 naming the parameter
// ("limit: expected an integer 1..1000"), or `message` when given.
Result<std::int64_t> IntegerQuery(const http::RequestContext& context, std::string_view name,
                                  std::optional<std::int64_t> fallback, std::int64_t lo, std::int64_t hi,
                                  std::string_view message = "");
Result<std::optional<double>> NumberQuery(const http::RequestContext& context, std::string_view name, double lo,
                                          double hi);

// The format a representation-choosing route serves: ?format= when given (checked by the
// route), else the one of `formats` ("json", "csv", ...) the Accept header ranks highest
// (application/json, text/csv; q-values, type/* and */* honoured; ties and no Accept: the
// first, the default).
std::string_view NegotiatedFormat(const http::RequestContext& context,
                                  std::initializer_list<std::string_view> formats);

// The next page of a list paged by `before` (newest first, ids descending): when the page
// is full (`count` == `limit`), "<path>?<kept filters>&limit=<limit>&before=<last_id>",
// else null (no more). `filters` are the query parameters the list honours besides limit
// and before, kept as the request gave them (percent-encoded).
Json NextPage(const http::RequestContext& context, std::string_view path,
              std::initializer_list<std::string_view> filters, std::size_t count, std::int64_t limit,
              std::int64_t last_id);

// 201 (created) or 200 (same content already stored) with the version's info, and a
// Location header pointing at `location`.
http::Response PutResponse(const storage::PutOutcome& outcome, const std::string& location);
// A stored version's content (canonical JSON) with ETag "<sha256>" and X-Hevcal-Version;
// 304 when If-None-Match matches.
http::Response VersionContentResponse(const http::RequestContext& context,
                                      const storage::VersionInfo& info, std::string content);

// OpenAPI fragments.
namespace openapi {
// A JSON response with a schema (required: every 2xx JSON answer has one).
Json JsonResponse(std::string_view description, Json schema);
// {"$ref": "#/components/schemas/NAME"}
Json Ref(std::string_view name);
// The problem+json answer.
Json ProblemResponse(std::string_view description);
// An operation: its operationId, summary, description and responses {"200": ..., "404": ...}.
Json Operation(std::string_view operation_id, std::string_view summary, std::string_view description,
               std::initializer_list<std::pair<const char*, Json>> responses);
Json QueryParameter(std::string_view name, std::string_view description, Json schema);
// A time series' 200 answer (format=json: the TimeSeries schema; csv; mf4 as octet-stream)
// and its ?format= parameter.
Json TimeSeriesResponse();
Json TimeSeriesFormatParameter();
}  // namespace openapi

}  // namespace hevcal::api

#endif  // HEVCAL_SERVER_API_ROUTE_UTIL_H_
