// Runs bound to the calibration's vehicle (issue 12 item 1): simulate, sweep, dp, optimize
// and validate jobs default to the vehicle version the calibration was made for; another
// vehicle needs "allow_other_vehicle": true and is recorded (vehicle_mismatch); a vehicle
// with another gear count is a 400 naming the field.
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/api/job_helpers.h"
#include "tests/api/server_fixture.h"

namespace hevcal::testing {
namespace {

using Json = nlohmann::json;

class VehicleBindingTest : public ApiTest {
 protected:
  void SetUp() override {
    ApiTest::SetUp();
    UploadDemoVehicle(server());
    UploadCycles(server());
    ASSERT_EQ(GenerateCalibration(server(), "bound", /*soc_dependent=*/false), 1);
    const Json demo = Json::parse(ReadShared("data/json/vehicles/p3-camaro-demo.json"));
    Json heavy = demo;  // 50 kg heavier, same gears
    heavy["name"] = "p3-heavy";
    heavy["mass_kg"] = demo["mass_kg"].get<double>() + 50;
    ASSERT_EQ(server().Post("/api/v1/vehicles/p3-heavy", heavy.dump(), "application/json").status, 201);
    Json seven = demo;  // one gear fewer
    seven["name"] = "p3-seven";
    seven["gear_ratios"].erase(seven["gear_ratios"].size() - 1);
    seven["gear_efficiency"].erase(seven["gear_efficiency"].size() - 1);
    const HttpResult r = server().Post("/api/v1/vehicles/p3-seven", seven.dump(), "application/json");
    ASSERT_EQ(r.status, 201) << r.body;
  }

  // The job requests of every type that runs a calibration on a vehicle, without a vehicle.
  static std::vector<Json> Requests() {
    return {{{"type", "simulate"}, {"calibration", "bound"}, {"cycle", "udds"}},
            {{"type", "sweep"}, {"calibrations", {"bound"}}, {"cycles", {"udds"}}},
            {{"type", "dp"}, {"calibration", "bound"}, {"cycle", "udds"}},
            {{"type", "optimize"}, {"calibration", "bound"}, {"cycles", {"udds"}}},
            {{"type", "validate"}, {"calibration", "bound"}}};
  }

