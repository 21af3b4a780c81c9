// The MDF 4.10 writer: its files read back by the reader, and their layout checked against
// the specification's fixed fields.
#include "server/mdf4/mdf4_writer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "server/mdf4/mdf4_reader.h"

namespace hevcal::mdf4 {
namespace {

using ::testing::HasSubstr;

uint64_t Le64(const std::string& s, size_t at) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(s[at + static_cast<size_t>(i)]);
  return v;
}

struct Table {
  std::vector<double> time_s;
  std::vector<WriteChannel> channels;
};

Table MakeTable(size_t n) {
  Table t;
  WriteChannel speed{"speed_kph", "km/h", "vehicle speed", {}};
  WriteChannel soc{"soc_pct", "%", "", {}};
  WriteChannel gear{"gear", "", "", {}};
  for (size_t i = 0; i < n; ++i) {
    t.time_s.push_back(0.1 * static_cast<double>(i));
    speed.values.push_back(50.0 + std::sin(0.01 * static_cast<double>(i)));
    soc.values.push_back(35.0 - 1e-4 * static_cast<double>(i));
    gear.values.push_back(static_cast<double>(1 + i % 8));
  }
  soc.values[n / 2] = std::nan("");  // NaN passes through unchanged
  t.channels = {speed, soc, gear};
  return t;
}

void ExpectSame(const Table& t, const File& f) {
  ASSERT_EQ(f.groups.size(), 1u);
  const ChannelGroup& g = f.groups[0];
  EXPECT_EQ(g.master_name, "time");
  EXPECT_EQ(g.time_s, t.time_s);
  ASSERT_EQ(g.channels.size(), t.channels.size());
  for (size_t c = 0; c < t.channels.size(); ++c) {
    EXPECT_EQ(g.channels[c].name, t.channels[c].name);
    EXPECT_EQ(g.channels[c].unit, t.channels[c].unit);
    EXPECT_EQ(g.channels[c].comment, t.channels[c].comment);
    ASSERT_EQ(g.channels[c].values.size(), t.channels[c].values.size());
    for (size_t i = 0; i < t.time_s.size(); ++i) {
      const double want = t.channels[c].values[i];
      const double got = g.channels[c].values[i];
      if (std::isnan(want)) {
        EXPECT_TRUE(std::isnan(got));
      } else {
        EXPECT_EQ(got, want);
      }
    }
  }
}

TEST(Mdf4Writer, UncompressedFileReadsBack) {
  const Table t = MakeTable(1000);
  WriteOptions o;
  o.comment = "run 12 <eec2>";
  o.start_time_ns = 1'700'000'000'000'000'000ull;
  auto bytes = WriteMdf4(t.time_s, t.channels, o);
  ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
  // IDBLOCK fields: id_file, id_vers, id_ver; the HD block follows at 64.
  EXPECT_EQ(bytes->substr(0, 16), "MDF     4.10    ");
  EXPECT_EQ(static_cast<unsigned char>((*bytes)[28]) | (static_cast<unsigned char>((*bytes)[29]) << 8), 410);
  EXPECT_EQ(bytes->substr(64, 4), "##HD");
  EXPECT_EQ(bytes->size() % 8, 0u);
  auto f = ParseMdf4(*bytes);
  ASSERT_TRUE(f.ok()) << f.status().ToString();
  EXPECT_EQ(f->version, 410);
  EXPECT_EQ(f->start_time_ns, o.start_time_ns);
  ExpectSame(t, *f);
}

TEST(Mdf4Writer, CompressedFileUsesHlDlAndTransposedDzBlocks) {
  const Table t = MakeTable(2500);
  WriteOptions o;
  o.compress = true;
  o.records_per_dz = 1000;
  auto bytes = WriteMdf4(t.time_s, t.channels, o);
  ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
  auto plain = WriteMdf4(t.time_s, t.channels);
  ASSERT_TRUE(plain.ok());
  EXPECT_LT(bytes->size(), plain->size() / 2);
  // Three DZ blocks of zip type 1 with the record size (4 doubles) as zip parameter.
  size_t dz_count = 0;
  for (size_t at = bytes->find("##DZ"); at != std::string::npos; at = bytes->find("##DZ", at + 4)) {
    ++dz_count;
    EXPECT_EQ(bytes->substr(at + 24, 2), "DT");
    EXPECT_EQ(static_cast<int>((*bytes)[at + 26]), 1);
    EXPECT_EQ(Le64(*bytes, at + 32), dz_count < 3 ? 32000u : 16000u);  // original data length
  }
  EXPECT_EQ(dz_count, 3u);
  EXPECT_NE(bytes->find("##HL"), std::string::npos);
  EXPECT_NE(bytes->find("##DL"), std::string::npos);
  auto f = ParseMdf4(*bytes);
  ASSERT_TRUE(f.ok()) << f.status().ToString();
  ExpectSame(t, *f);
}

TEST(Mdf4Writer, EmptyTableIsAValidFile) {
  auto bytes = WriteMdf4({}, std::vector<WriteChannel>{{"x", "V", "", {}}}, {});
  ASSERT_TRUE(bytes.ok());
  auto f = ParseMdf4(*bytes);
  ASSERT_TRUE(f.ok()) << f.status().ToString();
  EXPECT_TRUE(f->groups[0].time_s.empty());
}

TEST(Mdf4Writer, RefusesBadTables) {
  const std::vector<double> t{0, 1};
  EXPECT_THAT(WriteMdf4(t, std::vector<WriteChannel>{{"a", "", "", {1}}}).status().message(),
              HasSubstr("channel 'a' has 1 values for 2 time samples"));
  EXPECT_THAT(WriteMdf4(t, std::vector<WriteChannel>{{"a", "", "", {1, 2}}, {"a", "", "", {1, 2}}}).status().message(),
              HasSubstr("'a' is used twice"));
  EXPECT_THAT(WriteMdf4(t, std::vector<WriteChannel>{{"", "", "", {1, 2}}}).status().message(), HasSubstr("no name"));
  const std::vector<double> bad{0, INFINITY};
  EXPECT_THAT(WriteMdf4(bad, {}).status().message(), HasSubstr("time sample 1 is not finite"));
}

}  // namespace
}  // namespace hevcal::mdf4
