// `hevcal export` (build/hevcal or the binary of this build tree, HEVCAL_BINARY_DIR)
// writes the same bytes as Export() of the same calibration, to --out or stdout, and
// reports bad input as "FILE: /field: reason" with exit status 2.
#include <filesystem>

#include <gtest/gtest.h>

#include "tests/testing/require.h"

#include "server/codec/calibration_json.h"
#include "server/codec/label_profile_json.h"
#include "server/codec/schedule_json.h"
#include "server/export/export_input.h"
#include "tests/export/export_fixtures.h"

namespace hevcal::exports {
namespace {

using testing::HandSchedule;

class ExportCli : public ::testing::Test {
 protected:
  void SetUp() override {
    binary_ = std::filesystem::path(HEVCAL_BINARY_DIR) / "hevcal";
    HEVCAL_SKIP_OR_FAIL_UNLESS(std::filesystem::exists(binary_), binary_ << " is not built");
    // One folder per test: ctest runs the tests of this fixture in parallel.
    dir_ = testing::ScratchDir(std::string("cli_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    document_ = codec::ScheduleToJson(HandSchedule(true), {{"weight_efficiency", 0.5}, {"hysteresis_kph", 5}},
                                      {{"vehicle", {{"name", "p3-camaro-demo"}, {"version", 1}}}});
    input_ = dir_ / "p3-demo.json";
    testing::WriteText(input_, document_.dump(1) + "\n");
  }

  std::filesystem::path binary_, dir_, input_;
  nlohmann::json document_;
};

TEST_F(ExportCli, WritesTheSameBytesAsExportForEveryFormat) {
  auto calibration = CalibrationExportFromJson(document_, "p3-demo", 0);
  ASSERT_TRUE(calibration.ok()) << calibration.status().ToString();
  for (const char* name : {"json", "csv", "csv-sections", "m", "h", "c", "dcm", "cdfx", "a2l"}) {
    const ExportFormat format = *ParseExportFormat(name);
    auto expected = Export(*calibration, format);
    ASSERT_TRUE(expected.ok());
    const auto out = dir_ / FileName("p3-demo", 0, format);
    const auto run = testing::RunCommand(binary_.string() + " export --calibration " + input_.string() + " --format " +
                                         name + " --out " + out.string());
    ASSERT_EQ(run.status, 0) << run.output;
    EXPECT_EQ(hevcal::testing::ReadFile(out.string()), *expected) << name;
  }
}

TEST_F(ExportCli, WritesToStdoutWithoutOut) {
  auto calibration = CalibrationExportFromJson(document_, "p3-demo", 0);
  ASSERT_TRUE(calibration.ok());
  const auto run = testing::RunCommand("(" + binary_.string() + " export --calibration " + input_.string() +
                                       " --format dcm 2>/dev/null)");
  ASSERT_EQ(run.status, 0);
  EXPECT_EQ(run.output, *Export(*calibration, ExportFormat::kDcm));
}

TEST_F(ExportCli, NameAndVersionReproduceAStoredVersionsExport) {
  // A calibration JSON names itself; --version gives the stored version.
  Calibration cal;
  cal.name = "p3-demo";
  cal.schedule = HandSchedule(false);
  const nlohmann::json doc = codec::CalibrationToJson(cal, {{"vehicle", {{"name", "p3-camaro-demo"}, {"version", 1}}}});
  const auto path = dir_ / "downloaded.json";
  testing::WriteText(path, doc.dump());
  auto expected = CalibrationExportFromJson(doc, "", 3);
  ASSERT_TRUE(expected.ok());
  const auto out = dir_ / "p3-demo_v3.dcm";
  auto run = testing::RunCommand(binary_.string() + " export --calibration " + path.string() +
                                 " --format dcm --version 3 --out " + out.string());
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_EQ(hevcal::testing::ReadFile(out.string()), *Export(*expected, ExportFormat::kDcm));
  // --name renames it.
  auto renamed = CalibrationExportFromJson(doc, "other", 0);
  ASSERT_TRUE(renamed.ok());
  run = testing::RunCommand(binary_.string() + " export --calibration " + path.string() +
                            " --format h --name other --out " + out.string());
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_EQ(hevcal::testing::ReadFile(out.string()), *Export(*renamed, ExportFormat::kCHeader));
}

TEST_F(ExportCli, ProfileAndPrecisionGiveTheLibrarysBytesAndProfileErrorsNameTheProfile) {
  auto calibration = CalibrationExportFromJson(document_, "p3-demo", 0);
  ASSERT_TRUE(calibration.ok());
  const nlohmann::json profile_json = {
      {"kind", "label_profile"},
      {"name", "tcu"},
      {"tables", {{"upshift", {{"label", "Up{from}{to}{layer}"}, {"type", "UWORD"}, {"conversion", {{"factor", 0.1}}}}}}}};
  const auto profile_path = dir_ / "tcu.json";
  testing::WriteText(profile_path, profile_json.dump());
  auto profile = codec::LabelProfileFromJson(profile_json);
  ASSERT_TRUE(profile.ok()) << profile.status().ToString();
  ExportOptions options;
  options.profile = &*profile;
  options.precision = codec::Precision::kFull;
  for (const char* name : {"a2l", "dcm", "c"}) {
    const auto out = dir_ / (std::string("p.") + name);
    const auto run = testing::RunCommand(binary_.string() + " export --calibration " + input_.string() + " --format " +
                                         name + " --profile " + profile_path.string() + " --precision full --out " +
                                         out.string());
    ASSERT_EQ(run.status, 0) << run.output;
    EXPECT_EQ(hevcal::testing::ReadFile(out.string()), *Export(*calibration, *ParseExportFormat(name), options)) << name;
  }
  // 999 km/h (never shifts) needs raw 9990 at factor 0.1: fine; at 0.01 it does not fit UWORD.
  nlohmann::json tight = profile_json;
  tight["tables"]["upshift"]["conversion"]["factor"] = 0.01;
  testing::WriteText(profile_path, tight.dump());
  auto run = testing::RunCommand(binary_.string() + " export --calibration " + input_.string() +
                                 " --format dcm --profile " + profile_path.string());
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.output.rfind(profile_path.string() + ": /tables/upshift: ", 0), 0u) << run.output;
  tight["tables"]["upshift"]["label"] = "Up";
  testing::WriteText(profile_path, tight.dump());
  run = testing::RunCommand(binary_.string() + " export --calibration " + input_.string() + " --format dcm --profile " +
                            profile_path.string());
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.output.rfind(profile_path.string() + ": /tables/upshift/label: ", 0), 0u) << run.output;
}

TEST_F(ExportCli, ReadsTheVersionBodyOfTheApiWithItsReleaseHistory) {
  const nlohmann::json body = {{"name", "p3-demo"},          {"version", 4},
                               {"state", "released"},        {"created_by", "eng"},
                               {"created_at", "2026-01-01T00:00:00.000Z"}, {"note", nullptr},
                               {"released_by", "rel"},       {"released_at", "2026-01-02T00:00:00.000Z"},
                               {"release_note", "dyno ok"},  {"calibration", document_}};
  const auto path = dir_ / "v4.json";
  testing::WriteText(path, body.dump());
  const auto run = testing::RunCommand("(" + binary_.string() + " export --calibration " + path.string() +
                                       " --format cdfx 2>&1)");
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("<STATE>released</STATE>"), std::string::npos);
  EXPECT_NE(run.output.find("<CSUS>rel</CSUS>"), std::string::npos);
  EXPECT_NE(run.output.find("<P>dyno ok</P>"), std::string::npos);
  EXPECT_NE(run.output.find("<LONG-NAME>p3-demo v4</LONG-NAME>"), std::string::npos);
}

TEST_F(ExportCli, BadInputExitsTwoNamingFileAndField) {
  nlohmann::json bad = document_;
  bad["gear_map"][1][2][3] = 0;
  const auto bad_path = dir_ / "bad.json";
  testing::WriteText(bad_path, bad.dump());
  auto run = testing::RunCommand(binary_.string() + " export --calibration " + bad_path.string() + " --format h");
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.output.rfind(bad_path.string() + ": /gear_map/1/2/3: ", 0), 0u) << run.output;

  run = testing::RunCommand(binary_.string() + " export --calibration " + input_.string() + " --format xls");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.output.find("xls"), std::string::npos) << run.output;

  run = testing::RunCommand(binary_.string() + " export --calibration " + input_.string() + " --format h --version x");
  EXPECT_EQ(run.status, 2);

  run = testing::RunCommand(binary_.string() + " export --format dcm");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.output.find("calibration"), std::string::npos) << run.output;
}

}  // namespace
}  // namespace hevcal::exports
