#include "server/http/message.h"

#include <memory>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace hevcal::http {
namespace {

TEST(AcceptEncodingQuality, NamesQualitiesAndTheWildcard) {
  EXPECT_EQ(AcceptEncodingQuality("", "gzip"), 0);
  EXPECT_EQ(AcceptEncodingQuality("", "identity"), 1);
  EXPECT_EQ(AcceptEncodingQuality("gzip", "gzip"), 1);
  EXPECT_EQ(AcceptEncodingQuality("Gzip", "gzip"), 1);
  EXPECT_EQ(AcceptEncodingQuality("x-gzip", "gzip"), 1);
  EXPECT_EQ(AcceptEncodingQuality("deflate, gzip;q=0.5", "gzip"), 0.5);
  EXPECT_EQ(AcceptEncodingQuality("gzip ; Q=0.25 , br", "gzip"), 0.25);
  EXPECT_EQ(AcceptEncodingQuality("gzip;q=0", "gzip"), 0);
  EXPECT_EQ(AcceptEncodingQuality("gzip;q=0.000", "gzip"), 0);
  EXPECT_EQ(AcceptEncodingQuality("br", "gzip"), 0);
  EXPECT_EQ(AcceptEncodingQuality("*", "gzip"), 1);
  EXPECT_EQ(AcceptEncodingQuality("*;q=0.3", "gzip"), 0.3);
  // The coding's own entry wins over "*", in either order.
  EXPECT_EQ(AcceptEncodingQuality("gzip;q=0, *", "gzip"), 0);
  EXPECT_EQ(AcceptEncodingQuality("*;q=0, gzip", "gzip"), 1);
  // identity is acceptable unless refused by name or by "*;q=0".
  EXPECT_EQ(AcceptEncodingQuality("gzip", "identity"), 1);
  EXPECT_EQ(AcceptEncodingQuality("gzip, identity;q=0", "identity"), 0);
  EXPECT_EQ(AcceptEncodingQuality("gzip, *;q=0", "identity"), 0);
  EXPECT_EQ(AcceptEncodingQuality("*;q=0, identity", "identity"), 1);
}

TEST(AcceptEncodingQuality, MalformedQualitiesRefuse) {
  for (const char* header : {"gzip;q=", "gzip;q=abc", "gzip;q=1.5", "gzip;q=-1", "gzip;q=0.5x"}) {
    EXPECT_EQ(AcceptEncodingQuality(header, "gzip"), 0) << header;
  }
}

std::string Serialized(const Response& response) {
  std::ostringstream out;
  out << response;
  return out.str();
}

// A string that is not UTF-8 (the OpenAPI document took one from a Host header: a 500)
// is written as U+FFFD; the body stays JSON.
TEST(JsonResponse, InvalidUtf8BecomesTheReplacementCharacterNotAnException) {
  const nlohmann::json body = {{"host", std::string("a\xe1\x87")}, {"ok", "é"}};
  Response r = JsonResponse(HttpStatus::ok, body);
  EXPECT_EQ(r.result(), HttpStatus::ok);
  const std::string text(r.body().view());
  ASSERT_TRUE(nlohmann::json::accept(text)) << text;
  const nlohmann::json back = nlohmann::json::parse(text);
  EXPECT_EQ(back["host"].get<std::string>().rfind("a\xEF\xBF\xBD", 0), 0u) << text;
  EXPECT_EQ(back["ok"], "é");
}

TEST(BytesBody, SharedBytesAreWrittenWithoutACopy) {
  auto bytes = std::make_shared<const std::string>(std::string(200000, 'x') + "end");
  const Response response = MakeSharedResponse(HttpStatus::ok, bytes, "text/plain");
  EXPECT_TRUE(response.body().is_shared());
  EXPECT_EQ(response.body().view().data(), bytes->data());
  EXPECT_EQ(response.body().size(), bytes->size());
  EXPECT_EQ(response[beast_http::field::content_length], std::to_string(bytes->size()));
  const std::string wire = Serialized(response);
  ASSERT_GT(wire.size(), bytes->size());
  EXPECT_EQ(wire.substr(wire.size() - bytes->size()), *bytes);
  EXPECT_EQ(bytes.use_count(), 2);
}

TEST(BytesBody, OwnedBytesAndClear) {
  Response response = MakeResponse(HttpStatus::ok, "hello", "text/plain");
  EXPECT_FALSE(response.body().is_shared());
  EXPECT_EQ(response.body(), "hello");
  EXPECT_TRUE(Serialized(response).ends_with("\r\n\r\nhello"));
  response.body().clear();
  EXPECT_TRUE(response.body().empty());

  auto bytes = std::make_shared<const std::string>("shared");
  Response shared = MakeSharedResponse(HttpStatus::ok, bytes, "text/plain");
  shared.body().clear();
  EXPECT_TRUE(shared.body().empty());
  EXPECT_EQ(bytes.use_count(), 1);
  EXPECT_TRUE(MakeSharedResponse(HttpStatus::ok, nullptr, "text/plain").body().empty());
}

}  // namespace
}  // namespace hevcal::http
