#include "server/codec/problem_json.h"

#include <algorithm>
#include <cctype>
#include <string>

namespace hevcal::codec {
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

int HttpStatusCodeFor(StatusCode code) {
  switch (code) {
    case StatusCode::kOk: return 200;
    case StatusCode::kInvalidArgument: return 400;
    case StatusCode::kNotFound: return 404;
    case StatusCode::kAlreadyExists: return 409;
    case StatusCode::kFailedPrecondition: return 409;
    case StatusCode::kUnauthenticated: return 401;
    case StatusCode::kPermissionDenied: return 403;
    case StatusCode::kResourceExhausted: return 413;
    case StatusCode::kCancelled: return 409;
    case StatusCode::kDeadlineExceeded: return 504;
    case StatusCode::kUnavailable: return 503;
    case StatusCode::kDataLoss: return 500;
    case StatusCode::kInternal: return 500;
  }
  return 500;
}

nlohmann::json ProblemJson(const Status& status) { return ProblemJson(status, HttpStatusCodeFor(status.code())); }

nlohmann::json ProblemJson(const Status& status, int http_status, std::string_view type) {
  const std::string_view code_name = StatusCodeName(status.code());
  nlohmann::json errors = nlohmann::json::array();
  for (const FieldIssue& issue : status.issues()) errors.push_back({{"pointer", issue.pointer}, {"detail", issue.reason}});
  return {{"type", "urn:hevcal:problem:" + (type.empty() ? Slug(code_name) : std::string(type))},
          {"title", Title(code_name)},
          {"status", http_status},
          {"detail", status.message()},
          {"errors", std::move(errors)}};
}

}  // namespace hevcal::codec
