#include "server/http/message.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <optional>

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
  // Invalid UTF-8 in a string (a value taken from a request that slipped past its checks)
  // becomes U+FFFD instead of an exception that would turn the answer into a 500, as in
  // problem responses.
  return MakeResponse(status, body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
                      "application/json");
}

Response RawJsonResponse(HttpStatus status, std::string json_bytes) {
  return MakeResponse(status, std::move(json_bytes), "application/json");
}

namespace {

std::string_view TrimSpace(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  return text;
}

bool EqualsIgnoreCase(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](unsigned char x, unsigned char y) {
           return std::tolower(x) == std::tolower(y);
         });
}

// The q of one Accept-Encoding element's parameters (";q=0.5"): 1 when absent, 0 when
// malformed or outside 0..1.
double ElementQuality(std::string_view parameters) {
  double quality = 1;
  while (!parameters.empty()) {
    const std::size_t semicolon = parameters.find(';');
    const std::string_view parameter = TrimSpace(parameters.substr(0, semicolon));
    if (parameter.size() >= 2 && (parameter[0] == 'q' || parameter[0] == 'Q') && parameter[1] == '=') {
      const std::string_view value = TrimSpace(parameter.substr(2));
      const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), quality);
      if (value.empty() || ec != std::errc() || end != value.data() + value.size() || !(quality >= 0 && quality <= 1)) {
        return 0;
      }
    }
    if (semicolon == std::string_view::npos) break;
    parameters.remove_prefix(semicolon + 1);
  }
  return quality;
}

}  // namespace

double AcceptEncodingQuality(std::string_view header, std::string_view coding) {
  const bool gzip = EqualsIgnoreCase(coding, "gzip");
  std::optional<double> own;
  std::optional<double> any;
  while (!header.empty()) {
    const std::size_t comma = header.find(',');
    const std::string_view element = header.substr(0, comma);
    const std::size_t semicolon = element.find(';');
    const std::string_view name = TrimSpace(element.substr(0, semicolon));
    const double quality =
        semicolon == std::string_view::npos ? 1.0 : ElementQuality(element.substr(semicolon + 1));
    if (EqualsIgnoreCase(name, coding) || (gzip && EqualsIgnoreCase(name, "x-gzip"))) {
      own = std::max(own.value_or(0), quality);
    } else if (name == "*") {
      any = quality;
    }
    if (comma == std::string_view::npos) break;
    header.remove_prefix(comma + 1);
  }
  if (own) return *own;
  if (any) return *any;
  return EqualsIgnoreCase(coding, "identity") ? 1.0 : 0.0;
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
