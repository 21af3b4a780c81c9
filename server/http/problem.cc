#include "server/http/problem.h"

#include <algorithm>
#include <cctype>
#include <string>

namespace hevcal::http {

HttpStatus HttpStatusFor(StatusCode code) {
  switch (code) {
    case StatusCode::kOk: return HttpStatus::ok;
    case StatusCode::kInvalidArgument: return HttpStatus::bad_request;
    case StatusCode::kNotFound: return HttpStatus::not_found;
    case StatusCode::kAlreadyExists: return HttpStatus::conflict;
    case StatusCode::kFailedPrecondition: return HttpStatus::conflict;
    case StatusCode::kUnauthenticated: return HttpStatus::unauthorized;
    case StatusCode::kPermissionDenied: return HttpStatus::forbidden;
    case StatusCode::kResourceExhausted: return HttpStatus::payload_too_large;
    case StatusCode::kCancelled: return HttpStatus::conflict;
    case StatusCode::kDeadlineExceeded: return HttpStatus::gateway_timeout;
    case StatusCode::kUnavailable: return HttpStatus::service_unavailable;
    case StatusCode::kDataLoss: return HttpStatus::internal_server_error;
    case StatusCode::kInternal: return HttpStatus::internal_server_error;
  }
  return HttpStatus::internal_server_error;
}

namespace {

// "INVALID_ARGUMENT" -> "invalid-argument" and "Invalid argument".
std::string Slug(std::string_view code_name) {
  std::string slug(code_name);
  for (char& c : slug) c = c == '_' ? '-' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return slug;
}

std::string Title(std::string_view code_name) {
  std::string title = Slug(code_name);
  std::replace(title.begin(), title.end(), '-', ' ');
  if (!title.empty()) title[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(title[0])));
  return title;
}

}  // namespace

namespace {

nlohmann::json ProblemJsonWithStatus(const Status& status, HttpStatus http_status, std::string_view type = {}) {
  const std::string_view code_name = StatusCodeName(status.code());
  nlohmann::json errors = nlohmann::json::array();
  const std::string pointer = status.Pointer();
  if (!pointer.empty()) errors.push_back({{"pointer", pointer}, {"detail", status.Reason()}});
  return {{"type", "urn:hevcal:problem:" + (type.empty() ? Slug(code_name) : std::string(type))},
          {"title", Title(code_name)},
          {"status", static_cast<int>(http_status)},
          {"detail", status.message()},
          {"errors", std::move(errors)}};
}

}  // namespace

nlohmann::json ProblemJson(const Status& status) {
  return ProblemJsonWithStatus(status, HttpStatusFor(status.code()));
}

Response ProblemResponse(const Status& status) {
  return ProblemResponse(status, HttpStatusFor(status.code()), {});
}

Response ProblemResponse(const Status& status, HttpStatus http_status, std::string_view type) {
  // Messages may quote input (a path, a header): bytes that are not UTF-8 become U+FFFD
  // instead of making the serializer throw.
  Response response = MakeResponse(
      http_status,
      ProblemJsonWithStatus(status, http_status, type).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
      "application/problem+json");
  if (status.code() == StatusCode::kUnauthenticated) {
    response.set(beast_http::field::www_authenticate, "Bearer");
  }
  return response;
}

}  // namespace hevcal::http
