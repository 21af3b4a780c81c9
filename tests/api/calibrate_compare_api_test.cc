// The calibrate and compare jobs through the real HTTP API (issue 13 items 3 and 4):
// validation at submit (every field a pointer), the calibrated strategy stored as the next
// draft version of a named calibration with the report in its source and bound to its
// vehicle, the comparison table with one row per entry × cycle × initial SOC against the
// DP, and cancel. The first 300 s of UDDS and short searches keep the suite fast; the full
// figures are the golden test's (tests/sim/golden/strategy_comparison.md).
#include <chrono>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "tests/api/job_helpers.h"
#include "tests/api/server_fixture.h"

namespace hevcal::testing {
namespace {

using Json = nlohmann::json;
using std::chrono::milliseconds;
using std::chrono::steady_clock;

// The first `seconds` s of the shared UDDS, as its own cycle.
std::string UddsHead(int seconds) {
  std::istringstream in(ReadShared("data/cycles/udds.csv"));
  std::string line, out;
  for (int i = 0; i <= seconds && std::getline(in, line); ++i) out += line + "\n";
  return out;
}

class CalibrateCompareApiTest : public ::testing::Test {
 protected:
  CalibrateCompareApiTest() : server_(TestServer::Options{{"--job-workers", "2"}, ""}) {}
  void SetUp() override {
    server_.Start();
    UploadDemoVehicle(server_);
    UploadCycles(server_);
    const HttpResult r = server_.Post("/api/v1/cycles/udds-300", UddsHead(300), "text/csv");
    ASSERT_EQ(r.status, 201) << r.body;
    ASSERT_EQ(GenerateCalibration(server_, "cal", true), 1);
  }
  TestServer& server() { return server_; }

  // The pointers of a refused request's errors.
  std::vector<std::string> Pointers(const Json& request) {
    const HttpResult r = server().Post("/api/v1/jobs", request.dump(), "application/json");
    EXPECT_EQ(r.status, 400) << request.dump() << ": " << r.body;
    std::vector<std::string> pointers;
    if (r.status != 400) return pointers;
    for (const Json& e : r.Json().value("errors", Json::array())) pointers.push_back(e["pointer"].get<std::string>());
    EXPECT_FALSE(pointers.empty()) << r.body;
    return pointers;
  }

