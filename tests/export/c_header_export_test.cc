// The typed .h/.c pair compiled by the C compiler (cc -std=c99 -pedantic -Wall -Wextra
// -Werror) and by the C++ compiler (c++ -std=c++17, the same flags), linked with a tiny
// program that prints every array; the printed values are compared with the schedule JSON
// (CONTRACT.md) of the same schedule.
#include <algorithm>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "tests/testing/require.h"

#include "server/codec/schedule_json.h"
#include "tests/export/export_checks.h"
#include "tests/export/export_fixtures.h"

namespace hevcal::exports {
namespace {

using testing::DemoSchedule;
using testing::HandSchedule;
using testing::MakeExport;

// Compiles and runs the pair of `c` (tests/export/export_checks.h); returns the output lines.
std::vector<std::string> CompileAndRun(const CalibrationExport& c, const std::string& scratch, bool cplusplus = false) {
  auto header = Export(c, ExportFormat::kCHeader);
  auto source = Export(c, ExportFormat::kCSource);
  EXPECT_TRUE(header.ok()) << header.status().ToString();
  EXPECT_TRUE(source.ok()) << source.status().ToString();
  return header.ok() && source.ok() ? testing::CompileAndRunC(*header, *source, c, scratch, cplusplus)
                                    : std::vector<std::string>{};
}

class CHeaderExport : public ::testing::Test {
 protected:
  void SetUp() override {
    HEVCAL_SKIP_OR_FAIL_UNLESS(testing::HaveTool("cc"), "no C compiler (cc) on this machine");
  }
};

TEST_F(CHeaderExport, HandScheduleCompilesAsC99AndPrintsTheJsonValues) {
  for (bool soc_dependent : {false, true}) {
    const CalibrationExport c = MakeExport(HandSchedule(soc_dependent));
    testing::CheckCHeaderOutput(CompileAndRun(c, soc_dependent ? "h_hand_3d" : "h_hand_2d"), c);
  }
}

TEST_F(CHeaderExport, HandScheduleCompilesAsCxx17AndPrintsTheJsonValues) {
  HEVCAL_SKIP_OR_FAIL_UNLESS(testing::HaveTool("c++"), "no C++ compiler (c++) on this machine");
  const CalibrationExport c = MakeExport(HandSchedule(true));
  testing::CheckCHeaderOutput(CompileAndRun(c, "h_hand_cxx", true), c);
}

TEST_F(CHeaderExport, HeaderDeclaresAndTheSourceDefinesEachTableOnce) {
  const CalibrationExport c = MakeExport(HandSchedule(true));
  auto header = Export(c, ExportFormat::kCHeader);
  auto source = Export(c, ExportFormat::kCSource);
  ASSERT_TRUE(header.ok() && source.ok());
  EXPECT_NE(header->find("extern const double hevcal_upshift_kph[HEVCAL_NUM_SOC][HEVCAL_NUM_PAIRS][HEVCAL_NUM_APP];"),
            std::string::npos);
  EXPECT_NE(header->find("extern const uint8_t hevcal_gear_map["), std::string::npos);
  EXPECT_EQ(header->find("static"), std::string::npos);  // nothing copied into every includer
  EXPECT_EQ(header->find("= {"), std::string::npos);
  EXPECT_NE(source->find("#include \"p3-demo_v3.h\""), std::string::npos);
  EXPECT_NE(source->find("const double hevcal_upshift_kph[HEVCAL_NUM_SOC][HEVCAL_NUM_PAIRS][HEVCAL_NUM_APP] ="),
            std::string::npos);
}

TEST_F(CHeaderExport, IncludeGuardIsALegalIdentifierForAnyName) {
  CalibrationExport c = MakeExport(HandSchedule(false), "--3 speed..demo");
  auto header = Export(c, ExportFormat::kCHeader);
  ASSERT_TRUE(header.ok());
  EXPECT_NE(header->find("#ifndef HEVCAL_CALIBRATION_3_SPEED_DEMO_H_\n"), std::string::npos) << header->substr(0, 2000);
  const size_t guard = header->find("#ifndef ");
  const std::string line = header->substr(guard, header->find('\n', guard) - guard);
  EXPECT_EQ(line.find("__"), std::string::npos) << line;
}

TEST_F(CHeaderExport, GeneratedDemoSchedulesCompileAndPrintTheJsonValues) {
  for (bool soc_dependent : {false, true}) {
    const CalibrationExport c = MakeExport(DemoSchedule(soc_dependent), "p3-camaro-demo");
    testing::CheckCHeaderOutput(CompileAndRun(c, soc_dependent ? "h_demo_3d" : "h_demo_2d"), c);
  }
}

TEST_F(CHeaderExport, DocumentsTheSentinelInItsHeaderComment) {
  auto header = Export(MakeExport(HandSchedule(false)), ExportFormat::kCHeader);
  ASSERT_TRUE(header.ok());
  EXPECT_EQ(header->rfind("/*", 0), 0u);
  EXPECT_NE(header->find("HEVCAL_NEVER_SHIFT_KPH stands for JSON null"), std::string::npos);
  EXPECT_NE(header->find("#define HEVCAL_NEVER_SHIFT_KPH 999.0"), std::string::npos);
  EXPECT_NE(header->find("#ifndef HEVCAL_CALIBRATION_P3_DEMO_H_"), std::string::npos);
}

}  // namespace
}  // namespace hevcal::exports
