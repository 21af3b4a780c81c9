#include "server/api/route_util.h"

#include <algorithm>
#include <cctype>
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

namespace {

std::string_view MediaTypeOf(std::string_view format) {
  if (format == "json") return "application/json";
  if (format == "csv") return "text/csv";
  return "application/octet-stream";
}

std::string_view Trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  return text;
}

bool EqualsNoCase(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

// The quality Accept gives `media` ("text/csv"): the most specific matching range's q.
double MediaQuality(std::string_view accept, std::string_view media) {
  const std::string_view major = media.substr(0, media.find('/'));
  int best_specificity = -1;
  double best = 0;
  while (!accept.empty()) {
    const std::size_t comma = accept.find(',');
    const std::string_view element = accept.substr(0, comma);
    accept = comma == std::string_view::npos ? std::string_view() : accept.substr(comma + 1);
    const std::size_t semicolon = element.find(';');
    const std::string_view range = Trim(element.substr(0, semicolon));
    double quality = 1;
    for (std::string_view params = semicolon == std::string_view::npos ? "" : element.substr(semicolon + 1);
         !params.empty();) {
      const std::size_t next = params.find(';');
      const std::string_view param = Trim(params.substr(0, next));
      params = next == std::string_view::npos ? std::string_view() : params.substr(next + 1);
      if (param.size() > 2 && (param[0] == 'q' || param[0] == 'Q') && param[1] == '=') {
        double q = 0;
        const auto [end, ec] = std::from_chars(param.data() + 2, param.data() + param.size(), q);
        quality = ec == std::errc() && end == param.data() + param.size() ? std::clamp(q, 0.0, 1.0) : 0.0;
      }
    }
    int specificity = -1;
    if (EqualsNoCase(range, media)) {
      specificity = 2;
    } else if (range.size() == major.size() + 2 && EqualsNoCase(range.substr(0, major.size()), major) &&
               range.substr(major.size()) == "/*") {
      specificity = 1;
    } else if (range == "*/*") {
      specificity = 0;
    }
    if (specificity > best_specificity) {
      best_specificity = specificity;
      best = quality;
    }
  }
  return best_specificity < 0 ? 0 : best;
}

}  // namespace

std::string_view NegotiatedFormat(const http::RequestContext& context,
                                  std::initializer_list<std::string_view> formats) {
  const std::string_view accept = http::HeaderValue(context.request(), http::beast_http::field::accept);
  const std::string_view first = *formats.begin();
  if (accept.empty()) return first;
  std::string_view chosen = first;
  double chosen_quality = MediaQuality(accept, MediaTypeOf(first));
  for (const std::string_view format : formats) {
    const double quality = MediaQuality(accept, MediaTypeOf(format));
    if (quality > chosen_quality) {
      chosen = format;
      chosen_quality = quality;
    }
  }
  return chosen;
}

Json NextPage(const http::RequestContext& context, std::string_view path,
              std::initializer_list<std::string_view> filters, std::size_t count, std::int64_t limit,
              std::int64_t last_id) {
  if (count == 0 || count < static_cast<std::size_t>(limit)) return nullptr;
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string url(path);
  char separator = '?';
  for (const std::string_view name : filters) {
    if (!context.HasQuery(name)) continue;
    url.push_back(separator);
    separator = '&';
    url += name;
    url.push_back('=');
    for (const unsigned char c : context.Query(name)) {
      const bool plain = std::isalnum(c) != 0 || c == '-' || c == '.' || c == '_' || c == '~';
      if (plain) {
        url.push_back(static_cast<char>(c));
      } else {
        url.push_back('%');
        url.push_back(kHex[c >> 4]);
        url.push_back(kHex[c & 15]);
      }
    }
  }
  url.push_back(separator);
  url += "limit=" + std::to_string(limit) + "&before=" + std::to_string(last_id);
  return url;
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

Json TimeSeriesResponse() {
  return Json{{"description", "The time series"},
              {"content",
               {{"application/json", {{"schema", Ref("TimeSeries")}}},
                {"text/csv", {{"schema", {{"type", "string"}}}}},
                {"application/octet-stream", {{"schema", {{"type", "string"}, {"format", "binary"}}}}}}}};
}

Json TimeSeriesFormatParameter() {
  return QueryParameter("format", "json (default), csv or mf4", Json{{"enum", {"json", "csv", "mf4"}}});
}

Json QueryParameter(std::string_view name, std::string_view description, Json schema) {
  return Json{{"name", name}, {"in", "query"}, {"required", false}, {"description", description},
              {"schema", std::move(schema)}};
}

}  // namespace openapi

}  // namespace hevcal::api
