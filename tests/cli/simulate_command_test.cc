// `hevcal simulate` and `hevcal sweep` end to end on the demo vehicle and the shared
// cycles: outputs, names and units, the exit codes and one-line errors of CONTRACT.md.
#include "server/cli/simulate_command.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/schedule_generator.h"
#include "server/codec/calibration_json.h"
#include "server/codec/model_json.h"
#include "server/codec/schedule_json.h"
#include "tests/cli/command_test.h"
#include "tests/testing/shared_data.h"

namespace hevcal::cli {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

class SimulateCommand : public CommandTest {
 protected:
  static Json Read(const std::string& path) { return Json::parse(testing::ReadFile(path)); }

  // A generated schedule file (what `hevcal generate` writes).
  std::string Schedule(bool soc_dependent) {
    auto v = codec::VehicleModelFromJson(Json::parse(testing::ReadFile(vehicle_)));
    auto s = GenerateSchedule(*v, GenerationParams{}, soc_dependent);
    return Write(soc_dependent ? "3d.json" : "2d.json", codec::ScheduleToJson(*s).dump());
  }

  int Simulate(const std::vector<std::string>& args) { return Capture(RunSimulate, args); }
  int Sweep(const std::vector<std::string>& args) { return Capture(RunSweepCommand, args); }
};

TEST_F(SimulateCommand, WritesTheSummaryAndTimeSeriesForACycleFile) {
  const std::string cal = Schedule(false);
  ASSERT_EQ(Simulate({"--vehicle", vehicle_, "--calibration", cal, "--cycle", cycles_ + "/udds.csv", "--initial-soc-pct",
                      "35", "--out", Path("summary.json"), "--timeseries", Path("ts.csv")}),
            0)
      << err_.str();
  const Json s = Read(Path("summary.json"));
  for (const char* key : {"initial_soc_pct", "final_soc_pct", "fuel_g", "distance_km", "engine_fuel_economy_mpg",
                          "engine_efficiency_pct", "motor_discharge_efficiency_pct", "motor_charge_efficiency_pct",
                          "vehicle_fuel_economy_mpgge", "vehicle_efficiency_pct", "energy_balance_error_pct",
                          "shifts_per_km", "engine_starts", "j2951_eer_pct"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  EXPECT_EQ(s["cycle"], "udds");
  EXPECT_EQ(s["calibration"], "2d");
  EXPECT_EQ(s["strategy"], "cost_function");
  EXPECT_DOUBLE_EQ(s["initial_soc_pct"].get<double>(), 35.0);
  EXPECT_NEAR(s["distance_km"].get<double>(), 11.99, 0.01);
  EXPECT_TRUE(s["engine_starts"].is_number_integer());
  EXPECT_FALSE(s.contains("segments"));
  const std::string ts = testing::ReadFile(Path("ts.csv"));
  EXPECT_EQ(ts.substr(0, ts.find('\n')),
            "time_s,target_speed_kph,speed_kph,app_pct,gear,engine_on,engine_speed_rpm,engine_torque_nm,fuel_gps,"
            "motor_speed_rpm,motor_torque_nm,battery_current_a,battery_voltage_v,soc_pct,friction_brake_w,mode");
  EXPECT_EQ(std::count(ts.begin(), ts.end(), '\n'), 1 + 1370);
}

TEST_F(SimulateCommand, RunsTheEecCompositeFromTheCyclesFolderWithSegments) {
  const std::string cal = Schedule(true);
  ASSERT_EQ(Simulate({"--vehicle", vehicle_, "--calibration", cal, "--cycle", "eec", "--cycles-dir", cycles_, "--out",
                      Path("summary.json")}),
            0)
      << err_.str();
  const Json s = Read(Path("summary.json"));
  EXPECT_NEAR(s["distance_km"].get<double>(), 35.17, 0.01);
  EXPECT_DOUBLE_EQ(s["duration_s"].get<double>(), 1870.0);
  ASSERT_EQ(s["segments"].size(), 4u);
  EXPECT_EQ(s["segments"][0]["name"], "udds_505");
  EXPECT_DOUBLE_EQ(s["segments"][3]["weight_pct"].get<double>(), 45.0);
  EXPECT_GT(s["weighted"]["vehicle_fuel_economy_mpgge"].get<double>(), 0.0);
  EXPECT_FALSE(fs::exists(Path("ts.csv")));
}

TEST_F(SimulateCommand, AcceptsACalibrationWithTorqueSplitParameters) {
  auto v = codec::VehicleModelFromJson(Json::parse(testing::ReadFile(vehicle_)));
  Calibration c;
  c.name = "ecms-2d";
  c.schedule = *GenerateSchedule(*v, GenerationParams{}, false);
  c.torque_split.strategy = EcmsParams{};
  const std::string cal = Write("cal.json", codec::CalibrationToJson(c).dump());
  ASSERT_EQ(Simulate({"--vehicle", vehicle_, "--calibration", cal, "--cycle", "hwfet", "--cycles-dir", cycles_,
                      "--out", Path("summary.json")}),
            0)
      << err_.str();
  const Json s = Read(Path("summary.json"));
  EXPECT_EQ(s["calibration"], "ecms-2d");
  EXPECT_EQ(s["strategy"], "ecms");
}

TEST_F(SimulateCommand, BadInputIsOneLineNamingFileAndFieldWithExit2) {
  Json cal = Json::parse(testing::ReadFile(Schedule(false)));
  cal["gears"] = 7;
  const std::string bad = Write("bad.json", cal.dump());
  EXPECT_EQ(Simulate({"--vehicle", vehicle_, "--calibration", bad, "--cycle", cycles_ + "/udds.csv", "--out",
                      Path("s.json")}),
            2);
  EXPECT_EQ(err_.str().find(bad + ": /"), 0u) << err_.str();
  const std::string line = err_.str();
  EXPECT_EQ(std::count(line.begin(), line.end(), '\n'), 1);

  Json calibration = {{"kind", "calibration"},
                      {"schedule", Json::parse(testing::ReadFile(Schedule(false)))},
                      {"torque_split", {{"cost_function", {{"cs_k_exp", 2}}}}}};
  const std::string even = Write("even.json", calibration.dump());
  EXPECT_EQ(Simulate({"--vehicle", vehicle_, "--calibration", even, "--cycle", cycles_ + "/udds.csv", "--out",
                      Path("s.json")}),
            2);
  EXPECT_EQ(err_.str().rfind(even + ": /torque_split/cost_function/cs_k_exp: must be odd", 0), 0u) << err_.str();

  EXPECT_EQ(Simulate({"--vehicle", vehicle_, "--calibration", Schedule(false), "--cycle", "nosuch", "--cycles-dir",
                      cycles_, "--out", Path("s.json")}),
            2);
  EXPECT_NE(err_.str().find("nosuch"), std::string::npos);

  EXPECT_EQ(Simulate({"--vehicle", vehicle_, "--calibration", Schedule(false), "--cycle", "udds", "--cycles-dir",
                      cycles_, "--initial-soc-pct", "95", "--out", Path("s.json")}),
            2);
  EXPECT_NE(err_.str().find("--initial-soc-pct"), std::string::npos);

  EXPECT_EQ(Simulate({"--vehicle", vehicle_, "--cycle", "udds"}), 2);
  EXPECT_NE(err_.str().find("--calibration is required"), std::string::npos);
}

// Issue 12: from the battery's soc_min (20 %) the run used to stand still (fuel 0, 1 111
// trace-miss steps) and exit 0. It drives the trace now and charges back.
TEST_F(SimulateCommand, FromTheSocFloorTheRunDrivesTheTraceAndChargesBack) {
  ASSERT_EQ(Simulate({"--vehicle", vehicle_, "--calibration", Schedule(false), "--cycle", "udds", "--cycles-dir", cycles_,
                      "--initial-soc-pct", "20", "--out", Path("s.json")}),
            0)
      << err_.str();
  EXPECT_EQ(err_.str(), "");
  const Json s = Read(Path("s.json"));
  EXPECT_TRUE(s["valid"].get<bool>());
  EXPECT_FALSE(s.contains("invalid_reason"));
  EXPECT_GT(s["fuel_g"].get<double>(), 900.0);
  EXPECT_NEAR(s["distance_km"].get<double>(), 11.99, 0.01);
  EXPECT_EQ(s["limit_violation_steps"], 0);
  EXPECT_LT(s["longest_trace_excursion_s"].get<double>(), 2.0);
  EXPECT_GT(s["final_soc_pct"].get<double>(), 20.0);
  for (const char* key : {"forced_shifts", "hunting_events", "hunting_per_100km", "shortest_time_in_gear_s",
                          "median_time_in_gear_s", "engine_starts_per_km", "short_engine_on_events",
                          "trace_out_of_tolerance_s"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  EXPECT_GE(s["shortest_time_in_gear_s"].get<double>(), 2.0);
  // Slightly below the floor is a run too (a depleted battery); above soc_max is not.
  EXPECT_EQ(Simulate({"--vehicle", vehicle_, "--calibration", Schedule(false), "--cycle", "udds", "--cycles-dir", cycles_,
                      "--initial-soc-pct", "19.5", "--out", Path("s.json")}),
            0)
      << err_.str();
  EXPECT_TRUE(Read(Path("s.json"))["valid"].get<bool>());
}

TEST_F(SimulateCommand, AnInvalidRunIsWrittenAndWarnedAbout) {
  // 0 to 200 km/h in 10 s: no powertrain follows it.
  const std::string cycle = Write("sprint.csv", "time_s,speed_kph\n0,0\n10,200\n20,200\n30,0\n");
  ASSERT_EQ(Simulate({"--vehicle", vehicle_, "--calibration", Schedule(false), "--cycle", cycle, "--out",
                      Path("s.json")}),
            0)
      << err_.str();
  const Json s = Read(Path("s.json"));
  EXPECT_FALSE(s["valid"].get<bool>());
  EXPECT_NE(s["invalid_reason"].get<std::string>().find("trace tolerance"), std::string::npos) << s.dump();
  EXPECT_EQ(err_.str().rfind("hevcal simulate: warning: the run is invalid: the driven speed left", 0), 0u)
      << err_.str();

  // In a sweep the invalid column has no differences, and an invalid reference none at all.
  ASSERT_EQ(Sweep({"--vehicle", vehicle_, "--calibrations", Schedule(false), "--cycles", "udds," + cycle, "--cycles-dir",
                   cycles_, "--out", Path("t.json"), "--csv", Path("t.csv")}),
            0)
      << err_.str();
  EXPECT_NE(err_.str().find("sprint / 35 % is invalid"), std::string::npos) << err_.str();
  const Json t = Read(Path("t.json"));
  ASSERT_EQ(t["columns"].size(), 2u);
  EXPECT_TRUE(t["columns"][0]["valid"].get<bool>());
  EXPECT_FALSE(t["columns"][1]["valid"].get<bool>());
  EXPECT_TRUE(t["columns"][1].contains("invalid_reason"));
  for (const Json& row : t["rows"]) {
    EXPECT_TRUE(row["diff_pct"][1].is_null()) << row["name"];
    EXPECT_TRUE(row["values"][1].is_number() || row["values"][1].is_null());
  }
  const std::string csv = testing::ReadFile(Path("t.csv"));
  EXPECT_NE(csv.find("fuel_g,Fuel,g,"), std::string::npos);
  EXPECT_NE(csv.find(",invalid\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\ninvalid_reason,"), std::string::npos);
  ASSERT_EQ(Sweep({"--vehicle", vehicle_, "--calibrations", Schedule(false), "--cycles", "udds," + cycle, "--cycles-dir",
                   cycles_, "--reference", "1", "--out", Path("t.json")}),
            0);
  const Json table = Read(Path("t.json"));  // not in the loop header: the temporary would die before the loop
  for (const Json& row : table["rows"]) {
    EXPECT_TRUE(row["diff_pct"][0].is_null() && row["diff_pct"][1].is_null()) << row["name"];
  }
}

// A schedule that does not meet its driveability shaping (here: the unshaped Eq 12 lines,
// written as a schedule made before shaping existed) runs, with a warning naming the first
// failing field; with its shaping switched off in its params it runs without one.
TEST_F(SimulateCommand, AScheduleThatIsNotDriveableRunsWithAWarning) {
  auto v = codec::VehicleModelFromJson(Json::parse(testing::ReadFile(vehicle_)));
  GenerationParams off;
  off.shaping.enabled = false;
  auto s = GenerateSchedule(*v, off);
  ASSERT_TRUE(s.ok());
  s->raw.reset();
  const std::string old = Write("old.json", codec::ScheduleToJson(*s).dump());
  ASSERT_EQ(Simulate({"--vehicle", vehicle_, "--calibration", old, "--cycle", "udds", "--cycles-dir", cycles_, "--out",
                      Path("s.json")}),
            0)
      << err_.str();
  EXPECT_EQ(err_.str().rfind("hevcal simulate: warning: " + old + ": the schedule is not driveable: /schedule/", 0), 0u)
      << err_.str();
  EXPECT_TRUE(Read(Path("s.json"))["valid"].get<bool>());
  ASSERT_EQ(Sweep({"--vehicle", vehicle_, "--calibrations", "old=" + old, "--cycles", "udds", "--cycles-dir", cycles_,
                   "--out", Path("t.json")}),
            0)
      << err_.str();
  EXPECT_NE(err_.str().find("hevcal sweep: warning: " + old + ": the schedule is not driveable"), std::string::npos)
      << err_.str();
  const std::string unshaped = Write("unshaped.json", codec::ScheduleToJson(*s, codec::GenerationParamsToJson(off)).dump());
  ASSERT_EQ(Simulate({"--vehicle", vehicle_, "--calibration", unshaped, "--cycle", "udds", "--cycles-dir", cycles_,
                      "--out", Path("s.json")}),
            0);
  EXPECT_EQ(err_.str(), "");
}

TEST_F(SimulateCommand, SweepWritesOneTableWithDifferencesAgainstTheReference) {
  const std::string c2 = Schedule(false);
  const std::string c3 = Schedule(true);
  ASSERT_EQ(Sweep({"--vehicle", vehicle_, "--calibrations", "two=" + c2 + ",three=" + c3, "--cycles", "udds,hwfet",
                   "--cycles-dir", cycles_, "--initial-soc-pct", "30,40", "--reference", "two:udds:30", "--out",
                   Path("t.json"), "--csv", Path("t.csv")}),
            0)
      << err_.str();
  const Json t = Read(Path("t.json"));
  ASSERT_EQ(t["columns"].size(), 8u);
  EXPECT_EQ(t["reference_column"], 0);
  EXPECT_EQ(t["columns"][0]["label"], "two / udds / 30 %");
  EXPECT_EQ(t["columns"][7]["label"], "three / hwfet / 40 %");
  bool found = false;
  for (const Json& row : t["rows"]) {
    if (row["name"] == "final_soc_pct") {
      found = true;
      EXPECT_DOUBLE_EQ(row["diff_pct"][0].get<double>(), 0.0);
      const double ref = row["values"][0].get<double>();
      const double v1 = row["values"][1].get<double>();
      EXPECT_NEAR(row["diff_pct"][1].get<double>(), (v1 - ref) / ref * 100.0, 1e-9);
    }
  }
  EXPECT_TRUE(found);
  const std::string csv = testing::ReadFile(Path("t.csv"));
  EXPECT_EQ(csv.rfind("metric,label,unit,two / udds / 30 %", 0), 0u);

  EXPECT_EQ(Sweep({"--vehicle", vehicle_, "--calibrations", c2, "--cycles", "udds", "--cycles-dir", cycles_,
                   "--reference", "9", "--out", Path("t.json")}),
            2);
  EXPECT_NE(err_.str().find("--reference"), std::string::npos);
}

}  // namespace
}  // namespace hevcal::cli