  // Submits, checks the 202 and cancels what is slow to run; returns the job.
  Json Submit(const Json& request) {
    const HttpResult r = server().Post("/api/v1/jobs", request.dump(), "application/json");
    EXPECT_EQ(r.status, 202) << request.dump() << ": " << r.body;
    const std::int64_t id = r.Json().value("id", std::int64_t{0});
    const Json job = GetJob(server(), id);
    const std::string type = request["type"];
    if (type == "dp" || type == "optimize") server().Delete("/api/v1/jobs/" + std::to_string(id));
    return job;
  }
};

TEST_F(VehicleBindingTest, EveryJobTypeDefaultsToTheCalibrationsVehicle) {
  for (const Json& request : Requests()) {
    const Json job = Submit(request);
    EXPECT_EQ(job["inputs"]["vehicle"]["name"], kDemoVehicle) << request.dump();
    EXPECT_EQ(job["inputs"]["vehicle"]["version"], 1) << request.dump();
    EXPECT_FALSE(job["inputs"].contains("vehicle_mismatch")) << job.dump();
    EXPECT_FALSE(job["request"]["allow_other_vehicle"].get<bool>()) << job.dump();
  }
}

TEST_F(VehicleBindingTest, AnotherVehicleNeedsTheFlagAndIsRecorded) {
  for (Json request : Requests()) {
    request["vehicle"] = "p3-heavy";
    const HttpResult refused = server().Post("/api/v1/jobs", request.dump(), "application/json");
    EXPECT_EQ(refused.status, 400) << request.dump() << ": " << refused.body;
    EXPECT_EQ(refused.Json()["errors"][0]["pointer"], "/vehicle") << refused.body;
    EXPECT_NE(refused.body.find("calibration 'bound' v1 was made for p3-camaro-demo v1; run on p3-heavy v1"),
              std::string::npos)
        << refused.body;
    EXPECT_NE(refused.body.find("allow_other_vehicle"), std::string::npos) << refused.body;
    request["allow_other_vehicle"] = true;
    const Json job = Submit(request);
    EXPECT_EQ(job["inputs"]["vehicle"]["name"], "p3-heavy") << request.dump();
    EXPECT_NE(job["inputs"].value("vehicle_mismatch", "").find("run on p3-heavy v1"), std::string::npos)
        << job.dump();
  }
  // The simulate run records the mismatch and its title names the vehicle.
  const std::int64_t id = SubmitJob(server(), {{"type", "simulate"},
                                               {"calibration", "bound"},
                                               {"cycle", "udds"},
                                               {"vehicle", "p3-heavy"},
                                               {"allow_other_vehicle", true}});
  const Json job = WaitForJob(server(), id);
  ASSERT_EQ(job["status"], "succeeded") << job.dump();
  EXPECT_EQ(job["result"]["vehicle_mismatch"], job["inputs"]["vehicle_mismatch"]);
  const Json run = server().Get("/api/v1/runs/" + std::to_string(job["result"]["run_id"].get<int>())).Json();
  EXPECT_EQ(run["vehicle"], (Json{{"name", "p3-heavy"}, {"version", 1}}));
  EXPECT_EQ(run["vehicle_mismatch"], job["inputs"]["vehicle_mismatch"]);
  EXPECT_EQ(run["title"], "Run " + std::to_string(run["id"].get<int>()) + ": udds from 35 %, bound v1 on p3-heavy v1");
  // A run on its own vehicle has none.
  const std::int64_t own = SubmitJob(server(), {{"type", "simulate"}, {"calibration", "bound"}, {"cycle", "udds"}});
  const Json own_job = WaitForJob(server(), own);
  ASSERT_EQ(own_job["status"], "succeeded");
  EXPECT_FALSE(own_job["result"].contains("vehicle_mismatch"));
  const Json own_run = server().Get("/api/v1/runs/" + std::to_string(own_job["result"]["run_id"].get<int>())).Json();
  EXPECT_TRUE(own_run["vehicle_mismatch"].is_null());
  EXPECT_EQ(own_run["title"],
            "Run " + std::to_string(own_run["id"].get<int>()) + ": udds from 35 %, bound v1 on p3-camaro-demo v1");
}

TEST_F(VehicleBindingTest, AVehicleWithAnotherGearCountIsA400EvenWithTheFlag) {
  for (Json request : Requests()) {
    request["vehicle"] = "p3-seven";
    request["allow_other_vehicle"] = true;
    const HttpResult r = server().Post("/api/v1/jobs", request.dump(), "application/json");
    EXPECT_EQ(r.status, 400) << request.dump() << ": " << r.body;
    EXPECT_EQ(r.Json()["errors"][0]["pointer"], "/vehicle") << r.body;
    EXPECT_NE(r.body.find("p3-seven v1 has 7 gears, calibration 'bound' v1 schedules 8"), std::string::npos)
        << r.body;
  }
}

TEST_F(VehicleBindingTest, TheVersionTheCalibrationWasMadeForIsTheDefaultAfterANewVehicleVersion) {
  Json demo = Json::parse(ReadShared("data/json/vehicles/p3-camaro-demo.json"));
  demo["mass_kg"] = demo["mass_kg"].get<double>() + 50;
  ASSERT_EQ(server().Post(std::string("/api/v1/vehicles/") + kDemoVehicle, demo.dump(), "application/json").status,
            201);
  const Json job = Submit({{"type", "simulate"}, {"calibration", "bound"}, {"cycle", "udds"}});
  EXPECT_EQ(job["inputs"]["vehicle"]["version"], 1);
  // The name alone is its latest version, v2: another vehicle version than the calibration's.
  const HttpResult latest = server().Post(
      "/api/v1/jobs", R"({"type":"simulate","calibration":"bound","cycle":"udds","vehicle":"p3-camaro-demo"})",
      "application/json");
  EXPECT_EQ(latest.status, 400) << latest.body;
  EXPECT_NE(latest.body.find("run on p3-camaro-demo v2"), std::string::npos) << latest.body;
  // An uploaded calibration names its vehicle in its source; a sweep checks every calibration.
  Json uploaded = server().Get("/api/v1/calibrations/bound/versions/1").Json()["calibration"];
  uploaded["name"] = "uploaded";
  uploaded["source"] = {{"vehicle", {{"name", "p3-heavy"}, {"version", 1}}}};
  ASSERT_EQ(server().Post("/api/v1/calibrations/uploaded", uploaded.dump(), "application/json").status, 201);
  const Json on_heavy = Submit({{"type", "simulate"}, {"calibration", "uploaded"}, {"cycle", "udds"}});
  EXPECT_EQ(on_heavy["inputs"]["vehicle"]["name"], "p3-heavy");
  const HttpResult sweep = server().Post(
      "/api/v1/jobs", R"({"type":"sweep","calibrations":["bound","uploaded"],"cycles":["udds"]})", "application/json");
  EXPECT_EQ(sweep.status, 400) << sweep.body;
  EXPECT_EQ(sweep.Json()["errors"][0]["pointer"], "/calibrations/1") << sweep.body;
  // A calibration made for a vehicle this database does not hold needs one, and the flag.
  uploaded["name"] = "ghost";
  uploaded["source"] = {{"vehicle", {{"name", "ghost-car"}, {"version", 3}}}};
  ASSERT_EQ(server().Post("/api/v1/calibrations/ghost", uploaded.dump(), "application/json").status, 201);
  const HttpResult none = server().Post("/api/v1/jobs", R"({"type":"simulate","calibration":"ghost","cycle":"udds"})",
                                        "application/json");
  EXPECT_EQ(none.status, 400) << none.body;
  EXPECT_EQ(none.Json()["errors"][0]["pointer"], "/vehicle");
  const HttpResult unflagged = server().Post(
      "/api/v1/jobs", R"({"type":"simulate","calibration":"ghost","cycle":"udds","vehicle":"p3-heavy"})",
      "application/json");
  EXPECT_EQ(unflagged.status, 400) << unflagged.body;
  EXPECT_NE(unflagged.body.find("was made for ghost-car v3 (not stored); run on p3-heavy v1"), std::string::npos)
      << unflagged.body;
  const Json ghost = Submit(
      {{"type", "simulate"}, {"calibration", "ghost"}, {"cycle", "udds"}, {"vehicle", "p3-heavy"}, {"allow_other_vehicle", true}});
  EXPECT_EQ(ghost["inputs"]["vehicle"]["name"], "p3-heavy");
  const Json both = Submit(
      {{"type", "sweep"}, {"calibrations", {"bound", "uploaded"}}, {"cycles", {"udds"}}, {"allow_other_vehicle", true}});
  EXPECT_NE(both["inputs"].value("vehicle_mismatch", "").find("calibration 'uploaded' v1 was made for p3-heavy v1"),
            std::string::npos)
      << both.dump();
}

}  // namespace
}  // namespace hevcal::testing
