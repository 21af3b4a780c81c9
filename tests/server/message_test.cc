#include "server/http/message.h"

#include <memory>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace hevcal::http {
namespace {

std::string Serialized(const Response& response) {
  std::ostringstream out;
  out << response;
  return out.str();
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
