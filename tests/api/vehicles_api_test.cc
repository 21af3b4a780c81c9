// Vehicles over HTTP: inline maps become map versions, references are pinned, resolve.
#include <gtest/gtest.h>

#include "tests/api/json_compare.h"
#include "tests/api/server_fixture.h"
#include "tests/testing/shared_data.h"

namespace hevcal::testing {
namespace {

using Json = nlohmann::json;

constexpr const char* kVehicleJson = "data/json/vehicles/p3-camaro-demo.json";

TEST_F(ApiTest, VehicleWithInlineMapsStoresTheMapsAndPinsThem) {
  const Json vehicle = Json::parse(ReadShared(kVehicleJson));
  const HttpResult created = server().Post("/api/v1/vehicles/p3-camaro-demo", vehicle.dump(), "application/json");
  ASSERT_EQ(created.status, 201) << created.body;
  EXPECT_EQ(created.Json()["version"], 1);

  for (const std::string kind : {"engine", "motor", "battery"}) {
    const std::string map_name = vehicle[kind]["name"];
    const HttpResult map = server().Get("/api/v1/maps/" + kind + "/" + map_name + "/versions/1");
    ASSERT_EQ(map.status, 200) << kind;
    EXPECT_EQ(JsonDifference(vehicle[kind], map.Json(), 1e-12), "") << kind;
  }
  const Json stored = server().Get("/api/v1/vehicles/p3-camaro-demo/versions/1").Json();
  EXPECT_EQ(stored["engine"], (Json{{"name", "saturn-1p9l"}, {"version", 1}}));
  EXPECT_EQ(stored["motor"], (Json{{"name", "uqm-pm100"}, {"version", 1}}));

  const HttpResult resolved = server().Get("/api/v1/vehicles/p3-camaro-demo/versions/1?resolve=true");
  ASSERT_EQ(resolved.status, 200);
  EXPECT_EQ(JsonDifference(vehicle, resolved.Json(), 1e-12), "");

  const HttpResult again = server().Post("/api/v1/vehicles/p3-camaro-demo", vehicle.dump(), "application/json");
  EXPECT_EQ(again.status, 200);
  EXPECT_EQ(again.Json()["version"], 1);
}

TEST_F(ApiTest, UploadedMapsBeforeTheVehicleAreReused) {
  for (const char* file : {"data/json/maps/engine-saturn-1p9l.json", "data/json/maps/motor-uqm-pm100.json",
                           "data/json/maps/battery-saft-li-340v.json"}) {
    const Json map = Json::parse(ReadShared(file));
    ASSERT_EQ(server().Post("/api/v1/maps/" + map["kind"].get<std::string>() + "/" + map["name"].get<std::string>(),
                            map.dump(), "application/json").status, 201);
  }
  ASSERT_EQ(server().Post("/api/v1/vehicles/p3-camaro-demo", ReadShared(kVehicleJson), "application/json").status, 201);
  EXPECT_EQ(server().Get("/api/v1/maps/engine/saturn-1p9l").Json()["versions"].size(), 1u);
}

TEST_F(ApiTest, AReferenceWithoutVersionPinsTheLatest) {
  Json vehicle = Json::parse(ReadShared(kVehicleJson));
  Json engine = vehicle["engine"];
  ASSERT_EQ(server().Post("/api/v1/maps/engine/saturn-1p9l", engine.dump(), "application/json").status, 201);
  engine["max_rpm"] = 5500;
  ASSERT_EQ(server().Post("/api/v1/maps/engine/saturn-1p9l", engine.dump(), "application/json").status, 201);
  vehicle["engine"] = Json{{"name", "saturn-1p9l"}};
  vehicle["name"] = "ref-latest";
  const HttpResult created = server().Post("/api/v1/vehicles/ref-latest", vehicle.dump(), "application/json");
  ASSERT_EQ(created.status, 201) << created.body;
  EXPECT_EQ(server().Get("/api/v1/vehicles/ref-latest/versions/1").Json()["engine"]["version"], 2);
  vehicle["engine"] = Json{{"name", "saturn-1p9l"}, {"version", 1}};
  const HttpResult pinned = server().Post("/api/v1/vehicles/ref-latest", vehicle.dump(), "application/json");
  ASSERT_EQ(pinned.status, 201) << pinned.body;
  EXPECT_EQ(pinned.Json()["version"], 2);
  const Json resolved = server().Get("/api/v1/vehicles/ref-latest/versions/2?resolve=true").Json();
  EXPECT_EQ(resolved["engine"]["max_rpm"], 6000);
}

TEST_F(ApiTest, AnInvalidVehicleStoresNothingNotEvenItsInlineMaps) {
  Json vehicle = Json::parse(ReadShared(kVehicleJson));
  vehicle["mass_kg"] = -5;
  const HttpResult rejected = server().Post("/api/v1/vehicles/p3-camaro-demo", vehicle.dump(), "application/json");
  ASSERT_EQ(rejected.status, 400) << rejected.body;
  EXPECT_TRUE(rejected.IsProblem());
  EXPECT_EQ(rejected.Json()["errors"][0]["pointer"], "/mass_kg");
  EXPECT_EQ(server().Get("/api/v1/maps/engine").Json()["maps"].size(), 0u);
  EXPECT_EQ(server().Get("/api/v1/vehicles").Json()["vehicles"].size(), 0u);
}

TEST_F(ApiTest, AVehicleWithAnInvalidInlineMapNamesTheMapField) {
  Json vehicle = Json::parse(ReadShared(kVehicleJson));
  vehicle["engine"]["fuel_gps"][3][7] = "x";
  const HttpResult rejected = server().Post("/api/v1/vehicles/p3-camaro-demo", vehicle.dump(), "application/json");
  ASSERT_EQ(rejected.status, 400) << rejected.body;
  EXPECT_EQ(rejected.Json()["errors"][0]["pointer"], "/engine/fuel_gps/3/7");
  EXPECT_EQ(server().Get("/api/v1/maps/motor").Json()["maps"].size(), 0u);
}

// An inline map's name that is not a string was a 500 (read as a string before any check;
// the map_json fuzz target found it): a 400 at its field, nothing stored.
TEST_F(ApiTest, AnInlineMapWhoseNameIsNotAStringIsA400AtItsField) {
  Json vehicle = Json::parse(ReadShared(kVehicleJson));
  vehicle["name"] = "p3-camaro-demo";
  for (const Json& name : {Json(55), Json(nullptr), Json::array({"a"})}) {
    vehicle["engine"]["name"] = name;
    const HttpResult rejected = server().Post("/api/v1/vehicles/p3-camaro-demo", vehicle.dump(), "application/json");
    ASSERT_EQ(rejected.status, 400) << rejected.body;
    EXPECT_EQ(rejected.Json()["errors"][0]["pointer"], "/engine/name") << rejected.body;
  }
  EXPECT_EQ(server().Get("/api/v1/maps/motor").Json()["maps"].size(), 0u);
  EXPECT_EQ(server().Get("/api/v1/vehicles").Json()["vehicles"].size(), 0u);
  EXPECT_EQ(server().Log().find("handler threw"), std::string::npos) << server().Log();
}

TEST_F(ApiTest, AReferenceToAMissingMapIs404AndStoresNothing) {
  Json vehicle = Json::parse(ReadShared(kVehicleJson));
  vehicle["motor"] = Json{{"name", "no-such-motor"}, {"version", 1}};
  const HttpResult rejected = server().Post("/api/v1/vehicles/p3-camaro-demo", vehicle.dump(), "application/json");
  EXPECT_EQ(rejected.status, 404) << rejected.body;
  EXPECT_TRUE(rejected.IsProblem());
  EXPECT_EQ(server().Get("/api/v1/maps/engine").Json()["maps"].size(), 0u);
  EXPECT_EQ(server().Get("/api/v1/vehicles").Json()["vehicles"].size(), 0u);
}

}  // namespace
}  // namespace hevcal::testing
