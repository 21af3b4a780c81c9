// Maps over HTTP: JSON and CSV uploads, read-back, idempotence, versioning.
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/api/json_compare.h"
#include "tests/api/server_fixture.h"
#include "tests/testing/shared_data.h"

namespace hevcal::testing {
namespace {

using Json = nlohmann::json;

constexpr const char* kEngineJson = "data/json/maps/engine-saturn-1p9l.json";
constexpr const char* kMotorJson = "data/json/maps/motor-uqm-pm100.json";
constexpr const char* kBatteryJson = "data/json/maps/battery-saft-li-340v.json";
constexpr const char* kEngineCsvDir = "data/maps/engine/advisor_fc_si95_saturn_1p9l/";

struct MapFile {
  const char* kind;
  const char* path;
};

void PrintTo(const MapFile& file, std::ostream* os) { *os << file.kind; }

class MapUploadTest : public ApiTest, public ::testing::WithParamInterface<MapFile> {};

TEST_P(MapUploadTest, UploadsJsonAndReadsItBackEqual) {
  const Json original = Json::parse(ReadShared(GetParam().path));
  const std::string name = original["name"];
  const std::string base = std::string("/api/v1/maps/") + GetParam().kind + "/" + name;

  const HttpResult created = server().Post(base, original.dump(), "application/json");
  ASSERT_EQ(created.status, 201) << created.body;
  const Json info = created.Json();
  EXPECT_EQ(info["kind"], GetParam().kind);
  EXPECT_EQ(info["name"], name);
  EXPECT_EQ(info["version"], 1);
  EXPECT_EQ(info["sha256"].get<std::string>().size(), 64u);
  EXPECT_EQ(info["created_by"], "engineer");
  EXPECT_EQ(created.Header("location"), base + "/versions/1");

  const HttpResult version = server().Get(base + "/versions/1");
  ASSERT_EQ(version.status, 200) << version.body;
  EXPECT_EQ(version.Header("etag"), "\"" + info["sha256"].get<std::string>() + "\"");
  EXPECT_EQ(JsonDifference(original, version.Json(), 1e-12), "");

  const HttpResult latest = server().Get(base);
  ASSERT_EQ(latest.status, 200);
  EXPECT_EQ(latest.Json()["version"], 1);
  EXPECT_EQ(latest.Json()["versions"].size(), 1u);
  EXPECT_EQ(JsonDifference(original, latest.Json()["content"], 1e-12), "");

  const HttpResult list = server().Get(std::string("/api/v1/maps/") + GetParam().kind);
  ASSERT_EQ(list.status, 200);
  ASSERT_EQ(list.Json()["maps"].size(), 1u);
  EXPECT_EQ(list.Json()["maps"][0]["name"], name);
  EXPECT_EQ(list.Json()["maps"][0]["latest_version"], 1);
}

TEST_P(MapUploadTest, SameContentAgainAnswers200WithTheExistingVersion) {
  const Json original = Json::parse(ReadShared(GetParam().path));
  const std::string base = std::string("/api/v1/maps/") + GetParam().kind + "/" + original["name"].get<std::string>();
  const HttpResult first = server().Post(base, original.dump(), "application/json");
  ASSERT_EQ(first.status, 201);
  // The same content with other formatting and key order is the same version.
  const HttpResult again = server().Post(base, original.dump(2), "application/json");
  ASSERT_EQ(again.status, 200) << again.body;
  EXPECT_EQ(again.Json()["version"], 1);
  EXPECT_EQ(again.Json()["sha256"], first.Json()["sha256"]);
  EXPECT_EQ(server().Get(base).Json()["versions"].size(), 1u);
}

INSTANTIATE_TEST_SUITE_P(SharedMaps, MapUploadTest,
                         ::testing::Values(MapFile{"engine", kEngineJson}, MapFile{"motor", kMotorJson},
                                           MapFile{"battery", kBatteryJson}),
                         [](const auto& info) { return std::string(info.param.kind); });

TEST_F(ApiTest, ChangedContentBecomesTheNextVersion) {
  Json engine = Json::parse(ReadShared(kEngineJson));
  const std::string base = "/api/v1/maps/engine/saturn-1p9l";
  ASSERT_EQ(server().Post(base, engine.dump(), "application/json").status, 201);
  engine["max_rpm"] = 5800;
  const HttpResult second = server().Post(base, engine.dump(), "application/json");
  ASSERT_EQ(second.status, 201) << second.body;
  EXPECT_EQ(second.Json()["version"], 2);
  EXPECT_EQ(server().Get(base + "/versions/1").Json()["max_rpm"], 6000);
  EXPECT_EQ(server().Get(base + "/versions/2").Json()["max_rpm"], 5800);
  const Json latest = server().Get(base).Json();
  EXPECT_EQ(latest["version"], 2);
  ASSERT_EQ(latest["versions"].size(), 2u);
  EXPECT_NE(latest["versions"][0]["sha256"], latest["versions"][1]["sha256"]);
  // Going back to the first content answers with version 1 (content-addressed).
  engine["max_rpm"] = 6000;
  const HttpResult back = server().Post(base, engine.dump(), "application/json");
  EXPECT_EQ(back.status, 200);
  EXPECT_EQ(back.Json()["version"], 1);
}

TEST_F(ApiTest, IfNoneMatchOnAVersionAnswers304) {
  const std::string base = "/api/v1/maps/engine/saturn-1p9l";
  const HttpResult created = server().Post(base, ReadShared(kEngineJson), "application/json");
  ASSERT_EQ(created.status, 201);
  HttpRequestSpec spec;
  spec.target = base + "/versions/1";
  spec.headers = {{"Authorization", "Bearer " + server().Token("viewer")},
                  {"If-None-Match", "\"" + created.Json()["sha256"].get<std::string>() + "\""}};
  EXPECT_EQ(server().Request(spec).status, 304);
}

// The engine CSV folder of ../shared/data as a multipart upload, with the operating limits
// and fuel that the JSON map adds as form fields.
MultipartBody SharedEngineForm(const std::string& fuel_file = "fuel_rate_g_per_s.csv") {
  return BuildMultipart({
      {"fuel_gps", ReadShared(std::string(kEngineCsvDir) + fuel_file), fuel_file},
      {"max_torque_nm", ReadShared(std::string(kEngineCsvDir) + "max_torque.csv"), "max_torque.csv"},
      {"description", "Saturn 1.9L (95kW) DOHC SI Engine", ""},
      {"idle_rpm", "800", ""},
      {"min_rpm", "1000", ""},
      {"max_rpm", "6000", ""},
      {"fuel.name", "gasoline", ""},
      {"fuel.lhv_j_per_g", "42600", ""},
      {"fuel.density_g_per_l", "749", ""},
      {"fuel.carbon_mass_fraction", "0.866", ""},
  });
}

TEST_F(ApiTest, CsvUploadOfTheSharedEngineFolderMatchesTheJsonMap) {
  const MultipartBody form = SharedEngineForm();
  const HttpResult created = server().Post("/api/v1/maps/engine/saturn-1p9l", form.body, form.content_type);
  ASSERT_EQ(created.status, 201) << created.body;
  const HttpResult stored = server().Get("/api/v1/maps/engine/saturn-1p9l/versions/1");
  ASSERT_EQ(stored.status, 200);
  const Json json_map = Json::parse(ReadShared(kEngineJson));
  // The JSON map rounds the fuel rates to 6 decimals; the CSV keeps 10.
  EXPECT_EQ(JsonDifference(json_map, stored.Json(), 1e-9, 5.1e-7), "");
  EXPECT_EQ(stored.Json()["speed_rpm"][0], 500);  // rad/s converted to whole rpm
}

// A grid CSV of `values` with the given axes.
std::string GridCsv(const std::string& corner, const std::vector<double>& rows, const std::vector<double>& cols,
                    const Json& values) {
  std::ostringstream out;
  out.precision(17);
  out << corner;
  for (double c : cols) out << "," << c;
  out << "\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    out << rows[i];
    for (const auto& v : values[i]) out << "," << v.get<double>();
    out << "\n";
  }
  return out.str();
}

TEST_F(ApiTest, CsvAndJsonUploadsOfTheSameDataHaveTheSameSha256) {
  const Json engine = Json::parse(ReadShared(kEngineJson));
  const HttpResult from_json = server().Post("/api/v1/maps/engine/saturn-1p9l", engine.dump(), "application/json");
  ASSERT_EQ(from_json.status, 201);
  const auto speeds_rpm = engine["speed_rpm"].get<std::vector<double>>();
  std::vector<double> speeds_radps;
  for (double rpm : speeds_rpm) speeds_radps.push_back(rpm * std::numbers::pi / 30.0);
  const auto torques = engine["torque_nm"].get<std::vector<double>>();
  std::ostringstream max_torque;
  max_torque.precision(17);
  max_torque << "speed_rad_s,max_torque_Nm\n";
  for (std::size_t i = 0; i < speeds_radps.size(); ++i) max_torque << speeds_radps[i] << "," << engine["max_torque_nm"][i].get<double>() << "\n";
  for (const std::string corner : {"speed_rpm\\torque_Nm", "speed_rad_s\\torque_Nm"}) {
    const auto& rows = corner.starts_with("speed_rpm") ? speeds_rpm : speeds_radps;
    const MultipartBody form = BuildMultipart({
        {"fuel_gps", GridCsv(corner, rows, torques, engine["fuel_gps"]), "fuel.csv"},
        {"max_torque_nm", max_torque.str(), "max_torque.csv"},
        {"description", engine["description"], ""},
        {"idle_rpm", "800", ""},
        {"min_rpm", "1000", ""},
        {"max_rpm", "6000", ""},
        {"fuel.name", "gasoline", ""},
        {"fuel.lhv_j_per_g", "42600", ""},
        {"fuel.density_g_per_l", "749", ""},
        {"fuel.carbon_mass_fraction", "0.866", ""},
    });
    const HttpResult from_csv = server().Post("/api/v1/maps/engine/saturn-1p9l", form.body, form.content_type);
    EXPECT_EQ(from_csv.status, 200) << corner << ": " << from_csv.body;
    EXPECT_EQ(from_csv.Json()["sha256"], from_json.Json()["sha256"]) << corner;
    EXPECT_EQ(from_csv.Json()["version"], 1) << corner;
  }
}

TEST_F(ApiTest, CsvUploadOfTheSharedMotorFolder) {
  const std::string dir = "data/maps/motor/advisor_mc_pm100_uqm/";
  const MultipartBody form = BuildMultipart({
      {"efficiency", ReadShared(dir + "efficiency.csv"), "efficiency.csv"},
      {"max_torque_nm", ReadShared(dir + "max_torque.csv"), "max_torque.csv"},
      {"min_torque_nm", ReadShared(dir + "max_torque.csv"), "max_torque.csv"},
      {"columns.max_torque_nm", "peak_torque_Nm", ""},
      {"columns.min_torque_nm", "peak_regen_torque_Nm", ""},
      {"max_rpm", "4400", ""},
      {"description", "Unique Mobility 100kW (peak) PM motor/inverter", ""},
  });
  const HttpResult created = server().Post("/api/v1/maps/motor/uqm-pm100", form.body, form.content_type);
  ASSERT_EQ(created.status, 201) << created.body;
  const Json json_map = Json::parse(ReadShared(kMotorJson));
  EXPECT_EQ(JsonDifference(json_map, server().Get("/api/v1/maps/motor/uqm-pm100/versions/1").Json(), 1e-6, 1e-6), "");
}

// Issue 17: which map is which. Each version records where it came from (a JSON upload, a
// grid CSV upload and its files, inline in a vehicle) and the list and a name's versions
// say which vehicle versions pin it.
TEST_F(ApiTest, TheMapsListSaysWhereEachVersionCameFromAndWhichVehiclesUseIt) {
  const MultipartBody form = SharedEngineForm();
  ASSERT_EQ(server().Post("/api/v1/maps/engine/saturn-csv", form.body, form.content_type).status, 201);
  ASSERT_EQ(server().Post("/api/v1/maps/engine/saturn-1p9l", ReadShared(kEngineJson), "application/json").status, 201);
  // The demo vehicle holds its maps inline: its engine is the JSON map's content (v1, same
  // content), its motor and battery become new map versions stored inline.
  const HttpResult vehicle = server().Post("/api/v1/vehicles/p3-camaro-demo",
                                           ReadShared("data/json/vehicles/p3-camaro-demo.json"), "application/json");
  ASSERT_EQ(vehicle.status, 201) << vehicle.body;

  const HttpResult list = server().Get("/api/v1/maps/engine");
  ASSERT_EQ(list.status, 200) << list.body;
  const Json maps = list.Json()["maps"];
  std::map<std::string, Json> by_name;
  for (const Json& item : maps) by_name[item["name"]] = item;
  ASSERT_EQ(by_name.size(), 2u) << list.body;
  EXPECT_EQ(by_name["saturn-1p9l"]["used_by"],
            Json::parse(R"([{"name":"p3-camaro-demo","version":1,"map_version":1}])"));
  EXPECT_EQ(by_name["saturn-1p9l"]["sources"]["1"], "JSON upload by engineer");
  EXPECT_EQ(by_name["saturn-csv"]["used_by"], Json::array());
  EXPECT_EQ(by_name["saturn-csv"]["sources"]["1"],
            "grid CSV upload by engineer (fuel_gps: fuel_rate_g_per_s.csv, max_torque_nm: max_torque.csv)");

  const Json motor = server().Get("/api/v1/maps/motor/uqm-pm100").Json();
  ASSERT_EQ(motor["versions"].size(), 1u) << motor.dump();
  EXPECT_EQ(motor["versions"][0]["source"], "inline in vehicle 'p3-camaro-demo'");
  EXPECT_EQ(motor["versions"][0]["used_by"], Json::parse(R"([{"name":"p3-camaro-demo","version":1}])"));
  const Json csv = server().Get("/api/v1/maps/engine/saturn-csv").Json();
  EXPECT_EQ(csv["versions"][0]["used_by"], Json::array());

  // A refused upload records no source (nothing is stored).
  ASSERT_EQ(server().Post("/api/v1/maps/engine/broken", R"({"speed_rpm":[1000,900]})", "application/json").status, 400);
  EXPECT_EQ(server().Get("/api/v1/maps/engine").Json()["maps"].size(), 2u);
}

}  // namespace
}  // namespace hevcal::testing
