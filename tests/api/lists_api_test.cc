// What a calibration engineer's scripts lean on (issue 17): every field error of a body at
// once, lists that page with a `next` URL and link each item, the runs list without each
// run's per-segment summary, Accept: text/csv honoured where ?format= is, and a cycle sent
// as a multipart file part like the maps' CSVs.
#include <set>

#include <gtest/gtest.h>

#include "tests/api/job_helpers.h"
#include "tests/api/server_fixture.h"
#include "tests/testing/shared_data.h"

namespace hevcal::testing {
namespace {

using Json = nlohmann::json;

std::set<std::string> Pointers(const HttpResult& r) {
  std::set<std::string> pointers;
  const Json body = r.Json();
  for (const Json& e : body["errors"]) pointers.insert(e.value("pointer", ""));
  return pointers;
}

HttpResult GetAccepting(const TestServer& server, const std::string& target, const std::string& accept) {
  HttpRequestSpec spec;
  spec.target = target;
  spec.headers = {{"Authorization", "Bearer " + server.Token("viewer")}, {"Accept", accept}};
  return server.Request(spec);
}

// The demo vehicle, the cycles, and a coarse 2-D calibration "quick" (seconds, not a
// minute); returns the generate job's id (0 when it did not succeed).
std::int64_t QuickCalibration(const TestServer& server) {
  UploadDemoVehicle(server);
  UploadCycles(server);
  const std::int64_t id = SubmitJob(server, {{"type", "generate"},
                                             {"vehicle", kDemoVehicle},
                                             {"calibration", "quick"},
                                             {"params", {{"app_step_pct", 20}, {"speed_step_kph", 12.5}}}});
  const Json job = WaitForJob(server, id);
  EXPECT_EQ(job["status"], "succeeded") << job.dump();
  return job["status"] == "succeeded" ? id : 0;
}

TEST_F(ApiTest, AJobBodyWithSeveralBadFieldsListsEveryOne) {
  UploadDemoVehicle(server());
  // Two out-of-range generation parameters, a wrong type in a third, and an unknown field.
  const HttpResult r = server().Post(
      "/api/v1/jobs",
      R"({"type":"generate","vehicle":"p3-camaro-demo","calibration":"c","colour":"red",
          "params":{"weight_efficiency":-1,"hysteresis_kph":500,"soc_sigma_pct":"wide"}})",
      "application/json");
  ASSERT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(Pointers(r), (std::set<std::string>{"/colour", "/params/weight_efficiency", "/params/hysteresis_kph",
                                                "/params/soc_sigma_pct"}))
      << r.body;
  EXPECT_EQ(server().Get("/api/v1/jobs").Json()["jobs"].size(), 0u) << "nothing stored";
  // A range error and a type error in the grid parameters: both.
  const HttpResult grids = server().Post(
      "/api/v1/jobs",
      R"({"type":"generate","vehicle":"p3-camaro-demo","calibration":"c",
          "params":{"app_step_pct":0,"speed_step_kph":"fine","weight_power_loss":-2}})",
      "application/json");
  ASSERT_EQ(grids.status, 400) << grids.body;
  EXPECT_EQ(Pointers(grids), (std::set<std::string>{"/params/app_step_pct", "/params/speed_step_kph",
                                                    "/params/weight_power_loss"}))
      << grids.body;
  EXPECT_EQ(grids.body.find("unknown field"), std::string::npos) << "a known field is not unknown: " << grids.body;
}

