// The release gate (issue 12): the validate job over the deployment's checklist (the
// server config's "validation"), its stored runs and report, the version's latest
// validation, and a release refused (409 listing the failing checks) unless that
// validation passed on the calibration's own vehicle or the releaser gives a reason.
#include <fstream>
#include <map>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/api/job_helpers.h"
#include "tests/api/server_fixture.h"

namespace hevcal::testing {
namespace {

using Json = nlohmann::json;

// A config file with this "validation" object.
std::string ConfigWith(const std::string& name, const std::string& validation) {
  const std::string path = ::testing::TempDir() + "hevcal-" + name + "-" + std::to_string(::getpid()) + ".json";
  std::ofstream(path) << R"({"validation": )" << validation << "}";
  return path;
}

TestServer::Options WithConfig(const std::string& path) {
  TestServer::Options options;
  options.extra_args = {"--config", path};
  return options;
}

// The checklist eec2 from 35 and from 30 %, which the demo's generated calibration passes
// (final SOC within about 0.7 % of the target, 1 % of the fuel energy allowed); the limits
// are the defaults.
class ValidationApiTest : public ::testing::Test {
 protected:
  ValidationApiTest()
      : server_(WithConfig(ConfigWith("validation", R"({"checklist": [{"cycle": "eec2", "initial_soc_pct": 35},
                                                                    {"cycle": "eec2", "initial_soc_pct": 30}]})"))) {}
  void SetUp() override { server_.Start(); }
  TestServer& server() { return server_; }

  std::string Version(const std::string& name, int v) {
    return "/api/v1/calibrations/" + name + "/versions/" + std::to_string(v);
  }
  HttpResult Release(const std::string& name, int v, const Json& body, std::string_view role = "releaser") {
    return server().Post(Version(name, v) + "/release", body.dump(), "application/json", role);
  }
  Json Validate(const Json& request) {
    Json body = request;
    body["type"] = "validate";
    const std::int64_t id = SubmitJob(server(), body);
    return WaitForJob(server(), id);
  }

