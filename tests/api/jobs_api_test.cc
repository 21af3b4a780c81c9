// Jobs through the real HTTP API: validation at submit time, resolved input versions and
// timings, 30 concurrent simulate jobs with their stored runs, cancelling a long sweep
// within a second, a full queue answering 429, and a SIGKILL in the middle of a job
// (interrupted, then completed after the restart; a second interruption fails it).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "server/mdf4/mdf4_reader.h"
#include "tests/api/job_helpers.h"
#include "tests/api/server_fixture.h"

namespace hevcal::testing {
namespace {

using Json = nlohmann::json;
using std::chrono::milliseconds;
using std::chrono::steady_clock;

constexpr const char* kCal = "cal";

class JobsApiTest : public ::testing::Test {
 protected:
  explicit JobsApiTest(std::vector<std::string> extra = {"--job-workers", "2"})
      : server_(TestServer::Options{std::move(extra), ""}) {}
  void SetUp() override {
    server_.Start();
    UploadDemoVehicle(server_);
    UploadCycles(server_);
  }
  TestServer& server() { return server_; }

 private:
  TestServer server_;
};

bool HistoryHas(const Json& job, const std::string& status) {
  for (const Json& entry : job["history"]) {
    if (entry["status"] == status) return true;
  }
  return false;
}

TEST_F(JobsApiTest, SubmitValidatesAndResolvesEveryInputToAVersion) {
  const HttpResult unknown = server().Post("/api/v1/jobs", R"({"type":"bake"})", "application/json");
  EXPECT_EQ(unknown.status, 400);
  EXPECT_EQ(unknown.Json()["errors"][0]["pointer"], "/type");
  const HttpResult no_vehicle = server().Post(
      "/api/v1/jobs", R"({"type":"generate","vehicle":"nope","calibration":"c"})", "application/json");
  EXPECT_EQ(no_vehicle.status, 400);
  EXPECT_EQ(no_vehicle.Json()["errors"][0]["pointer"], "/vehicle");
  const HttpResult bad_params = server().Post(
      "/api/v1/jobs", R"({"type":"generate","vehicle":"p3-camaro-demo","calibration":"c","params":{"hysteresis_kph":-1}})",
      "application/json");
  EXPECT_EQ(bad_params.status, 400);
  EXPECT_EQ(bad_params.Json()["errors"][0]["pointer"], "/params/hysteresis_kph") << bad_params.body;
  EXPECT_EQ(server().Post("/api/v1/jobs", R"({"type":"generate","vehicle":"p3-camaro-demo","calibration":"c","x":1})",
                          "application/json")
                .status,
            400);
  EXPECT_EQ(server().Post("/api/v1/jobs", R"({"type":"generate"})", "application/json", "viewer").status, 403);

  const std::int64_t id = SubmitJob(server(), {{"type", "generate"},
                                               {"vehicle", {{"name", kDemoVehicle}}},
                                               {"calibration", kCal},
                                               {"note", "first try"}});
  const Json job = WaitForJob(server(), id);
  ASSERT_EQ(job["status"], "succeeded") << job.dump();
  EXPECT_EQ(job["type"], "generate");
  EXPECT_EQ(job["progress"], 1.0);
  EXPECT_EQ(job["created_by"], "engineer");
  EXPECT_EQ(job["inputs"]["vehicle"]["version"], 1);  // "latest" resolved at submit time
  EXPECT_EQ(job["attempts"], 1);
  EXPECT_FALSE(job["started_at"].is_null());
  EXPECT_FALSE(job["finished_at"].is_null());
  EXPECT_GE(job["wait_ms"].get<std::int64_t>(), 0);
  EXPECT_TRUE(HistoryHas(job, "queued") && HistoryHas(job, "running") && HistoryHas(job, "succeeded"));
  EXPECT_EQ(job["result"]["calibration"]["name"], kCal);
  EXPECT_EQ(job["result"]["calibration"]["version"], 1);
  const Json calibration = server().Get(std::string("/api/v1/calibrations/") + kCal + "/versions/1").Json();
  EXPECT_EQ(calibration["job_id"], id);
  EXPECT_EQ(calibration["note"], "first try");

  // Composites need the stored cycles they are built from, and say which is missing.
  const HttpResult missing = server().Post(
      "/api/v1/jobs", R"({"type":"simulate","calibration":"cal","cycle":"nycc"})", "application/json");
  EXPECT_EQ(missing.status, 400);
  EXPECT_NE(missing.Json()["detail"].get<std::string>().find("nycc"), std::string::npos);

  const Json listed = server().Get("/api/v1/jobs?type=generate&status=succeeded").Json();
  ASSERT_EQ(listed["jobs"].size(), 1u);
  EXPECT_EQ(listed["jobs"][0]["id"], id);
  EXPECT_FALSE(listed["jobs"][0].contains("result"));
  // Without filters every job is listed (no filter means none, not "status = ''").
  const Json all = server().Get("/api/v1/jobs").Json();
  ASSERT_GE(all["jobs"].size(), 1u);
  EXPECT_EQ(all["jobs"][0]["id"], id);
  EXPECT_EQ(server().Get("/api/v1/jobs?status=bogus").status, 400);
  EXPECT_EQ(server().Get("/api/v1/jobs/999").status, 404);
}

// An initial SOC outside the vehicle's battery window (20..80 % on the demo pack) cannot
// run: refused at submit with the window named, no job stored.
TEST_F(JobsApiTest, AnInitialSocOutsideTheBatteryWindowIsRefusedAtSubmit) {
  ASSERT_EQ(GenerateCalibration(server(), kCal, false), 1);
  const std::size_t jobs_before = server().Get("/api/v1/jobs").Json()["jobs"].size();
  const HttpResult low = server().Post(
      "/api/v1/jobs", R"({"type":"simulate","calibration":"cal","cycle":"udds","initial_soc_pct":5})",
      "application/json");
  EXPECT_EQ(low.status, 400) << low.body;
  ASSERT_TRUE(low.IsProblem());
  EXPECT_EQ(low.Json()["errors"][0]["pointer"], "/initial_soc_pct");
  EXPECT_EQ(low.Json()["errors"][0]["detail"], "must lie within the battery's window 20..80 %") << low.body;
  const HttpResult sweep = server().Post(
      "/api/v1/jobs",
      R"({"type":"sweep","calibrations":["cal"],"cycles":["udds"],"initial_soc_pct":[35,85]})",
      "application/json");
  EXPECT_EQ(sweep.status, 400) << sweep.body;
  EXPECT_EQ(sweep.Json()["errors"][0]["pointer"], "/initial_soc_pct/1") << sweep.body;
  EXPECT_EQ(server().Get("/api/v1/jobs").Json()["jobs"].size(), jobs_before);
  // The window's edges themselves are allowed.
  const std::int64_t id = SubmitJob(
      server(), {{"type", "simulate"}, {"calibration", kCal}, {"cycle", "udds"}, {"initial_soc_pct", 80}});
  EXPECT_EQ(WaitForJob(server(), id)["status"], "succeeded");
}

TEST_F(JobsApiTest, CompositeCyclesNameTheMissingStoredCycle) {
  TestServer bare;
  bare.Start();
  UploadDemoVehicle(bare);
  ASSERT_EQ(GenerateCalibration(bare, kCal, false), 1);
  const HttpResult udds = bare.Post("/api/v1/cycles/udds", ReadShared("data/cycles/udds.csv"), "text/csv");
  ASSERT_EQ(udds.status, 201);
  const HttpResult r = bare.Post("/api/v1/jobs", R"({"type":"simulate","calibration":"cal","cycle":"eec"})",
                                 "application/json");
  EXPECT_EQ(r.status, 400);
  EXPECT_TRUE(r.IsProblem());
  EXPECT_EQ(r.Json()["errors"][0]["pointer"], "/cycle");
  EXPECT_NE(r.Json()["detail"].get<std::string>().find("'hwfet'"), std::string::npos) << r.body;
}

TEST_F(JobsApiTest, ThirtyConcurrentSimulateJobsAllSucceedAndStoreTheirRuns) {
  ASSERT_EQ(GenerateCalibration(server(), kCal, false), 1);
  constexpr int kJobs = 30;
  std::vector<std::int64_t> ids(kJobs, 0);
  std::vector<std::thread> clients;
  for (int i = 0; i < kJobs; ++i) {
    clients.emplace_back([&, i] {
      const Json request = {{"type", "simulate"},
                            {"calibration", {{"name", kCal}, {"version", 1}}},
                            {"cycle", i % 3 == 0 ? "eec" : (i % 3 == 1 ? "udds" : "hwfet")},
                            {"initial_soc_pct", 33 + i % 5},
                            {"timeseries", i < 3}};
      const HttpResult r = server().Post("/api/v1/jobs", request.dump(), "application/json");
      if (r.status == 202) ids[static_cast<std::size_t>(i)] = r.Json()["id"].get<std::int64_t>();
    });
  }
  for (std::thread& t : clients) t.join();
  for (int i = 0; i < kJobs; ++i) ASSERT_GT(ids[static_cast<std::size_t>(i)], 0) << "submit " << i;
  for (int i = 0; i < kJobs; ++i) {
    const Json job = WaitForJob(server(), ids[static_cast<std::size_t>(i)], std::chrono::seconds(300));
    ASSERT_EQ(job["status"], "succeeded") << job.dump();
    const std::int64_t run_id = job["result"]["run_id"].get<std::int64_t>();
    const HttpResult run = server().Get("/api/v1/runs/" + std::to_string(run_id));
    ASSERT_EQ(run.status, 200) << run.body;
    const Json r = run.Json();
    EXPECT_EQ(r["job_id"], ids[static_cast<std::size_t>(i)]);
    EXPECT_EQ(r["calibration"], (Json{{"name", kCal}, {"version", 1}}));
    EXPECT_EQ(r["vehicle"]["version"], 1);
    EXPECT_EQ(r["initial_soc_pct"], 33 + i % 5);
    EXPECT_NEAR(r["summary"]["initial_soc_pct"].get<double>(), 33 + i % 5, 1e-9);
    EXPECT_GT(r["summary"]["fuel_g"].get<double>(), 0.0);
    EXPECT_LT(std::abs(r["summary"]["energy_balance_error_pct"].get<double>()), 0.5);
    if (i % 3 == 0) {
      EXPECT_EQ(r["cycle"], "eec");
      EXPECT_EQ(r["cycle_inputs"]["cycles"].size(), 3u);
      EXPECT_EQ(r["summary"]["segments"].size(), 4u);
      EXPECT_TRUE(r["summary"].contains("weighted"));
    }
  }
  EXPECT_EQ(server().Get("/api/v1/runs?limit=100").Json()["runs"].size(), static_cast<std::size_t>(kJobs));

  // The first runs kept their time series: CSV and column JSON with the same rows.
  const Json first = GetJob(server(), ids[1]);
  const std::string run_path = "/api/v1/runs/" + std::to_string(first["result"]["run_id"].get<std::int64_t>());
  const HttpResult csv = server().Get(run_path + "/timeseries?format=csv");
  ASSERT_EQ(csv.status, 200);
  EXPECT_EQ(csv.body.rfind("time_s,target_speed_kph,speed_kph,", 0), 0u);
  const HttpResult json = server().Get(run_path + "/timeseries?format=json");
  ASSERT_EQ(json.status, 200);
  const Json series = json.Json();
  ASSERT_EQ(series["signals"][0]["name"], "time_s");
  EXPECT_EQ(series["signals"][0]["unit"], "s");
  const std::size_t rows = static_cast<std::size_t>(std::count(csv.body.begin(), csv.body.end(), '\n')) - 1;
  EXPECT_EQ(series["data"][0].size(), rows);
  EXPECT_EQ(series["data"].size(), series["signals"].size());
  EXPECT_EQ(server().Get(run_path + "/timeseries?format=xml").status, 400);
  // MDF4: the reader finds every signal but time_s (the master) with the JSON's values.
  const HttpResult mf4 = server().Get(run_path + "/timeseries?format=mf4");
  ASSERT_EQ(mf4.status, 200);
  EXPECT_EQ(mf4.Header("content-type"), "application/octet-stream");
  EXPECT_NE(mf4.Header("content-disposition").find(".mf4"), std::string::npos);
  const auto file = mdf4::ParseMdf4(mf4.body);
  ASSERT_TRUE(file.ok()) << file.status().message();
  ASSERT_EQ(file->groups.size(), 1u);
  const mdf4::ChannelGroup& group = file->groups[0];
  EXPECT_EQ(group.time_s.size(), rows);
  ASSERT_EQ(group.channels.size() + 1, series["signals"].size());
  for (std::size_t i = 1; i < series["signals"].size(); ++i) {
    EXPECT_EQ(group.channels[i - 1].name, series["signals"][i]["name"]);
  }
  const auto soc = file->Find("soc_pct");
  ASSERT_TRUE(soc.ok());
  const Json& soc_json = series["data"][13];
  ASSERT_EQ(series["signals"][13]["name"], "soc_pct");
  EXPECT_NEAR(soc->channel->values.back(), soc_json.back().get<double>(), 1e-9);
  EXPECT_EQ(soc->channel->unit, "%");
  const auto mode = file->Find("mode");
  ASSERT_TRUE(mode.ok());
  EXPECT_NE(mode->channel->comment.find("1 ev"), std::string::npos);
  const HttpResult traces = server().Get(run_path + "/plots/traces.svg");
  ASSERT_EQ(traces.status, 200);
  EXPECT_EQ(traces.Header("content-type"), "image/svg+xml");
  EXPECT_NE(traces.body.find("<svg"), std::string::npos);
}

TEST_F(JobsApiTest, CancelStopsALongSweepWithinASecond) {
  ASSERT_EQ(GenerateCalibration(server(), kCal, false), 1);
  const std::int64_t id = SubmitJob(server(), LongSweep(kCal, 2000));
  const Json running = WaitUntilRunning(server(), id);
  ASSERT_EQ(running["status"], "running") << running.dump();
  std::this_thread::sleep_for(milliseconds(300));
  const auto asked = steady_clock::now();
  const HttpResult cancel = server().Delete("/api/v1/jobs/" + std::to_string(id));
  ASSERT_EQ(cancel.status, 202) << cancel.body;
  EXPECT_TRUE(cancel.Json()["cancel_requested"].get<bool>());
  const Json job = WaitForJob(server(), id, std::chrono::seconds(10));
  const auto took = steady_clock::now() - asked;
  EXPECT_EQ(job["status"], "cancelled") << job.dump();
  EXPECT_LT(std::chrono::duration_cast<milliseconds>(took).count(), 1000);
  EXPECT_TRUE(job["cancel_requested"].get<bool>());
  EXPECT_LT(job["progress"].get<double>(), 1.0);
  // Cancelling a finished job changes nothing.
  const HttpResult again = server().Delete("/api/v1/jobs/" + std::to_string(id));
  EXPECT_EQ(again.status, 200);
  EXPECT_EQ(again.Json()["status"], "cancelled");
  EXPECT_EQ(server().Delete("/api/v1/jobs/12345").status, 404);
}

class SmallQueueTest : public JobsApiTest {
 protected:
  SmallQueueTest() : JobsApiTest({"--job-workers", "1", "--job-queue-limit", "2"}) {}
};

TEST_F(SmallQueueTest, AFullQueueAnswers429AndQueuedJobsCancelAtOnce) {
  ASSERT_EQ(GenerateCalibration(server(), kCal, false), 1);
  const std::int64_t busy = SubmitJob(server(), LongSweep(kCal, 2000));
  ASSERT_EQ(WaitUntilRunning(server(), busy)["status"], "running");
  const std::int64_t a = SubmitJob(server(), LongSweep(kCal, 2));
  const std::int64_t b = SubmitJob(server(), LongSweep(kCal, 2));
  const HttpResult full = server().Post("/api/v1/jobs", LongSweep(kCal, 2).dump(), "application/json");
  EXPECT_EQ(full.status, 429) << full.body;
  EXPECT_TRUE(full.IsProblem());
  EXPECT_EQ(full.Header("retry-after"), "1");
  // A queued job is cancelled at once and frees its place.
  const HttpResult cancelled = server().Delete("/api/v1/jobs/" + std::to_string(a));
  EXPECT_EQ(cancelled.status, 202);
  EXPECT_EQ(cancelled.Json()["status"], "cancelled");
  EXPECT_FALSE(cancelled.Json()["cancel_requested"].get<bool>());
  const std::int64_t c = SubmitJob(server(), LongSweep(kCal, 2));
  EXPECT_GT(c, 0);
  // Progress is written while the sweep runs.
  double progress = 0.0;
  const auto deadline = steady_clock::now() + std::chrono::seconds(60);
  while (progress == 0.0 && steady_clock::now() < deadline) {
    progress = GetJob(server(), busy)["progress"].get<double>();
    std::this_thread::sleep_for(milliseconds(50));
  }
  EXPECT_GT(progress, 0.0);
  EXPECT_LT(progress, 1.0);
  server().Delete("/api/v1/jobs/" + std::to_string(busy));
  EXPECT_EQ(WaitForJob(server(), busy)["status"], "cancelled");
  EXPECT_EQ(WaitForJob(server(), b)["status"], "succeeded");
  EXPECT_EQ(WaitForJob(server(), c)["status"], "succeeded");
  const Json sweep = GetJob(server(), c);
  EXPECT_EQ(sweep["result"]["table"]["columns"].size(), 2u);
  EXPECT_NE(sweep["result"]["csv"].get<std::string>().find("metric,label,unit"), std::string::npos);
}

class CrashTest : public JobsApiTest {
 protected:
  CrashTest() : JobsApiTest({"--job-workers", "1"}) {}
};

TEST_F(CrashTest, ASigkillMidJobLeavesItInterruptedAndItCompletesAfterRestart) {
  ASSERT_EQ(GenerateCalibration(server(), kCal, false), 1);
  const std::int64_t id = SubmitJob(server(), LongSweep(kCal, 300));
  ASSERT_EQ(WaitUntilRunning(server(), id)["status"], "running");
  std::this_thread::sleep_for(milliseconds(200));
  server().Kill9();
  server().Start();
  const Json after = GetJob(server(), id);
  EXPECT_EQ(after["interruptions"], 1) << after.dump();
  EXPECT_TRUE(HistoryHas(after, "interrupted")) << after.dump();
  const std::string status = after["status"];
  EXPECT_TRUE(status == "interrupted" || status == "running" || status == "succeeded") << status;
  const Json done = WaitForJob(server(), id, std::chrono::seconds(300));
  EXPECT_EQ(done["status"], "succeeded") << done.dump();
  EXPECT_EQ(done["attempts"], 2);
  EXPECT_EQ(done["result"]["table"]["columns"].size(), 300u);
  // Nothing is left running, and the log says what happened.
  EXPECT_EQ(server().Get("/api/v1/jobs?status=running").Json()["jobs"].size(), 0u);
  EXPECT_NE(server().Log().find("was interrupted"), std::string::npos);
}

TEST_F(CrashTest, ASecondInterruptionFailsTheJobWithAClearError) {
  ASSERT_EQ(GenerateCalibration(server(), kCal, false), 1);
  const std::int64_t id = SubmitJob(server(), LongSweep(kCal, 2000));
  for (int kill = 0; kill < 2; ++kill) {
    const Json running = WaitUntilRunning(server(), id);
    ASSERT_EQ(running["status"], "running") << running.dump();
    server().Kill9();
    server().Start();
  }
  const Json job = GetJob(server(), id);
  EXPECT_EQ(job["status"], "failed") << job.dump();
  EXPECT_EQ(job["interruptions"], 2);
  EXPECT_NE(job["error"]["detail"].get<std::string>().find("not tried again"), std::string::npos) << job.dump();
}

TEST_F(CrashTest, AGracefulStopPutsARunningJobBackInTheQueue) {
  ASSERT_EQ(GenerateCalibration(server(), kCal, false), 1);
  const std::int64_t id = SubmitJob(server(), LongSweep(kCal, 300));
  ASSERT_EQ(WaitUntilRunning(server(), id)["status"], "running");
  EXPECT_EQ(server().Stop(), 0);
  server().Start();
  const Json done = WaitForJob(server(), id, std::chrono::seconds(300));
  EXPECT_EQ(done["status"], "succeeded") << done.dump();
  EXPECT_EQ(done["interruptions"], 0);
  EXPECT_EQ(done["attempts"], 2);
}

}  // namespace
}  // namespace hevcal::testing
