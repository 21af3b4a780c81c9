// The MDF4 reader on files assembled field by field from the ASAM MDF 4.1 block layouts.
#include "server/mdf4/mdf4_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "tests/mdf4/spec_bytes.h"

namespace hevcal::mdf4 {
namespace {

using ::testing::HasSubstr;
using testing::Be;
using testing::Bits;
using testing::F64;
using testing::Le;
using testing::SpecFile;
using Cn = SpecFile::Cn;

std::string HexOf(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "0x%llx", static_cast<unsigned long long>(v));
  return buf;
}

// One sorted group: HD → DG → CG with the given CNs; the records are attached by the test.
struct OneGroup {
  SpecFile f;
  uint64_t hd = 0, dg = 0, cg = 0;
  OneGroup(uint64_t cycles, uint32_t data_bytes, uint32_t inval_bytes = 0, uint8_t rec_id = 0) {
    hd = f.Hd(1'600'000'000'000'000'000ull);
    dg = f.Dg(rec_id);
    cg = f.Cg(cycles, data_bytes, inval_bytes);
    f.SetLink(hd, 0, dg);
    f.SetLink(dg, 1, cg);
  }
  void Channels(const std::vector<Cn>& cns) {
    std::vector<uint64_t> at;
    for (const Cn& c : cns) at.push_back(f.AddCn(c));
    f.Chain(cg, at);
  }
  void Data(uint64_t block) { f.SetLink(dg, 2, block); }
};

Cn TimeF64(uint32_t byte_offset = 0) {
  Cn c;
  c.name = "time";
  c.type = 2;  // master
  c.sync = 1;  // time
  c.data_type = 4;
  c.byte_offset = byte_offset;
  c.bit_count = 64;
  return c;
}

const Channel& Get(const File& file, const std::string& name) {
  auto found = file.Find(name);
  EXPECT_TRUE(found.ok()) << found.status().ToString();
  static const Channel kNone;
  return found.ok() && found->channel != nullptr ? *found->channel : kNone;
}

TEST(Mdf4Reader, FloatChannelsInOneDtWithUnitsAndComments) {
  // Record: time f64 @0, speed f32 @8, soc f64 @12 → 20 bytes.
  OneGroup g(3, 20);
  Cn speed{.name = "VehSpd", .data_type = 4, .byte_offset = 8, .bit_count = 32};
  speed.unit = g.f.Tx("km/h");
  speed.comment = g.f.Md("<CNcomment><TX>vehicle speed &amp; more</TX></CNcomment>");
  Cn soc{.name = "SOC", .data_type = 4, .byte_offset = 12, .bit_count = 64};
  soc.unit = g.f.Md("<CNunit><TX>%</TX></CNunit>");
  g.Channels({TimeF64(), speed, soc});
  std::string records;
  for (int i = 0; i < 3; ++i) {
    F64(&records, 0.1 * i);
    Le(&records, Bits(static_cast<float>(10.5 * i)), 4);
    F64(&records, 35.0 + i);
  }
  g.Data(g.f.Block("DT", {}, records));

  auto file = ParseMdf4(g.f.bytes);
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  EXPECT_EQ(file->version, 410);
  EXPECT_EQ(file->program, "spectest");
  EXPECT_EQ(file->start_time_ns, 1'600'000'000'000'000'000ull);
  ASSERT_EQ(file->groups.size(), 1u);
  const ChannelGroup& group = file->groups[0];
  EXPECT_EQ(group.master_name, "time");
  EXPECT_EQ(group.time_s, (std::vector<double>{0.0, 0.1, 0.2}));
  const Channel& v = Get(*file, "VehSpd");
  EXPECT_EQ(v.unit, "km/h");
  EXPECT_EQ(v.comment, "vehicle speed & more");
  EXPECT_EQ(v.values, (std::vector<double>{0.0, 10.5, 21.0}));
  EXPECT_EQ(Get(*file, "SOC").unit, "%");
  EXPECT_EQ(Get(*file, "soc").values[2], 37.0);  // case-insensitive lookup
  auto master = file->Find("time");
  ASSERT_TRUE(master.ok());
  EXPECT_EQ(master->channel, nullptr);
}

TEST(Mdf4Reader, IntegersWithLinearConversionAndBitFields) {
  // Record (8 bytes): time u32 with linear 1e-3 s @0; coolant u16 raw·0.1 − 40 °C @4;
  // gear: 4 bits at bit offset 4 of byte 6; flag: 1 bit at bit 0 of byte 6;
  // torque: int16 made of 12 bits at bit offset 2 spanning bytes 6-7 (signed).
  OneGroup g(2, 8);
  Cn time{.name = "t", .type = 2, .sync = 1, .data_type = 0, .byte_offset = 0, .bit_count = 32};
  time.cc = g.f.Cc(1, {0.0, 1e-3});
  Cn coolant{.name = "TCool", .data_type = 0, .byte_offset = 4, .bit_count = 16};
  coolant.cc = g.f.Cc(1, {-40.0, 0.1}, g.f.Tx("degC"));  // unit from the CC
  Cn gear{.name = "Gear", .data_type = 0, .bit_offset = 4, .byte_offset = 6, .bit_count = 4};
  Cn flag{.name = "Flag", .data_type = 0, .bit_offset = 0, .byte_offset = 6, .bit_count = 1};
  Cn torque{.name = "Trq", .data_type = 2, .bit_offset = 2, .byte_offset = 6, .bit_count = 12};
  g.Channels({time, coolant, gear, flag, torque});
  std::string records;
  auto record = [&](uint32_t t_ms, uint16_t raw_cool, uint16_t bits67) {
    Le(&records, t_ms, 4);
    Le(&records, raw_cool, 2);
    Le(&records, bits67, 2);
  };
  // bits 6-7 as a 16-bit LE word: flag = bit 0, gear = bits 4-7, torque = bits 2-13.
  const uint16_t w0 = static_cast<uint16_t>((5u << 4) | 1u);               // gear 5, flag 1, torque raw 0x014
  const int16_t torque1 = -100;                                          // 12-bit two's complement
  const uint16_t w1 = static_cast<uint16_t>(((static_cast<uint16_t>(torque1) & 0xfff) << 2));
  record(1000, 600, w0);
  record(1250, 1400, w1);
  g.Data(g.f.Block("DT", {}, records));

  auto file = ParseMdf4(g.f.bytes);
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  EXPECT_EQ(file->groups[0].time_s, (std::vector<double>{1.0, 1.25}));
  const Channel& c = Get(*file, "TCool");
  EXPECT_EQ(c.unit, "degC");
  EXPECT_DOUBLE_EQ(c.values[0], 20.0);
  EXPECT_DOUBLE_EQ(c.values[1], 100.0);
  EXPECT_EQ(Get(*file, "Gear").values[0], 5.0);
  EXPECT_EQ(Get(*file, "Flag").values[0], 1.0);
  EXPECT_EQ(Get(*file, "Flag").values[1], 0.0);
  EXPECT_EQ(Get(*file, "Trq").values[0], static_cast<double>((w0 >> 2) & 0xfff));
  EXPECT_EQ(Get(*file, "Trq").values[1], -100.0);
}

TEST(Mdf4Reader, BigEndianIntegersFloatsAndBitFields) {
  // Record (23 bytes): time f64 BE @0, u16 BE @8, i32 BE @10, f32 BE @14, f64 LE @18... no:
  // time f64 BE @0, u16 BE @8, i32 BE @10, f32 BE @14, 10-bit BE field at bit offset 3 of
  // bytes 18-19, u24 BE @20.
  OneGroup g(2, 23);
  Cn time = TimeF64();
  time.data_type = 5;
  Cn u16{.name = "u16", .data_type = 1, .byte_offset = 8, .bit_count = 16};
  Cn i32{.name = "i32", .data_type = 3, .byte_offset = 10, .bit_count = 32};
  Cn f32{.name = "f32", .data_type = 5, .byte_offset = 14, .bit_count = 32};
  Cn field{.name = "field", .data_type = 1, .bit_offset = 3, .byte_offset = 18, .bit_count = 10};
  Cn u24{.name = "u24", .data_type = 1, .byte_offset = 20, .bit_count = 24};
  g.Channels({time, u16, i32, f32, field, u24});
  std::string records;
  for (int i = 0; i < 2; ++i) {
    Be(&records, Bits(0.5 * i), 8);
    Be(&records, 0x1234 + i, 2);
    Be(&records, static_cast<uint32_t>(-70000 - i), 4);
    Be(&records, Bits(static_cast<float>(-2.5f * (i + 1))), 4);
    Be(&records, static_cast<uint16_t>((0x2a5 + i) << 3), 2);  // the 16-bit BE word holds value << 3
    Be(&records, 0xabcdef + i, 3);
  }
  g.Data(g.f.Block("DT", {}, records));
  auto file = ParseMdf4(g.f.bytes);
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  EXPECT_EQ(file->groups[0].time_s[1], 0.5);
  EXPECT_EQ(Get(*file, "u16").values[1], 0x1235);
  EXPECT_EQ(Get(*file, "i32").values[0], -70000);
  EXPECT_EQ(Get(*file, "i32").values[1], -70001);
  EXPECT_EQ(Get(*file, "f32").values[1], -5.0);
  EXPECT_EQ(Get(*file, "field").values[0], 0x2a5);
  EXPECT_EQ(Get(*file, "u24").values[1], 0xabcdf0);
}

TEST(Mdf4Reader, InvalidationBitsMarkSamples) {
  // Record: time f64 @0, value i8 @8, then 1 invalidation byte; value invalid when bit 3 set.
  OneGroup g(3, 9, 1);
  Cn v{.name = "v", .data_type = 2, .byte_offset = 8, .bit_count = 8, .flags = 2, .inval_pos = 3};
  Cn all{.name = "dead", .data_type = 2, .byte_offset = 8, .bit_count = 8, .flags = 1};
  g.Channels({TimeF64(), v, all});
  std::string records;
  for (int i = 0; i < 3; ++i) {
    F64(&records, i);
    Le(&records, static_cast<uint8_t>(-5 + i), 1);
    Le(&records, i == 1 ? 0x08 : 0x00, 1);
  }
  g.Data(g.f.Block("DT", {}, records));
  auto file = ParseMdf4(g.f.bytes);
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  const Channel& c = Get(*file, "v");
  EXPECT_EQ(c.values[0], -5);
  EXPECT_TRUE(c.valid(0));
  EXPECT_FALSE(c.valid(1));
  EXPECT_TRUE(c.valid(2));
  EXPECT_FALSE(Get(*file, "dead").valid(0));
}

TEST(Mdf4Reader, VirtualMasterAndRecordIdPrefix) {
  // A virtual master (the record index at 10 Hz: t = 0.1·i + 5) and 1-byte record IDs.
  OneGroup g(4, 2, 0, /*rec_id=*/1);
  Cn t{.name = "t", .type = 3, .sync = 1, .data_type = 0, .bit_count = 0};
  t.cc = g.f.Cc(1, {5.0, 0.1});
  Cn rpm{.name = "nmot\\ETKC:1", .data_type = 0, .byte_offset = 0, .bit_count = 16};
  g.Channels({t, rpm});
  std::string records;
  for (int i = 0; i < 4; ++i) {
    Le(&records, 7, 1);  // record ID
    Le(&records, 800 + 100 * i, 2);
  }
  g.Data(g.f.Block("DT", {}, records));
  auto file = ParseMdf4(g.f.bytes);
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  EXPECT_NEAR(file->groups[0].time_s[3], 5.3, 1e-12);
  EXPECT_EQ(Get(*file, "nmot").values[3], 1100);  // the name before INCA's '\'
}

TEST(Mdf4Reader, DataListOfDtBlocksWithARecordSplitAcrossBlocks) {
  OneGroup g(3, 16);
  Cn v{.name = "v", .data_type = 4, .byte_offset = 8, .bit_count = 64};
  g.Channels({TimeF64(), v});
  std::string records;
  for (int i = 0; i < 3; ++i) {
    F64(&records, i);
    F64(&records, 100.0 + i);
  }
  const uint64_t dt1 = g.f.Block("DT", {}, records.substr(0, 20));
  const uint64_t dt2 = g.f.Block("DT", {}, records.substr(20));
  g.Data(g.f.Dl({dt1, dt2}, {0, 20}));
  auto file = ParseMdf4(g.f.bytes);
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  EXPECT_EQ(Get(*file, "v").values, (std::vector<double>{100, 101, 102}));
}

std::string TenRecords(int n) {
  std::string records;
  for (int i = 0; i < n; ++i) {
    F64(&records, 0.1 * i);
    Le(&records, 1000 + 7 * i, 2);
    Le(&records, Bits(static_cast<float>(i) * 0.25f), 4);
  }
  return records;
}

void ExpectTenRecords(const File& file, int n) {
  ASSERT_EQ(file.groups.size(), 1u);
  ASSERT_EQ(file.groups[0].time_s.size(), static_cast<size_t>(n));
  const Channel& a = Get(file, "a");
  const Channel& b = Get(file, "b");
  for (int i = 0; i < n; ++i) {
    EXPECT_DOUBLE_EQ(file.groups[0].time_s[static_cast<size_t>(i)], 0.1 * i);
    EXPECT_EQ(a.values[static_cast<size_t>(i)], 1000 + 7 * i);
    EXPECT_EQ(b.values[static_cast<size_t>(i)], i * 0.25);
  }
}

OneGroup TenRecordGroup(int n) {
  OneGroup g(static_cast<uint64_t>(n), 14);
  Cn a{.name = "a", .data_type = 0, .byte_offset = 8, .bit_count = 16};
  Cn b{.name = "b", .data_type = 4, .byte_offset = 10, .bit_count = 32};
  g.Channels({TimeF64(), a, b});
  return g;
}

TEST(Mdf4Reader, DzDeflateAsTheDataBlock) {
  OneGroup g = TenRecordGroup(10);
  g.Data(g.f.Dz(TenRecords(10), /*zip_type=*/0, 0));
  auto file = ParseMdf4(g.f.bytes);
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  ExpectTenRecords(*file, 10);
}

TEST(Mdf4Reader, DzRawDeflateStreamIsAcceptedToo) {
  OneGroup g = TenRecordGroup(10);
  g.Data(g.f.Dz(TenRecords(10), 0, 0, /*raw_deflate=*/true));
  auto file = ParseMdf4(g.f.bytes);
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  ExpectTenRecords(*file, 10);
}

TEST(Mdf4Reader, HlWithDlOfTransposedDzBlocks) {
  OneGroup g = TenRecordGroup(25);
  const std::string records = TenRecords(25);
  // Two DZ blocks (zip type 1, transposition over the 14-byte record), split mid-record,
  // plus a third whose zip parameter (8) leaves an untransposed tail.
  const uint64_t dz1 = g.f.Dz(records.substr(0, 140), 1, 14);
  const uint64_t dz2 = g.f.Dz(records.substr(140, 101), 1, 14);
  const uint64_t dz3 = g.f.Dz(records.substr(241), 1, 8);
  const uint64_t dl = g.f.Dl({dz1, dz2, dz3}, {0, 140, 241});
  g.Data(g.f.Hl(dl, 1));
  auto file = ParseMdf4(g.f.bytes);
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  ExpectTenRecords(*file, 25);
}

TEST(Mdf4Reader, ValueTableAndRationalConversions) {
  OneGroup g(3, 9);
  Cn interp{.name = "interp", .data_type = 0, .byte_offset = 8, .bit_count = 8};
  interp.cc = g.f.Cc(4, {0, 0, 10, 100, 20, 120});
  Cn nearest{.name = "nearest", .data_type = 0, .byte_offset = 8, .bit_count = 8};
  nearest.cc = g.f.Cc(5, {0, 0, 10, 100, 20, 120});
  Cn rational{.name = "rational", .data_type = 0, .byte_offset = 8, .bit_count = 8};
  rational.cc = g.f.Cc(2, {0, 2, 1, 0, 0, 4});  // (2x + 1) / 4
  Cn range{.name = "range", .data_type = 0, .byte_offset = 8, .bit_count = 8};
  range.cc = g.f.Cc(6, {0, 4, 1, 5, 14, 2, -1});
  g.Channels({TimeF64(), interp, nearest, rational, range});
  std::string records;
  for (int raw : {4, 15, 30}) {
    F64(&records, raw);
    Le(&records, raw, 1);
  }
  g.Data(g.f.Block("DT", {}, records));
  auto file = ParseMdf4(g.f.bytes);
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  EXPECT_EQ(Get(*file, "interp").values, (std::vector<double>{40, 110, 120}));
  EXPECT_EQ(Get(*file, "nearest").values, (std::vector<double>{0, 100, 120}));  // 15: tie → lower key
  EXPECT_EQ(Get(*file, "rational").values, (std::vector<double>{2.25, 7.75, 15.25}));
  EXPECT_EQ(Get(*file, "range").values, (std::vector<double>{1, -1, -1}));
}

TEST(Mdf4Reader, RefusesAnUnsortedFileNamingTheDataGroup) {
  SpecFile f;
  const uint64_t hd = f.Hd();
  const uint64_t dg = f.Dg(1);
  const uint64_t cg1 = f.Cg(1, 8, 0, 0, 1);
  const uint64_t cg2 = f.Cg(1, 8, 0, 0, 2);
  f.SetLink(hd, 0, dg);
  f.SetLink(dg, 1, cg1);
  f.SetLink(cg1, 0, cg2);
  f.Chain(cg1, {f.AddCn(TimeF64())});
  Cn x{.name = "x", .data_type = 4, .bit_count = 64};
  f.Chain(cg2, {f.AddCn(x)});
  auto file = ParseMdf4(f.bytes);
  ASSERT_FALSE(file.ok());
  EXPECT_EQ(file.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(file.status().message(), "DGBLOCK at " + HexOf(dg) +
                                         ": unsorted data group (2 channel groups share its records); sort the file "
                                         "first (e.g. asammdf or the MDF4 tools)");
}

TEST(Mdf4Reader, UnsupportedChannelsAreNamedWhenAskedFor) {
  OneGroup g(1, 16);
  Cn vlsd{.name = "Comment", .type = 1, .data_type = 7, .byte_offset = 8, .bit_count = 64};
  Cn text{.name = "Mode", .data_type = 0, .byte_offset = 8, .bit_count = 8};
  const uint64_t cc = g.f.Cc(7, {0, 1});
  text.cc = cc;
  Cn formula{.name = "Formula", .data_type = 0, .byte_offset = 8, .bit_count = 8};
  const uint64_t cc3 = g.f.Cc(3, {});
  formula.cc = cc3;
  Cn str{.name = "Str", .data_type = 6, .byte_offset = 8, .bit_count = 64};
  Cn ok{.name = "Ok", .data_type = 0, .byte_offset = 8, .bit_count = 8};
  g.Channels({TimeF64(), vlsd, text, formula, str, ok});
  std::string records;
  F64(&records, 0);
  F64(&records, 0);
  g.Data(g.f.Block("DT", {}, records));
  auto file = ParseMdf4(g.f.bytes);
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  EXPECT_TRUE(file->Find("Ok").ok());
  auto vlsd_found = file->Find("Comment");
  EXPECT_EQ(vlsd_found.status().code(), StatusCode::kNotFound);
  EXPECT_THAT(vlsd_found.status().message(), HasSubstr("CNBLOCK at 0x"));
  EXPECT_THAT(vlsd_found.status().message(), HasSubstr("(channel 'Comment'): VLSD channels (cn_type 1"));
  EXPECT_THAT(file->Find("Mode").status().message(),
              HasSubstr("CCBLOCK at " + HexOf(cc) + " (channel 'Mode'): conversion type 7"));
  EXPECT_THAT(file->Find("Formula").status().message(),
              HasSubstr("CCBLOCK at " + HexOf(cc3) + " (channel 'Formula'): algebraic"));
  EXPECT_THAT(file->Find("Str").status().message(), HasSubstr("data type 6 (a string (SBC)) is not numeric"));
  EXPECT_THAT(file->Find("nothing").status().message(), HasSubstr("no channel named 'nothing' (channels: Ok)"));
}

TEST(Mdf4Reader, RefusesCorruptOrForeignFiles) {
  EXPECT_THAT(ParseMdf4("hello").status().message(), HasSubstr("not an MDF file"));
  SpecFile mdf3("3.30    ", 330);
  mdf3.bytes.append(64, '\0');
  EXPECT_THAT(ParseMdf4(mdf3.bytes).status().message(), HasSubstr("IDBLOCK: MDF 3.30 files are not supported"));

  // A DT shorter than the cycle count says.
  OneGroup g(5, 8);
  g.Channels({TimeF64()});
  std::string records;
  F64(&records, 0);
  g.Data(g.f.Block("DT", {}, records));
  EXPECT_THAT(ParseMdf4(g.f.bytes).status().message(),
              HasSubstr("DGBLOCK at " + HexOf(g.dg) + ": its data holds 1 records of 8 bytes, CGBLOCK at " +
                        HexOf(g.cg) + " says 5"));

  // A link to something that is not the block it should be.
  OneGroup wrong(1, 8);
  wrong.Channels({TimeF64()});
  wrong.Data(wrong.cg);
  EXPECT_THAT(ParseMdf4(wrong.f.bytes).status().message(), HasSubstr("points at a ##CG block, expected ##DT"));

  // A truncated file.
  OneGroup cut(1, 8);
  cut.Channels({TimeF64()});
  std::string one;
  F64(&one, 0);
  cut.Data(cut.f.Block("DT", {}, one));
  std::string truncated = cut.f.bytes.substr(0, cut.f.bytes.size() - 4);
  EXPECT_THAT(ParseMdf4(truncated).status().message(), HasSubstr("runs past the end of the file"));

  // A DL that lists itself.
  OneGroup loop(0, 8);
  loop.Channels({TimeF64()});
  const uint64_t dl = loop.f.Dl({}, {});
  loop.f.SetLink(dl, 0, dl);
  loop.Data(dl);
  EXPECT_THAT(ParseMdf4(loop.f.bytes).status().message(), HasSubstr("DLBLOCK at " + HexOf(dl) + ": the block list loops"));

  // A DZ claiming an impossible original size.
  OneGroup bomb(1, 8);
  bomb.Channels({TimeF64()});
  const uint64_t dz = bomb.f.Dz(one, 0, 0);
  for (int i = 0; i < 8; ++i) bomb.f.bytes[dz + 24 + 8 + i] = static_cast<char>(i == 5 ? 1 : 0);  // 2^40 bytes
  bomb.Data(dz);
  EXPECT_THAT(ParseMdf4(bomb.f.bytes).status().message(), HasSubstr("is impossible for"));

  // An unfinished file other than stale cycle counters.
  SpecFile unfinished("4.10    ", 410, "UnFinMF ", 0x0004);
  unfinished.Hd();
  EXPECT_THAT(ParseMdf4(unfinished.bytes).status().message(), HasSubstr("the file is unfinished"));
}

TEST(Mdf4Reader, StaleCycleCountersOfAnUnfinishedFileComeFromTheDataSize) {
  SpecFile f("4.10    ", 410, "UnFinMF ", 0x0001);
  const uint64_t hd = f.Hd();
  const uint64_t dg = f.Dg();
  const uint64_t cg = f.Cg(0, 8);  // cycle count never updated
  f.SetLink(hd, 0, dg);
  f.SetLink(dg, 1, cg);
  f.Chain(cg, {f.AddCn(TimeF64())});
  std::string records;
  for (int i = 0; i < 4; ++i) F64(&records, i);
  f.SetLink(dg, 2, f.Block("DT", {}, records));
  auto file = ParseMdf4(f.bytes);
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  EXPECT_EQ(file->groups[0].time_s.size(), 4u);
}

TEST(Mdf4Reader, SurvivesEveryTruncationAndByteFlip) {
  OneGroup g = TenRecordGroup(6);
  const uint64_t dz = g.f.Dz(TenRecords(6), 1, 14);
  g.Data(g.f.Hl(g.f.Dl({dz}, {0}), 1));
  const std::string good = g.f.bytes;
  ASSERT_TRUE(ParseMdf4(good).ok());
  for (size_t n = 0; n < good.size(); ++n) {
    auto r = ParseMdf4(std::string_view(good).substr(0, n));
    if (r.ok()) {
      EXPECT_FALSE(r->groups.empty());
    }
  }
  for (size_t i = 0; i < good.size(); ++i) {
    for (unsigned char flip : {0x01, 0x80, 0xff}) {
      std::string bad = good;
      bad[i] = static_cast<char>(static_cast<unsigned char>(bad[i]) ^ flip);
      auto r = ParseMdf4(bad);
      if (!r.ok()) {
        EXPECT_FALSE(r.status().message().empty());
      }
    }
  }
}

}  // namespace
}  // namespace hevcal::mdf4
