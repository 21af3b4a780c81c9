// Hand edits of a calibration version through the real HTTP API (POST
// /api/v1/calibrations/{name}/versions/{v}/edits): a new draft whose source lists the edit
// and whose content differs exactly there, a refused edit naming every failing field and
// storing nothing, the roles, If-Match, a missing version.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "tests/api/job_helpers.h"
#include "tests/api/server_fixture.h"

namespace hevcal::testing {
namespace {

using Json = nlohmann::json;

constexpr const char* kCal = "edit-cal";

std::string Version(std::int64_t v) { return std::string("/api/v1/calibrations/") + kCal + "/versions/" + std::to_string(v); }

double At(const Json& x) { return x.is_null() ? INFINITY : x.get<double>(); }

// A downshift point of layer `l` that can go 0.5 km/h lower and keep every property: above
// the APP point below it and the pair below it, and its upshift above the line's lowest
// point (so the pair is clear of the engine's min_rpm bound, which is the same at every APP).
bool LowerableDownshift(const Json& schedule, size_t l, size_t* k_out, size_t* j_out) {
  const Json& up = schedule["upshift_kph"][l];
  const Json& dn = schedule["downshift_kph"][l];
  for (size_t k = 0; k < dn.size(); ++k) {
    for (size_t j = 1; j < dn[k].size(); ++j) {
      if (dn[k][j].is_null() || dn[k][j - 1].is_null()) continue;
      const double x = dn[k][j].get<double>();
      if (!(dn[k][j - 1].get<double>() <= x - 0.5)) continue;
      if (k > 0 && !(At(dn[k - 1][j]) <= x - 0.5)) continue;
      if (!(up[k][j].get<double>() > up[k][0].get<double>() + 1.0)) continue;
      *k_out = k;
      *j_out = j;
      return true;
    }
  }
  return false;
}

class CalibrationEditsApiTest : public ApiTest {
 protected:
  void SetUp() override {
    ApiTest::SetUp();
    UploadDemoVehicle(server());
    ASSERT_EQ(GenerateCalibration(server(), kCal, /*soc_dependent=*/true), 1);
    const HttpResult v1 = server().Get(Version(1));
    ASSERT_EQ(v1.status, 200) << v1.body;
    v1_ = v1.Json();
  }
  int VersionCount() { return static_cast<int>(server().Get(std::string("/api/v1/calibrations/") + kCal).Json()["versions"].size()); }
  Json v1_;
};

TEST_F(CalibrationEditsApiTest, AnEditMakesTheNextDraftWhoseSourceListsItAndWhoseContentDiffersExactlyThere) {
  const Json& schedule = v1_["calibration"]["schedule"];
  const size_t layer = 3;  // 35 %
  ASSERT_EQ(schedule["soc_pct"][layer], 35);
  size_t k = 0, j = 0;
  ASSERT_TRUE(LowerableDownshift(schedule, layer, &k, &j));
  const double old_kph = schedule["downshift_kph"][layer][k][j].get<double>();
  const double new_kph = old_kph - 0.5;
  const std::string pair = std::to_string(k + 2) + "-" + std::to_string(k + 1);
  const Json app_pct = schedule["app_pct"][j];
  const Json body = {{"edits",
                      {{{"kind", "shift_point"},
                        {"soc_pct", 35},
                        {"direction", "down"},
                        {"pair", pair},
                        {"app_pct", app_pct},
                        {"speed_kph", new_kph}}}},
                     {"note", "later downshift at light load"}};
  // Only the edited version's ETag passes If-Match.
  HttpRequestSpec stale;
  stale.method = "POST";
  stale.target = Version(1) + "/edits";
  stale.body = body.dump();
  stale.headers = {{"Content-Type", "application/json"}, {"If-Match", "\"0000\""},
                   {"Authorization", "Bearer " + server().Token("engineer")}};
  EXPECT_EQ(server().Request(stale).status, 412);
  stale.headers[1].second = "\"" + v1_["sha256"].get<std::string>() + "\"";
  const HttpResult made = server().Request(stale);
  ASSERT_EQ(made.status, 201) << made.body;
  EXPECT_EQ(made.Header("Location"), Version(2));
  const Json meta = made.Json();
  EXPECT_EQ(meta["version"], 2);
  EXPECT_EQ(meta["state"], "draft");
  EXPECT_EQ(meta["created_by"], "engineer");
  EXPECT_EQ(meta["note"], "later downshift at light load");

  const Json v2 = server().Get(Version(2)).Json();
  const Json& edit = v2["source"]["edit"];
  EXPECT_EQ(edit["from_version"], 1);
  EXPECT_EQ(edit["from_sha256"], v1_["sha256"]);
  EXPECT_EQ(edit["by"], "engineer");
  ASSERT_EQ(edit["edits"].size(), 1u);
  const Json& e = edit["edits"][0];
  EXPECT_EQ(e["kind"], "shift_point");
  EXPECT_EQ(e["soc_pct"], 35);
  EXPECT_EQ(e["direction"], "down");
  EXPECT_EQ(e["pair"], pair);
  EXPECT_EQ(e["app_pct"], app_pct);
  EXPECT_EQ(e["old_speed_kph"], old_kph);
  EXPECT_NEAR(e["speed_kph"].get<double>(), new_kph, 1e-9);
  EXPECT_EQ(e["gear_cells_changed"], 0);
  // The binding to the vehicle stays.
  EXPECT_EQ(v2["source"]["vehicle"], v1_["source"]["vehicle"]);

  // The content differs in that one value; everything else is v1's.
  Json expected = v1_["calibration"];
  expected["schedule"]["downshift_kph"][layer][k][j] = v2["calibration"]["schedule"]["downshift_kph"][layer][k][j];
  expected["source"] = v2["calibration"]["source"];
  EXPECT_EQ(v2["calibration"], expected);
  EXPECT_NEAR(v2["calibration"]["schedule"]["downshift_kph"][layer][k][j].get<double>(), new_kph, 1e-9);

  // The diff against v1 names the one changed point.
  const Json diff = server().Get(Version(2) + "/diff?against=1").Json();
  EXPECT_TRUE(diff["gear_map"].empty());
  ASSERT_EQ(diff["shift_lines"].size(), 1u);
  EXPECT_EQ(diff["shift_lines"][0]["pair"], pair);
  EXPECT_EQ(diff["shift_lines"][0]["changed_points"], 1);

  // The same edit again is the same content: 200, the existing version.
  const HttpResult again = server().Post(Version(1) + "/edits", body.dump(), "application/json");
  EXPECT_EQ(again.status, 200) << again.body;
  EXPECT_EQ(again.Json()["version"], 2);
}

TEST_F(CalibrationEditsApiTest, ARefusedEditNamesEveryFailingFieldAndStoresNothing) {
  const Json& schedule = v1_["calibration"]["schedule"];
  const size_t layer = 3;
  const Json& up = schedule["upshift_kph"][layer];
  const size_t last = schedule["app_pct"].size() - 1;
  // Edit 0: the 2→3 upshift at 100 % APP below its 0 % point: it falls in APP, comes
  // below the 1→2 upshift and its gap is gone.
  // Edit 1: a fine edit that is still not stored.
  // Edit 2: the 3→2 downshift at 0 % APP at the upshift's speed: no gap.
  const double low = up[1][0].get<double>() - 5.0;
  const Json body = {
      {"edits",
       {{{"kind", "shift_point"}, {"soc_pct", 35}, {"direction", "up"}, {"pair", "2-3"},
         {"app_pct", schedule["app_pct"][last]}, {"speed_kph", low}},
        {{"kind", "gear_cells"}, {"soc_pct", 35}, {"app_pct", {0, 0}}, {"speed_kph", {0, 0}}, {"gear", 1}},
        {{"kind", "shift_point"}, {"soc_pct", 35}, {"direction", "down"}, {"pair", "3-2"}, {"app_pct", 0},
         {"speed_kph", up[1][0]}}}}};
  const HttpResult refused = server().Post(Version(1) + "/edits", body.dump(), "application/json");
  ASSERT_EQ(refused.status, 400) << refused.body;
  ASSERT_TRUE(refused.IsProblem());
  bool falls = false, gap = false;
  const Json problem = refused.Json();
  for (const Json& issue : problem["errors"]) {
    const std::string pointer = issue["pointer"];
    const std::string detail = issue["detail"];
    EXPECT_TRUE(pointer == "/edits/0/speed_kph" || pointer == "/edits/2/speed_kph") << pointer << ": " << detail;
    if (pointer == "/edits/0/speed_kph" &&
        detail.find("upshift 2→3 at 100 % APP would fall below the 98 % APP point") != std::string::npos) {
      falls = true;
    }
    if (pointer == "/edits/2/speed_kph" && detail.find("downshift 3→2 at 0 % APP") != std::string::npos &&
        detail.find("would be only 0 km/h below upshift 2→3") != std::string::npos) {
      gap = true;
    }
  }
  EXPECT_TRUE(falls) << refused.body;
  EXPECT_TRUE(gap) << refused.body;
  EXPECT_EQ(VersionCount(), 1);

  // Bad fields of the request itself, all at once.
  const Json bad = {{"edits",
                     {{{"kind", "shift_point"}, {"direction", "sideways"}, {"pair", "2-3"}, {"app_pct", 41},
                       {"speed_kph", 50}},
                      {{"kind", "gear_cells"}, {"soc_pct", 33}, {"app_pct", {50, 40}}, {"speed_kph", {0, 10}},
                       {"gear", 9}},
                      {{"kind", "nudge"}, {"soc_pct", 35}}}}};
  const HttpResult fields = server().Post(Version(1) + "/edits", bad.dump(), "application/json");
  ASSERT_EQ(fields.status, 400) << fields.body;
  std::vector<std::string> pointers;
  const Json field_problem = fields.Json();
  for (const Json& issue : field_problem["errors"]) pointers.push_back(issue["pointer"]);
  EXPECT_EQ(pointers, (std::vector<std::string>{"/edits/0/soc_pct", "/edits/0/direction", "/edits/0/app_pct",
                                                "/edits/1/soc_pct", "/edits/1/app_pct", "/edits/2/kind"}))
      << fields.body;
  EXPECT_EQ(server().Post(Version(1) + "/edits", R"({"edits":[]})", "application/json").status, 400);
  EXPECT_EQ(VersionCount(), 1);
}

TEST_F(CalibrationEditsApiTest, RolesAndMissingVersions) {
  const std::string body =
      R"({"edits":[{"kind":"gear_cells","soc_pct":35,"app_pct":[0,0],"speed_kph":[0,0],"gear":1}]})";
  EXPECT_EQ(server().Post(Version(1) + "/edits", body, "application/json", "vehicle").status, 403);
  EXPECT_EQ(server().Post(Version(1) + "/edits", body, "application/json", "viewer").status, 403);
  EXPECT_EQ(server().Post(Version(7) + "/edits", body, "application/json").status, 404);
  EXPECT_EQ(server().Post("/api/v1/calibrations/nothing/versions/1/edits", body, "application/json").status, 404);
  EXPECT_EQ(VersionCount(), 1);
  // A cell set to the gear it has changes no value but records the edit: a new draft.
  const HttpResult same = server().Post(Version(1) + "/edits", body, "application/json", "releaser");
  ASSERT_EQ(same.status, 201) << same.body;
  const Json v2 = server().Get(Version(2)).Json();
  EXPECT_EQ(v2["calibration"]["schedule"], v1_["calibration"]["schedule"]);
  EXPECT_EQ(v2["source"]["edit"]["by"], "releaser");
  EXPECT_EQ(v2["source"]["edit"]["edits"][0]["old_gears"], Json::array({Json::array({1})}));
  EXPECT_EQ(v2["source"]["edit"]["edits"][0]["gear_cells_changed"], 0);
}

}  // namespace
}  // namespace hevcal::testing
