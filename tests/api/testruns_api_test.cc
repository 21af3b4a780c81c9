// Measured test-cell runs over HTTP (issue 14): a simulated run's time series (CSV and
// MDF4, downloaded from /api/v1/runs) uploaded back as a test run gives the simulation's
// own metrics; the comparison job against the same calibration differs by about nothing;
// bad uploads are 400s naming the part, and store nothing.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "server/mdf4/mdf4_reader.h"
#include "tests/api/job_helpers.h"
#include "tests/api/server_fixture.h"

namespace hevcal::testing {
namespace {

using Json = nlohmann::json;

constexpr const char* kCal = "cal";

class TestRunsApiTest : public ::testing::Test {
 protected:
  void SetUp() override {
    server_.Start();
    UploadDemoVehicle(server_);
    UploadCycles(server_);
    ASSERT_EQ(GenerateCalibration(server_, kCal, false), 1);
    const std::int64_t id = SubmitJob(server_, {{"type", "simulate"},
                                                {"calibration", kCal},
                                                {"vehicle", kDemoVehicle},
                                                {"cycle", "udds"},
                                                {"initial_soc_pct", 50}});
    const Json job = WaitForJob(server_, id);
    ASSERT_EQ(job["status"], "succeeded") << job.dump();
    summary_ = job["result"]["summary"];
    run_path_ = "/api/v1/runs/" + std::to_string(job["result"]["run_id"].get<std::int64_t>());
  }

  HttpResult Upload(const std::string& name, const std::string& file_name, const std::string& bytes,
                    const Json& meta, const std::string& role = "engineer") {
    const MultipartBody body = BuildMultipart({{"meta", meta.dump(), ""}, {"file", bytes, file_name}});
    return server_.Post("/api/v1/testruns/" + name, body.body, body.content_type, role);
  }

  static Json Meta() { return {{"vehicle", kDemoVehicle}, {"cycle", "udds"}, {"calibration", kCal}}; }

  static std::string Pointer(const HttpResult& r) { return r.Json()["errors"][0]["pointer"].get<std::string>(); }
  static std::string Detail(const HttpResult& r) { return r.Json()["errors"][0]["detail"].get<std::string>(); }

