#include "server/http/router.h"

#include <stdexcept>

#include <gtest/gtest.h>

#include "server/http/problem.h"
#include "server/util/etag.h"

namespace hevcal::http {
namespace {

using Json = nlohmann::json;

Request MakeRequest(Verb verb, std::string target, std::string authorization = "") {
  Request request(verb, target, 11);
  if (!authorization.empty()) request.set(beast_http::field::authorization, authorization);
  return request;
}

class RouterTest : public ::testing::Test {
 protected:
  RouterTest()
      : router_(
            [](std::string_view header) -> Result<auth::Principal> {
              if (header == "Bearer viewer") return auth::Principal{1, "v", auth::Role::kViewer};
              if (header == "Bearer engineer") return auth::Principal{2, "e", auth::Role::kEngineer};
              return Status::Unauthenticated("unknown token");
            },
            &metrics_) {
    router_.Add({Verb::get, "/api/v1/things/{kind}/{name}", auth::Access::kRead,
                 [](const RequestContext& c) -> Result<Response> {
                   return JsonResponse(HttpStatus::ok, Json{{"kind", c.Param("kind")},
                                                            {"name", c.Param("name")},
                                                            {"q", c.Query("q")},
                                                            {"flag", c.QueryFlag("flag")},
                                                            {"caller", c.CallerName()}});
                 },
                 Json::object()});
    router_.Add({Verb::post, "/api/v1/things/{kind}/{name}", auth::Access::kWrite,
                 [](const RequestContext&) -> Result<Response> { return Status::FieldError("/mass_kg", "must be > 0"); },
                 Json::object()});
    router_.Add({Verb::get, "/boom", auth::Access::kPublic,
                 [](const RequestContext&) -> Result<Response> { throw std::runtime_error("bug"); }, Json::object()});
    router_.SetFallback(
        [](const RequestContext& c) -> Result<Response> {
          if (c.path() == "/index.html") return MakeResponse(HttpStatus::ok, "<p>", "text/html");
          return Status::NotFound("no file");
        },
        "(static)");
  }
  Metrics metrics_;
  Router router_;
};

TEST_F(RouterTest, MatchesTemplatesAndDecodesParameters) {
  const Response response = router_.Handle(
      MakeRequest(Verb::get, "/api/v1/things/engine/a%2Db?q=x%20y+z&flag", "Bearer viewer"));
  ASSERT_EQ(response.result(), HttpStatus::ok) << response.body();
  const Json body = Json::parse(response.body().view());
  EXPECT_EQ(body["kind"], "engine");
  EXPECT_EQ(body["name"], "a-b");
  EXPECT_EQ(body["q"], "x y z");
  EXPECT_EQ(body["flag"], true);
  EXPECT_EQ(body["caller"], "v");
}

TEST_F(RouterTest, AuthenticatesAndChecksRoles) {
  const Response missing = router_.Handle(MakeRequest(Verb::get, "/api/v1/things/a/b"));
  EXPECT_EQ(missing.result(), HttpStatus::unauthorized);
  EXPECT_EQ(missing[beast_http::field::www_authenticate], "Bearer");
  EXPECT_EQ(missing[beast_http::field::content_type], "application/problem+json");
  EXPECT_EQ(router_.Handle(MakeRequest(Verb::get, "/api/v1/things/a/b", "Bearer nope")).result(),
            HttpStatus::unauthorized);
  EXPECT_EQ(router_.Handle(MakeRequest(Verb::post, "/api/v1/things/a/b", "Bearer viewer")).result(),
            HttpStatus::forbidden);
  const Response invalid = router_.Handle(MakeRequest(Verb::post, "/api/v1/things/a/b", "Bearer engineer"));
  EXPECT_EQ(invalid.result(), HttpStatus::bad_request);
  const Json problem = Json::parse(invalid.body().view());
  EXPECT_EQ(problem["status"], 400);
  EXPECT_EQ(problem["detail"], "/mass_kg: must be > 0");
  EXPECT_EQ(problem["errors"], Json::parse(R"([{"pointer":"/mass_kg","detail":"must be > 0"}])"));
}

TEST_F(RouterTest, UnknownPathsMethodsAndExceptions) {
  EXPECT_EQ(router_.Handle(MakeRequest(Verb::get, "/api/v1/nothing")).result(), HttpStatus::not_found);
  EXPECT_EQ(router_.Handle(MakeRequest(Verb::get, "/api/v1/things/a")).result(), HttpStatus::not_found);
  EXPECT_EQ(router_.Handle(MakeRequest(Verb::get, "/api/v1/things/a/b/c", "Bearer viewer")).result(),
            HttpStatus::not_found);
  const Response wrong = router_.Handle(MakeRequest(Verb::delete_, "/api/v1/things/a/b"));
  EXPECT_EQ(wrong.result(), HttpStatus::method_not_allowed);
  EXPECT_EQ(wrong[beast_http::field::allow], "GET, HEAD, POST");  // HEAD is served wherever GET is
  EXPECT_EQ(Json::parse(wrong.body().view())["type"], "urn:hevcal:problem:method-not-allowed");
  EXPECT_EQ(router_.Handle(MakeRequest(Verb::get, "/boom")).result(), HttpStatus::internal_server_error);
  EXPECT_EQ(router_.Handle(MakeRequest(Verb::get, "/index.html")).result(), HttpStatus::ok);
  EXPECT_EQ(router_.Handle(MakeRequest(Verb::get, "/other.html")).result(), HttpStatus::not_found);
  // API paths never fall through to static files.
  EXPECT_EQ(router_.Handle(MakeRequest(Verb::post, "/index.html")).result(), HttpStatus::not_found);
}

TEST_F(RouterTest, HeadAnswersLikeGetWithoutABody) {
  const Response head = router_.Handle(MakeRequest(Verb::head, "/index.html"));
  EXPECT_EQ(head.result(), HttpStatus::ok);
  EXPECT_TRUE(head.body().empty());
  EXPECT_EQ(head[beast_http::field::content_length], "3");
}

TEST_F(RouterTest, RecordsMetricsByRouteTemplate) {
  router_.Handle(MakeRequest(Verb::get, "/api/v1/things/a/b", "Bearer viewer"));
  router_.Handle(MakeRequest(Verb::get, "/api/v1/things/c/d", "Bearer viewer"));
  router_.Handle(MakeRequest(Verb::get, "/nope"));
  const std::string text = metrics_.PrometheusText();
  EXPECT_NE(text.find(R"(hevcal_http_requests_total{method="GET",route="/api/v1/things/{kind}/{name}",status="200"} 2)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("route=\"(static)\",status=\"404\"} 1"), std::string::npos) << text;
  EXPECT_NE(text.find(R"(hevcal_http_request_duration_seconds_count{route="/api/v1/things/{kind}/{name}"} 2)"),
            std::string::npos);
}

TEST_F(RouterTest, ParametersAndQueriesMustBeUtf8) {
  for (const char* target : {"/api/v1/things/%ff/b", "/api/v1/things/a/%c3", "/api/v1/things/a/b?q=%ed%a0%80",
                             "/api/v1/things/a/b?%fe=1"}) {
    const Response response = router_.Handle(MakeRequest(Verb::get, target, "Bearer viewer"));
    EXPECT_EQ(response.result(), HttpStatus::bad_request) << target;
    EXPECT_TRUE(Json::accept(response.body().view())) << target;
  }
  EXPECT_EQ(router_.Handle(MakeRequest(Verb::get, "/api/v1/things/%c3%a9/b", "Bearer viewer")).result(), HttpStatus::ok);
  // Authentication comes first: no token, no detail.
  EXPECT_EQ(router_.Handle(MakeRequest(Verb::get, "/api/v1/things/%ff/b")).result(), HttpStatus::unauthorized);
  // A message quoting bytes that are not UTF-8 still serializes.
  const Response quoted = ProblemResponse(Status::NotFound("no file '\xff\xfe'"));
  EXPECT_NE(Json::parse(quoted.body().view())["detail"].get<std::string>().find("\xef\xbf\xbd"), std::string::npos);
}

TEST_F(RouterTest, UnknownMethodsShareOneMetricsLabel) {
  for (int i = 0; i < 50; ++i) {
    Request request(Verb::unknown, "/api/v1/things/a/b", 11);
    request.method_string("X" + std::to_string(i));
    EXPECT_EQ(router_.Handle(request).result(), HttpStatus::method_not_allowed);
  }
  const std::string text = metrics_.PrometheusText();
  EXPECT_EQ(text.find("X17"), std::string::npos);
  EXPECT_NE(text.find(R"x(method="OTHER",route="(method-not-allowed)",status="405"} 50)x"), std::string::npos) << text;
}

TEST_F(RouterTest, EveryAnswerCarriesTheSecurityHeaders) {
  for (const Response& response : {router_.Handle(MakeRequest(Verb::get, "/index.html")),
                                   router_.Handle(MakeRequest(Verb::get, "/api/v1/things/a/b")),
                                   router_.Handle(MakeRequest(Verb::get, "/boom"))}) {
    EXPECT_NE(response["Content-Security-Policy"].find("frame-ancestors 'none'"), std::string::npos);
    EXPECT_EQ(response["X-Content-Type-Options"], "nosniff");
    EXPECT_EQ(response["X-Frame-Options"], "DENY");
    EXPECT_EQ(response["Referrer-Policy"], "no-referrer");
  }
}

TEST(EtagListMatches, WeakForIfNoneMatchStrongForIfMatch) {
  using util::EtagComparison;
  using util::EtagListMatches;
  EXPECT_TRUE(EtagListMatches(R"("a", "b")", R"("b")", EtagComparison::kStrong));
  EXPECT_TRUE(EtagListMatches("*", R"("b")", EtagComparison::kStrong));
  EXPECT_TRUE(EtagListMatches(R"(W/"b")", R"("b")", EtagComparison::kWeak));
  EXPECT_FALSE(EtagListMatches(R"(W/"b")", R"("b")", EtagComparison::kStrong));
  EXPECT_FALSE(EtagListMatches(R"("bb")", R"("b")", EtagComparison::kWeak));
  EXPECT_FALSE(EtagListMatches("", R"("b")", EtagComparison::kWeak));
}

TEST(Problem, OneTableFromStatusToHttp) {
  EXPECT_EQ(HttpStatusFor(StatusCode::kInvalidArgument), HttpStatus::bad_request);
  EXPECT_EQ(HttpStatusFor(StatusCode::kUnauthenticated), HttpStatus::unauthorized);
  EXPECT_EQ(HttpStatusFor(StatusCode::kPermissionDenied), HttpStatus::forbidden);
  EXPECT_EQ(HttpStatusFor(StatusCode::kNotFound), HttpStatus::not_found);
  EXPECT_EQ(HttpStatusFor(StatusCode::kAlreadyExists), HttpStatus::conflict);
  EXPECT_EQ(HttpStatusFor(StatusCode::kResourceExhausted), HttpStatus::payload_too_large);
  EXPECT_EQ(HttpStatusFor(StatusCode::kUnavailable), HttpStatus::service_unavailable);
  EXPECT_EQ(HttpStatusFor(StatusCode::kInternal), HttpStatus::internal_server_error);
  const Json problem = ProblemJson(Status::NotFound("engine map 'x' not found"));
  EXPECT_EQ(problem["type"], "urn:hevcal:problem:not-found");
  EXPECT_EQ(problem["title"], "Not found");
  EXPECT_EQ(problem["status"], 404);
  EXPECT_TRUE(problem["errors"].empty());
}

TEST(PercentDecode, DecodesEscapes) {
  EXPECT_EQ(PercentDecode("a%20b+c%zz%4", false), "a b+c%zz%4");
  EXPECT_EQ(PercentDecode("a+b", true), "a b");
}

}  // namespace
}  // namespace hevcal::http
