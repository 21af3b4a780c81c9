// `hevcal dp` and `hevcal optimize` (server/cli/dp_command.h, optimize_command.h) in
// process: outputs, the contract's summary fields, and one-line "FILE: /field: reason"
// errors with exit 2. Small grids and short searches keep it fast.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "server/cli/command.h"
#include "server/cli/dp_command.h"
#include "server/cli/generate_command.h"
#include "server/cli/optimize_command.h"
#include "server/cli/run_inputs.h"
#include "tests/cli/command_test.h"
#include "tests/testing/shared_data.h"

namespace hevcal::cli {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

class DpOptimizeCommands : public CommandTest {
 protected:
  int Dp(std::vector<std::string> args) {
    args.insert(args.end(), {"--cycles-dir", cycles_});
    return Capture(RunDpCommand, args);
  }
  int Optimize(std::vector<std::string> args) {
    args.insert(args.end(), {"--cycles-dir", cycles_});
    return Capture(RunOptimizeCommand, args);
  }
  // The stderr text, which must be exactly one line.
  std::string OneLine() const {
    const std::string e = err_.str();
    EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << e;
    return e;
  }
};

TEST_F(DpOptimizeCommands, DpWritesTheSummaryTheDerivedScheduleAndTheTimeSeries) {
  ASSERT_EQ(Dp({"--vehicle", vehicle_, "--cycle", "udds", "--initial-soc-pct", "40", "--soc-step-pct", "0.2",
                "--soc-window-pct", "6", "--out", Path("dp.json"), "--schedule-out", Path("sched.json"), "--timeseries",
                Path("ts.csv")}),
            0)
      << err_.str();
  const Json dp = Json::parse(testing::ReadFile(Path("dp.json")));
  EXPECT_EQ(dp["initial_soc_pct"], 40.0);
  EXPECT_GE(dp["final_soc_pct"].get<double>(), 40.0 - 1e-9);
  EXPECT_GT(dp["fuel_g"].get<double>(), 0.0);
  EXPECT_EQ(dp["strategy"], "dp");
  EXPECT_EQ(dp["cycle"], "udds");
  EXPECT_EQ(dp["dp"]["soc_points"], 61);
  EXPECT_EQ(dp["dp"]["soc_step_pct"], 0.2);
  EXPECT_EQ(dp["dp"]["final_soc_min_pct"], 40.0);
  const Json& derived = dp["derived_schedule"];
  EXPECT_GE(derived["gap_to_dp_pct"].get<double>(), -1.0);
  EXPECT_GT(derived["fuel_g"].get<double>(), 0.0);
  // The schedule is a contract schedule JSON that the calibration loader accepts.
  auto cal = LoadCalibration(Path("sched.json"));
  ASSERT_TRUE(cal.ok()) << cal.status().ToString();
  EXPECT_FALSE(cal->calibration.schedule.soc_dependent);
  EXPECT_EQ(cal->source["kind"], "dp_derived");
  const std::string ts = testing::ReadFile(Path("ts.csv"));
  EXPECT_EQ(ts.rfind("time_s,", 0), 0u);
  EXPECT_EQ(std::count(ts.begin(), ts.end(), '\n'), 1371);  // header + 1370 rows (udds: 1369 steps + row 0)
}

TEST_F(DpOptimizeCommands, DpDecomposesACalibrationsGapIntoItsScheduleAndItsTorqueSplit) {
  // A DP-derived schedule driven by the default online split is the calibration.
  ASSERT_EQ(Dp({"--vehicle", vehicle_, "--cycle", "hwfet", "--soc-step-pct", "0.2", "--out", Path("dp0.json"),
                "--schedule-out", Path("sched.json")}),
            0)
      << err_.str();
  ASSERT_EQ(Dp({"--vehicle", vehicle_, "--cycle", "hwfet", "--soc-step-pct", "0.2", "--calibration", Path("sched.json"),
                "--gap-decomposition", "--out", Path("dp.json")}),
            0)
      << err_.str();
  const Json dp = Json::parse(testing::ReadFile(Path("dp.json")));
  const Json& g = dp["gap_decomposition"];
  EXPECT_TRUE(g["valid"].get<bool>()) << g.dump();
  // Both DPs end at the calibration's final SOC; the shares add up to the gap.
  EXPECT_NEAR(dp["dp"]["final_soc_min_pct"].get<double>(), g["final_soc_pct"].get<double>(), 1e-6);
  EXPECT_GE(dp["final_soc_pct"].get<double>(), g["final_soc_pct"].get<double>() - 1e-6);
  EXPECT_NEAR(g["gap_pct"].get<double>(), (g["fuel_g"].get<double>() / dp["fuel_g"].get<double>() - 1) * 100, 1e-6);
  EXPECT_NEAR(g["gap_pct"].get<double>(),
              g["schedule_share_pct"].get<double>() + g["torque_split_share_pct"].get<double>(), 1e-6);
  // Holding the gears can only cost fuel; the run's engine ran on most of hwfet.
  EXPECT_GE(g["dp_fixed_gears_fuel_g"].get<double>(), dp["fuel_g"].get<double>() * (1 - 1e-9));
  EXPECT_GT(g["fixed_gear_steps"].get<int>(), 300);
  EXPECT_NE(out_.str().find("hwfet from 35 %: gap to the DP "), std::string::npos) << out_.str();
  EXPECT_NE(out_.str().find(" = schedule "), std::string::npos) << out_.str();
  // It needs a calibration and sets the terminal constraint itself.
  EXPECT_EQ(Dp({"--vehicle", vehicle_, "--cycle", "hwfet", "--gap-decomposition", "--out", Path("x.json")}), 2);
  EXPECT_EQ(OneLine().rfind("hevcal dp: --gap-decomposition needs --calibration", 0), 0u);
  EXPECT_EQ(Dp({"--vehicle", vehicle_, "--cycle", "hwfet", "--calibration", Path("sched.json"), "--gap-decomposition",
                "--final-soc-min-pct", "35", "--out", Path("x.json")}),
            2);
  EXPECT_NE(OneLine().find("drop --final-soc-min-pct"), std::string::npos);
  EXPECT_FALSE(fs::exists(Path("x.json")));
}

TEST_F(DpOptimizeCommands, DpReadsItsParamsFileAndTheFlagsOverrideIt) {
  const std::string params = Write("p.json", R"({"soc_step_pct": 0.5, "soc_window_pct": 5, "shift_penalty_g": 0.2,
      "schedule": {"soc_dependent": true, "soc_pct": [33, 35, 37]}})");
  ASSERT_EQ(Dp({"--vehicle", vehicle_, "--cycle", "hwfet", "--params", params, "--soc-step-pct", "0.25", "--out",
                Path("dp.json"), "--schedule-out", Path("s.json")}),
            0)
      << err_.str();
  const Json dp = Json::parse(testing::ReadFile(Path("dp.json")));
  EXPECT_EQ(dp["dp"]["soc_step_pct"], 0.25);
  EXPECT_EQ(dp["dp"]["shift_penalty_g"], 0.2);
  EXPECT_EQ(dp["dp"]["soc_points"], 41);
  const Json s = Json::parse(testing::ReadFile(Path("s.json")));
  EXPECT_EQ(s["soc_dependent"], true);
  EXPECT_EQ(s["soc_pct"], Json::parse("[33, 35, 37]"));
}

