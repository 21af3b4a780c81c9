// The dp and optimize jobs through the real HTTP API (issue 7): validation at submit time,
// results as new calibration versions with the gap to the DP optimum in their source,
// progress, and cancel within a second. Reduced DP grids (0.2 % over ±6 %) and short
// searches keep the suite fast; the long jobs for the cancel tests use fine grids.
#include <chrono>
#include <map>
#include <thread>

#include <gtest/gtest.h>

#include "tests/api/job_helpers.h"
#include "tests/api/server_fixture.h"

namespace hevcal::testing {
namespace {

using Json = nlohmann::json;
using std::chrono::milliseconds;
using std::chrono::steady_clock;

const Json kSmallDp = {{"soc_step_pct", 0.2}, {"soc_window_pct", 6}};

class DpOptimizeApiTest : public ::testing::Test {
 protected:
  DpOptimizeApiTest() : server_(TestServer::Options{{"--job-workers", "2"}, ""}) {}
  void SetUp() override {
    server_.Start();
    UploadDemoVehicle(server_);
    UploadCycles(server_);
    ASSERT_EQ(GenerateCalibration(server_, "cal", true), 1);
  }
  TestServer& server() { return server_; }

  // Submits, waits until it runs, cancels, and returns how long the cancel took to land.
  milliseconds CancelWhileRunning(const Json& request) {
    const std::int64_t id = SubmitJob(server(), request);
    const Json running = WaitUntilRunning(server(), id);
    EXPECT_EQ(running["status"], "running") << running.dump();
    std::this_thread::sleep_for(milliseconds(200));
    const auto t0 = steady_clock::now();
    const HttpResult del = server().Delete("/api/v1/jobs/" + std::to_string(id));
    EXPECT_EQ(del.status, 202) << del.body;
    const Json job = WaitForJob(server(), id, std::chrono::seconds(30));
    EXPECT_EQ(job["status"], "cancelled") << job.dump();
    return std::chrono::duration_cast<milliseconds>(steady_clock::now() - t0);
  }