 private:
  TestServer server_;
};

TEST_F(ValidationApiTest, AReleaseNeedsAPassedValidationOrAReason) {
  UploadDemoVehicle(server());
  ASSERT_EQ(GenerateCalibration(server(), "gate", /*soc_dependent=*/false), 1);

  // The deployment's checklist needs stored cycles: without them the job is refused (409).
  const HttpResult no_cycles =
      server().Post("/api/v1/jobs", R"({"type":"validate","calibration":"gate"})", "application/json");
  EXPECT_EQ(no_cycles.status, 409) << no_cycles.body;
  EXPECT_NE(no_cycles.Json()["detail"].get<std::string>().find("validation checklist"), std::string::npos)
      << no_cycles.body;
  UploadCycles(server());

  // Never validated: refused, the version stays a draft.
  const HttpResult unvalidated = Release("gate", 1, {{"note", "first try"}});
  EXPECT_EQ(unvalidated.status, 409) << unvalidated.body;
  EXPECT_TRUE(unvalidated.IsProblem());
  EXPECT_EQ(unvalidated.Json()["errors"][0]["pointer"], "/validation");
  EXPECT_NE(unvalidated.body.find("has no validation"), std::string::npos) << unvalidated.body;
  EXPECT_EQ(server().Get(Version("gate", 1)).Json()["state"], "draft");
  EXPECT_TRUE(server().Get(Version("gate", 1)).Json()["validation"].is_null());

  // Validated on its own vehicle (the default), over the config's two cases.
  const Json job = Validate({{"calibration", {{"name", "gate"}, {"version", 1}}}});
  ASSERT_EQ(job["status"], "succeeded") << job.dump();
  EXPECT_EQ(job["inputs"]["vehicle"]["name"], kDemoVehicle);
  EXPECT_EQ(job["inputs"]["params"]["checklist"].size(), 2u);
  const Json& result = job["result"];
  EXPECT_TRUE(result["passed"].get<bool>()) << result.dump();
  EXPECT_TRUE(result["failures"].empty());
  EXPECT_FALSE(result.contains("vehicle_mismatch"));
  ASSERT_EQ(result["cases"].size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const Json& c = result["cases"][i];
    EXPECT_EQ(c["cycle"], "eec2");
    EXPECT_DOUBLE_EQ(c["initial_soc_pct"].get<double>(), i == 0 ? 35.0 : 30.0);
    ASSERT_EQ(c["checks"].size(), 4u) << c.dump();
    EXPECT_EQ(c["checks"][0]["name"], "charge_sustaining");
    // Each case is a stored run, with its time series.
    const HttpResult run = server().Get(c["run"].get<std::string>());
    ASSERT_EQ(run.status, 200) << run.body;
    EXPECT_EQ(run.Json()["id"], c["run_id"]);
    EXPECT_EQ(run.Json()["job_id"], job["id"]);
    EXPECT_DOUBLE_EQ(run.Json()["initial_soc_pct"].get<double>(), c["initial_soc_pct"].get<double>());
    EXPECT_GT(run.Json()["summary"]["fuel_g"].get<double>(), 0.0);
    EXPECT_EQ(run.Json()["title"], "Run " + std::to_string(c["run_id"].get<int>()) + ": eec2 from " +
                                       (i == 0 ? "35" : "30") + " %, gate v1 on p3-camaro-demo v1");
    EXPECT_TRUE(run.Json()["vehicle_mismatch"].is_null());
    EXPECT_EQ(server().Get(c["run"].get<std::string>() + "/timeseries?format=csv").status, 200);
  }
  EXPECT_EQ(server().Get("/api/v1/runs?job_id=" + std::to_string(job["id"].get<int>())).Json()["runs"].size(), 2u);
  const Json version = server().Get(Version("gate", 1)).Json();
  EXPECT_EQ(version["validation"]["job_id"], job["id"]);
  EXPECT_TRUE(version["validation"]["passed"].get<bool>());
  EXPECT_EQ(version["validation"]["cases"], result["cases"]);

  // Passed: released, and the release names the validation it relied on.
  const HttpResult released = Release("gate", 1, {{"note", "eec2 charge sustaining"}});
  ASSERT_EQ(released.status, 200) << released.body;
  EXPECT_EQ(released.Json()["release_validation_job_id"], job["id"]);
  EXPECT_TRUE(released.Json()["release_override_reason"].is_null());
  const Json after = server().Get(Version("gate", 1)).Json();
  EXPECT_EQ(after["state"], "released");
  EXPECT_EQ(after["release_validation_job_id"], job["id"]);
  EXPECT_TRUE(after["release_override_reason"].is_null());
  EXPECT_EQ(server().Get("/api/v1/calibrations/gate/released").Json()["release_validation_job_id"], job["id"]);
  const Json manifest = server().Get(Version("gate", 1) + "/manifest").Json();
  EXPECT_EQ(manifest["release_gate"], (Json{{"validation_job_id", job["id"]}, {"override_reason", nullptr}}));
}

TEST_F(ValidationApiTest, AFailedValidationListsItsChecksAndAReasonOverridesIt) {
  UploadDemoVehicle(server());
  UploadCycles(server());
  ASSERT_EQ(GenerateCalibration(server(), "base", /*soc_dependent=*/false), 1);
  // The same calibration aiming at 60 % SOC: runs from 35 and 30 % cannot come back to it.
  Json document = server().Get(Version("base", 1)).Json()["calibration"];
  document["name"] = "high";
  document["torque_split"]["soc_target_pct"] = 60;
  const HttpResult stored = server().Post("/api/v1/calibrations/high", document.dump(), "application/json");
  ASSERT_EQ(stored.status, 201) << stored.body;

  const Json job = Validate({{"calibration", "high"}});
  ASSERT_EQ(job["status"], "succeeded") << job.dump();
  const Json& result = job["result"];
  EXPECT_FALSE(result["passed"].get<bool>());
  ASSERT_EQ(result["failures"].size(), 2u) << result.dump();
  EXPECT_EQ(result["failures"][0].get<std::string>().rfind("eec2 from 35 %: charge_sustaining: final SOC", 0), 0u)
      << result["failures"][0];
  EXPECT_FALSE(result["cases"][0]["checks"][0]["passed"].get<bool>());

  const HttpResult refused = Release("high", 1, {{"note", "ship it"}});
  EXPECT_EQ(refused.status, 409) << refused.body;
  const Json errors = refused.Json()["errors"];
  ASSERT_EQ(errors.size(), 3u) << refused.body;
  EXPECT_EQ(errors[0]["pointer"], "/validation");
  EXPECT_NE(errors[0]["detail"].get<std::string>().find("failed its latest validation (job " +
                                                        std::to_string(job["id"].get<int>()) + "): 2 check(s)"),
            std::string::npos)
      << errors[0];
  EXPECT_EQ(errors[1]["pointer"], "/validation/cases/0/checks/0");
  EXPECT_EQ(errors[1]["detail"], result["failures"][0]);
  EXPECT_EQ(errors[2]["pointer"], "/validation/cases/1/checks/0");
  // The pointers point into the version's validation.
  const Json version = server().Get(Version("high", 1)).Json();
  EXPECT_EQ(version["state"], "draft");
  EXPECT_EQ(version["validation"]["cases"][1]["checks"][0]["name"], "charge_sustaining");
  EXPECT_FALSE(version["validation"]["cases"][1]["checks"][0]["passed"].get<bool>());

  // An override needs a reason, and a releaser.
  const HttpResult empty = Release("high", 1, {{"note", "ship it"}, {"override_reason", " "}});
  EXPECT_EQ(empty.status, 400) << empty.body;
  EXPECT_EQ(empty.Json()["errors"][0]["pointer"], "/override_reason");
  EXPECT_EQ(Release("high", 1, {{"note", "ship it"}, {"override_reason", "x"}}, "engineer").status, 403);
  EXPECT_EQ(server().Get(Version("high", 1)).Json()["state"], "draft");
  const std::string reason = "fleet test at 60 % SOC: the target is right for this car";
  const HttpResult overridden = Release("high", 1, {{"note", "ship it"}, {"override_reason", reason}});
  ASSERT_EQ(overridden.status, 200) << overridden.body;
  EXPECT_EQ(overridden.Json()["release_override_reason"], reason);
  EXPECT_EQ(overridden.Json()["release_validation_job_id"], job["id"]);
  const Json after = server().Get(Version("high", 1)).Json();
  EXPECT_EQ(after["state"], "released");
  EXPECT_EQ(after["release_override_reason"], reason);
  EXPECT_FALSE(after["validation"]["passed"].get<bool>());  // the evidence stays visible
  // The signed manifest says it too.
  const Json manifest = server().Get(Version("high", 1) + "/manifest").Json();
  EXPECT_EQ(manifest["release_gate"], (Json{{"validation_job_id", job["id"]}, {"override_reason", reason}}));
}

TEST_F(ValidationApiTest, AValidationOnAnotherVehicleNeedsTheFlagAndOpensNoGate) {
  UploadDemoVehicle(server());
  UploadCycles(server());
  ASSERT_EQ(GenerateCalibration(server(), "own", /*soc_dependent=*/false), 1);
  Json heavy = Json::parse(ReadShared("data/json/vehicles/p3-camaro-demo.json"));
  heavy["name"] = "p3-heavy";
  heavy["mass_kg"] = heavy["mass_kg"].get<double>() + 50;
  ASSERT_EQ(server().Post("/api/v1/vehicles/p3-heavy", heavy.dump(), "application/json").status, 201);

  const HttpResult unflagged = server().Post(
      "/api/v1/jobs", R"({"type":"validate","calibration":"own","vehicle":"p3-heavy"})", "application/json");
  EXPECT_EQ(unflagged.status, 400) << unflagged.body;
  EXPECT_EQ(unflagged.Json()["errors"][0]["pointer"], "/vehicle");
  EXPECT_NE(unflagged.body.find("was made for p3-camaro-demo v1; run on p3-heavy v1"), std::string::npos)
      << unflagged.body;
  EXPECT_NE(unflagged.body.find("allow_other_vehicle"), std::string::npos);

  const Json job = Validate({{"calibration", "own"}, {"vehicle", "p3-heavy"}, {"allow_other_vehicle", true}});
  ASSERT_EQ(job["status"], "succeeded") << job.dump();
  EXPECT_EQ(job["result"]["vehicle"]["name"], "p3-heavy");
  EXPECT_NE(job["result"]["vehicle_mismatch"].get<std::string>().find("p3-heavy v1"), std::string::npos);
  const HttpResult run = server().Get(job["result"]["cases"][0]["run"].get<std::string>());
  EXPECT_EQ(run.Json()["vehicle"]["name"], "p3-heavy");
  EXPECT_EQ(run.Json()["vehicle_mismatch"], job["result"]["vehicle_mismatch"]);

  // Issue 17: the calibrations list says the latest validation ran on another vehicle.
  const auto listed = [&]() {
    const Json items = server().Get("/api/v1/calibrations").Json()["calibrations"];
    return items.at(0)["validation"];
  };
  EXPECT_EQ(listed()["own_vehicle"], false) << listed().dump();
  EXPECT_EQ(listed()["job_id"], job["id"]);
  EXPECT_EQ(listed()["gap_to_dp"], Json::array());

  const HttpResult refused = Release("own", 1, {{"note", "heavy car passed"}});
  EXPECT_EQ(refused.status, 409) << refused.body;
  EXPECT_NE(refused.Json()["errors"][0]["detail"].get<std::string>().find("ran on another vehicle"),
            std::string::npos)
      << refused.body;
  // Naming the calibration's own vehicle explicitly is no mismatch.
  const Json own = Validate({{"calibration", "own"}, {"vehicle", {{"name", kDemoVehicle}, {"version", 1}}}});
  ASSERT_EQ(own["status"], "succeeded") << own.dump();
  EXPECT_FALSE(own["result"].contains("vehicle_mismatch"));
  EXPECT_EQ(listed()["own_vehicle"], true);
  EXPECT_EQ(listed()["job_id"], own["id"]);
  EXPECT_EQ(Release("own", 1, {{"note", "own car passed"}}).status, 200);
}

TEST(ValidationGapToDp, IsReportedPerCaseWhenTheDeploymentAsksAndNeverGates) {
  TestServer server(WithConfig(ConfigWith("gap", R"({"checklist": [{"cycle": "udds"}], "gap_to_dp": true,
                                                    "charge_sustaining_pct": 100})")));
  server.Start();
  UploadDemoVehicle(server);
  UploadCycles(server);
  ASSERT_EQ(GenerateCalibration(server, "gap", /*soc_dependent=*/false), 1);
  const std::int64_t id = SubmitJob(server, {{"type", "validate"}, {"calibration", "gap"}, {"timeseries", false}});
  const Json job = WaitForJob(server, id);
  ASSERT_EQ(job["status"], "succeeded") << job.dump();
  EXPECT_TRUE(job["inputs"]["params"]["gap_to_dp"].get<bool>());
  const Json& c = job["result"]["cases"][0];
  ASSERT_EQ(c["checks"].size(), 5u) << c.dump();
  const Json& gap = c["checks"][4];
  EXPECT_EQ(gap["name"], "gap_to_dp");
  EXPECT_FALSE(gap["gated"].get<bool>());
  EXPECT_GT(gap["measured"].get<double>(), 0.0) << gap.dump();
  EXPECT_EQ(gap["measured"], c["gap_to_dp_pct"]);
  EXPECT_LT(c["dp_fuel_g"].get<double>(), server.Get(c["run"].get<std::string>()).Json()["summary"]["fuel_g"].get<double>());
  EXPECT_TRUE(job["result"]["passed"].get<bool>()) << job["result"]["failures"];

  // Issue 17: the calibrations list shows the latest validation and its gap, small (no
  // report); a version never validated has null.
  ASSERT_EQ(GenerateCalibration(server, "unvalidated", /*soc_dependent=*/true), 1);
  const HttpResult list = server.Get("/api/v1/calibrations");
  ASSERT_EQ(list.status, 200);
  EXPECT_LT(list.body.size(), 1500u) << list.body;
  std::map<std::string, Json> by_name;
  const Json items = list.Json()["calibrations"];
  for (const Json& item : items) by_name[item["name"]] = item;
  EXPECT_TRUE(by_name["unvalidated"]["validation"].is_null()) << list.body;
  const Json& v = by_name["gap"]["validation"];
  EXPECT_EQ(v["job_id"], id);
  EXPECT_EQ(v["passed"], true);
  EXPECT_EQ(v["own_vehicle"], true);
  EXPECT_EQ(v["cases"], 1);
  EXPECT_EQ(v["failed_cases"], 0);
  ASSERT_EQ(v["gap_to_dp"].size(), 1u) << v.dump();
  EXPECT_EQ(v["gap_to_dp"][0]["cycle"], c["cycle"]);
  EXPECT_EQ(v["gap_to_dp"][0]["initial_soc_pct"], c["initial_soc_pct"]);
  EXPECT_DOUBLE_EQ(v["gap_to_dp"][0]["gap_to_dp_pct"].get<double>(), c["gap_to_dp_pct"].get<double>());
  // A vehicle token lists no validations (nothing of the drafts it may not read).
  EXPECT_EQ(server.Get("/api/v1/calibrations", "vehicle").Json()["calibrations"].size(), 0u);
}

}  // namespace
}  // namespace hevcal::testing