TEST_F(DpOptimizeCommands, DpHoldsEveryEngineOnEventToTheMinimumFromTheFlagOrTheParamsFile) {
  ASSERT_EQ(Dp({"--vehicle", vehicle_, "--cycle", "udds", "--soc-step-pct", "0.2", "--soc-window-pct", "6",
                "--out", Path("free.json")}),
            0)
      << err_.str();
  ASSERT_EQ(Dp({"--vehicle", vehicle_, "--cycle", "udds", "--soc-step-pct", "0.2", "--soc-window-pct", "6",
                "--min-engine-on-s", "5", "--out", Path("held.json")}),
            0)
      << err_.str();
  const Json free = Json::parse(testing::ReadFile(Path("free.json")));
  const Json held = Json::parse(testing::ReadFile(Path("held.json")));
  EXPECT_GT(free["short_engine_on_events"].get<int>(), 0);
  EXPECT_EQ(free["dp"]["min_engine_on_s"], 0.0);
  EXPECT_EQ(held["short_engine_on_events"], 0);
  EXPECT_EQ(held["dp"]["min_engine_on_s"], 5.0);
  EXPECT_GE(held["dp"]["value_estimate_g"].get<double>(), free["dp"]["value_estimate_g"].get<double>() - 1e-9);
  const std::string params = Write("p.json", R"({"soc_step_pct": 0.2, "soc_window_pct": 6, "min_engine_on_s": 5})");
  ASSERT_EQ(Dp({"--vehicle", vehicle_, "--cycle", "udds", "--params", params, "--out", Path("file.json")}), 0)
      << err_.str();
  EXPECT_EQ(Json::parse(testing::ReadFile(Path("file.json")))["fuel_g"], held["fuel_g"]);
  EXPECT_EQ(Dp({"--vehicle", vehicle_, "--cycle", "udds", "--min-engine-on-s", "-1", "--out", Path("x.json")}), 2);
  EXPECT_EQ(OneLine().rfind("hevcal dp: --min-engine-on-s: ", 0), 0u);
  const std::string bad = Write("bad_on.json", R"({"min_engine_on_s": 100})");
  EXPECT_EQ(Dp({"--vehicle", vehicle_, "--cycle", "udds", "--params", bad, "--out", Path("x.json")}), 2);
  EXPECT_EQ(OneLine().rfind(bad + ": /min_engine_on_s: ", 0), 0u);
  EXPECT_FALSE(fs::exists(Path("x.json")));
}