TEST_F(ApiTest, ListsPageWithANextLinkAndLinkEachItem) {
  const std::int64_t generate = QuickCalibration(server());
  ASSERT_GT(generate, 0);
  // The calibrations list gives each name's overview: state, vehicle, 2-D or 3-D.
  const Json calibrations = server().Get("/api/v1/calibrations").Json()["calibrations"];
  ASSERT_EQ(calibrations.size(), 1u);
  EXPECT_EQ(calibrations[0]["state"], "draft");
  EXPECT_EQ(calibrations[0]["soc_dependent"], false);
  EXPECT_EQ(calibrations[0]["vehicle"]["name"], kDemoVehicle) << calibrations.dump();
  EXPECT_EQ(calibrations[0]["vehicle"]["version"], 1) << calibrations.dump();
  std::vector<std::int64_t> jobs = {generate};
  for (const char* cycle : {"udds", "hwfet", "eec"}) {
    jobs.push_back(SubmitJob(server(), {{"type", "simulate"}, {"calibration", "quick"}, {"cycle", cycle}}));
  }
  for (std::size_t i = 1; i < jobs.size(); ++i) ASSERT_EQ(WaitForJob(server(), jobs[i])["status"], "succeeded");

  // Jobs: two per page, newest first, each with its location; `next` keeps the filters.
  const Json first = server().Get("/api/v1/jobs?limit=2&status=succeeded").Json();
  ASSERT_EQ(first["jobs"].size(), 2u) << first.dump();
  EXPECT_EQ(first["jobs"][0]["id"], jobs[3]);
  EXPECT_EQ(first["jobs"][0]["location"], "/api/v1/jobs/" + std::to_string(jobs[3]));
  EXPECT_EQ(first["next"], "/api/v1/jobs?status=succeeded&limit=2&before=" + std::to_string(jobs[2]));
  const Json second = server().Get(first["next"].get<std::string>()).Json();
  ASSERT_EQ(second["jobs"].size(), 2u);
  EXPECT_EQ(second["jobs"][1]["id"], generate);
  const Json last = server().Get(second["next"].get<std::string>()).Json();
  EXPECT_EQ(last["jobs"].size(), 0u);
  EXPECT_TRUE(last["next"].is_null());
  // The location has the result the list leaves out.
  const Json job = server().Get(first["jobs"][0]["location"].get<std::string>()).Json();
  EXPECT_TRUE(job["result"].contains("run_id")) << job.dump();

  // Runs: the same paging; the list's summary has the run metrics, not the segments.
  const Json runs = server().Get("/api/v1/runs?limit=2").Json();
  ASSERT_EQ(runs["runs"].size(), 2u);
  const Json& eec = runs["runs"][0];
  EXPECT_EQ(eec["cycle"], "eec");
  EXPECT_EQ(eec["location"], "/api/v1/runs/" + std::to_string(eec["id"].get<std::int64_t>()));
  EXPECT_TRUE(eec["summary"].contains("fuel_g"));
  EXPECT_TRUE(eec["summary"].contains("final_soc_pct"));
  EXPECT_FALSE(eec["summary"].contains("segments")) << eec["summary"].dump();
  const Json full_run = server().Get(eec["location"].get<std::string>()).Json();
  EXPECT_GE(full_run["summary"]["segments"].size(), 2u) << full_run["summary"].dump();
  EXPECT_EQ(server().Get("/api/v1/runs?limit=2&summary=full").Json()["runs"][0]["summary"], full_run["summary"]);
  EXPECT_EQ(runs["next"], "/api/v1/runs?limit=2&before=" + std::to_string(runs["runs"][1]["id"].get<std::int64_t>()));
  const Json rest = server().Get(runs["next"].get<std::string>()).Json();
  EXPECT_EQ(rest["runs"].size(), 1u);
  EXPECT_TRUE(rest["next"].is_null());
  EXPECT_EQ(server().Get("/api/v1/runs?summary=some").status, 400);
  const std::size_t full_bytes = server().Get("/api/v1/runs?summary=full").body.size();
  const std::size_t list_bytes = server().Get("/api/v1/runs").body.size();
  EXPECT_LT(list_bytes, full_bytes) << list_bytes << " vs " << full_bytes;

  // Accept: text/csv chooses CSV where ?format= is not given; ?format= wins.
  const std::string series = eec["location"].get<std::string>() + "/timeseries";
  const HttpResult csv = GetAccepting(server(), series, "text/csv");
  ASSERT_EQ(csv.status, 200);
  EXPECT_EQ(csv.Header("content-type"), "text/csv; charset=utf-8");
  EXPECT_EQ(csv.body.rfind("time_s,", 0), 0u);
  EXPECT_EQ(csv.Header("vary"), "Accept");
  EXPECT_EQ(GetAccepting(server(), series, "application/json, text/csv;q=0.5").Header("content-type"), "application/json");
  EXPECT_EQ(GetAccepting(server(), series, "text/*").Header("content-type"), "text/csv; charset=utf-8");
  EXPECT_EQ(GetAccepting(server(), series, "*/*").Header("content-type"), "application/json");
  EXPECT_EQ(GetAccepting(server(), series + "?format=json", "text/csv").Header("content-type"), "application/json");
  const std::string export_url = "/api/v1/calibrations/quick/versions/1/export";
  const HttpResult cal_csv = GetAccepting(server(), export_url, "text/csv");
  ASSERT_EQ(cal_csv.status, 200) << cal_csv.body;
  EXPECT_EQ(cal_csv.body, server().Get(export_url + "?format=csv").body);
  EXPECT_NE(cal_csv.Header("vary").find("Accept"), std::string::npos);
  EXPECT_EQ(server().Get(export_url).body, server().Get(export_url + "?format=json").body);
}


