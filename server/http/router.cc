#include "server/http/router.h"

#include <algorithm>
#include <chrono>
#include <exception>

#include "server/http/problem.h"
#include "server/util/log.h"
#include "server/util/utf8.h"

namespace hevcal::http {
namespace {

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::vector<std::string_view> SplitPath(std::string_view path) {
  std::vector<std::string_view> segments;
  std::size_t start = 1;
  while (start <= path.size()) {
    const std::size_t end = path.find('/', start);
    const std::size_t stop = end == std::string_view::npos ? path.size() : end;
    segments.push_back(path.substr(start, stop - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return segments;
}

// "GET", "POST", ...: the methods Beast knows by name; any other token is "OTHER", so that a
// client cannot grow the metrics or the logs with made-up method names.
std::string MethodLabel(const Request& request) {
  if (request.method() == Verb::unknown) return "OTHER";
  return std::string(beast_http::to_string(request.method()));
}

// The Allow header of a 405: the route's methods, HEAD wherever GET is (Handle serves it),
// each once, in a fixed order.
std::string AllowHeader(std::vector<Verb> methods) {
  if (std::find(methods.begin(), methods.end(), Verb::get) != methods.end()) methods.push_back(Verb::head);
  std::sort(methods.begin(), methods.end());
  methods.erase(std::unique(methods.begin(), methods.end()), methods.end());
  std::string allow;
  for (const Verb method : methods) {
    if (!allow.empty()) allow += ", ";
    allow += std::string(beast_http::to_string(method));
  }
  return allow;
}

}  // namespace

void SetSecurityHeaders(Response& response) {
  // The page loads its scripts, styles and plotting libraries from web/ only; Plotly adds
  // <style> rules at run time (style-src 'unsafe-inline'); images are SVG from the API or
  // data: URLs; nothing may frame it.
  response.set("Content-Security-Policy",
               "default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; "
               "img-src 'self' data: blob:; font-src 'self' data:; connect-src 'self'; object-src 'none'; "
               "base-uri 'none'; form-action 'self'; frame-ancestors 'none'");
  response.set("X-Content-Type-Options", "nosniff");
  response.set("X-Frame-Options", "DENY");
  response.set("Referrer-Policy", "no-referrer");
}

std::string PercentDecode(std::string_view text, bool plus_is_space) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '%' && i + 2 < text.size()) {
      const int high = HexValue(text[i + 1]);
      const int low = HexValue(text[i + 2]);
      if (high >= 0 && low >= 0) {
        out.push_back(static_cast<char>(high * 16 + low));
        i += 2;
        continue;
      }
    }
    out.push_back(plus_is_space && c == '+' ? ' ' : c);
  }
  return out;
}

std::string_view RequestContext::Param(std::string_view name) const {
  for (const auto& [key, value] : params_) {
    if (key == name) return value;
  }
  return {};
}

std::string_view RequestContext::Query(std::string_view name) const {
  for (const auto& [key, value] : query_) {
    if (key == name) return value;
  }
  return {};
}

bool RequestContext::HasQuery(std::string_view name) const {
  for (const auto& [key, value] : query_) {
    if (key == name) return true;
  }
  return false;
}

bool RequestContext::QueryFlag(std::string_view name) const {
  if (!HasQuery(name)) return false;
  const std::string_view value = Query(name);
  return value.empty() || value == "true" || value == "1" || value == "yes";
}

void RequestContext::ParseQuery(std::string_view query) {
  while (!query.empty()) {
    const std::size_t amp = query.find('&');
    const std::string_view pair = query.substr(0, amp);
    if (!pair.empty()) {
      const std::size_t eq = pair.find('=');
      query_.emplace_back(PercentDecode(pair.substr(0, eq), true),
                          eq == std::string_view::npos ? std::string()
                                                       : PercentDecode(pair.substr(eq + 1), true));
    }
    if (amp == std::string_view::npos) break;
    query.remove_prefix(amp + 1);
  }
}

void Router::Add(Route route) {
  CompiledRoute compiled;
  for (const std::string_view segment : SplitPath(route.path)) compiled.segments.emplace_back(segment);
  compiled_.push_back(std::move(compiled));
  routes_.push_back(std::move(route));
}

void Router::SetFallback(Handler handler, std::string metrics_label) {
  fallback_ = std::move(handler);
  fallback_label_ = std::move(metrics_label);
}

bool Router::Match(const CompiledRoute& compiled, const std::vector<std::string_view>& segments,
                   std::vector<std::pair<std::string, std::string>>* params) {
  if (compiled.segments.size() != segments.size()) return false;
  params->clear();
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const std::string& pattern = compiled.segments[i];
    if (pattern.size() > 2 && pattern.front() == '{' && pattern.back() == '}') {
      if (segments[i].empty()) return false;
      params->emplace_back(pattern.substr(1, pattern.size() - 2), PercentDecode(segments[i], false));
    } else if (pattern != segments[i]) {
      return false;
    }
  }
  return true;
}

