#include "server/http/problem.h"

#include "server/codec/problem_json.h"

namespace hevcal::http {

HttpStatus HttpStatusFor(StatusCode code) { return static_cast<HttpStatus>(codec::HttpStatusCodeFor(code)); }

nlohmann::json ProblemJson(const Status& status) { return codec::ProblemJson(status); }

Response ProblemResponse(const Status& status) {
  return ProblemResponse(status, HttpStatusFor(status.code()), {});
}

Response ProblemResponse(const Status& status, HttpStatus http_status, std::string_view type) {
  // Messages may quote input (a path, a header): bytes that are not UTF-8 become U+FFFD
  // instead of making the serializer throw.
  Response response = MakeResponse(http_status,
                                   codec::ProblemJson(status, static_cast<int>(http_status), type)
                                       .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
                                   "application/problem+json");
  if (status.code() == StatusCode::kUnauthenticated) {
    response.set(beast_http::field::www_authenticate, "Bearer");
  }
  return response;
}

}  // namespace hevcal::http
