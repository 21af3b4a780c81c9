// The review's findings (issue 16), each against the real server: requests that once took
// it down or answered 500, unbounded work, the input rules, and the smaller ones (draft
// existence, the Bearer scheme, file modes, security headers, If-Match, 405, who may cancel).
#include <sys/stat.h>

#include <algorithm>
#include <fstream>
#include <regex>
#include <set>

#include <gtest/gtest.h>

#include "server/storage/database.h"
#include "tests/api/job_helpers.h"
#include "tests/api/server_fixture.h"
#include "tests/testing/shared_data.h"

namespace hevcal::testing {
namespace {

using Json = nlohmann::json;

std::string FirstPointer(const HttpResult& r) {
  const Json j = r.Json();
  if (!j.is_object() || !j.contains("errors") || j["errors"].empty()) return "";
  return j["errors"][0].value("pointer", "");
}

HttpResult WithAuthorization(const TestServer& server, const std::string& target, const std::string& authorization) {
  HttpRequestSpec spec;
  spec.target = target;
  spec.headers.emplace_back("Authorization", authorization);
  return server.Request(spec);
}

int Mode(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 ? static_cast<int>(st.st_mode & 0777) : -1;
}

// Every route of the OpenAPI document with a method, its parameters filled with `value`.
std::vector<std::pair<std::string, std::string>> Routes(const TestServer& server, const std::string& value) {
  std::vector<std::pair<std::string, std::string>> routes;
  const Json paths = server.Get("/api/v1/openapi.json").Json()["paths"];
  for (const auto& [path, operations] : paths.items()) {
    for (const auto& [method, operation] : operations.items()) {
      std::string target = std::regex_replace(path, std::regex("\\{kind\\}"), "engine");
      target = std::regex_replace(target, std::regex("\\{version\\}"), "1");
      target = std::regex_replace(target, std::regex("\\{[a-z_]+\\}"), value);
      std::string upper = method;
      for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      routes.emplace_back(upper, target);
    }
  }
  return routes;
}

class HardeningTest : public ApiTest {
 protected:
  void UploadTwoPointCycle() {
    const HttpResult r = server().Post("/api/v1/cycles/rt-two", "time_s,speed_mps\n0,0\n1,1\n", "text/csv");
    ASSERT_EQ(r.status, 201) << r.body;
  }
};

TEST_F(HardeningTest, ADpRequestAskingForTooManyThreadsOrTooFineAGridIsRefusedAtSubmit) {
  UploadDemoVehicle(server());
  UploadTwoPointCycle();
  // Once: 202, then "terminate called without an active exception", twice.
  Json dp = {{"type", "dp"}, {"vehicle", kDemoVehicle}, {"cycle", "rt-two"}, {"initial_soc_pct", 35},
             {"params", {{"soc_step_pct", 0.0001}, {"soc_window_pct", 100}, {"threads", 100000}}}};
  HttpResult r = server().Post("/api/v1/jobs", dp.dump(), "application/json");
  EXPECT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(FirstPointer(r), "/params/threads") << r.body;
  EXPECT_NE(r.body.find("job_threads"), std::string::npos) << r.body;
  // The same grid with a sane thread count: too many SOC points (the demo window 20..80 %
  // at 0.0001 %: 600 001), named.
  dp["params"]["threads"] = 1;
  r = server().Post("/api/v1/jobs", dp.dump(), "application/json");
  EXPECT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(FirstPointer(r), "/params/soc_step_pct") << r.body;
  EXPECT_NE(r.body.find("dp_soc_points"), std::string::npos) << r.body;
  // 1e-9 % once became an int of 1.5e10.
  dp["params"]["soc_step_pct"] = 1e-9;
  r = server().Post("/api/v1/jobs", dp.dump(), "application/json");
  EXPECT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(FirstPointer(r), "/params/soc_step_pct") << r.body;
  // A sane request still runs, and the server is alive.
  dp["params"] = {{"threads", 1}};
  const Json job = WaitForJob(server(), SubmitJob(server(), dp));
  EXPECT_EQ(job["status"], "succeeded") << job.dump();
  EXPECT_EQ(server().Get("/healthz").status, 200);
}

TEST_F(HardeningTest, GenerationGridsAndLayersAreBounded) {
  UploadDemoVehicle(server());
  Json speeds = Json::array();
  for (int i = 0; i < 200000; ++i) speeds.push_back(i * 0.0005);  // once: a 43 MB calibration
  HttpResult r = server().Post(
      "/api/v1/jobs",
      Json{{"type", "generate"}, {"vehicle", kDemoVehicle}, {"calibration", "huge"}, {"params", {{"speed_kph", speeds}}}}
          .dump(),
      "application/json");
  EXPECT_EQ(r.status, 400) << r.body.substr(0, 300);
  EXPECT_EQ(FirstPointer(r), "/params/speed_kph") << r.body.substr(0, 300);
  EXPECT_NE(r.body.find("axis_points"), std::string::npos);
  Json layers = Json::array();
  for (int i = 0; i < 1000; ++i) layers.push_back(20 + i * 0.05);  // once: 100 000 layers accepted
  r = server().Post("/api/v1/jobs",
                    Json{{"type", "generate"}, {"vehicle", kDemoVehicle}, {"calibration", "layers"},
                         {"soc_dependent", true}, {"params", {{"soc_pct", layers}}}}
                        .dump(),
                    "application/json");
  EXPECT_EQ(r.status, 400) << r.body.substr(0, 300);
  EXPECT_EQ(FirstPointer(r), "/params/soc_pct");
  EXPECT_NE(r.body.find("soc_layers"), std::string::npos);
}

TEST_F(HardeningTest, CyclesAndMapsOverTheirLimitsAre413NamingTheLimit) {
  // time_s [0, 1e300] once simulated to a final SOC of -1.3e285.
  HttpResult r = server().Post("/api/v1/cycles/forever", R"({"time_s":[0,1e300],"speed_mps":[0,0]})",
                               "application/json");
  EXPECT_EQ(r.status, 413) << r.body;
  EXPECT_EQ(FirstPointer(r), "/time_s");
  EXPECT_NE(r.body.find("cycle_duration_s"), std::string::npos);
  std::string csv = "time_s,speed_mps\n";
  for (int i = 0; i <= 100000; ++i) csv += std::to_string(i * 0.1) + ",1\n";
  r = server().Post("/api/v1/cycles/long", csv, "text/csv");
  EXPECT_EQ(r.status, 413) << r.body;
  EXPECT_NE(r.body.find("100001 points is over the limit cycle_points = 100000"), std::string::npos) << r.body;
  Json engine = Json::parse(ReadShared("data/json/maps/engine-saturn-1p9l.json"));
  Json speeds = Json::array();
  Json grid = Json::array();
  Json wot = Json::array();
  for (int i = 0; i < 1500; ++i) {
    speeds.push_back(1000 + i);
    grid.push_back(Json::array({1.0, 2.0}));
    wot.push_back(100);
  }
  engine["name"] = "wide";
  engine["speed_rpm"] = speeds;
  engine["torque_nm"] = {0, 200};
  engine["fuel_gps"] = grid;
  engine["max_torque_nm"] = wot;
  r = server().Post("/api/v1/maps/engine/wide", engine.dump(), "application/json");
  EXPECT_EQ(r.status, 413) << r.body;
  EXPECT_EQ(FirstPointer(r), "/speed_rpm");
  EXPECT_NE(r.body.find("axis_points"), std::string::npos);
  EXPECT_EQ(server().Get("/api/v1/cycles").Json()["cycles"].size(), 0u);
  EXPECT_EQ(server().Get("/api/v1/maps/engine").Json()["maps"].size(), 0u);
}

TEST_F(HardeningTest, NumbersTooLargeForADoubleAre400WithAPointerInEveryBody) {
  const std::string digits(400, '7');
  int checked = 0;
  for (const auto& [method, target] : Routes(server(), "x")) {
    if (method != "POST") continue;
    for (const std::string& number : {std::string("1e309"), std::string("-1e309"), digits}) {
      HttpRequestSpec spec;
      spec.method = method;
      spec.target = target;
      spec.body = R"({"note": "n", "deep": [0, {"value": )" + number + "}]}";
      spec.headers = {{"Authorization", "Bearer " + server().Token("admin")}, {"Content-Type", "application/json"}};
      const HttpResult r = server().Request(spec);
      EXPECT_EQ(r.status, 400) << method << " " << target << ": " << r.body;
      EXPECT_TRUE(r.IsProblem()) << target;
      EXPECT_EQ(FirstPointer(r), "/deep/1/value") << target << ": " << r.body;
    }
    ++checked;
  }
  EXPECT_GE(checked, 7);
}

TEST_F(HardeningTest, PathsThatAreNotUtf8Are400Or404NeverA500) {
  int checked = 0;
  for (const std::string& bad : {std::string("%ff%fe"), std::string("%ff"), std::string("a%c3"), std::string("%ed%a0%80")}) {
    for (const auto& [method, target] : Routes(server(), bad)) {
      if (target.find(bad) == std::string::npos) continue;
      for (const char* role : {"admin", "vehicle", "viewer"}) {
        HttpRequestSpec spec;
        spec.method = method;
        spec.target = target;
        spec.body = method == "POST" ? "{}" : "";
        spec.headers = {{"Authorization", "Bearer " + server().Token(role)}, {"Content-Type", "application/json"}};
        const HttpResult r = server().Request(spec);
        EXPECT_TRUE(r.status == 400 || r.status == 404 || r.status == 403) << method << " " << target << " as " << role
                                                                            << ": " << r.status << " " << r.body;
        EXPECT_TRUE(r.IsProblem()) << target;
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 100);
  for (const char* target : {"/%ff.html", "/web/%ff%fe", "/api/v1/jobs?status=%ff", "/api/v1/runs?calibration=%ff"}) {
    const HttpResult r = server().Get(target);
    EXPECT_TRUE(r.status == 400 || r.status == 404) << target << ": " << r.status << " " << r.body;
    EXPECT_TRUE(r.IsProblem()) << target;
  }
  const HttpResult note = server().Post("/api/v1/calibrations/c?note=%ff", "{}", "application/json");
  EXPECT_EQ(note.status, 400) << note.body;
}

TEST_F(HardeningTest, DuplicatedKeysAndPartsAre400) {
  Json engine = Json::parse(ReadShared("data/json/maps/engine-saturn-1p9l.json"));
  std::string text = engine.dump();
  text.insert(1, R"("min_rpm": 1, )");  // min_rpm twice
  HttpResult r = server().Post("/api/v1/maps/engine/saturn-1p9l", text, "application/json");
  EXPECT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(FirstPointer(r), "/min_rpm") << r.body;
  EXPECT_NE(r.body.find("duplicate key \\\"min_rpm\\\""), std::string::npos) << r.body;
  r = server().Post("/api/v1/jobs", R"({"type":"generate","type":"simulate"})", "application/json");
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(FirstPointer(r), "/type");

  const std::string grid = "speed_rpm\\torque_Nm,0,100\n1000,0.5,1.5\n2000,1,3\n";
  const std::string wot = "speed_rpm,max_torque_nm\n1000,100\n2000,120\n";
  const MultipartBody twice = BuildMultipart({{"fuel_gps", grid, "a.csv"},
                                              {"fuel_gps", grid, "b.csv"},
                                              {"max_torque_nm", wot, "w.csv"},
                                              {"min_rpm", "1000", ""},
                                              {"max_rpm", "2000", ""},
                                              {"fuel.lhv_j_per_g", "42600", ""},
                                              {"fuel.density_g_per_l", "749", ""},
                                              {"fuel.carbon_mass_fraction", "0.866", ""}});
  r = server().Post("/api/v1/maps/engine/twice", twice.body, twice.content_type);
  EXPECT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(FirstPointer(r), "/fuel_gps") << r.body;
  const MultipartBody not_utf8 = BuildMultipart({{"fuel_gps", grid, "a.csv"},
                                                 {"max_torque_nm", wot, "w.csv"},
                                                 {"fuel.name", "\xff\xfe", ""}});
  r = server().Post("/api/v1/maps/engine/bytes", not_utf8.body, not_utf8.content_type);
  EXPECT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(server().Get("/api/v1/maps/engine").Json()["maps"].size(), 0u);
}

TEST_F(HardeningTest, AnEngineMapNeedsItsFuel) {
  Json engine = Json::parse(ReadShared("data/json/maps/engine-saturn-1p9l.json"));
  engine.erase("fuel");
  const HttpResult r = server().Post("/api/v1/maps/engine/saturn-1p9l", engine.dump(), "application/json");
  EXPECT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(FirstPointer(r), "/fuel");
  EXPECT_NE(r.body.find("lhv_j_per_g"), std::string::npos);
}

TEST_F(HardeningTest, TheBearerSchemeIsCaseInsensitive) {
  const std::string token = server().Token("viewer");
  for (const char* scheme : {"Bearer ", "bearer ", "BEARER ", "bEaReR   "}) {
    const HttpResult r = WithAuthorization(server(), "/api/v1/whoami", std::string(scheme) + token);
    EXPECT_EQ(r.status, 200) << "'" << scheme << "': " << r.body;
  }
  for (const std::string& bad : {"Bearer" + token, "Basic " + token, "Bearerx " + token}) {
    EXPECT_EQ(WithAuthorization(server(), "/api/v1/whoami", bad).status, 401) << bad;
  }
}

TEST_F(HardeningTest, DatabaseFilesAreTheOwnersOnly) {
  EXPECT_EQ(Mode(server().db_path()), 0600);
  EXPECT_EQ(Mode(server().db_path() + "-wal"), 0600);
  EXPECT_EQ(Mode(server().db_path() + "-shm"), 0600);
  EXPECT_EQ(Mode(server().db_path() + ".lock"), 0600);
}

TEST_F(HardeningTest, EveryResponseCarriesTheSecurityHeaders) {
  HttpRequestSpec page;
  page.target = "/";
  for (const HttpResult& r : {server().Request(page), server().Get("/api/v1/whoami"), server().Get("/api/v1/nope"),
                              server().Get("/healthz"), server().Get("/api/v1/openapi.json"),
                              WithAuthorization(server(), "/api/v1/maps/engine", "Bearer nope")}) {
    EXPECT_NE(r.Header("content-security-policy").find("default-src 'self'"), std::string::npos) << r.status;
    EXPECT_NE(r.Header("content-security-policy").find("frame-ancestors 'none'"), std::string::npos);
    EXPECT_NE(r.Header("content-security-policy").find("script-src 'self';"), std::string::npos);
    EXPECT_EQ(r.Header("x-content-type-options"), "nosniff");
    EXPECT_EQ(r.Header("x-frame-options"), "DENY");
    EXPECT_EQ(r.Header("referrer-policy"), "no-referrer");
  }
}

TEST_F(HardeningTest, MethodNotAllowedHasItsOwnProblemTypeAndAllowsHead) {
  const HttpResult r = server().Delete("/api/v1/maps/engine/saturn-1p9l");
  EXPECT_EQ(r.status, 405);
  EXPECT_TRUE(r.IsProblem());
  EXPECT_EQ(r.Json()["type"], "urn:hevcal:problem:method-not-allowed");
  EXPECT_EQ(r.Header("allow"), "GET, HEAD, POST");
  EXPECT_EQ(server().Put("/api/v1/jobs", "{}", "application/json").Header("allow"), "GET, HEAD, POST");
}

TEST_F(HardeningTest, MetricsLabelsStayBoundedWhateverMethodsClientsSend) {
  auto send_methods = [&](int from) {
    for (int i = from; i < from + 300; ++i) {
      HttpRequestSpec spec;
      spec.method = "M" + std::to_string(i) + "X";
      spec.target = i % 2 == 0 ? "/healthz" : "/api/v1/nothing";
      EXPECT_NE(server().Request(spec).status, 0);
    }
    const std::string text = server().Get("/metrics").body;
    return std::count(text.begin(), text.end(), '\n');
  };
  send_methods(0);  // the first of each route and status, and the scrape's own series
  const auto series_after_first = send_methods(300);
  const auto series_after_second = send_methods(600);  // 300 more made-up methods: no new series
  EXPECT_EQ(series_after_second, series_after_first);
  const std::string metrics = server().Get("/metrics").body;
  EXPECT_EQ(metrics.find("M17X"), std::string::npos);
  EXPECT_NE(metrics.find("method=\"OTHER\""), std::string::npos) << metrics;
}

TEST_F(HardeningTest, ReleaseHonoursIfMatch) {
  UploadDemoVehicle(server());
  ASSERT_EQ(GenerateCalibration(server(), "c", false), 1);
  const std::string base = "/api/v1/calibrations/c/versions/1";
  const std::string sha = server().Get(base).Json()["sha256"];
  auto release = [&](const std::string& if_match) {
    HttpRequestSpec spec;
    spec.method = "POST";
    spec.target = base + "/release";
    spec.body = R"({"note":"dyno ok","override_reason":"test"})";
    spec.headers = {{"Authorization", "Bearer " + server().Token("releaser")},
                    {"Content-Type", "application/json"},
                    {"If-Match", if_match}};
    return server().Request(spec);
  };
  for (const std::string& wrong : {std::string("\"0000\""), "W/\"" + sha + "\"", "\"" + sha + "-gzip\""}) {
    const HttpResult r = release(wrong);
    EXPECT_EQ(r.status, 412) << wrong << ": " << r.body;
    EXPECT_TRUE(r.IsProblem());
    EXPECT_EQ(r.Json()["type"], "urn:hevcal:problem:precondition-failed");
    EXPECT_EQ(server().Get(base).Json()["state"], "draft");
  }
  EXPECT_EQ(server().Get(base + "/export?format=json").Header("etag"), "\"" + sha + "\"");
  const HttpResult ok = release("\"other\", \"" + sha + "\"");
  EXPECT_EQ(ok.status, 200) << ok.body;
  EXPECT_EQ(server().Get(base).Json()["state"], "released");
}

TEST_F(HardeningTest, EngineersCancelTheirOwnJobsReleasersAndAdminsAny) {
  UploadDemoVehicle(server());
  const HttpResult other = server().Post("/api/v1/tokens", R"({"role":"engineer","name":"other-engineer"})",
                                         "application/json", "admin");
  ASSERT_EQ(other.status, 201) << other.body;
  const std::string other_token = other.Json()["token"];
  const std::int64_t id =
      SubmitJob(server(), {{"type", "generate"}, {"vehicle", kDemoVehicle}, {"calibration", "mine"}});
  const std::string target = "/api/v1/jobs/" + std::to_string(id);
  HttpRequestSpec spec;
  spec.method = "DELETE";
  spec.target = target;
  spec.headers = {{"Authorization", "Bearer " + other_token}};
  const HttpResult denied = server().Request(spec);
  EXPECT_EQ(denied.status, 403) << denied.body;
  EXPECT_NE(denied.body.find("submitted by 'engineer'"), std::string::npos) << denied.body;
  for (const char* role : {"engineer", "releaser", "admin"}) {
    const HttpResult allowed = server().Delete(target, role);
    EXPECT_TRUE(allowed.status == 200 || allowed.status == 202) << role << ": " << allowed.body;
  }
  EXPECT_EQ(server().Delete(target, "viewer").status, 403);
}

TEST_F(HardeningTest, ASimulateJobRunAgainAfterACrashKeepsOneRun) {
  UploadDemoVehicle(server());
  UploadCycles(server());
  ASSERT_EQ(GenerateCalibration(server(), "c", false), 1);
  const std::int64_t id = SubmitJob(server(), {{"type", "simulate"}, {"calibration", "c"}, {"cycle", "udds"}});
  const Json done = WaitForJob(server(), id);
  ASSERT_EQ(done["status"], "succeeded") << done.dump();
  const std::int64_t run_id = done["result"]["run_id"];
  ASSERT_EQ(server().Stop(), 0);
  // The database as a crash leaves it between storing the run and finishing the job.
  {
    auto db = storage::Database::Open(server().db_path());
    ASSERT_TRUE(db.ok());
    ASSERT_TRUE((*db)->Exec("UPDATE jobs SET status = 'running', result = NULL, finished_at = NULL WHERE id = " +
                            std::to_string(id))
                    .ok());
  }
  server().Start();
  const Json again = WaitForJob(server(), id);
  ASSERT_EQ(again["status"], "succeeded") << again.dump();
  EXPECT_EQ(again["attempts"], 2);
  EXPECT_EQ(again["result"]["run_id"], run_id);
  const HttpResult runs = server().Get("/api/v1/runs?job_id=" + std::to_string(id));
  ASSERT_EQ(runs.status, 200);
  EXPECT_EQ(runs.Json()["runs"].size(), 1u) << runs.body;
}

TEST(SingleInstance, ASecondServerOnTheSameDatabaseRefusesToStartAndTouchesNothing) {
  TestServer first;
  first.Start();
  UploadDemoVehicle(first);
  UploadCycles(first);
  ASSERT_EQ(GenerateCalibration(first, "c", false), 1);
  const std::int64_t id = SubmitJob(first, LongSweep("c", 1500));
  ASSERT_EQ(WaitUntilRunning(first, id)["status"], "running");
  const CliResult second = first.RunCli(
      {"serve", "--listen", "127.0.0.1:0", "--db", first.db_path(), "--web", first.web_dir()}, std::chrono::seconds(30));
  EXPECT_NE(second.exit_code, 0);
  EXPECT_NE(second.exit_code, -1) << "the second server did not exit";
  EXPECT_NE(second.err.find("in use by another hevcal serve"), std::string::npos) << second.err;
  EXPECT_EQ(second.out.find("hevcal listening"), std::string::npos);
  // The first server's job ran on, never interrupted.
  const Json job = WaitForJob(first, id);
  EXPECT_EQ(job["status"], "succeeded") << job.dump();
  EXPECT_EQ(job["attempts"], 1);
  EXPECT_EQ(job["interruptions"], 0);
  // A killed server leaves no lock behind: the next one starts at once.
  first.Kill9();
  first.Start();
  EXPECT_EQ(first.Get("/healthz").status, 200);
}

}  // namespace
}  // namespace hevcal::testing
