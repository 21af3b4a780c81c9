// The HTTP message types of the server and small helpers to build responses.
//
// A Response's body is a BodyBytes: bytes the response owns, or immutable bytes shared
// with a cache (BodyBytes::Shared), which are written to the socket from where they are,
// without a per-response copy. BodyBytes is thread-compatible; the shared bytes must not
// change while referenced. The free functions are thread-safe.
#ifndef HEVCAL_SERVER_HTTP_MESSAGE_H_
#define HEVCAL_SERVER_HTTP_MESSAGE_H_

#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>

#include <boost/asio/buffer.hpp>
#include <boost/beast/http.hpp>
#include <boost/optional.hpp>
#include <nlohmann/json.hpp>

namespace hevcal::http {

namespace beast_http = boost::beast::http;

class BodyBytes {
 public:
  BodyBytes() = default;
  explicit BodyBytes(std::string owned) : owned_(std::move(owned)) {}
  // Refers to `bytes` (null: empty) instead of copying them.
  static BodyBytes Shared(std::shared_ptr<const std::string> bytes);

  std::string_view view() const { return shared_ ? std::string_view(*shared_) : std::string_view(owned_); }
  std::size_t size() const { return view().size(); }
  bool empty() const { return view().empty(); }
  void clear();
  // True when the bytes are shared, not owned.
  bool is_shared() const { return shared_ != nullptr; }

  friend bool operator==(const BodyBytes& a, std::string_view b) { return a.view() == b; }
  friend std::ostream& operator<<(std::ostream& out, const BodyBytes& body) { return out << body.view(); }

 private:
  std::string owned_;
  std::shared_ptr<const std::string> shared_;
};

// A Beast body (serialization only) whose value is a BodyBytes; the writer yields one
// buffer over the bytes.
struct BytesBody {
  using value_type = BodyBytes;

  static std::uint64_t size(const value_type& body) { return body.size(); }

  class writer {
   public:
    using const_buffers_type = boost::asio::const_buffer;

    template <bool kIsRequest, class Fields>
    writer(const beast_http::header<kIsRequest, Fields>&, const value_type& body) : body_(body) {}

    void init(boost::beast::error_code& ec) { ec = {}; }

    boost::optional<std::pair<const_buffers_type, bool>> get(boost::beast::error_code& ec) {
      ec = {};
      const std::string_view bytes = body_.view();
      if (bytes.empty()) return boost::none;
      return std::make_pair(const_buffers_type(bytes.data(), bytes.size()), false);
    }

   private:
    const value_type& body_;
  };
};

using Request = beast_http::request<beast_http::string_body>;
using Response = beast_http::response<BytesBody>;
using Verb = beast_http::verb;
using HttpStatus = beast_http::status;

// A response with `body` and Content-Type `content_type`.
Response MakeResponse(HttpStatus status, std::string body, std::string_view content_type);
// The same with shared immutable bytes (not copied).
Response MakeSharedResponse(HttpStatus status, std::shared_ptr<const std::string> body,
                            std::string_view content_type);
// application/json, the body dumped compactly; invalid UTF-8 in its strings is written as
// U+FFFD (never an exception).
Response JsonResponse(HttpStatus status, const nlohmann::json& body);
// application/json from bytes that already are JSON (e.g. stored canonical content).
Response RawJsonResponse(HttpStatus status, std::string json_bytes);

// The quality value (0..1) that Accept-Encoding header value `header` gives content coding
// `coding` ("gzip", "identity"; RFC 9110 section 12.5.3): the coding's own entry, else
// that of "*", else 1 for identity and 0 for the rest. Names compare case-insensitively,
// "x-gzip" counts as "gzip", and a malformed q gives 0. An empty header (or none) accepts
// identity only.
double AcceptEncodingQuality(std::string_view header, std::string_view coding);

// The value of header `name`, or empty.
std::string_view HeaderValue(const Request& request, beast_http::field name);
// The media type of Content-Type without parameters, lower-cased ("multipart/form-data").
std::string MediaType(const Request& request);

}  // namespace hevcal::http

#endif  // HEVCAL_SERVER_HTTP_MESSAGE_H_