 private:
  TestServer server_;
};

TEST_F(DpOptimizeApiTest, DpJobReportsTheOptimumTheGapOfACalibrationAndStoresTheDerivedSchedule) {
  const std::int64_t id = SubmitJob(server(), {{"type", "dp"},
                                               {"cycle", "udds"},
                                               {"initial_soc_pct", 35},
                                               {"params", kSmallDp},
                                               {"calibration", {{"name", "cal"}, {"version", 1}}},
                                               {"derived_calibration", "dp-cal"},
                                               {"note", "DP-derived from udds"}});
  const Json job = WaitForJob(server(), id);
  ASSERT_EQ(job["status"], "succeeded") << job.dump();
  EXPECT_EQ(job["type"], "dp");
  EXPECT_EQ(job["progress"], 1.0);
  EXPECT_EQ(job["inputs"]["vehicle"]["name"], kDemoVehicle);  // the calibration's source vehicle
  const Json& result = job["result"];
  const Json& summary = result["summary"];
  EXPECT_EQ(summary["initial_soc_pct"], 35.0);
  EXPECT_GE(summary["final_soc_pct"].get<double>(), 35.0 - 1e-9);
  EXPECT_GT(summary["fuel_g"].get<double>(), 0.0);
  EXPECT_EQ(summary["dp"]["soc_points"], 61);
  EXPECT_EQ(summary["dp"]["threads"], 1);  // a job runs on its worker's thread
  // The stored calibration, simulated on the same cycle, is behind the optimum.
  EXPECT_EQ(result["calibration"]["name"], "cal");
  EXPECT_GT(result["calibration"]["fuel_g"].get<double>(), summary["fuel_g"].get<double>());
  EXPECT_GT(result["calibration"]["gap_to_dp_pct"].get<double>(), 0.0);
  // The DP-derived schedule is the first version of dp-cal, with the gap in its source.
  ASSERT_EQ(result["derived"]["calibration"]["name"], "dp-cal");
  EXPECT_EQ(result["derived"]["calibration"]["version"], 1);
  const HttpResult stored = server().Get("/api/v1/calibrations/dp-cal/versions/1");
  ASSERT_EQ(stored.status, 200) << stored.body;
  const Json version = stored.Json();
  EXPECT_EQ(version["state"], "draft");
  const Json& source = version["calibration"]["source"];
  EXPECT_EQ(source["kind"], "dp_derived");
  EXPECT_EQ(source["gap_to_dp_pct"], result["derived"]["gap_to_dp_pct"]);
  EXPECT_EQ(source["job_id"], id);
  EXPECT_EQ(source["cycle"]["name"], "udds");
  EXPECT_EQ(version["calibration"]["schedule"]["gears"], 8);
  // The derived calibration runs like any other: a simulate job on it succeeds.
  const std::int64_t sim = SubmitJob(server(), {{"type", "simulate"},
                                                {"vehicle", kDemoVehicle},
                                                {"calibration", {{"name", "dp-cal"}, {"version", 1}}},
                                                {"cycle", "udds"}});
  EXPECT_EQ(WaitForJob(server(), sim)["status"], "succeeded");
}

// Issue 17: a dp job keeps its optimal trajectory's time series like a run's, and its
// operating points are an SVG on the engine (efficiency, BSFC) and motor maps whose
// time-weighted shares sum to 100 %.
TEST_F(DpOptimizeApiTest, ADpJobSplitsACalibrationsGapIntoItsGearsAndItsTorqueSplit) {
  const std::int64_t id = SubmitJob(server(), {{"type", "dp"},
                                               {"cycle", "hwfet"},
                                               {"params", kSmallDp},
                                               {"calibration", "cal"},
                                               {"gap_decomposition", true}});
  const Json job = WaitForJob(server(), id);
  ASSERT_EQ(job["status"], "succeeded") << job.dump();
  const Json& result = job["result"];
  const Json& d = result["calibration"]["decomposition"];
  ASSERT_TRUE(d["valid"].get<bool>()) << d.dump();
  // The optimum is the one at the calibration's end SOC, and the shares add up to the gap.
  EXPECT_NEAR(result["summary"]["dp"]["final_soc_min_pct"].get<double>(), d["final_soc_pct"].get<double>(), 1e-6);
  EXPECT_NEAR(result["calibration"]["final_soc_pct"].get<double>(), d["final_soc_pct"].get<double>(), 1e-9);
  EXPECT_NEAR(d["dp_fuel_g"].get<double>(), result["summary"]["fuel_g"].get<double>(), 1e-9);
  EXPECT_NEAR(d["gap_pct"].get<double>(), d["schedule_share_pct"].get<double>() + d["torque_split_share_pct"].get<double>(),
              1e-6);
  EXPECT_GE(d["dp_fixed_gears_fuel_g"].get<double>(), d["dp_fuel_g"].get<double>() * (1 - 1e-9));
  EXPECT_GT(d["fixed_gear_steps"].get<int>(), 100);
  EXPECT_EQ(job["progress"], 1.0);
}

TEST_F(DpOptimizeApiTest, ADpJobHeldToAMinimumEngineOnTimeHasNoShortEvent) {
  Json params = kSmallDp;
  params["min_engine_on_s"] = 5;
  const std::int64_t id =
      SubmitJob(server(), {{"type", "dp"}, {"vehicle", kDemoVehicle}, {"cycle", "udds"}, {"params", params}});
  const Json job = WaitForJob(server(), id);
  ASSERT_EQ(job["status"], "succeeded") << job.dump();
  EXPECT_EQ(job["result"]["summary"]["short_engine_on_events"], 0) << job["result"]["summary"].dump();
  EXPECT_EQ(job["result"]["summary"]["dp"]["min_engine_on_s"], 5.0);
  EXPECT_GT(job["result"]["summary"]["engine_starts"].get<int>(), 0);
}

TEST_F(DpOptimizeApiTest, ADpJobKeepsItsOptimalTrajectoryAndItsOperatingPoints) {
  const std::int64_t id =
      SubmitJob(server(), {{"type", "dp"}, {"vehicle", kDemoVehicle}, {"cycle", "udds"}, {"params", kSmallDp}});
  const Json job = WaitForJob(server(), id);
  ASSERT_EQ(job["status"], "succeeded") << job.dump();
  const std::string series = "/api/v1/jobs/" + std::to_string(id) + "/timeseries";
  EXPECT_EQ(job["result"]["timeseries"], series);
  const HttpResult json = server().Get(series + "?format=json");
  ASSERT_EQ(json.status, 200) << json.body;
  const Json columns = json.Json();
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < columns["signals"].size(); ++i) index[columns["signals"][i]["name"]] = i;
  for (const char* signal : {"time_s", "engine_speed_rpm", "engine_torque_nm", "motor_speed_rpm", "motor_torque_nm",
                             "gear", "soc_pct", "engine_on"}) {
    ASSERT_TRUE(index.count(signal)) << signal << ": " << columns["signals"].dump();
  }
  const Json& time = columns["data"][index["time_s"]];
  EXPECT_EQ(time.size(), 1370u);  // udds: one row per 1 s step and the initial state
  EXPECT_EQ(time.back(), 1369);
  // The series ends where the optimum's summary does.
  EXPECT_NEAR(columns["data"][index["soc_pct"]].back().get<double>(),
              job["result"]["summary"]["final_soc_pct"].get<double>(), 1e-3);
  const HttpResult csv = server().Get(series + "?format=csv");
  ASSERT_EQ(csv.status, 200);
  EXPECT_EQ(csv.body.rfind("time_s,", 0), 0u) << csv.body.substr(0, 80);
  EXPECT_EQ(server().Get(series + "?format=mf4").status, 200);

