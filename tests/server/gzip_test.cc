#include "server/util/gzip.h"

#include <string>

#include <gtest/gtest.h>

namespace hevcal::util {
namespace {

TEST(Gzip, RoundTripsAndCompressesText) {
  std::string text;
  for (int i = 0; i < 5000; ++i) text += "GEAR_MAP_SOC30 " + std::to_string(i % 8) + "\n";
  const Result<std::string> gzip = GzipCompress(text);
  ASSERT_TRUE(gzip.ok()) << gzip.status().ToString();
  EXPECT_LT(gzip->size(), text.size() / 10);
  // The gzip magic, deflate.
  ASSERT_GE(gzip->size(), 18u);
  EXPECT_EQ(static_cast<unsigned char>((*gzip)[0]), 0x1f);
  EXPECT_EQ(static_cast<unsigned char>((*gzip)[1]), 0x8b);
  EXPECT_EQ((*gzip)[2], 8);
  const Result<std::string> back = GzipDecompress(*gzip);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(*back, text);
}

TEST(Gzip, EmptyAndBinaryInput) {
  const Result<std::string> empty = GzipCompress("");
  ASSERT_TRUE(empty.ok());
  EXPECT_EQ(*GzipDecompress(*empty), "");
  std::string binary;
  for (int i = 0; i < 70000; ++i) binary.push_back(static_cast<char>((i * 7919) % 251));
  EXPECT_EQ(*GzipDecompress(*GzipCompress(binary)), binary);
}

TEST(Gzip, ConcatenatedMembersDecompressToTheConcatenation) {
  EXPECT_EQ(*GzipDecompress(*GzipCompress("first ") + *GzipCompress("second")), "first second");
}

TEST(Gzip, RejectsTruncatedCorruptAndOversizedInput) {
  const std::string gzip = *GzipCompress(std::string(100000, 'a'));
  EXPECT_FALSE(GzipDecompress(gzip.substr(0, gzip.size() - 5)).ok());
  EXPECT_FALSE(GzipDecompress("not gzip at all").ok());
  std::string corrupt = gzip;
  corrupt[corrupt.size() - 2] ^= 0x55;  // the length in the trailer
  EXPECT_FALSE(GzipDecompress(corrupt).ok());
  const Result<std::string> limited = GzipDecompress(gzip, 1000);
  ASSERT_FALSE(limited.ok());
  EXPECT_EQ(limited.status().code(), StatusCode::kResourceExhausted);
}

}  // namespace
}  // namespace hevcal::util