TEST_F(DpOptimizeCommands, DpBadInputIsOneLineNamingFileFieldAndReasonWithExit2) {
  const std::string params = Write("bad.json", R"({"soc_step_pct": -1})");
  EXPECT_EQ(Dp({"--vehicle", vehicle_, "--cycle", "udds", "--params", params, "--out", Path("dp.json")}), 2);
  EXPECT_EQ(OneLine(), params + ": /soc_step_pct: must be > 0 and <= 5 %\n");
  const std::string typo = Write("typo.json", R"({"soc_stp_pct": 1})");
  EXPECT_EQ(Dp({"--vehicle", vehicle_, "--cycle", "udds", "--params", typo, "--out", Path("dp.json")}), 2);
  EXPECT_NE(OneLine().find(typo + ": /soc_stp_pct: "), std::string::npos);
  EXPECT_EQ(Dp({"--vehicle", vehicle_, "--cycle", "udds", "--initial-soc-pct", "95", "--out", Path("dp.json")}), 2);
  EXPECT_EQ(OneLine().rfind("hevcal dp: --initial-soc-pct: ", 0), 0u);
  EXPECT_EQ(Dp({"--vehicle", vehicle_, "--cycle", "udds", "--torque-levels", "x", "--out", Path("dp.json")}), 2);
  EXPECT_EQ(OneLine().rfind("hevcal dp: --torque-levels: ", 0), 0u);
  EXPECT_EQ(Dp({"--vehicle", vehicle_, "--out", Path("dp.json")}), 2);
  EXPECT_EQ(OneLine().rfind("hevcal dp: --cycle is required", 0), 0u);
  const std::string v = Write("v.json", R"({"name": "x"})");
  EXPECT_EQ(Dp({"--vehicle", v, "--cycle", "udds", "--out", Path("dp.json")}), 2);
  EXPECT_EQ(OneLine().rfind(v + ": /", 0), 0u);
  // A trace the car cannot follow names the cycle and the step.
  const std::string launch = Write("launch.csv", "time_s,speed_mps\n0,0\n1,0\n2,40\n");
  EXPECT_EQ(Dp({"--vehicle", vehicle_, "--cycle", launch, "--out", Path("dp.json")}), 2);
  EXPECT_EQ(OneLine().rfind(launch + ": step 2 (t=2", 0), 0u);
  EXPECT_FALSE(fs::exists(Path("dp.json")));
}