  const std::string plot = "/api/v1/jobs/" + std::to_string(id) + "/plots/operating-points.svg";
  for (const std::string query : {"", "?view=bsfc", "?machine=motor"}) {
    const HttpResult svg = server().Get(plot + query);
    ASSERT_EQ(svg.status, 200) << query << ": " << svg.body;
    EXPECT_EQ(svg.Header("content-type"), "image/svg+xml");
    EXPECT_NE(svg.body.find("DP optimum, udds from 35 % (job " + std::to_string(id) + ")"), std::string::npos) << query;
    const std::vector<double> shares = PointShares(svg.body);
    EXPECT_GT(shares.size(), 5u) << query;
    double total = 0;
    for (const double share : shares) total += share;
    EXPECT_NEAR(total, 100, 0.05) << query;
  }
  EXPECT_EQ(server().Get(plot + "?machine=motor&view=bsfc").status, 400);
  // Not a dp job, no such job: 404.
  const std::int64_t simulate = SubmitJob(server(), {{"type", "simulate"}, {"calibration", "cal"}, {"cycle", "udds"}});
  ASSERT_EQ(WaitForJob(server(), simulate)["status"], "succeeded");
  EXPECT_EQ(server().Get("/api/v1/jobs/" + std::to_string(simulate) + "/timeseries").status, 404);
  EXPECT_EQ(server().Get("/api/v1/jobs/999/plots/operating-points.svg").status, 404);
}

TEST_F(DpOptimizeApiTest, DpAndOptimizeRequestsAreValidatedAtSubmit) {
  auto pointer = [&](const Json& request) {
    const HttpResult r = server().Post("/api/v1/jobs", request.dump(), "application/json");
    EXPECT_EQ(r.status, 400) << r.body;
    return r.Json()["errors"][0]["pointer"].get<std::string>();
  };
  EXPECT_EQ(pointer({{"type", "dp"}, {"vehicle", kDemoVehicle}}), "/cycle");
  EXPECT_EQ(pointer({{"type", "dp"}, {"cycle", "udds"}}), "/vehicle");
  EXPECT_EQ(pointer({{"type", "dp"}, {"vehicle", kDemoVehicle}, {"cycle", "udds"}, {"params", {{"soc_step_pct", 0}}}}),
            "/params/soc_step_pct");
  EXPECT_EQ(pointer({{"type", "dp"}, {"vehicle", kDemoVehicle}, {"cycle", "udds"}, {"initial_soc_pct", 90}}),
            "/initial_soc_pct");
  EXPECT_EQ(pointer({{"type", "dp"}, {"vehicle", kDemoVehicle}, {"cycle", "nope"}}), "/cycle");
  EXPECT_EQ(pointer({{"type", "dp"}, {"vehicle", kDemoVehicle}, {"cycle", "udds"}, {"gap_decomposition", true}}),
            "/calibration");
  EXPECT_EQ(pointer({{"type", "dp"}, {"calibration", "cal"}, {"cycle", "udds"}, {"gap_decomposition", true},
                     {"params", {{"final_soc_min_pct", 35}}}}),
            "/params/final_soc_min_pct");
  EXPECT_EQ(pointer({{"type", "dp"}, {"vehicle", kDemoVehicle}, {"cycle", "udds"}, {"params", {{"min_engine_on_s", -1}}}}),
            "/params/min_engine_on_s");
  EXPECT_EQ(pointer({{"type", "optimize"}, {"calibration", "cal"}}), "/cycles");
  EXPECT_EQ(pointer({{"type", "optimize"}, {"calibration", "cal"}, {"cycles", {"udds"}},
                     {"options", {{"algorithm", "simplex"}}}}),
            "/options/algorithm");
  EXPECT_EQ(pointer({{"type", "optimize"}, {"calibration", "cal"}, {"cycles", {"udds"}},
                     {"options", {{"k_exp_values", {4}}}}}),
            "/options/k_exp_values/0");
  EXPECT_EQ(pointer({{"type", "optimize"}, {"calibration", "nope"}, {"cycles", {"udds"}}}), "/calibration");
  EXPECT_EQ(server().Post("/api/v1/jobs", Json{{"type", "dp"}}.dump(), "application/json", "viewer").status, 403);
}

TEST_F(DpOptimizeApiTest, OptimizeJobStoresTheNextVersionWithTheGapToTheOptimum) {
  const std::int64_t id = SubmitJob(server(), {{"type", "optimize"},
                                               {"calibration", {{"name", "cal"}, {"version", 1}}},
                                               {"cycles", {"udds"}},
                                               {"options", {{"max_evaluations", 16}, {"k_exp_values", {3}}}},
                                               {"dp_params", kSmallDp},
                                               {"note", "tuned on udds"}});
  const Json job = WaitForJob(server(), id);
  ASSERT_EQ(job["status"], "succeeded") << job.dump();
  EXPECT_EQ(job["progress"], 1.0);
  const Json& result = job["result"];
  EXPECT_EQ(result["calibration"]["name"], "cal");
  EXPECT_EQ(result["calibration"]["version"], 2);
  EXPECT_LE(result["evaluations"].get<int>(), 16);
  EXPECT_GT(result["gap_to_dp_pct"].get<double>(), 0.0);
  EXPECT_GT(result["start_gap_to_dp_pct"].get<double>(), 0.0);
  EXPECT_EQ(result["report"]["kind"], "optimize_report");
  const HttpResult stored = server().Get("/api/v1/calibrations/cal/versions/2");
  ASSERT_EQ(stored.status, 200) << stored.body;
  const Json version = stored.Json();
  const Json& source = version["calibration"]["source"];
  EXPECT_EQ(source["kind"], "optimized");
  EXPECT_EQ(source["gap_to_dp_pct"], result["gap_to_dp_pct"]);
  EXPECT_EQ(source["start"]["version"], 1);
  EXPECT_EQ(source["vehicle"]["name"], kDemoVehicle);
  EXPECT_TRUE(version["calibration"]["schedule"]["soc_dependent"].get<bool>());
  // The versions differ by their parameters (the diff endpoint sees them).
  const HttpResult diff = server().Get("/api/v1/calibrations/cal/versions/2/diff?against=1");
  EXPECT_EQ(diff.status, 200) << diff.body;
}

TEST_F(DpOptimizeApiTest, CancellingALongDpJobStopsItWithinASecond) {
  const milliseconds took = CancelWhileRunning(
      {{"type", "dp"}, {"vehicle", kDemoVehicle}, {"cycle", "eec"}, {"params", {{"soc_step_pct", 0.05}}}});
  EXPECT_LT(took.count(), 1000);
}

TEST_F(DpOptimizeApiTest, CancellingALongOptimizeJobStopsItWithinASecond) {
  const milliseconds took = CancelWhileRunning({{"type", "optimize"},
                                                {"calibration", "cal"},
                                                {"cycles", {"eec2"}},
                                                {"options", {{"max_evaluations", 5000}}},
                                                {"gap_to_dp", false}});
  EXPECT_LT(took.count(), 1000);
}

}  // namespace
}  // namespace hevcal::testing