Response Router::Dispatch(const Request& request, std::string* route_label) const {
  const std::string_view target(request.target().data(), request.target().size());
  const std::size_t question = target.find('?');
  const std::string_view path = target.substr(0, question);
  const std::string_view query =
      question == std::string_view::npos ? std::string_view() : target.substr(question + 1);
  if (path.empty() || path.front() != '/') {
    *route_label = "(invalid)";
    return ProblemResponse(Status::InvalidArgument("request target must be an absolute path"));
  }
  RequestContext context(request, path, query);
  const Verb method = request.method() == Verb::head ? Verb::get : request.method();
  const std::vector<std::string_view> segments = SplitPath(path);
  std::vector<std::pair<std::string, std::string>> params;
  std::vector<Verb> allowed;
  const Route* found = nullptr;
  for (std::size_t i = 0; i < routes_.size(); ++i) {
    if (!Match(compiled_[i], segments, &params)) continue;
    if (routes_[i].method != method) {
      allowed.push_back(routes_[i].method);
      continue;
    }
    found = &routes_[i];
    context.params_ = std::move(params);
    break;
  }
  if (found == nullptr) {
    if (!allowed.empty()) {
      *route_label = "(method-not-allowed)";
      Response response = ProblemResponse(
          Status::InvalidArgument(MethodLabel(request) + " is not allowed on " + std::string(path)),
          HttpStatus::method_not_allowed, "method-not-allowed");
      response.set(beast_http::field::allow, AllowHeader(allowed));
      return response;
    }
    const bool api = path.starts_with("/api/");
    if (fallback_ && !api && method == Verb::get) {
      *route_label = fallback_label_;
      Result<Response> response = fallback_(context);
      return response.ok() ? std::move(response).value() : ProblemResponse(response.status());
    }
    *route_label = "(unmatched)";
    return ProblemResponse(Status::NotFound("no resource at " + std::string(path)));
  }
  *route_label = found->path;
  auth::Principal principal;
  if (found->access != auth::Access::kPublic) {
    Result<auth::Principal> caller =
        authenticate_ ? authenticate_(HeaderValue(request, beast_http::field::authorization))
                      : Result<auth::Principal>(Status::Unauthenticated("no authenticator"));
    if (!caller.ok()) return ProblemResponse(caller.status());
    principal = std::move(caller).value();
    if (!auth::Allows(principal.role, found->access)) {
      return ProblemResponse(Status::PermissionDenied(
          "role " + std::string(auth::RoleName(principal.role)) + " may not " +
          std::string(request.method_string()) + " " + found->path + " (needs one of: " +
          auth::AccessRoles(found->access) + ")"));
    }
    context.principal_ = &principal;
  }
  // Handlers see only valid UTF-8 (names and query values end up in JSON).
  for (const auto& [name, value] : context.params_) {
    if (!util::IsValidUtf8(value)) {
      return ProblemResponse(Status::InvalidArgument("path parameter {" + name + "} is not valid UTF-8"));
    }
  }
  for (const auto& [name, value] : context.query_) {
    if (!util::IsValidUtf8(name) || !util::IsValidUtf8(value)) {
      return ProblemResponse(Status::InvalidArgument("a query parameter is not valid UTF-8"));
    }
  }
  Result<Response> response = found->handler(context);
  return response.ok() ? std::move(response).value() : ProblemResponse(response.status());
}

Response Router::Handle(const Request& request) const {
  const auto start = std::chrono::steady_clock::now();
  std::string route_label;
  Response response;
  try {
    response = Dispatch(request, &route_label);
  } catch (const std::exception& e) {
    util::LogError(std::string("handler threw: ") + e.what());
    response = ProblemResponse(Status::Internal("unexpected error while handling the request"));
  }
  response.version(request.version());
  response.keep_alive(request.keep_alive());
  response.set(beast_http::field::server, "hevcal");
  SetSecurityHeaders(response);
  if (request.method() == Verb::head) {
    const auto length = response.body().size();
    response.body().clear();
    response.content_length(length);
  }
  if (metrics_ != nullptr) {
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    metrics_->Record(MethodLabel(request), route_label, response.result_int(), seconds);
  }
  return response;
}

}  // namespace hevcal::http
