// `hevcal testrun` end to end, and `hevcal simulate --timeseries ts.mf4`: a simulated run
// exported as MDF4 and CSV by the CLI and evaluated again by the CLI as a measured run.
#include "server/cli/testrun_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/schedule_generator.h"
#include "server/cli/simulate_command.h"
#include "server/codec/model_json.h"
#include "server/codec/schedule_json.h"
#include "server/mdf4/mdf4_reader.h"
#include "tests/cli/command_test.h"

namespace hevcal::cli {
namespace {

using Json = nlohmann::json;
using ::testing::HasSubstr;

class TestrunCommand : public CommandTest {
 protected:
  static Json Read(const std::string& path) { return Json::parse(testing::ReadFile(path)); }
  std::string Schedule() {
    auto v = codec::VehicleModelFromJson(Json::parse(testing::ReadFile(vehicle_)));
    auto s = GenerateSchedule(*v, GenerationParams{}, false);
    return Write("2d.json", codec::ScheduleToJson(*s).dump());
  }
  int Simulate(const std::vector<std::string>& args) { return Capture(RunSimulate, args); }
  int Testrun(const std::vector<std::string>& args) { return Capture(RunTestrun, args); }
};

TEST_F(TestrunCommand, SimulatedRunExportedAsMdf4AndCsvEvaluatesToItsOwnMetrics) {
  const std::string cal = Schedule();
  ASSERT_EQ(Simulate({"--vehicle", vehicle_, "--calibration", cal, "--cycle", "udds", "--cycles-dir", cycles_,
                      "--initial-soc-pct", "35", "--out", Path("sim.json"), "--timeseries", Path("ts.mf4")}),
            0)
      << err_.str();
  ASSERT_EQ(Simulate({"--vehicle", vehicle_, "--calibration", cal, "--cycle", "udds", "--cycles-dir", cycles_,
                      "--initial-soc-pct", "35", "--out", Path("sim.json"), "--timeseries", Path("ts.csv")}),
            0)
      << err_.str();
  const std::string mf4 = testing::ReadFile(Path("ts.mf4"));
  ASSERT_TRUE(mdf4::LooksLikeMdf(mf4));
  auto parsed = mdf4::ParseMdf4(mf4);
  ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
  EXPECT_TRUE(parsed->Find("soc_pct").ok());
  EXPECT_EQ(parsed->Find("soc_pct")->channel->unit, "%");

  const Json sim = Read(Path("sim.json"));
  for (const char* file : {"ts.mf4", "ts.csv"}) {
    ASSERT_EQ(Testrun({"--vehicle", vehicle_, "--calibration", cal, "--cycle", "udds", "--cycles-dir", cycles_,
                       "--file", Path(file), "--out", Path("report.json")}),
              0)
        << file << ": " << err_.str();
    const Json r = Read(Path("report.json"));
    EXPECT_EQ(r["kind"], "testrun_report");
    EXPECT_EQ(r["format"], std::string(file).substr(3));
    for (const char* key : {"fuel_g", "final_soc_pct", "engine_fuel_economy_mpg", "vehicle_fuel_economy_mpgge",
                            "engine_efficiency_pct", "motor_discharge_efficiency_pct", "shifts_per_km"}) {
      EXPECT_NEAR(r["measured"][key].get<double>(), sim[key].get<double>(), 1e-3 * std::abs(sim[key].get<double>()))
          << file << " " << key;
    }
    EXPECT_NEAR(r["comparison"]["whole"]["fuel_diff_pct"].get<double>(), 0.0, 0.1);
    EXPECT_NEAR(r["comparison"]["whole"]["gear_agreement_pct"].get<double>(), 100.0, 1e-6);
  }
}

TEST_F(TestrunCommand, MetaMapsChannelsAndBaselineAddsTable2) {
  const std::string cal = Schedule();
  std::string csv = "t;v [km/h];fuel [g/s];batt_soc [%];gang\n";
  std::string base = csv;
  for (int t = 0; t <= 1369; ++t) {
    csv += std::to_string(t) + ";30;0,30;35;1\n";
    base += std::to_string(t) + ";30;0,25;35;1\n";
  }
  const std::string meta = Write("meta.json", R"({"channels":{"time":"t","speed":"v","soc":"batt_soc"},
      "emissions_g":{"hc":0.1,"co":1.0,"co2":900.0},"test_cell":"VETL","driver":"A. Driver"})");
  ASSERT_EQ(Testrun({"--vehicle", vehicle_, "--calibration", cal, "--cycle", cycles_ + "/udds.csv", "--file",
                     Write("run.csv", csv), "--meta", meta, "--baseline-file", Write("base.csv", base),
                     "--baseline-meta", meta, "--out", Path("report.json")}),
            0)
      << err_.str();
  const Json r = Read(Path("report.json"));
  EXPECT_EQ(r["meta"]["test_cell"], "VETL");
  EXPECT_EQ(r["measured"]["emissions_source"], "bags");
  EXPECT_TRUE(r["measured"]["carbon_balance_fuel_economy_mpg"].is_number());
  ASSERT_TRUE(r.contains("table2"));
  for (const Json& row : r["table2"]["rows"]) {
    if (row["name"] == "fuel_g") {
      EXPECT_NEAR(row["diff_pct"][1].get<double>(), 20.0, 1e-6);
    }
  }
}

TEST_F(TestrunCommand, BadInputIsOneLineNamingFileAndFieldWithExit2) {
  const std::string cal = Schedule();
  const std::string bad = Write("bad.csv", "time_s,speed_kph\n0,0\n1,abc\n");
  EXPECT_EQ(Testrun({"--vehicle", vehicle_, "--calibration", cal, "--cycle", "udds", "--cycles-dir", cycles_, "--file",
                     bad, "--out", Path("r.json")}),
            2);
  EXPECT_EQ(err_.str(), bad + ": line 3, speed_kph: not a number ('abc')\n");
  const std::string meta = Write("meta.json", R"({"channels":{"sped":"v"}})");
  EXPECT_EQ(Testrun({"--vehicle", vehicle_, "--calibration", cal, "--cycle", "udds", "--cycles-dir", cycles_, "--file",
                     bad, "--meta", meta, "--out", Path("r.json")}),
            2);
  EXPECT_THAT(err_.str(), HasSubstr(meta + ": /channels/sped: unknown signal"));
  EXPECT_EQ(Testrun({"--vehicle", vehicle_, "--calibration", cal, "--file", bad, "--out", Path("r.json")}), 2);
  EXPECT_THAT(err_.str(), HasSubstr("hevcal testrun: give --cycle, or a \"cycle\" in the meta"));
  EXPECT_EQ(Testrun({"--vehicle", vehicle_, "--calibration", cal, "--cycle", "udds", "--cycles-dir", cycles_, "--file",
                     Path("missing.mf4"), "--out", Path("r.json")}),
            2);
  EXPECT_THAT(err_.str(), HasSubstr("missing.mf4: cannot be read"));
}

}  // namespace
}  // namespace hevcal::cli
