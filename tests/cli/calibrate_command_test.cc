// `hevcal calibrate`, `hevcal compare` and `hevcal synthetic-vehicle` in process, on the
// synthetic compact vehicle (6 gears, its own engine, motor and a 6.9 kWh pack; nothing
// of the demo's): the calibration written is one `hevcal simulate` and the exports take,
// the report lists every run against the DP, and bad input is one line with exit 2. Short
// searches and two cycles keep it fast; the full calibration is the golden test's.
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "server/cli/calibrate_command.h"
#include "server/cli/command.h"
#include "server/cli/compare_command.h"
#include "server/cli/simulate_command.h"
#include "server/codec/calibration_json.h"
#include "server/export/calibration_export.h"
#include "server/export/export_input.h"
#include "tests/cli/command_test.h"

namespace hevcal::cli {

int RunSyntheticVehicle(const std::vector<std::string>& args);

namespace {

using Json = nlohmann::json;

class CalibrateCommands : public CommandTest {
 protected:
  void SetUp() override {
    CommandTest::SetUp();
    compact_ = Path("compact.json");
    ASSERT_EQ(RunSyntheticVehicle({"--preset", "compact", "--out", compact_}), 0);
  }
  int Calibrate(std::vector<std::string> args) {
    args.insert(args.end(), {"--cycles-dir", cycles_});
    return Capture(RunCalibrateCommand, args);
  }
  int Compare(std::vector<std::string> args) {
    args.insert(args.end(), {"--cycles-dir", cycles_});
    return Capture(RunCompareCommand, args);
  }
  std::string OneLine() const {
    const std::string e = err_.str();
    EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << e;
    return e;
  }
  std::string compact_;
};

TEST_F(CalibrateCommands, CalibratesTheCompactVehicleIntoACalibrationEveryToolTakes) {
  const Json vehicle = Json::parse(testing::ReadFile(compact_));
  ASSERT_EQ(vehicle["gear_ratios"].size(), 6u);
  ASSERT_EQ(Calibrate({"--vehicle", compact_, "--cycles", "udds,hwfet", "--initial-soc-pct", "30,40",
                       "--schedules", "eq12-2d,dp-2d", "--min-engine-off-s", "1.5", "--motor-torque-refinements", "2",
                       "--seed", "3", "--max-evaluations", "40",
                       "--threads", "2", "--out", Path("cal.json"), "--report", Path("report.json")}),
            0)
      << err_.str();
  EXPECT_NE(out_.str().find("calibrate: adaptive_ecms on "), std::string::npos) << out_.str();
  const Json cal = Json::parse(testing::ReadFile(Path("cal.json")));
  EXPECT_EQ(cal["kind"], "calibration");
  EXPECT_EQ(cal["name"], "p3-synthetic-compact-adaptive_ecms-calibrated");
  EXPECT_EQ(cal["schedule"]["gears"], 6);
  EXPECT_EQ(cal["torque_split"]["strategy"], "adaptive_ecms");
  EXPECT_EQ(cal["torque_split"]["adaptive_ecms"]["min_engine_off_s"], 1.5);  // kept, not searched
  EXPECT_EQ(cal["torque_split"]["motor_torque_refinements"], 2);             // the same
  EXPECT_TRUE(cal["source"]["seed"] == 3 || cal["source"]["seed"] == 4) << cal["source"];  // the winner's
  EXPECT_EQ(cal["source"]["kind"], "calibrated");
  EXPECT_EQ(cal["source"]["cycles"], Json::array({"udds", "hwfet"}));
  const Json report = Json::parse(testing::ReadFile(Path("report.json")));
  EXPECT_EQ(report["kind"], "calibrate_report");
  EXPECT_EQ(report["candidates"].size(), 2u);
  EXPECT_LE(report["evaluations"].get<int>(), 2 * 40);  // two restarts by default, 40 each
  ASSERT_EQ(report["restarts"].size(), 2u);
  EXPECT_EQ(report["restarts"][0]["seed"], 3);
  EXPECT_EQ(report["restarts"][1]["seed"], 4);
  // Step 7's polish never leaves the searches' best worse.
  EXPECT_LE(report["objective_pct"].get<double>(), report["search_objective_pct"].get<double>());
  EXPECT_LE(report["level"].get<int>(), report["search_level"].get<int>());
  ASSERT_EQ(report["runs"].size(), 4u);
  for (const Json& run : report["runs"]) {
    EXPECT_GT(run["fuel_g"].get<double>(), 0.0);
    EXPECT_GE(run["fuel_g"].get<double>(), run["dp_same_end_soc_fuel_g"].get<double>() - 1e-6);
    EXPECT_TRUE(run["gap_same_end_soc_pct"].is_number());
    for (const char* field : {"soc_corrected_fuel_g", "final_soc_pct", "shifts_per_km", "engine_starts",
                              "cs_target_soc_pct", "charge_sustaining"}) {
      EXPECT_TRUE(run.contains(field)) << field;
    }
  }
  // Per cycle, the calibration's shifts per km over its runs beside the paper controller's.
  const Json& by_cycle = report["summary"]["shifts_by_cycle"];
  ASSERT_EQ(by_cycle.size(), 2u);
  for (const Json& c : by_cycle) {
    double shifts = 0.0;
    double km = 0.0;
    for (const Json& run : report["runs"]) {
      if (run["cycle"] != c["cycle"]) continue;
      shifts += run["shifts_per_km"].get<double>() * run["distance_km"].get<double>();
      km += run["distance_km"].get<double>();
    }
    EXPECT_NEAR(c["shifts_per_km"].get<double>(), shifts / km, 1e-6) << c["cycle"];
    EXPECT_GT(c["paper_shifts_per_km"].get<double>(), 0.0) << c["cycle"];
  }
  for (const Json& t : report["targets"]) EXPECT_GT(t["paper_shifts_per_km"].get<double>(), 0.0) << t["cycle"];
  // Every tool takes it: simulate, compare, the exports.
  ASSERT_EQ(Capture(RunSimulate, {"--vehicle", compact_, "--calibration", Path("cal.json"), "--cycle", "sc03",
                                  "--cycles-dir", cycles_, "--out", Path("sum.json")}),
            0)
      << err_.str();
  EXPECT_EQ(Json::parse(testing::ReadFile(Path("sum.json")))["strategy"], "adaptive_ecms");
  auto exported = exports::CalibrationExportFromJson(cal, "", 1);
  ASSERT_TRUE(exported.ok()) << exported.status().ToString();
  for (const auto format : {exports::ExportFormat::kDcm, exports::ExportFormat::kCdfx, exports::ExportFormat::kCHeader}) {
    auto bytes = exports::Export(*exported, format);
    ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
    EXPECT_NE(bytes->find("adaptive_ecms_kp_per_pct"), std::string::npos);
  }
}

TEST_F(CalibrateCommands, CompareWritesOneRowPerStrategyScheduleCycleAndSoc) {
  ASSERT_EQ(Compare({"--vehicle", compact_, "--strategies", "cost,aecms", "--schedules", "eq12-2d", "--cycles",
                     "udds", "--initial-soc-pct", "35,40", "--out", Path("t.json"), "--csv", Path("t.csv")}),
            0)
      << err_.str();
  const Json t = Json::parse(testing::ReadFile(Path("t.json")));
  ASSERT_EQ(t["rows"].size(), 4u);
  EXPECT_EQ(t["rows"][0]["strategy"], "cost_function");
  EXPECT_EQ(t["rows"][2]["strategy"], "adaptive_ecms");
  EXPECT_EQ(t["rows"][1]["initial_soc_pct"], 40.0);
  // The paper's cost function keeps the engine on; the adaptive ECMS is closer to the DP.
  EXPECT_LT(t["rows"][2]["gap_same_end_soc_pct"].get<double>(), t["rows"][0]["gap_same_end_soc_pct"].get<double>());
  const std::string csv = testing::ReadFile(Path("t.csv"));
  EXPECT_EQ(csv.substr(0, csv.find(',', csv.find(',', csv.find(',') + 1) + 1)), "strategy,schedule,cycle");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
  const std::string lines = out_.str();
  EXPECT_EQ(std::count(lines.begin(), lines.end(), '\n'), 4);
}

TEST_F(CalibrateCommands, CompareHoldsTheRowsOptimumToTheDriveabilityLineWhenAsked) {
  const std::vector<std::string> base = {"--vehicle", compact_, "--strategies", "aecms", "--schedules", "eq12-2d",
                                         "--cycles", "udds", "--initial-soc-pct", "35"};
  std::vector<std::string> free = base;
  free.insert(free.end(), {"--out", Path("free.json")});
  ASSERT_EQ(Compare(free), 0) << err_.str();
  std::vector<std::string> held = base;
  held.insert(held.end(), {"--dp-min-engine-on-s", "5", "--out", Path("held.json")});
  ASSERT_EQ(Compare(held), 0) << err_.str();
  const Json f = Json::parse(testing::ReadFile(Path("free.json")));
  const Json h = Json::parse(testing::ReadFile(Path("held.json")));
  EXPECT_EQ(f["dp_min_engine_on_s"], 0.0);
  EXPECT_EQ(h["dp_min_engine_on_s"], 5.0);
  // The same run, another optimum: the free DP's short engine-on events are not allowed.
  EXPECT_EQ(h["rows"][0]["fuel_g"], f["rows"][0]["fuel_g"]);
  EXPECT_NE(h["rows"][0]["dp_same_end_soc_fuel_g"], f["rows"][0]["dp_same_end_soc_fuel_g"]);
  std::vector<std::string> bad = base;
  bad.insert(bad.end(), {"--dp-min-engine-on-s", "61", "--out", Path("bad.json")});
  EXPECT_EQ(Compare(bad), kExitBadInput);
  EXPECT_EQ(OneLine(), "hevcal compare: --dp-min-engine-on-s must be from 0 to 60\n");
  EXPECT_FALSE(std::filesystem::exists(Path("bad.json")));
}

TEST_F(CalibrateCommands, BadInputIsOneLineWithExit2) {
  EXPECT_EQ(Calibrate({"--vehicle", compact_, "--strategy", "fuzzy", "--out", Path("c.json")}), kExitBadInput);
  EXPECT_EQ(OneLine(), "hevcal calibrate: --strategy: must be aecms, ecms or cost, got 'fuzzy'\n");
  EXPECT_EQ(Calibrate({"--vehicle", compact_, "--schedules", "eq12-2d,magic", "--out", Path("c.json")}), kExitBadInput);
  EXPECT_NE(OneLine().find("--schedules: must be eq12-2d, eq12-3d, dp-2d or dp-3d"), std::string::npos);
  EXPECT_EQ(Calibrate({"--vehicle", compact_, "--initial-soc-pct", "95", "--out", Path("c.json")}), kExitBadInput);
  EXPECT_NE(OneLine().find("--initial-soc-pct"), std::string::npos);
  EXPECT_EQ(Calibrate({"--vehicle", compact_, "--min-engine-off-s", "-1", "--out", Path("c.json")}), kExitBadInput);
  EXPECT_NE(OneLine().find("--min-engine-off-s: "), std::string::npos);
  EXPECT_EQ(Calibrate({"--vehicle", compact_, "--motor-torque-refinements", "21", "--out", Path("c.json")}),
            kExitBadInput);
  EXPECT_EQ(OneLine(), "hevcal calibrate: --motor-torque-refinements: must be from 0 to 20\n");
  EXPECT_EQ(Calibrate({"--vehicle", compact_, "--seed", "-1", "--out", Path("c.json")}), kExitBadInput);
  EXPECT_EQ(OneLine(), "hevcal calibrate: --seed: must be ≥ 0\n");
  EXPECT_EQ(Calibrate({"--vehicle", compact_, "--restarts", "0", "--out", Path("c.json")}), kExitBadInput);
  EXPECT_EQ(OneLine(), "hevcal calibrate: --restarts: must be from 1 to 16\n");
  EXPECT_EQ(Calibrate({"--vehicle", compact_, "--cycles", "nowhere", "--out", Path("c.json")}), kExitBadInput);
  OneLine();
  EXPECT_EQ(Calibrate({"--vehicle", compact_}), kExitBadInput);
  EXPECT_NE(OneLine().find("--out is required"), std::string::npos);
  EXPECT_EQ(Compare({"--vehicle", compact_, "--strategies", "x", "--out", Path("t.json")}), kExitBadInput);
  EXPECT_EQ(OneLine(),
            "hevcal compare: --strategies: must be aecms, ecms or cost (or adaptive_ecms, cost_function), got \"x\"\n");
  EXPECT_EQ(Compare({"--vehicle", compact_, "--strategies", "", "--out", Path("t.json")}), kExitBadInput);
  EXPECT_NE(OneLine().find("nothing to compare"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(Path("c.json")));
  EXPECT_FALSE(std::filesystem::exists(Path("t.json")));
}

}  // namespace
}  // namespace hevcal::cli