TEST_F(DpOptimizeCommands, OptimizeWritesABetterCalibrationAndAReport) {
  ASSERT_EQ(RunGenerate({"--vehicle", vehicle_, "--soc-dependent", "--out", Path("start.json")}, out_, err_), 0);
  ASSERT_EQ(Optimize({"--vehicle", vehicle_, "--calibration", Path("start.json"), "--cycles", "udds", "--k-exp", "3",
                      "--max-evaluations", "25", "--out", Path("best.json"), "--report", Path("report.json")}),
            0)
      << err_.str();
  EXPECT_EQ(out_.str().rfind("optimize: ", 0), 0u) << out_.str();
  auto best = LoadCalibration(Path("best.json"));
  ASSERT_TRUE(best.ok()) << best.status().ToString();
  EXPECT_TRUE(best->calibration.schedule.soc_dependent);
  EXPECT_EQ(best->source["kind"], "optimized");
  EXPECT_EQ(best->source["evaluations"].get<int>(), Json::parse(testing::ReadFile(Path("report.json")))["evaluations"]);
  EXPECT_TRUE(best->schedule_params.contains("current_saturation_a"));
  const Json report = Json::parse(testing::ReadFile(Path("report.json")));
  EXPECT_EQ(report["kind"], "optimize_report");
  EXPECT_LE(report["evaluations"].get<int>(), 25);
  EXPECT_EQ(report["history"].size(), report["evaluations"].get<size_t>());
  EXPECT_EQ(report["parameters"].size(), 9u);
  EXPECT_LE(report["best"]["objective"].get<double>(), report["start"]["objective"].get<double>());
  EXPECT_EQ(report["best"]["soc_corrected_fuel_g"], best->source["soc_corrected_fuel_g"]);
}

TEST_F(DpOptimizeCommands, OptimizeRecordsTheGapToTheDpOptimum) {
  ASSERT_EQ(RunGenerate({"--vehicle", vehicle_, "--out", Path("start.json")}, out_, err_), 0);
  ASSERT_EQ(Optimize({"--vehicle", vehicle_, "--calibration", Path("start.json"), "--cycles", "hwfet", "--k-exp",
                      "3", "--max-evaluations", "8", "--gap-to-dp", "--out", Path("best.json")}),
            0)
      << err_.str();
  auto best = LoadCalibration(Path("best.json"));
  ASSERT_TRUE(best.ok()) << best.status().ToString();
  EXPECT_FALSE(best->calibration.schedule.soc_dependent);
  EXPECT_GT(best->source["gap_to_dp_pct"].get<double>(), 0.0);
  EXPECT_GT(best->source["start_gap_to_dp_pct"].get<double>(), 0.0);
  EXPECT_GT(best->source["dp_soc_corrected_fuel_g"].get<double>(), 0.0);
  EXPECT_NE(out_.str().find("gap to the DP optimum"), std::string::npos);
}

TEST_F(DpOptimizeCommands, OptimizeBadInputIsOneLineWithExit2) {
  ASSERT_EQ(RunGenerate({"--vehicle", vehicle_, "--out", Path("start.json")}, out_, err_), 0);
  const std::string opts = Write("o.json", R"({"parameters": {"w2_ic_loss": {"lo": -1}}})");
  EXPECT_EQ(Optimize({"--vehicle", vehicle_, "--calibration", Path("start.json"), "--cycles", "udds", "--options",
                      opts, "--out", Path("best.json")}),
            2);
  EXPECT_NE(OneLine().find("/parameters/w2_ic_loss"), std::string::npos);
  const std::string typo = Write("t.json", R"({"max_evals": 3})");
  EXPECT_EQ(Optimize({"--vehicle", vehicle_, "--calibration", Path("start.json"), "--cycles", "udds", "--options",
                      typo, "--out", Path("best.json")}),
            2);
  EXPECT_EQ(OneLine().rfind(typo + ": /max_evals: ", 0), 0u);
  EXPECT_EQ(Optimize({"--vehicle", vehicle_, "--calibration", Path("start.json"), "--cycles", "udds", "--k-exp", "2",
                      "--out", Path("best.json")}),
            2);
  EXPECT_NE(OneLine().find("/k_exp_values/0"), std::string::npos);
  EXPECT_EQ(Optimize({"--vehicle", vehicle_, "--calibration", Path("nope.json"), "--cycles", "udds", "--out",
                      Path("best.json")}),
            2);
  EXPECT_EQ(OneLine().rfind(Path("nope.json") + ": ", 0), 0u);
  EXPECT_FALSE(fs::exists(Path("best.json")));
}

}  // namespace
}  // namespace hevcal::cli
