// Calibrations through the real HTTP API: the demo vehicle -> generate job -> v1 (draft) ->
// release -> the vehicle's download of every export, each checked by the export checkers
// (tests/export/export_checks.h): DCM read back, CDFX parsed as XML, the .h compiled by the
// C compiler and the .m evaluated by GNU Octave, all compared with the calibration JSON;
// ETag/304, Content-Encoding: gzip negotiation, Content-Disposition, the vehicle token's
// limits, the release rules, upload, diff and plots.
#include <map>

#include <gtest/gtest.h>

#include "server/export/calibration_export.h"
#include "server/export/export_input.h"
#include "server/util/gzip.h"
#include "server/util/sha256.h"
#include "tests/api/job_helpers.h"
#include "tests/api/server_fixture.h"
#include "tests/export/export_checks.h"
#include "tests/export/export_fixtures.h"

namespace hevcal::testing {
namespace {

using Json = nlohmann::json;
namespace ex = hevcal::exports;

constexpr const char* kCal = "p3-demo-cal";

std::string Base(std::int64_t version) {
  return std::string("/api/v1/calibrations/") + kCal + "/versions/" + std::to_string(version);
}

HttpResult GetWithHeaders(const TestServer& server, const std::string& target, std::string_view role,
                          std::vector<std::pair<std::string, std::string>> headers = {}) {
  HttpRequestSpec spec;
  spec.target = target;
  spec.headers = std::move(headers);
  spec.headers.emplace_back("Authorization", "Bearer " + server.Token(role));
  return server.Request(spec);
}

class CalibrationApiTest : public ApiTest {
 protected:
  void SetUp() override {
    ApiTest::SetUp();
    UploadDemoVehicle(server());
  }
};

TEST_F(CalibrationApiTest, GenerateReleaseAndDownloadEveryExportAsTheVehicle) {
  const std::int64_t version = GenerateCalibration(server(), kCal, /*soc_dependent=*/true);
  ASSERT_EQ(version, 1);
  const Json meta = server().Get(Base(1)).Json();
  EXPECT_EQ(meta["state"], "draft");
  EXPECT_EQ(meta["source"]["vehicle"]["name"], kDemoVehicle);
  EXPECT_EQ(meta["source"]["vehicle"]["version"], 1);
  EXPECT_EQ(meta["source"]["engine"]["version"], 1);
  EXPECT_EQ(meta["calibration"]["kind"], "calibration");
  EXPECT_EQ(meta["calibration"]["schedule"]["soc_pct"].size(), 7u);

  // A draft is not the vehicle's: for a vehicle token it does not exist (404, not a 403
  // that would tell it a draft is there).
  EXPECT_EQ(server().Get(std::string("/api/v1/calibrations/") + kCal + "/released", "vehicle").status, 404);
  EXPECT_EQ(server().Get(Base(1), "vehicle").status, 404);
  EXPECT_EQ(server().Get(Base(1) + "/export?format=dcm", "vehicle").status, 404);

  // Releasing takes a releaser and a note; it happens once.
  EXPECT_EQ(server().Post(Base(1) + "/release", R"({"note":"x"})", "application/json", "engineer").status, 403);
  const HttpResult no_note = server().Post(Base(1) + "/release", "{}", "application/json", "releaser");
  EXPECT_EQ(no_note.status, 400);
  EXPECT_TRUE(no_note.IsProblem());
  const HttpResult released =
      server().Post(Base(1) + "/release", R"({"note":"first drive on the dyno","override_reason":"test"})", "application/json", "releaser");
  ASSERT_EQ(released.status, 200) << released.body;
  EXPECT_EQ(released.Json()["state"], "released");
  EXPECT_EQ(released.Json()["released_by"], "releaser");
  EXPECT_EQ(released.Json()["release_note"], "first drive on the dyno");
  EXPECT_EQ(server().Post(Base(1) + "/release", R"({"note":"again"})", "application/json", "releaser").status, 409);

  const HttpResult newest = server().Get(std::string("/api/v1/calibrations/") + kCal + "/released", "vehicle");
  ASSERT_EQ(newest.status, 200) << newest.body;
  EXPECT_EQ(newest.Json()["version"], 1);
  EXPECT_EQ(newest.Json()["sha256"], meta["sha256"]);

  // The JSON export is the stored calibration: its ETag is the version's SHA-256.
  const std::string released_export = std::string("/api/v1/calibrations/") + kCal + "/released/export?format=";
  const HttpResult json = server().Get(released_export + "json", "vehicle");
  ASSERT_EQ(json.status, 200) << json.body;
  EXPECT_EQ(json.Header("etag"), "\"" + meta["sha256"].get<std::string>() + "\"");
  auto input = ex::CalibrationExportFromJson(Json::parse(json.body), kCal, 1);
  ASSERT_TRUE(input.ok()) << input.status().ToString();
  // The exports carry the version's state and history (the CDFX's SW-CS-HISTORY, the csv's
  // state row), as `hevcal export` reads them from the version body.
  const Json body = newest.Json();
  const auto text = [&](const char* key) { return body[key].is_string() ? body[key].get<std::string>() : ""; };
  input->release = {text("state"),       text("created_by"),  text("created_at"), text("note"),
                    text("released_by"), text("released_at"), text("release_note"), 0, ""};
  const ex::CalibrationExport& c = *input;

  std::map<std::string, std::string> bodies;
  for (const char* format : {"json", "csv", "csv-sections", "m", "h", "c", "dcm", "cdfx", "a2l"}) {
    SCOPED_TRACE(format);
    const HttpResult r = server().Get(released_export + format, "vehicle");
    ASSERT_EQ(r.status, 200) << r.body;
    EXPECT_EQ(r.Header("etag"), "\"" + util::Sha256Hex(r.body) + "\"");
    const std::string file = ex::FileName(kCal, 1, *ex::ParseExportFormat(format));
    EXPECT_EQ(r.Header("content-disposition"), "attachment; filename=\"" + file + "\"");
    EXPECT_NE(file.find("_v1."), std::string::npos);
    EXPECT_EQ(r.Header("x-hevcal-version"), "1");
    // The same bytes as `hevcal export` and the version's own export.
    EXPECT_EQ(r.body, *ex::Export(c, *ex::ParseExportFormat(format)));
    EXPECT_EQ(server().Get(Base(1) + "/export?format=" + format, "vehicle").body, r.body);
    // 304 on a matching ETag, also in a list; a different one gets the bytes.
    const HttpResult not_modified =
        GetWithHeaders(server(), released_export + format, "vehicle", {{"If-None-Match", r.Header("etag")}});
    EXPECT_EQ(not_modified.status, 304);
    EXPECT_TRUE(not_modified.body.empty());
    EXPECT_EQ(not_modified.Header("etag"), r.Header("etag"));
    EXPECT_EQ(GetWithHeaders(server(), released_export + format, "vehicle",
                             {{"If-None-Match", "\"abc\", " + r.Header("etag")}})
                  .status,
              304);
    EXPECT_EQ(GetWithHeaders(server(), released_export + format, "vehicle", {{"If-None-Match", "\"abc\""}}).status,
              200);
    bodies[format] = r.body;
  }

  // DCM read back by the strict checker, one map and curve set per SOC layer.
  const ex::testing::DcmFile dcm = ex::testing::ParseDcm(bodies["dcm"]);
  ex::testing::CheckDcmSchedule(dcm, c.schedule, "_Soc30", c.params.size());
  // CDFX parsed as XML with the expected elements.
  ex::testing::CheckCdfx(bodies["cdfx"], c);
  // The .h compiled by the C compiler; the values it prints equal the JSON's.
  if (ex::testing::HaveTool("cc")) {
    ex::testing::CheckCHeaderOutput(ex::testing::CompileAndRunC(bodies["h"], bodies["c"], c, "api_h"), c);
  } else {
    ADD_FAILURE() << "no C compiler (cc); deploy/install-deps.sh installs one";
  }
  // The .m evaluated by GNU Octave.
  if (ex::testing::HaveTool("octave-cli")) {
    const auto lines = ex::testing::RunOctaveScripts({{"api", bodies["m"]}}, "api_m");
    ex::testing::CheckOctaveOutput(lines, "api", c);
  } else {
    ADD_FAILURE() << "GNU Octave (octave-cli) is missing; deploy/install-deps.sh installs it";
  }
  // CSV: one section per layer with the gear map rows.
  EXPECT_NE(bodies["csv"].find("35"), std::string::npos);

  const HttpResult bad_format = server().Get(released_export + "xls", "vehicle");
  EXPECT_EQ(bad_format.status, 400);
  EXPECT_TRUE(bad_format.IsProblem());
}

TEST_F(CalibrationApiTest, DownloadsAreGzipWhenAcceptEncodingAllowsItWithTheirOwnETag) {
  ASSERT_EQ(GenerateCalibration(server(), kCal, /*soc_dependent=*/false), 1);
  ASSERT_EQ(server().Post(Base(1) + "/release", R"({"note":"gzip","override_reason":"test"})", "application/json", "releaser").status, 200);
  const std::string url = std::string("/api/v1/calibrations/") + kCal + "/released/export?format=dcm";
  const auto get = [&](std::vector<std::pair<std::string, std::string>> headers) {
    return GetWithHeaders(server(), url, "vehicle", std::move(headers));
  };

  // Without Accept-Encoding: identity, its ETag the SHA-256 of the bytes, as before.
  const HttpResult identity = get({});
  ASSERT_EQ(identity.status, 200) << identity.body;
  EXPECT_EQ(identity.Header("content-encoding"), "");
  const std::string identity_etag = "\"" + util::Sha256Hex(identity.body) + "\"";
  EXPECT_EQ(identity.Header("etag"), identity_etag);
  EXPECT_EQ(identity.Header("vary"), "Accept-Encoding");

  // With gzip: the same bytes compressed, the same headers otherwise, a different ETag.
  const HttpResult gzip = get({{"Accept-Encoding", "gzip, deflate, br"}});
  ASSERT_EQ(gzip.status, 200) << gzip.body;
  EXPECT_EQ(gzip.Header("content-encoding"), "gzip");
  EXPECT_EQ(gzip.Header("vary"), "Accept-Encoding");
  EXPECT_EQ(gzip.Header("content-type"), identity.Header("content-type"));
  EXPECT_EQ(gzip.Header("content-disposition"), identity.Header("content-disposition"));
  EXPECT_EQ(gzip.Header("x-hevcal-version"), "1");
  EXPECT_EQ(gzip.Header("content-length"), std::to_string(gzip.body.size()));
  EXPECT_LT(gzip.body.size(), identity.body.size() / 4);
  const Result<std::string> decompressed = util::GzipDecompress(gzip.body);
  ASSERT_TRUE(decompressed.ok()) << decompressed.status().ToString();
  EXPECT_EQ(*decompressed, identity.body);
  const std::string gzip_etag = "\"" + util::Sha256Hex(identity.body) + "-gzip\"";
  EXPECT_EQ(gzip.Header("etag"), gzip_etag);

  // What counts as accepting gzip (RFC 9110 section 12.5.3).
  for (const char* accept : {"gzip;q=0", "identity", "deflate, br", "*;q=0, identity", "gzip;q=0, *", ""}) {
    SCOPED_TRACE(accept);
    const HttpResult r = get({{"Accept-Encoding", accept}});
    ASSERT_EQ(r.status, 200);
    EXPECT_EQ(r.Header("content-encoding"), "");
    EXPECT_EQ(r.body, identity.body);
    EXPECT_EQ(r.Header("etag"), identity_etag);
  }
  for (const char* accept : {"GZIP", "x-gzip", "br;q=1.0, gzip;q=0.5", "*", "identity;q=0.5, gzip; q=0.001"}) {
    SCOPED_TRACE(accept);
    const HttpResult r = get({{"Accept-Encoding", accept}});
    ASSERT_EQ(r.status, 200);
    EXPECT_EQ(r.Header("content-encoding"), "gzip");
    EXPECT_EQ(r.body, gzip.body);
  }

  // 304 for the representation the client has, with that representation's ETag.
  const HttpResult gzip_304 = get({{"Accept-Encoding", "gzip"}, {"If-None-Match", gzip_etag}});
  EXPECT_EQ(gzip_304.status, 304);
  EXPECT_TRUE(gzip_304.body.empty());
  EXPECT_EQ(gzip_304.Header("etag"), gzip_etag);
  EXPECT_EQ(gzip_304.Header("vary"), "Accept-Encoding");
  const HttpResult identity_304 = get({{"If-None-Match", identity_etag}});
  EXPECT_EQ(identity_304.status, 304);
  EXPECT_EQ(identity_304.Header("etag"), identity_etag);
  // A gzip-capable client that holds the identity bytes keeps them.
  const HttpResult kept = get({{"Accept-Encoding", "gzip"}, {"If-None-Match", identity_etag}});
  EXPECT_EQ(kept.status, 304);
  EXPECT_EQ(kept.Header("etag"), identity_etag);
  // Both held: the gzip one is the answer to a gzip request, the identity one otherwise.
  EXPECT_EQ(get({{"Accept-Encoding", "gzip"}, {"If-None-Match", identity_etag + ", " + gzip_etag}}).Header("etag"),
            gzip_etag);
  EXPECT_EQ(get({{"If-None-Match", gzip_etag + ", " + identity_etag}}).Header("etag"), identity_etag);
  // The gzip ETag does not validate for a client that does not accept gzip, and the
  // identity one not for a client that refuses identity.
  const HttpResult not_gzip = get({{"If-None-Match", gzip_etag}});
  EXPECT_EQ(not_gzip.status, 200);
  EXPECT_EQ(not_gzip.body, identity.body);
  const HttpResult no_identity = get({{"Accept-Encoding", "gzip, identity;q=0"}, {"If-None-Match", identity_etag}});
  EXPECT_EQ(no_identity.status, 200);
  EXPECT_EQ(no_identity.Header("content-encoding"), "gzip");
  EXPECT_EQ(no_identity.Header("etag"), gzip_etag);
  // "*" matches whichever representation is selected.
  EXPECT_EQ(get({{"Accept-Encoding", "gzip"}, {"If-None-Match", "*"}}).Header("etag"), gzip_etag);
  EXPECT_EQ(get({{"If-None-Match", "*"}}).Header("etag"), identity_etag);

  // HEAD announces the length of the representation GET would send.
  HttpRequestSpec head;
  head.method = "HEAD";
  head.target = url;
  head.headers = {{"Authorization", "Bearer " + server().Token("vehicle")}, {"Accept-Encoding", "gzip"}};
  const HttpResult head_gzip = server().Request(head);
  EXPECT_EQ(head_gzip.status, 200);
  EXPECT_EQ(head_gzip.Header("content-encoding"), "gzip");
  EXPECT_EQ(head_gzip.Header("content-length"), std::to_string(gzip.body.size()));

  // The version's own export and the plots negotiate the same way.
  const HttpResult version_gzip =
      GetWithHeaders(server(), Base(1) + "/export?format=dcm", "vehicle", {{"Accept-Encoding", "gzip"}});
  EXPECT_EQ(version_gzip.Header("content-encoding"), "gzip");
  EXPECT_EQ(version_gzip.Header("etag"), gzip_etag);
  EXPECT_EQ(version_gzip.body, gzip.body);
  const HttpResult plot = server().Get(Base(1) + "/plots/gear-map.svg");
  const HttpResult plot_gzip = GetWithHeaders(server(), Base(1) + "/plots/gear-map.svg", "viewer", {{"Accept-Encoding", "gzip"}});
  EXPECT_EQ(plot_gzip.Header("content-encoding"), "gzip");
  EXPECT_EQ(*util::GzipDecompress(plot_gzip.body), plot.body);
  EXPECT_NE(plot_gzip.Header("etag"), plot.Header("etag"));
}

TEST_F(CalibrationApiTest, VehicleTokensCannotUploadOrReadDrafts) {
  ASSERT_EQ(GenerateCalibration(server(), kCal, false), 1);
  const std::string calibration = server().Get(Base(1)).Json()["calibration"].dump();
  for (const auto& [target, body] : std::vector<std::pair<std::string, std::string>>{
           {"/api/v1/calibrations/other", calibration},
           {"/api/v1/vehicles/v2", ReadShared("data/json/vehicles/p3-camaro-demo.json")},
           {"/api/v1/jobs", R"({"type":"generate","vehicle":"p3-camaro-demo","calibration":"x"})"}}) {
    const HttpResult r = server().Post(target, body, "application/json", "vehicle");
    EXPECT_EQ(r.status, 403) << target;
    EXPECT_TRUE(r.IsProblem()) << target;
  }
  EXPECT_EQ(server().Post(Base(1) + "/release", R"({"note":"n"})", "application/json", "vehicle").status, 403);
  for (const std::string& target : {std::string("/api/v1/calibrations/") + kCal, Base(1) + "/plots/shift-lines.svg",
                                     std::string("/api/v1/jobs")}) {
    EXPECT_EQ(server().Get(target, "vehicle").status, 403) << target;
  }
  // A draft answers a vehicle exactly like a version that does not exist.
  for (const std::string& suffix : {std::string(), std::string("/export?format=json"), std::string("/export?format=dcm")}) {
    const HttpResult draft = server().Get(Base(1) + suffix, "vehicle");
    const HttpResult missing = server().Get(Base(1) + "0" + suffix, "vehicle");
    EXPECT_EQ(draft.status, 404) << suffix;
    EXPECT_EQ(missing.status, 404) << suffix;
    EXPECT_EQ(draft.Json()["type"], missing.Json()["type"]) << suffix;
    EXPECT_EQ(draft.Json()["detail"].get<std::string>().find("draft"), std::string::npos) << draft.body;
    std::string expected = missing.Json()["detail"].get<std::string>();
    expected.replace(expected.find("version 10"), 10, "version 1");
    EXPECT_EQ(draft.Json()["detail"], expected) << suffix;
  }
  // The vehicle's list of calibrations names released ones only: none yet.
  const HttpResult none = server().Get("/api/v1/calibrations", "vehicle");
  ASSERT_EQ(none.status, 200) << none.body;
  EXPECT_EQ(none.Json()["calibrations"].size(), 0u);
  EXPECT_EQ(server().Get("/api/v1/calibrations", "viewer").Json()["calibrations"].size(), 1u);
  // After the release the same version is the vehicle's to read, and listed.
  ASSERT_EQ(server().Post(Base(1) + "/release", R"({"note":"ok","override_reason":"test"})", "application/json", "releaser").status, 200);
  const Json listed = server().Get("/api/v1/calibrations", "vehicle").Json()["calibrations"];
  ASSERT_EQ(listed.size(), 1u) << listed.dump();
  EXPECT_EQ(listed[0]["name"], kCal);
  EXPECT_EQ(listed[0]["latest_version"], 1);
  EXPECT_EQ(listed[0]["released_version"], 1);
  EXPECT_EQ(server().Get(Base(1), "vehicle").status, 200);
  EXPECT_EQ(server().Get(Base(1) + "/export?format=dcm", "vehicle").status, 200);
  EXPECT_EQ(server().Get(std::string("/api/v1/calibrations/") + kCal + "/released/export?format=dcm", "vehicle").status,
            200);
  // No token at all: 401.
  HttpRequestSpec anonymous;
  anonymous.target = std::string("/api/v1/calibrations/") + kCal + "/released/export?format=dcm";
  EXPECT_EQ(server().Request(anonymous).status, 401);
}

TEST_F(CalibrationApiTest, UploadedVersionsAreImmutableNumberedAndDiffable) {
  ASSERT_EQ(GenerateCalibration(server(), kCal, false), 1);
  Json calibration = server().Get(Base(1)).Json()["calibration"];
  // The same content again is version 1; a change is version 2, a draft.
  const HttpResult same = server().Post(std::string("/api/v1/calibrations/") + kCal, calibration.dump(), "application/json");
  EXPECT_EQ(same.status, 200) << same.body;
  EXPECT_EQ(same.Json()["version"], 1);
  calibration["torque_split"]["cost_function"]["w1_ev_loss"] = 0.8;
  const int old_gear = calibration["schedule"]["gear_map"][0][10][20].get<int>();
  const int new_gear = old_gear == 1 ? 2 : old_gear - 1;
  calibration["schedule"]["gear_map"][0][10][20] = new_gear;
  // The first APP row where the 3->4 upshift happens moves 6.25 kph later.
  Json& up_3_4 = calibration["schedule"]["upshift_kph"][0][2];
  std::size_t app = 0;
  while (app < up_3_4.size() && up_3_4[app].is_null()) ++app;
  ASSERT_LT(app, up_3_4.size());
  up_3_4[app] = up_3_4[app].get<double>() + 6.25;
  const HttpResult v2 = server().Post(std::string("/api/v1/calibrations/") + kCal + "?note=softer%20EV",
                                      calibration.dump(), "application/json");
  ASSERT_EQ(v2.status, 201) << v2.body;
  EXPECT_EQ(v2.Json()["version"], 2);
  EXPECT_EQ(v2.Json()["state"], "draft");
  EXPECT_EQ(v2.Json()["note"], "softer EV");
  EXPECT_EQ(v2.Header("location"), Base(2));

  const Json list = server().Get(std::string("/api/v1/calibrations/") + kCal).Json();
  ASSERT_EQ(list["versions"].size(), 2u);
  EXPECT_EQ(list["latest_version"], 2);
  EXPECT_TRUE(list["released_version"].is_null());

  const HttpResult diff = server().Get(Base(2) + "/diff?against=1");
  ASSERT_EQ(diff.status, 200) << diff.body;
  const Json d = diff.Json();
  EXPECT_EQ(d["from"], 1);
  EXPECT_EQ(d["to"], 2);
  EXPECT_FALSE(d["grid_changed"].get<bool>());
  ASSERT_EQ(d["gear_map"].size(), 1u);
  EXPECT_EQ(d["gear_map"][0]["changed_cells"], 1);
  EXPECT_EQ(d["gear_map"][0]["cells"][0]["from"], old_gear);
  EXPECT_EQ(d["gear_map"][0]["cells"][0]["to"], new_gear);
  bool found_line = false;
  for (const Json& line : d["shift_lines"]) {
    if (line["pair"] == "3-4" && line["direction"] == "up") {
      found_line = true;
      EXPECT_NEAR(line["max_change_kph"].get<double>(), 6.25, 1e-9);
      EXPECT_EQ(line["changed_points"], 1);
    }
  }
  EXPECT_TRUE(found_line) << d["shift_lines"].dump();
  ASSERT_EQ(d["params"].size(), 1u) << d["params"].dump();
  EXPECT_EQ(d["params"][0]["name"], "torque_split/cost_function/w1_ev_loss");
  EXPECT_EQ(d["params"][0]["to"], 0.8);
  EXPECT_EQ(server().Get(Base(2) + "/diff").status, 400);
  EXPECT_EQ(server().Get(Base(2) + "/diff?against=9").status, 404);

  // A name that disagrees with the URL and an invalid schedule are rejected, naming the field.
  calibration["name"] = "other";
  const HttpResult wrong_name = server().Post(std::string("/api/v1/calibrations/") + kCal, calibration.dump(), "application/json");
  EXPECT_EQ(wrong_name.status, 400);
  calibration["name"] = kCal;
  calibration["schedule"]["gear_map"][0][0][0] = 42;
  const HttpResult invalid = server().Post(std::string("/api/v1/calibrations/") + kCal, calibration.dump(), "application/json");
  EXPECT_EQ(invalid.status, 400);
  EXPECT_NE(invalid.Json()["detail"].get<std::string>().find("/schedule/gear_map/0/0/0"), std::string::npos)
      << invalid.body;

  // The newest released version wins for the vehicle; an older release does not move it back.
  ASSERT_EQ(server().Post(Base(2) + "/release", R"({"note":"v2","override_reason":"test"})", "application/json", "releaser").status, 200);
  ASSERT_EQ(server().Post(Base(1) + "/release", R"({"note":"v1 too","override_reason":"test"})", "application/json", "releaser").status, 200);
  const HttpResult download =
      server().Get(std::string("/api/v1/calibrations/") + kCal + "/released/export?format=json", "vehicle");
  EXPECT_EQ(download.Header("x-hevcal-version"), "2");
  EXPECT_EQ(server().Get("/api/v1/calibrations").Json()["calibrations"][0]["released_version"], 2);
}

// Issue 17: an upload lists every bad field at once (the page shows each at its field),
// and stores nothing.
TEST_F(CalibrationApiTest, AnUploadListsEveryBadFieldAtOnceAndStoresNothing) {
  ASSERT_EQ(GenerateCalibration(server(), kCal, false), 1);
  Json calibration = server().Get(Base(1)).Json()["calibration"];
  calibration["name"] = "other";
  calibration["schedule"]["gear_map"][0][0][0] = 42;
  calibration["shift_logic"]["min_time_in_gear_s"] = -1;
  calibration["shift_logic"]["upshift_torque_reserve"] = 99;
  calibration["surplus"] = 1;
  const HttpResult invalid = server().Post(std::string("/api/v1/calibrations/") + kCal, calibration.dump(), "application/json");
  ASSERT_EQ(invalid.status, 400) << invalid.body;
  std::vector<std::string> pointers;
  const Json errors = invalid.Json()["errors"];
  for (const Json& error : errors) pointers.push_back(error["pointer"]);
  EXPECT_EQ(pointers, (std::vector<std::string>{"/name", "/surplus", "/schedule/gear_map/0/0/0"})) << invalid.body;
  // Once the document reads, the shift logic's two bad ranges come together.
  calibration["name"] = kCal;
  calibration.erase("surplus");
  calibration["schedule"]["gear_map"][0][0][0] = 1;
  const HttpResult logic = server().Post(std::string("/api/v1/calibrations/") + kCal, calibration.dump(), "application/json");
  ASSERT_EQ(logic.status, 400) << logic.body;
  pointers.clear();
  const Json logic_errors = logic.Json()["errors"];
  for (const Json& error : logic_errors) pointers.push_back(error["pointer"]);
  EXPECT_EQ(pointers, (std::vector<std::string>{"/shift_logic/min_time_in_gear_s", "/shift_logic/upshift_torque_reserve"}))
      << logic.body;
  EXPECT_EQ(server().Get(std::string("/api/v1/calibrations/") + kCal).Json()["versions"].size(), 1u);
}

TEST_F(CalibrationApiTest, PlotsAreSvgForAnySocLayer) {
  ASSERT_EQ(GenerateCalibration(server(), kCal, true), 1);
  for (const std::string plot : {"shift-lines.svg", "gear-map.svg"}) {
    for (const std::string soc : {"", "?soc_pct=30", "?soc_pct=35", "?soc_pct=37.5"}) {
      const HttpResult r = server().Get(Base(1) + "/plots/" + plot + soc);
      ASSERT_EQ(r.status, 200) << plot << soc << " " << r.body;
      EXPECT_EQ(r.Header("content-type"), "image/svg+xml");
      EXPECT_NE(r.body.find("<svg"), std::string::npos);
      EXPECT_FALSE(r.Header("etag").empty());
    }
  }
  const HttpResult shift = server().Get(Base(1) + "/plots/shift-lines.svg?soc_pct=35");
  EXPECT_NE(shift.body.find("class=\"upshift\" data-pair=\"1-2\""), std::string::npos);
  EXPECT_NE(shift.body.find("class=\"downshift\" data-pair=\"7-8\""), std::string::npos);
  EXPECT_NE(shift.body, server().Get(Base(1) + "/plots/shift-lines.svg?soc_pct=30").body);
  EXPECT_EQ(server().Get(Base(1) + "/plots/gear-map.svg?soc_pct=140").status, 400);
  EXPECT_EQ(server().Get(Base(9) + "/plots/gear-map.svg").status, 404);
}

}  // namespace
}  // namespace hevcal::testing
