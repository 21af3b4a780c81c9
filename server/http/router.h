// The request router: a plain function from Request to Response, testable without sockets.
//
// Routes are registered per resource file (server/api/*.cc, each with a Register...Routes
// function listed in server/api/routes.cc). A Route carries its method, a path template
// with {param} segments, the Access it needs (checked here against the caller's token),
// the handler, and its OpenAPI operation object, from which GET /api/v1/openapi.json is
// built. Handle() authenticates, dispatches, turns a handler's error Status (and any
// exception) into problem+json, answers 404/405 (405: problem type
// urn:hevcal:problem:method-not-allowed, Allow lists the route's methods and HEAD with
// GET), serves HEAD from GET routes, refuses path parameters and query values that are not
// valid UTF-8 (400), sets the security headers (SetSecurityHeaders) and records metrics
// under the route template and the method (unknown method tokens as "OTHER").
//
// Add() and SetFallback() are for start-up (thread-compatible); afterwards the Router is
// immutable and Handle() is safe to call from many threads at once.
#ifndef HEVCAL_SERVER_HTTP_ROUTER_H_
#define HEVCAL_SERVER_HTTP_ROUTER_H_

#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/status.h"
#include "server/auth/roles.h"
#include "server/http/message.h"
#include "server/http/metrics.h"

namespace hevcal::http {

// "%41b+c" -> "Ab c" when `plus_is_space`; malformed escapes are kept as they are.
std::string PercentDecode(std::string_view text, bool plus_is_space);

// The headers every response carries (Handle sets them; the server's own early answers
// too): Content-Security-Policy (scripts, styles, images, connections from this origin
// only, frame-ancestors 'none'), X-Content-Type-Options: nosniff, X-Frame-Options: DENY,
// Referrer-Policy: no-referrer.
void SetSecurityHeaders(Response& response);

// What a handler sees of a request.
class RequestContext {
 public:
  RequestContext(const Request& request, std::string_view path, std::string_view query)
      : request_(request), path_(path) {
    ParseQuery(query);
  }

  const Request& request() const { return request_; }
  std::string_view path() const { return path_; }
  // A {param} of the route template, percent-decoded; empty when absent.
  std::string_view Param(std::string_view name) const;
  // A query parameter, percent-decoded; empty when absent.
  std::string_view Query(std::string_view name) const;
  bool HasQuery(std::string_view name) const;
  // "true"/"1"/"yes" (or present without a value) -> true.
  bool QueryFlag(std::string_view name) const;
  // The caller; nullptr on public routes.
  const auth::Principal* principal() const { return principal_; }
  // The caller's name for created_by ("anonymous" on public routes).
  std::string CallerName() const { return principal_ ? principal_->name : "anonymous"; }

 private:
  friend class Router;
  void ParseQuery(std::string_view query);

  const Request& request_;
  std::string_view path_;
  std::vector<std::pair<std::string, std::string>> params_;
  std::vector<std::pair<std::string, std::string>> query_;
  const auth::Principal* principal_ = nullptr;
};

using Handler = std::function<Result<Response>(const RequestContext&)>;

struct Route {
  Verb method = Verb::get;
  std::string path;  // "/api/v1/maps/{kind}/{name}"
  auth::Access access = auth::Access::kRead;
  Handler handler;
  // The OpenAPI 3.1 operation object (summary, description, parameters, requestBody,
  // responses). Path parameters, security and the 401/403 answers are added for you.
  nlohmann::json openapi = nlohmann::json::object();
};

class Router {
 public:
  using AuthenticateFn = std::function<Result<auth::Principal>(std::string_view header)>;

  // `metrics` may be null (tests).
  Router(AuthenticateFn authenticate, Metrics* metrics)
      : authenticate_(std::move(authenticate)), metrics_(metrics) {}

  void Add(Route route);
  // Handles GET/HEAD requests that match no route (static files); `metrics_label` is the
  // route label recorded for them.
  void SetFallback(Handler handler, std::string metrics_label);

  Response Handle(const Request& request) const;

  const std::vector<Route>& routes() const { return routes_; }

 private:
  struct CompiledRoute {
    std::vector<std::string> segments;  // "{kind}" marks a parameter
  };
  Response Dispatch(const Request& request, std::string* route_label) const;
  static bool Match(const CompiledRoute& compiled, const std::vector<std::string_view>& segments,
                    std::vector<std::pair<std::string, std::string>>* params);

  AuthenticateFn authenticate_;
  Metrics* metrics_;
  std::vector<Route> routes_;
  std::vector<CompiledRoute> compiled_;
  Handler fallback_;
  std::string fallback_label_;
};

}  // namespace hevcal::http

#endif  // HEVCAL_SERVER_HTTP_ROUTER_H_
