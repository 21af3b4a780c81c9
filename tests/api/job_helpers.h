// Helpers for the job, calibration and run API tests: uploading the demo vehicle and the
// shared cycles (read from HEVCAL_SHARED_DIR, never copied), submitting jobs and polling
// them to a final status.
#ifndef HEVCAL_TESTS_API_JOB_HELPERS_H_
#define HEVCAL_TESTS_API_JOB_HELPERS_H_

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/api/server_fixture.h"
#include "tests/testing/shared_data.h"

namespace hevcal::testing {

inline constexpr const char* kDemoVehicle = "p3-camaro-demo";

inline void UploadDemoVehicle(const TestServer& server) {
  const HttpResult r = server.Post(std::string("/api/v1/vehicles/") + kDemoVehicle,
                                   ReadShared("data/json/vehicles/p3-camaro-demo.json"), "application/json");
  ASSERT_TRUE(r.status == 201 || r.status == 200) << r.status << " " << r.body;
}

// udds, hwfet and us06: what simulate needs for plain cycles and the eec/eec2 composites.
inline void UploadCycles(const TestServer& server) {
  for (const char* name : {"udds", "hwfet", "us06"}) {
    const HttpResult r = server.Post(std::string("/api/v1/cycles/") + name,
                                     ReadShared(std::string("data/cycles/") + name + ".csv"), "text/csv");
    ASSERT_TRUE(r.status == 201 || r.status == 200) << name << ": " << r.status << " " << r.body;
  }
}

// POST /api/v1/jobs; returns the id (0 after a failed expectation).
inline std::int64_t SubmitJob(const TestServer& server, const nlohmann::json& request) {
  const HttpResult r = server.Post("/api/v1/jobs", request.dump(), "application/json");
  EXPECT_EQ(r.status, 202) << r.body;
  if (r.status != 202) return 0;
  EXPECT_EQ(r.Json()["status"], "queued");
  EXPECT_EQ(r.Header("location"), "/api/v1/jobs/" + std::to_string(r.Json()["id"].get<std::int64_t>()));
  return r.Json()["id"].get<std::int64_t>();
}

inline nlohmann::json GetJob(const TestServer& server, std::int64_t id) {
  const HttpResult r = server.Get("/api/v1/jobs/" + std::to_string(id));
  EXPECT_EQ(r.status, 200) << r.body;
  return r.Json();
}

inline bool IsFinished(const nlohmann::json& job) {
  const std::string status = job.value("status", "");
  return status == "succeeded" || status == "failed" || status == "cancelled";
}

// Polls until the job has finished (or `timeout` passed); returns its last state.
inline nlohmann::json WaitForJob(const TestServer& server, std::int64_t id,
                                 std::chrono::seconds timeout = std::chrono::seconds(120)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  nlohmann::json job;
  while (std::chrono::steady_clock::now() < deadline) {
    job = GetJob(server, id);
    if (IsFinished(job)) return job;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ADD_FAILURE() << "job " << id << " did not finish: " << job.dump();
  return job;
}

// Polls until the job runs (status running); returns its state.
inline nlohmann::json WaitUntilRunning(const TestServer& server, std::int64_t id,
                                       std::chrono::seconds timeout = std::chrono::seconds(60)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  nlohmann::json job;
  while (std::chrono::steady_clock::now() < deadline) {
    job = GetJob(server, id);
    if (job.value("status", "") == "running" || IsFinished(job)) return job;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ADD_FAILURE() << "job " << id << " never ran: " << job.dump();
  return job;
}

// A generate job for the demo vehicle; returns the new calibration version.
inline std::int64_t GenerateCalibration(const TestServer& server, const std::string& name, bool soc_dependent) {
  const std::int64_t id = SubmitJob(
      server, {{"type", "generate"}, {"vehicle", kDemoVehicle}, {"calibration", name}, {"soc_dependent", soc_dependent}});
  const nlohmann::json job = WaitForJob(server, id);
  EXPECT_EQ(job["status"], "succeeded") << job.dump();
  if (job["status"] != "succeeded") return 0;
  return job["result"]["calibration"]["version"].get<std::int64_t>();
}

// A sweep of `columns` eec2 runs at initial SOCs spread over 30..70 % (the demo battery allows 20..80 %): about
// 4 ms of one worker per column, for the cancel, queue and crash tests.
inline nlohmann::json LongSweep(const std::string& calibration, int columns) {
  nlohmann::json socs = nlohmann::json::array();
  for (int i = 0; i < columns; ++i) socs.push_back(30.0 + 40.0 * i / columns);
  return {{"type", "sweep"},
          {"calibrations", {{{"name", calibration}, {"version", 1}}}},
          {"cycles", {"eec2"}},
          {"initial_soc_pct", socs}};
}

// The shares of the <circle class="point" data-share-pct="..."> of an operating-point SVG.
inline std::vector<double> PointShares(const std::string& svg) {
  std::vector<double> shares;
  const std::string key = "class=\"point\" data-share-pct=\"";
  for (std::size_t at = svg.find(key); at != std::string::npos; at = svg.find(key, at + 1)) {
    shares.push_back(std::stod(svg.substr(at + key.size())));
  }
  return shares;
}

}  // namespace hevcal::testing

#endif  // HEVCAL_TESTS_API_JOB_HELPERS_H_
