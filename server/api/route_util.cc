#include "server/api/route_util.h"

#include <charconv>
#include <limits>

#include "server/codec/json_parse.h"
#include "server/service/catalog.h"

namespace hevcal::api {

Result<Json> ParseJsonBody(const http::RequestContext& context) {
  const std::string& body = context.request().body();
  if (body.empty()) return Status::InvalidArgument("empty body (expected JSON)");
  return codec::ParseJson(body);
}

namespace {

std::optional<std::int64_t> ParseInteger(std::string_view text) {
  std::int64_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

}  // namespace

std::optional<std::int64_t> PositiveIntegerParam(const http::RequestContext& context, std::string_view name) {
  const std::optional<std::int64_t> value = ParseInteger(context.Param(name));
  if (!value || *value < 1) return std::nullopt;
  return value;
}

Result<std::int64_t> VersionParam(const http::RequestContext& context) {
  const std::optional<std::int64_t> version = PositiveIntegerParam(context, "version");
  if (!version) {
    return Status::NotFound("no version '" + std::string(context.Param("version")) + "' (versions are 1, 2, 3, ...)");
  }
  return *version;
}

Result<std::int64_t> IntegerQuery(const http::RequestContext& context, std::string_view name,
                                  std::optional<std::int64_t> fallback, std::int64_t lo, std::int64_t hi,
                                  std::string_view message) {
  const auto fail = [&] {
    if (!message.empty()) return Status::FieldError(name, message);
    const std::string range = hi == std::numeric_limits<std::int64_t>::max()
                                  ? ">= " + std::to_string(lo)
                                  : std::to_string(lo) + ".." + std::to_string(hi);
    return Status::FieldError(name, "expected an integer " + range);
  };
  if (!context.HasQuery(name)) {
    if (fallback) return *fallback;
    return fail();
  }
  const std::optional<std::int64_t> value = ParseInteger(context.Query(name));
  if (!value || *value < lo || *value > hi) return fail();
  return *value;
}

Result<std::optional<double>> NumberQuery(const http::RequestContext& context, std::string_view name, double lo,
                                          double hi) {
  if (!context.HasQuery(name)) return std::optional<double>();
  const std::string text(context.Query(name));
  double value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || !(value >= lo && value <= hi)) {
    return Status::FieldError(name, "expected a number " + FormatNumber(lo) + ".." + FormatNumber(hi));
  }
  return std::optional<double>(value);
}

http::Response PutResponse(const storage::PutOutcome& outcome, const std::string& location) {
  http::Response response = http::JsonResponse(
      outcome.created ? http::HttpStatus::created : http::HttpStatus::ok, service::VersionInfoJson(outcome.info));
  response.set(http::beast_http::field::location, location);
  return response;
}

http::Response VersionContentResponse(const http::RequestContext& context,
                                      const storage::VersionInfo& info, std::string content) {
  std::string etag;
  etag.reserve(info.sha256.size() + 2);
  etag.push_back('"');
  etag += info.sha256;
  etag.push_back('"');
  const std::string version = std::to_string(info.version);
  if (http::HeaderValue(context.request(), http::beast_http::field::if_none_match) == etag) {
    http::Response response(http::HttpStatus::not_modified, 11);
    response.set(http::beast_http::field::etag, etag);
    response.set("X-Hevcal-Version", version);
    return response;
  }
  http::Response response = http::RawJsonResponse(http::HttpStatus::ok, std::move(content));
  response.set(http::beast_http::field::etag, etag);
  response.set("X-Hevcal-Version", version);
  response.set("X-Hevcal-Created-By", info.created_by);
  response.set("X-Hevcal-Created-At", info.created_at);
  response.set(http::beast_http::field::cache_control, "private, max-age=31536000, immutable");
  return response;
}

namespace openapi {

Json Ref(std::string_view name) { return Json{{"$ref", "#/components/schemas/" + std::string(name)}}; }

Json JsonResponse(std::string_view description, Json schema) {
  return Json{{"description", description},
              {"content", {{"application/json", {{"schema", std::move(schema)}}}}}};
}

Json ProblemResponse(std::string_view description) {
  return Json{{"description", description},
              {"content", {{"application/problem+json", {{"schema", {{"$ref", "#/components/schemas/Problem"}}}}}}}};
}

Json Operation(std::string_view operation_id, std::string_view summary, std::string_view description,
               std::initializer_list<std::pair<const char*, Json>> responses) {
  Json operation{{"operationId", operation_id},
                 {"summary", summary},
                 {"description", description},
                 {"responses", Json::object()}};
  for (const auto& [code, response] : responses) operation["responses"][code] = response;
  return operation;
}

Json QueryParameter(std::string_view name, std::string_view description, Json schema) {
  return Json{{"name", name}, {"in", "query"}, {"required", false}, {"description", description},
              {"schema", std::move(schema)}};
}

}  // namespace openapi

}  // namespace hevcal::api