  TestServer server_;
  Json summary_;
  std::string run_path_;
};

TEST_F(TestRunsApiTest, SimulatedCsvAndMdf4UploadBackWithTheSimulationsMetrics) {
  const HttpResult csv = server_.Get(run_path_ + "/timeseries?format=csv");
  ASSERT_EQ(csv.status, 200);
  const HttpResult created = Upload("cell-udds", "udds.csv", csv.body, Meta());
  ASSERT_EQ(created.status, 201) << created.body;
  EXPECT_EQ(created.Json()["version"], 1);
  EXPECT_EQ(created.Header("location"), "/api/v1/testruns/cell-udds/versions/1");
  // The same file and meta again: the same version.
  EXPECT_EQ(Upload("cell-udds", "udds.csv", csv.body, Meta()).status, 200);

  const HttpResult got = server_.Get("/api/v1/testruns/cell-udds/versions/1");
  ASSERT_EQ(got.status, 200);
  const Json content = got.Json();
  EXPECT_EQ(content["vehicle"]["name"], kDemoVehicle);
  EXPECT_EQ(content["vehicle"]["version"], 1);
  EXPECT_EQ(content["calibration"]["name"], kCal);
  EXPECT_EQ(content["cycle"]["name"], "udds");
  EXPECT_EQ(content["file"]["format"], "csv");
  EXPECT_EQ(content["file"]["bytes"], csv.body.size());
  const Json& measured = content["measured"];
  EXPECT_EQ(measured["soc_source"], "logged");
  for (const char* key : {"fuel_g", "distance_km", "final_soc_pct", "engine_on_time_s"}) {
    const double sim = summary_[key].get<double>();
    EXPECT_NEAR(measured[key].get<double>(), sim, 1e-3 * std::abs(sim) + 1e-9) << key;
  }
  EXPECT_EQ(server_.Get("/api/v1/testruns").Json()["testruns"][0]["name"], "cell-udds");
  const HttpResult file = server_.Get("/api/v1/testruns/cell-udds/versions/1/file");
  ASSERT_EQ(file.status, 200);
  EXPECT_EQ(file.body, csv.body);

  // The MDF4 download of the run, uploaded as a test run: the same metrics.
  const HttpResult mf4 = server_.Get(run_path_ + "/timeseries?format=mf4");
  ASSERT_EQ(mf4.status, 200);
  const HttpResult from_mf4 = Upload("cell-udds-mf4", "udds.mf4", mf4.body, Meta());
  ASSERT_EQ(from_mf4.status, 201) << from_mf4.body;
  const Json mf4_content = server_.Get("/api/v1/testruns/cell-udds-mf4/versions/1").Json();
  EXPECT_EQ(mf4_content["file"]["format"], "mf4");
  EXPECT_NEAR(mf4_content["measured"]["fuel_g"].get<double>(), summary_["fuel_g"].get<double>(),
              1e-3 * summary_["fuel_g"].get<double>());

  // The measured trace on the cycle's points: JSON, CSV and MDF4 agree.
  const HttpResult series = server_.Get("/api/v1/testruns/cell-udds/versions/1/timeseries");
  ASSERT_EQ(series.status, 200) << series.body;
  const Json trace = series.Json();
  ASSERT_EQ(trace["signals"][0]["name"], "time_s");
  const std::size_t points = trace["data"][0].size();
  EXPECT_GT(points, 1000u);
  const HttpResult trace_csv = server_.Get("/api/v1/testruns/cell-udds/versions/1/timeseries?format=csv");
  ASSERT_EQ(trace_csv.status, 200);
  EXPECT_EQ(trace_csv.body.rfind("time_s,target_speed_kph,speed_kph,app_pct,gear,engine_on,soc_pct\n", 0), 0u);
  const HttpResult trace_mf4 = server_.Get("/api/v1/testruns/cell-udds/versions/1/timeseries?format=mf4");
  ASSERT_EQ(trace_mf4.status, 200);
  const auto parsed = mdf4::ParseMdf4(trace_mf4.body);
  ASSERT_TRUE(parsed.ok()) << parsed.status().message();
  ASSERT_EQ(parsed->groups.size(), 1u);
  EXPECT_EQ(parsed->groups[0].time_s.size(), points);
  const auto soc = parsed->Find("soc_pct");
  ASSERT_TRUE(soc.ok());
  EXPECT_NEAR(soc->channel->values.back(), trace["data"][6].back().get<double>(), 1e-9);
  EXPECT_EQ(server_.Get("/api/v1/testruns/cell-udds/versions/1/timeseries?format=xml").status, 400);
}

TEST_F(TestRunsApiTest, ComparisonJobAgainstTheSameCalibrationDiffersByAboutNothing) {
  const HttpResult csv = server_.Get(run_path_ + "/timeseries?format=csv");
  ASSERT_EQ(Upload("cell-udds", "udds.csv", csv.body, Meta()).status, 201);
  const std::int64_t id = SubmitJob(server_, {{"type", "testrun"}, {"testrun", "cell-udds"}});
  const Json job = WaitForJob(server_, id);
  ASSERT_EQ(job["status"], "succeeded") << job.dump();
  EXPECT_DOUBLE_EQ(job["progress"].get<double>(), 1.0);
  EXPECT_EQ(job["inputs"]["testrun"]["version"], 1);
  EXPECT_EQ(job["inputs"]["calibration"]["name"], kCal);
  const Json& report = job["result"]["report"];
  const Json& whole = report["comparison"]["whole"];
  EXPECT_NEAR(whole["fuel_diff_pct"].get<double>(), 0.0, 0.1);
  EXPECT_NEAR(whole["soc_rmse_pct"].get<double>(), 0.0, 0.05);
  EXPECT_NEAR(whole["gear_agreement_pct"].get<double>(), 100.0, 0.5);
  EXPECT_EQ(whole["shift_count_diff"], 0);
  EXPECT_TRUE(report["table"].contains("columns"));
  EXPECT_NEAR(report["simulated"]["fuel_g"].get<double>(), summary_["fuel_g"].get<double>(), 1e-6);

  // A test run without a calibration needs one in the request; an unknown run is a 400.
  Json meta = Meta();
  meta.erase("calibration");
  ASSERT_EQ(Upload("no-cal", "udds.csv", csv.body, meta).status, 201);
  const HttpResult missing = server_.Post("/api/v1/jobs", Json{{"type", "testrun"}, {"testrun", "no-cal"}}.dump(),
                                          "application/json");
  ASSERT_EQ(missing.status, 400) << missing.body;
  EXPECT_EQ(Pointer(missing), "/calibration");
  const HttpResult unknown = server_.Post("/api/v1/jobs", Json{{"type", "testrun"}, {"testrun", "nope"}}.dump(),
                                          "application/json");
  ASSERT_EQ(unknown.status, 400) << unknown.body;
  EXPECT_EQ(Pointer(unknown), "/testrun");
}

// The paper's Table 2 between two measurements: the same calibration's run from 50 % (the
// fixture's) as the baseline, one from 40 % as this run; the fuel row's values and % difference
// are the two simulations' own (each uploaded back as a measurement). A missing baseline is a
// 400 at /baseline.
TEST_F(TestRunsApiTest, ComparisonJobWithABaselineGivesTheTwoMeasurementsTableTwo) {
  const HttpResult base_csv = server_.Get(run_path_ + "/timeseries?format=csv");
  ASSERT_EQ(Upload("cell-stock", "stock.csv", base_csv.body, Meta()).status, 201);
  const std::int64_t sim = SubmitJob(server_, {{"type", "simulate"},
                                               {"calibration", kCal},
                                               {"vehicle", kDemoVehicle},
                                               {"cycle", "udds"},
                                               {"initial_soc_pct", 40}});
  const Json other = WaitForJob(server_, sim);
  ASSERT_EQ(other["status"], "succeeded") << other.dump();
  const HttpResult csv =
      server_.Get("/api/v1/runs/" + std::to_string(other["result"]["run_id"].get<std::int64_t>()) + "/timeseries?format=csv");
  ASSERT_EQ(Upload("cell-new", "new.csv", csv.body, Meta()).status, 201);

  const std::int64_t id =
      SubmitJob(server_, {{"type", "testrun"}, {"testrun", "cell-new"}, {"baseline", {{"name", "cell-stock"}, {"version", 1}}}});
  const Json job = WaitForJob(server_, id);
  ASSERT_EQ(job["status"], "succeeded") << job.dump();
  EXPECT_EQ(job["inputs"]["baseline"]["name"], "cell-stock");
  const Json& report = job["result"]["report"];
  EXPECT_EQ(report["baseline"]["testrun"]["name"], "cell-stock");
  const Json& table2 = report["table2"];
  ASSERT_EQ(table2["columns"].size(), 2u);
  EXPECT_EQ(table2["reference_column"], 0);
  EXPECT_EQ(table2["columns"][0]["calibration"], "cell-stock v1");  // the label adds cycle and SOC
  const double base_fuel = summary_["fuel_g"].get<double>();
  const double new_fuel = other["result"]["summary"]["fuel_g"].get<double>();
  bool found = false;
  for (const Json& row : table2["rows"]) {
    if (row["name"] != "fuel_g") continue;
    found = true;
    EXPECT_NEAR(row["values"][0].get<double>(), base_fuel, 0.001 * base_fuel);
    EXPECT_NEAR(row["values"][1].get<double>(), new_fuel, 0.001 * new_fuel);
    EXPECT_NEAR(row["diff_pct"][1].get<double>(), (new_fuel - base_fuel) / base_fuel * 100.0, 0.2);
  }
  EXPECT_TRUE(found) << table2.dump();
  EXPECT_GT(std::abs(new_fuel - base_fuel), 1.0);  // the two runs differ, so the row can tell

  const HttpResult missing = server_.Post(
      "/api/v1/jobs", Json{{"type", "testrun"}, {"testrun", "cell-new"}, {"baseline", "nope"}}.dump(), "application/json");
  ASSERT_EQ(missing.status, 400) << missing.body;
  EXPECT_EQ(Pointer(missing), "/baseline");
}

TEST_F(TestRunsApiTest, JsonColumnsUpload) {
  Json columns = {{"time_s", {0, 1, 2, 3}}, {"speed [km/h]", {0, 0, 0, 0}}, {"soc [%]", {50, 50, 50, 50}}};
  Json cycle = {{"name", "idle"}, {"time_s", {0, 1, 2, 3}}, {"speed_mps", {0, 0, 0, 0}}};
  ASSERT_EQ(server_.Post("/api/v1/cycles/idle", cycle.dump(), "application/json").status, 201);
  Json meta = {{"vehicle", kDemoVehicle}, {"cycle", "idle"}};
  const HttpResult r = server_.Post("/api/v1/testruns/idle-run", Json{{"meta", meta}, {"columns", columns}}.dump(),
                                    "application/json");
  ASSERT_EQ(r.status, 201) << r.body;
  const Json content = server_.Get("/api/v1/testruns/idle-run/versions/1").Json();
  EXPECT_EQ(content["file"]["name"], "columns.csv");
  EXPECT_NEAR(content["measured"]["final_soc_pct"].get<double>(), 50.0, 1e-9);

  columns["soc [%]"] = {50, "x", 50, 50};
  const HttpResult bad = server_.Post("/api/v1/testruns/idle-run", Json{{"meta", meta}, {"columns", columns}}.dump(),
                                      "application/json");
  ASSERT_EQ(bad.status, 400);
  EXPECT_EQ(Pointer(bad), "/columns/soc [%]/1");
}

TEST_F(TestRunsApiTest, BadUploadsNameThePartAndStoreNothing) {
  const std::string good = "time_s,speed_kph,soc_pct\n0,0,50\n1,0,50\n2,0,50\n";
  // The meta: required fields, unknown references, bad mappings.
  Json no_vehicle = Meta();
  no_vehicle.erase("vehicle");
  HttpResult r = Upload("bad", "run.csv", good, no_vehicle);
  ASSERT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(Pointer(r), "/meta/vehicle");
  Json unknown_vehicle = Meta();
  unknown_vehicle["vehicle"] = "nope";
  r = Upload("bad", "run.csv", good, unknown_vehicle);
  ASSERT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(Pointer(r), "/meta/vehicle");
  Json unknown_cycle = Meta();
  unknown_cycle["cycle"] = "nope";
  r = Upload("bad", "run.csv", good, unknown_cycle);
  ASSERT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(Pointer(r), "/meta/cycle");
  Json bad_mapping = Meta();
  bad_mapping["channels"] = {{"speed", "VehSpd"}};
  r = Upload("bad", "run.csv", good, bad_mapping);
  ASSERT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(Pointer(r), "/meta/channels/speed");
  EXPECT_NE(Detail(r).find("VehSpd"), std::string::npos) << r.body;
  Json unknown_signal = Meta();
  unknown_signal["channels"] = {{"sped", "v"}};
  r = Upload("bad", "run.csv", good, unknown_signal);
  ASSERT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(Pointer(r), "/meta/channels/sped");

  // The file: a bad row names the file, its line and the channel.
  const std::string bad_row = "time_s,speed_kph,soc_pct\n0,0,50\n1,zero,50\n2,0,50\n";
  r = Upload("bad", "run.csv", bad_row, Meta());
  ASSERT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(Pointer(r), "/file");
  EXPECT_NE(Detail(r).find("run.csv"), std::string::npos) << r.body;
  EXPECT_NE(Detail(r).find("line 3"), std::string::npos) << r.body;
  // A truncated MDF4 file names the file (and the reader's block and offset).
  const std::string mf4 = server_.Get(run_path_ + "/timeseries?format=mf4").body;
  r = Upload("bad", "run.mf4", mf4.substr(0, 200), Meta());
  ASSERT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(Pointer(r), "/file");
  EXPECT_EQ(Detail(r).rfind("run.mf4: ", 0), 0u) << r.body;
  // Parts: a missing file part, a missing meta part.
  const MultipartBody only_meta = BuildMultipart({{"meta", Meta().dump(), ""}});
  r = server_.Post("/api/v1/testruns/bad", only_meta.body, only_meta.content_type);
  ASSERT_EQ(r.status, 400);
  EXPECT_EQ(Pointer(r), "/file");
  const MultipartBody only_file = BuildMultipart({{"file", good, "run.csv"}});
  r = server_.Post("/api/v1/testruns/bad", only_file.body, only_file.content_type);
  ASSERT_EQ(r.status, 400);
  EXPECT_EQ(Pointer(r), "/meta");

  // Nothing was stored.
  EXPECT_EQ(server_.Get("/api/v1/testruns/bad").status, 404);
  EXPECT_TRUE(server_.Get("/api/v1/testruns").Json()["testruns"].empty());
}

TEST_F(TestRunsApiTest, RolesAsForRuns) {
  const std::string csv = server_.Get(run_path_ + "/timeseries?format=csv").body;
  EXPECT_EQ(Upload("cell", "udds.csv", csv, Meta(), "viewer").status, 403);
  ASSERT_EQ(Upload("cell", "udds.csv", csv, Meta()).status, 201);
  EXPECT_EQ(server_.Get("/api/v1/testruns/cell/versions/1", "viewer").status, 200);
  EXPECT_EQ(server_.Get("/api/v1/testruns", "vehicle").status, 403);
  EXPECT_EQ(server_.Get("/api/v1/testruns/cell/versions/1", "vehicle").status, 403);
  EXPECT_EQ(server_.Get("/api/v1/testruns/cell/versions/1/file", "vehicle").status, 403);
  EXPECT_EQ(server_.Get("/api/v1/testruns/cell/versions/1/timeseries", "vehicle").status, 403);
}

}  // namespace
}  // namespace hevcal::testing