 private:
  TestServer server_;
};

const Json kShortCalibrate = {{"type", "calibrate"},
                              {"vehicle", kDemoVehicle},
                              {"cycles", {"udds-300"}},
                              {"initial_soc_pct", {35}},
                              {"schedules", {"eq12-2d"}},
                              {"max_evaluations", 12},
                              {"threads", 2}};

TEST_F(CalibrateCompareApiTest, CalibrateStoresTheNextDraftWithTheReportInItsSource) {
  Json request = kShortCalibrate;
  request["target"] = "cal";  // v1 is the generated one: this becomes v2
  request["note"] = "adaptive ECMS on the first 300 s of UDDS";
  request["min_engine_off_s"] = 1.5;
  request["motor_torque_refinements"] = 3;
  request["seed"] = 2;
  const std::int64_t id = SubmitJob(server(), request);
  const Json job = WaitForJob(server(), id, std::chrono::seconds(300));
  ASSERT_EQ(job["status"], "succeeded") << job.dump();
  EXPECT_EQ(job["progress"], 1.0);
  EXPECT_EQ(job["inputs"]["cycles"][0]["name"], "udds-300");
  const Json& result = job["result"];
  EXPECT_EQ(result["calibration"]["name"], "cal");
  EXPECT_EQ(result["calibration"]["version"], 2);
  EXPECT_EQ(result["calibration"]["state"], "draft");
  EXPECT_EQ(result["strategy"], "adaptive_ecms");
  EXPECT_EQ(result["schedule"], "eq12-2d");
  EXPECT_LE(result["evaluations"].get<int>(), 2 * 12);  // two restarts by default
  EXPECT_GE(result["dp_solves"].get<int>(), 2);  // the references and the report's DP
  EXPECT_EQ(result["summary"]["runs"], 1);
  EXPECT_EQ(result["report"]["kind"], "calibrate_report");
  ASSERT_EQ(result["report"]["runs"].size(), 1u);
  const Json& run = result["report"]["runs"][0];
  EXPECT_GE(run["fuel_g"].get<double>(), run["dp_same_end_soc_fuel_g"].get<double>() - 1e-6);
  EXPECT_EQ(result["summary"]["max_gap_same_end_soc_pct"], run["gap_same_end_soc_pct"]);

  const HttpResult stored = server().Get("/api/v1/calibrations/cal/versions/2");
  ASSERT_EQ(stored.status, 200) << stored.body;
  const Json version = stored.Json();
  EXPECT_EQ(version["state"], "draft");
  EXPECT_EQ(version["note"], "adaptive ECMS on the first 300 s of UDDS");
  const Json& cal = version["calibration"];
  EXPECT_EQ(cal["torque_split"]["strategy"], "adaptive_ecms");
  EXPECT_EQ(cal["torque_split"]["adaptive_ecms"]["min_engine_off_s"], 1.5);
  EXPECT_EQ(cal["torque_split"]["motor_torque_refinements"], 3);
  ASSERT_EQ(result["report"]["restarts"].size(), 2u);  // seeds 2 and 3, the winner's in the source
  EXPECT_EQ(result["report"]["restarts"][0]["seed"], 2);
  EXPECT_EQ(cal["source"]["seed"], result["report"]["seed"]);
  EXPECT_TRUE(cal["source"]["seed"] == 2 || cal["source"]["seed"] == 3) << cal["source"];
  EXPECT_EQ(cal["schedule"]["gears"], 8);
  const Json& source = cal["source"];
  EXPECT_EQ(source["kind"], "calibrated");
  EXPECT_EQ(source["job_id"], id);
  EXPECT_EQ(source["vehicle"]["name"], kDemoVehicle);
  EXPECT_EQ(source["vehicle"]["version"], 1);
  EXPECT_EQ(source["cycles"][0]["name"], "udds-300");
  EXPECT_EQ(source["report"], result["report"]);
  // Bound to its vehicle: a simulate job without a vehicle runs it on the demo vehicle.
  const std::int64_t sim = SubmitJob(
      server(), {{"type", "simulate"}, {"calibration", {{"name", "cal"}, {"version", 2}}}, {"cycle", "udds"}});
  const Json simulated = WaitForJob(server(), sim);
  ASSERT_EQ(simulated["status"], "succeeded") << simulated.dump();
  EXPECT_EQ(simulated["inputs"]["vehicle"]["name"], kDemoVehicle);
}

TEST_F(CalibrateCompareApiTest, CalibrateAndCompareRequestsAreValidatedAtSubmitEveryFieldAtOnce) {
  using V = std::vector<std::string>;
  EXPECT_EQ(Pointers({{"type", "calibrate"}}), V{"/vehicle"});
  auto with = [](Json request, const char* key, Json value) {
    request[key] = std::move(value);
    return request;
  };
  EXPECT_EQ(Pointers(with(kShortCalibrate, "strategy", "fuzzy")), V{"/strategy"});
  EXPECT_EQ(Pointers(with(kShortCalibrate, "schedules", {"eq12-2d", "dp-9d"})), V{"/schedules/1"});
  EXPECT_EQ(Pointers(with(kShortCalibrate, "max_evaluations", 3)), V{"/max_evaluations"});
  EXPECT_EQ(Pointers(with(kShortCalibrate, "max_evaluations", 10000001)), V{"/max_evaluations"});
  EXPECT_EQ(Pointers(with(kShortCalibrate, "threads", 1000)), V{"/threads"});
  EXPECT_EQ(Pointers(with(kShortCalibrate, "initial_soc_pct", {35, 99})), V{"/initial_soc_pct/1"});
  EXPECT_EQ(Pointers(with(kShortCalibrate, "cycles", {"udds-300", "nope"})), V{"/cycles/1"});
  EXPECT_EQ(Pointers(with(kShortCalibrate, "cycles", {"udds", "udds"})), V{"/cycles/1"});
  EXPECT_EQ(Pointers(with(kShortCalibrate, "algorithm", "simplex")), V{"/algorithm"});
  EXPECT_EQ(Pointers(with(kShortCalibrate, "min_engine_off_s", -1)), V{"/min_engine_off_s"});
  EXPECT_EQ(Pointers(with(kShortCalibrate, "min_engine_off_s", 4000)), V{"/min_engine_off_s"});
  EXPECT_EQ(Pointers(with(kShortCalibrate, "motor_torque_refinements", 21)), V{"/motor_torque_refinements"});
  EXPECT_EQ(Pointers(with(kShortCalibrate, "motor_torque_refinements", -1)), V{"/motor_torque_refinements"});
  EXPECT_EQ(Pointers(with(kShortCalibrate, "seed", -1)), V{"/seed"});
  EXPECT_EQ(Pointers(with(kShortCalibrate, "restarts", 0)), V{"/restarts"});
  EXPECT_EQ(Pointers(with(kShortCalibrate, "restarts", 17)), V{"/restarts"});
  // Shape errors of several fields come together.
  EXPECT_EQ(Pointers(with(with(kShortCalibrate, "threads", 0), "soc_target_pct", 150)),
            (V{"/soc_target_pct", "/threads"}));

  const Json compare = {{"type", "compare"},          {"vehicle", kDemoVehicle}, {"strategies", {"cost"}},
                        {"schedules", {"eq12-2d"}},   {"cycles", {"udds-300"}},  {"initial_soc_pct", {35}}};
  EXPECT_EQ(Pointers(with(compare, "strategies", {"cost", "x", "cost"})), (V{"/strategies/1", "/strategies/2"}));
  EXPECT_EQ(Pointers(with(compare, "dp_min_engine_on_s", 61)), V{"/dp_min_engine_on_s"});
  EXPECT_EQ(Pointers(with(compare, "dp_min_engine_on_s", "5")), V{"/dp_min_engine_on_s"});
  EXPECT_EQ(Pointers(with(compare, "schedules", {"own"})), V{"/schedules/0"});
  EXPECT_EQ(Pointers(with(compare, "strategies", Json::array())), V{"/strategies"});
  EXPECT_EQ(Pointers(with(compare, "calibrations", {"nope"})), V{"/calibrations/0"});
  EXPECT_EQ(Pointers(with(compare, "initial_soc_pct", 95)), V{"/initial_soc_pct/0"});
  EXPECT_EQ(Pointers(with(compare, "cycles", {"nope"})), V{"/cycles/0"});
  EXPECT_EQ(Pointers(with(compare, "threads", 100000)), V{"/threads"});
  EXPECT_EQ(server().Post("/api/v1/jobs", compare.dump(), "application/json", "viewer").status, 403);
  EXPECT_EQ(server().Post("/api/v1/jobs", kShortCalibrate.dump(), "application/json", "viewer").status, 403);
}

TEST_F(CalibrateCompareApiTest, CompareGivesOneRowPerEntryCycleAndSocAgainstTheDp) {
  const std::int64_t id = SubmitJob(server(), {{"type", "compare"},
                                               {"vehicle", kDemoVehicle},
                                               {"strategies", {"cost", "aecms"}},
                                               {"schedules", {"eq12-2d"}},
                                               {"calibrations", {{{"name", "cal"}, {"version", 1}}}},
                                               {"cycles", {"udds-300"}},
                                               {"initial_soc_pct", {35, 40}},
                                               {"threads", 2}});
  const Json job = WaitForJob(server(), id, std::chrono::seconds(300));
  ASSERT_EQ(job["status"], "succeeded") << job.dump();
  EXPECT_EQ(job["progress"], 1.0);
  EXPECT_TRUE(job["inputs"]["dp_cycles"].is_null() || job["inputs"]["dp_cycles"].empty());  // no dp-* schedule
  const Json& result = job["result"];
  EXPECT_EQ(result["vehicle"]["name"], kDemoVehicle);
  EXPECT_FALSE(result.contains("vehicle_mismatch"));
  const Json& rows = result["table"]["rows"];
  ASSERT_EQ(rows.size(), 6u);  // (2 strategies × 1 schedule + 1 calibration) × 1 cycle × 2 SOCs
  EXPECT_EQ(rows[0]["strategy"], "cost_function");
  EXPECT_EQ(rows[2]["strategy"], "adaptive_ecms");
  EXPECT_EQ(rows[4]["strategy"], "cal v1");
  EXPECT_EQ(rows[4]["schedule"], "own");
  EXPECT_EQ(rows[5]["initial_soc_pct"], 40.0);
  for (const Json& row : rows) {
    EXPECT_EQ(row["cycle"], "udds-300");
    EXPECT_GT(row["fuel_g"].get<double>(), 0.0) << row.dump();
    EXPECT_GE(row["fuel_g"].get<double>(), row["dp_same_end_soc_fuel_g"].get<double>() - 1e-6) << row.dump();
    EXPECT_TRUE(row["gap_same_end_soc_pct"].is_number()) << row.dump();
  }
  const std::string csv = result["csv"].get<std::string>();
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);
}

TEST_F(CalibrateCompareApiTest, CancellingACalibrateJobStopsItPromptly) {
  Json request = kShortCalibrate;
  request["cycles"] = {"eec2"};
  request["max_evaluations"] = 5000;
  request["threads"] = 1;
  const std::int64_t id = SubmitJob(server(), request);
  const Json running = WaitUntilRunning(server(), id);
  ASSERT_EQ(running["status"], "running") << running.dump();
  std::this_thread::sleep_for(milliseconds(300));
  const auto t0 = steady_clock::now();
  ASSERT_EQ(server().Delete("/api/v1/jobs/" + std::to_string(id)).status, 202);
  const Json job = WaitForJob(server(), id, std::chrono::seconds(30));
  EXPECT_EQ(job["status"], "cancelled") << job.dump();
  EXPECT_LT(std::chrono::duration_cast<milliseconds>(steady_clock::now() - t0).count(), 2000);
  EXPECT_EQ(server().Get(std::string("/api/v1/calibrations/") + kDemoVehicle + "-adaptive_ecms-calibrated").status, 404);
}

}  // namespace
}  // namespace hevcal::testing
