#include "server/http/message.h"

#include <algorithm>
#include <cctype>

namespace hevcal::http {

BodyBytes BodyBytes::Shared(std::shared_ptr<const std::string> bytes) {
  BodyBytes body;
  body.shared_ = std::move(bytes);
  return body;
}

void BodyBytes::clear() {
  owned_.clear();
  shared_.reset();
}

namespace {

Response WithBody(HttpStatus status, BodyBytes body, std::string_view content_type) {
  Response response(status, 11);
  response.set(beast_http::field::content_type, content_type);
  response.body() = std::move(body);
  response.prepare_payload();
  return response;
}

}  // namespace

Response MakeResponse(HttpStatus status, std::string body, std::string_view content_type) {
  return WithBody(status, BodyBytes(std::move(body)), content_type);
}

Response MakeSharedResponse(HttpStatus status, std::shared_ptr<const std::string> body,
                            std::string_view content_type) {
  return WithBody(status, BodyBytes::Shared(std::move(body)), content_type);
}

Response JsonResponse(HttpStatus status, const nlohmann::json& body) {
  return MakeResponse(status, body.dump(), "application/json");
}

Response RawJsonResponse(HttpStatus status, std::string json_bytes) {
  return MakeResponse(status, std::move(json_bytes), "application/json");
}

std::string_view HeaderValue(const Request& request, beast_http::field name) {
  const auto it = request.find(name);
  if (it == request.end()) return {};
  return std::string_view(it->value().data(), it->value().size());
}

std::string MediaType(const Request& request) {
  std::string_view value = HeaderValue(request, beast_http::field::content_type);
  value = value.substr(0, value.find(';'));
  std::string media(value);
  media.erase(std::remove_if(media.begin(), media.end(),
                             [](unsigned char c) { return std::isspace(c); }),
              media.end());
  std::transform(media.begin(), media.end(), media.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return media;
}

}  // namespace hevcal::http