TEST_F(ApiTest, ARunsOperatingPointsAreAnSvgOnItsEngineAndMotorMaps) {
  ASSERT_GT(QuickCalibration(server()), 0);
  const std::int64_t simulate = SubmitJob(server(), {{"type", "simulate"}, {"calibration", "quick"}, {"cycle", "udds"}});
  const Json job = WaitForJob(server(), simulate);
  ASSERT_EQ(job["status"], "succeeded") << job.dump();
  const std::string base = "/api/v1/runs/" + std::to_string(job["result"]["run_id"].get<std::int64_t>()) +
                           "/plots/operating-points.svg";
  for (const std::string query : {"", "?view=bsfc", "?machine=motor"}) {
    const HttpResult svg = server().Get(base + query);
    ASSERT_EQ(svg.status, 200) << query << ": " << svg.body;
    EXPECT_EQ(svg.Header("content-type"), "image/svg+xml") << query;
    EXPECT_EQ(svg.body.rfind("<svg", 0) == 0 || svg.body.rfind("<?xml", 0) == 0, true) << query;
    EXPECT_NE(svg.body.find("class=\"limit\""), std::string::npos) << query;
    const std::vector<double> shares = PointShares(svg.body);
    EXPECT_GT(shares.size(), 5u) << query;
    double total = 0;
    for (const double share : shares) total += share;
    EXPECT_NEAR(total, 100, 0.05) << query;
  }
  EXPECT_NE(server().Get(base + "?view=bsfc").body.find("BSFC g/kWh"), std::string::npos);
  EXPECT_NE(server().Get(base + "?machine=motor").body.find("minimum (regen) torque"), std::string::npos);
  const HttpResult bad = server().Get(base + "?machine=motor&view=bsfc");
  EXPECT_EQ(bad.status, 400);
  EXPECT_EQ(bad.Json()["errors"][0]["pointer"], "view") << bad.body;
  EXPECT_EQ(server().Get(base + "?machine=gearbox").status, 400);
  EXPECT_EQ(server().Get("/api/v1/runs/999/plots/operating-points.svg").status, 404);
}

TEST_F(ApiTest, ACycleUploadsAsAMultipartFilePartLikeTheMaps) {
  const std::string csv = ReadShared("data/cycles/udds.csv");
  const MultipartBody form = BuildMultipart({{"cycle", csv, "udds.csv"}});
  const HttpResult created = server().Post("/api/v1/cycles/udds", form.body, form.content_type);
  ASSERT_EQ(created.status, 201) << created.body;
  // The same bytes as a text/csv body are the same version.
  const HttpResult same = server().Post("/api/v1/cycles/udds", csv, "text/csv");
  EXPECT_EQ(same.status, 200) << same.body;
  EXPECT_EQ(same.Json()["version"], 1);
  // A JSON file part.
  const std::string json = server().Get("/api/v1/cycles/udds/versions/1").body;
  const MultipartBody json_form = BuildMultipart({{"cycle", json, "udds.json"}});
  EXPECT_EQ(server().Post("/api/v1/cycles/udds", json_form.body, json_form.content_type).status, 200);
  // Not a file, or two files: refused, naming the part.
  const MultipartBody plain = BuildMultipart({{"cycle", csv, ""}});
  const HttpResult refused = server().Post("/api/v1/cycles/x", plain.body, plain.content_type);
  EXPECT_EQ(refused.status, 400);
  EXPECT_EQ(refused.Json()["errors"][0]["pointer"], "/cycle") << refused.body;
  const MultipartBody two = BuildMultipart({{"a", csv, "a.csv"}, {"b", csv, "b.csv"}});
  EXPECT_EQ(server().Post("/api/v1/cycles/x", two.body, two.content_type).status, 400);
  EXPECT_EQ(server().Get("/api/v1/cycles/x").status, 404);
}

}  // namespace
}  // namespace hevcal::testing
