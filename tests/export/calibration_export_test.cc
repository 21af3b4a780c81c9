// Export(): formats, file names, validation, determinism, the json and csv formats, and
// the header comment every format opens with.
#include "server/export/calibration_export.h"

#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "server/codec/calibration_json.h"
#include "server/codec/schedule_json.h"
#include "server/export/export_input.h"
#include "tests/export/export_fixtures.h"

namespace hevcal::exports {
namespace {

using testing::DemoSchedule;
using testing::HandSchedule;
using testing::MakeExport;

constexpr const auto& kAll = kAllExportFormats;

TEST(ExportFormat, ParsesEveryNameAndRejectsOthers) {
  for (ExportFormat f : kAll) EXPECT_EQ(ParseExportFormat(ExportFormatName(f)), f);
  EXPECT_FALSE(ParseExportFormat("xml").has_value());
  EXPECT_FALSE(ParseExportFormat("DCM").has_value());
  EXPECT_EQ(ExportContentType(ExportFormat::kCdfx), "application/xml");
  EXPECT_EQ(ExportContentType(ExportFormat::kJson), "application/json");
}

TEST(FileName, CarriesNameVersionAndExtension) {
  EXPECT_EQ(FileName("p3-demo", 3, ExportFormat::kDcm), "p3-demo_v3.dcm");
  EXPECT_EQ(FileName("p3-demo", 3, ExportFormat::kCdfx), "p3-demo_v3.cdfx");
  EXPECT_EQ(FileName("p3 demo/x", 1, ExportFormat::kCsv), "p3_demo_x_v1.csv");
  // A MATLAB script name is an identifier.
  EXPECT_EQ(FileName("p3-demo", 3, ExportFormat::kMatlab), "p3_demo_v3.m");
  EXPECT_EQ(FileName("3-speed", 1, ExportFormat::kMatlab), "cal_3_speed_v1.m");
  EXPECT_EQ(FileName("", 2, ExportFormat::kCHeader), "calibration_v2.h");
}

TEST(Export, IsDeterministic) {
  for (bool soc_dependent : {false, true}) {
    const CalibrationExport c = MakeExport(HandSchedule(soc_dependent));
    for (ExportFormat f : kAll) {
      auto a = Export(c, f);
      auto b = Export(MakeExport(HandSchedule(soc_dependent)), f);
      ASSERT_TRUE(a.ok()) << a.status().ToString();
      ASSERT_TRUE(b.ok());
      EXPECT_EQ(*a, *b) << ExportFormatName(f);
    }
  }
}

TEST(Export, EveryCommentedFormatOpensWithTheHeader) {
  const CalibrationExport c = MakeExport(HandSchedule(true));
  for (ExportFormat f : kAll) {
    if (f == ExportFormat::kJson || f == ExportFormat::kCsv) continue;  // the tidy csv has meta rows instead
    auto bytes = Export(c, f);
    ASSERT_TRUE(bytes.ok());
    const std::string head = bytes->substr(0, 1500);
    EXPECT_NE(head.find("calibration: p3-demo"), std::string::npos) << ExportFormatName(f);
    EXPECT_NE(head.find("version: 3"), std::string::npos) << ExportFormatName(f);
    EXPECT_NE(head.find("content_sha256: " + c.content_sha256), std::string::npos) << ExportFormatName(f);
    EXPECT_NE(head.find("engine saturn-1p9l v1, vehicle p3-camaro-demo v2"), std::string::npos)
        << ExportFormatName(f);
    EXPECT_NE(head.find("generator: hevcal"), std::string::npos) << ExportFormatName(f);
    if (f != ExportFormat::kCsvSections) {
      EXPECT_NE(head.find("never-shift sentinel: 999 kph"), std::string::npos) << ExportFormatName(f);
    }
    EXPECT_NE(head.find("rounding: table values and axes fixed-point with at most 6 decimals"), std::string::npos)
        << ExportFormatName(f);
  }
}

TEST(Export, JsonIsTheCanonicalDocumentSoItsHashIsTheContentHash) {
  const CalibrationExport c = MakeExport(HandSchedule(false));
  auto bytes = Export(c, ExportFormat::kJson);
  ASSERT_TRUE(bytes.ok());
  EXPECT_EQ(*bytes, c.document.dump());
  EXPECT_EQ(util::Sha256Hex(*bytes), c.content_sha256);
}

TEST(Export, RejectsWhatItCannotWrite) {
  CalibrationExport c = MakeExport(HandSchedule(false));
  c.params.push_back({"weight-efficiency", 1, "-", "collides with weight_efficiency as an identifier"});
  EXPECT_EQ(Export(c, ExportFormat::kDcm).status().Pointer(), "/params/3/name");

  c = MakeExport(HandSchedule(false));
  c.params[0].value = testing::kNaN;
  EXPECT_EQ(Export(c, ExportFormat::kCdfx).status().Pointer(), "/params/0/value");

  c = MakeExport(HandSchedule(false));
  c.schedule.gear_map[0][1][2] = 7;
  EXPECT_EQ(Export(c, ExportFormat::kCHeader).status().Pointer(), "/schedule/gear_map/0/1/2");

  c = MakeExport(HandSchedule(false));
  c.document = nullptr;
  EXPECT_EQ(Export(c, ExportFormat::kJson).status().Pointer(), "/document");
  EXPECT_TRUE(Export(c, ExportFormat::kCsvSections).ok());

  c = MakeExport(HandSchedule(false));
  c.name.clear();
  EXPECT_EQ(Export(c, ExportFormat::kCsvSections).status().code(), StatusCode::kInvalidArgument);
}

// Splits a csv export into its sections (name → rows of fields).
std::map<std::string, std::vector<std::vector<std::string>>> CsvSections(const std::string& text) {
  std::map<std::string, std::vector<std::vector<std::string>>> sections;
  std::istringstream in(text);
  std::string line, current;
  while (std::getline(in, line)) {
    if (line.rfind("# section: ", 0) == 0) {
      current = line.substr(11);
      sections[current];
      continue;
    }
    if (line.empty() || line[0] == '#' || current.empty()) continue;
    std::vector<std::string> fields;
    std::string field;
    std::istringstream fs(line);
    while (std::getline(fs, field, ',')) fields.push_back(field);
    if (!line.empty() && line.back() == ',') fields.push_back("");
    sections[current].push_back(fields);
  }
  return sections;
}

TEST(CsvExport, HasOneSectionPerLayerAndTableWithTheScheduleValues) {
  const ShiftSchedule s = HandSchedule(true);
  auto bytes = Export(MakeExport(s), ExportFormat::kCsvSections);
  ASSERT_TRUE(bytes.ok());
  const auto sections = CsvSections(*bytes);
  ASSERT_EQ(sections.size(), 7u);  // 2 layers x 3 tables + params
  const auto& gm = sections.at("gear_map soc_pct=40");
  ASSERT_EQ(gm.size(), 4u);
  EXPECT_EQ(gm[0], (std::vector<std::string>{"app_pct\\speed_kph", "0", "12.5", "25", "37.5", "50"}));
  EXPECT_EQ(gm[2], (std::vector<std::string>{"50", "1", "1", "2", "3", "3"}));
  const auto& up = sections.at("upshift_kph soc_pct=40");
  EXPECT_EQ(up[0], (std::vector<std::string>{"app_pct", "1->2", "2->3"}));
  EXPECT_EQ(up[3], (std::vector<std::string>{"100", "27.5", ""}));  // never: empty cell
  const auto& dn = sections.at("downshift_kph soc_pct=30");
  EXPECT_EQ(dn[0], (std::vector<std::string>{"app_pct", "2->1", "3->2"}));
  EXPECT_EQ(dn[1], (std::vector<std::string>{"0", "5", "25"}));
  const auto& params = sections.at("params");
  EXPECT_EQ(params[1], (std::vector<std::string>{"weight_efficiency", "0.5", "-", "W_eta: weight of engine efficiency"}));
  EXPECT_NE(bytes->find("45,A,\"I_sat \"\"sigmoid\"\" <saturation> & more\""), std::string::npos);
}

TEST(CsvExport, GeneratedScheduleRowsMatchTheGearMap) {
  const ShiftSchedule& s = DemoSchedule(false);
  auto bytes = Export(MakeExport(s), ExportFormat::kCsvSections);
  ASSERT_TRUE(bytes.ok());
  const auto sections = CsvSections(*bytes);
  const auto& gm = sections.at("gear_map soc_pct=35");
  ASSERT_EQ(gm.size(), s.app.size() + 1);
  for (size_t j = 0; j < s.app.size(); ++j) {
    ASSERT_EQ(gm[j + 1].size(), s.speed_mps.size() + 1);
    for (size_t i = 0; i < s.speed_mps.size(); ++i) EXPECT_EQ(std::stoi(gm[j + 1][i + 1]), s.gear_map[0][j][i]);
  }
}

const ExportScalar* FindParam(const CalibrationExport& c, const std::string& name) {
  for (const ExportScalar& p : c.params) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

TEST(CalibrationExportFromJson, ReadsAScheduleJsonAsACalibrationWithDefaultParameters) {
  const nlohmann::json source = {{"vehicle", {{"name", "v"}, {"version", 4}}}};
  const nlohmann::json gen = {{"weight_efficiency", 0.5}, {"hysteresis_kph", 5}, {"soc_pct", {30, 40}}};
  const nlohmann::json doc = codec::ScheduleToJson(HandSchedule(true), gen, source);
  auto c = CalibrationExportFromJson(doc, "hand", 0);
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_EQ(c->name, "hand");
  // The document is the canonical calibration, with the name, and the hash is of its bytes.
  Calibration expected;
  expected.name = "hand";
  expected.schedule = HandSchedule(true);
  EXPECT_EQ(c->document, codec::CalibrationToJson(expected, source, gen));
  EXPECT_EQ(c->content_sha256, util::Sha256Hex(c->document.dump()));
  EXPECT_EQ(c->source, source);
  // Canonical is a fixed point: the json export read back gives the same bytes and hash.
  auto again = CalibrationExportFromJson(nlohmann::json::parse(*Export(*c, ExportFormat::kJson)), "", 0);
  ASSERT_TRUE(again.ok()) << again.status().ToString();
  EXPECT_EQ(again->document, c->document);
  EXPECT_EQ(again->content_sha256, c->content_sha256);
  EXPECT_EQ(again->name, "hand");

  const ExportScalar* w1 = FindParam(*c, "ts_cost_function_w1_ev_loss");
  ASSERT_NE(w1, nullptr);
  EXPECT_EQ(w1->value, CostFunctionParams{}.w1_ev_loss);
  const ExportScalar* dwell = FindParam(*c, "shift_min_time_in_gear_s");
  ASSERT_NE(dwell, nullptr);
  EXPECT_EQ(dwell->value, 2.0);
  EXPECT_EQ(dwell->unit, "s");
  const ExportScalar* standstill = FindParam(*c, "shift_first_gear_at_standstill");
  ASSERT_NE(standstill, nullptr);
  EXPECT_EQ(standstill->value, 0.0);
  const ExportScalar* reserve = FindParam(*c, "shift_upshift_torque_reserve");
  ASSERT_NE(reserve, nullptr);
  EXPECT_EQ(reserve->value, 0.2);
  const ExportScalar* hysteresis = FindParam(*c, "gen_hysteresis_kph");
  ASSERT_NE(hysteresis, nullptr);
  EXPECT_EQ(hysteresis->value, 5.0);
  EXPECT_EQ(hysteresis->unit, "km/h");
  EXPECT_EQ(FindParam(*c, "gen_soc_pct"), nullptr);  // an axis, not a scalar
  ASSERT_EQ(c->notes.size(), 1u);
  EXPECT_NE(c->notes[0].find("torque split strategy: cost_function"), std::string::npos);
  for (ExportFormat f : kAll) EXPECT_TRUE(Export(*c, f).ok()) << ExportFormatName(f);
}

TEST(CalibrationExportFromJson, ReadsACalibrationJsonWithItsOwnNameAndStrategy) {
  Calibration cal;
  cal.name = "p3-ecms";
  cal.schedule = HandSchedule(false);
  cal.torque_split.strategy = EcmsParams{};
  const nlohmann::json doc = codec::CalibrationToJson(cal, {{"vehicle", {{"name", "v"}, {"version", 1}}}});
  auto c = CalibrationExportFromJson(doc, "", 7);
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_EQ(c->name, "p3-ecms");
  EXPECT_EQ(c->version, 7);
  EXPECT_EQ(c->document, doc);
  EXPECT_NE(FindParam(*c, "ts_ecms_equivalence_factor"), nullptr);
  EXPECT_EQ(FindParam(*c, "ts_cost_function_w1_ev_loss"), nullptr);
  EXPECT_NE(c->notes[0].find("ecms"), std::string::npos);
  auto renamed = CalibrationExportFromJson(doc, "other", 1);
  ASSERT_TRUE(renamed.ok());
  EXPECT_EQ(renamed->document["name"], "other");
}

TEST(CalibrationExportFromJson, ReportsTheFieldOfBadInput) {
  const nlohmann::json doc = codec::ScheduleToJson(HandSchedule(true));
  nlohmann::json bad = doc;
  bad["gear_map"][0][1][2] = 9;
  EXPECT_EQ(CalibrationExportFromJson(bad, "hand", 0).status().Pointer(), "/gear_map/0/1/2");
  Calibration cal;
  cal.schedule = HandSchedule(false);
  bad = codec::CalibrationToJson(cal);
  bad["schedule"]["gear_map"][0][1][2] = 9;
  EXPECT_EQ(CalibrationExportFromJson(bad, "c", 0).status().Pointer(), "/schedule/gear_map/0/1/2");
  bad = doc;
  bad["kind"] = "engine";
  EXPECT_EQ(CalibrationExportFromJson(bad, "hand", 0).status().Pointer(), "/kind");
  EXPECT_EQ(CalibrationExportFromJson(doc, "", 0).status().Pointer(), "/name");
}

TEST(ScalarsFromParams, FlattensNestedObjectsWithUnitsFromTheSuffix) {
  const auto scalars = ScalarsFromParams(
      {{"strategy", "cost_function"}, {"cost_function", {{"w1_ev_loss", 1.0}, {"trns_k_sat_nm", 50}}},
       {"min_engine_state_s", 3}, {"enabled", true}});
  ASSERT_EQ(scalars.size(), 4u);
  EXPECT_EQ(scalars[0].name, "cost_function_trns_k_sat_nm");
  EXPECT_EQ(scalars[0].unit, "Nm");
  EXPECT_EQ(scalars[1].name, "cost_function_w1_ev_loss");
  EXPECT_EQ(scalars[1].unit, "-");
  EXPECT_EQ(scalars[2].name, "enabled");
  EXPECT_EQ(scalars[2].value, 1.0);
  EXPECT_EQ(scalars[3].unit, "s");
}

}  // namespace
}  // namespace hevcal::exports
