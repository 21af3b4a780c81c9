// The hevcal binary's subcommands: import, migrate, token, seed, exit codes.
#include <sqlite3.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "tests/api/server_fixture.h"

namespace hevcal::testing {
namespace {

using Json = nlohmann::json;

TEST(HevcalCli, ImportLoadsTheSharedDataAndIsIdempotent) {
  TestServer server;
  const std::string shared = std::string(HEVCAL_SHARED_DIR) + "/data";
  const CliResult first = server.RunCli({"import", shared, "--db", server.db_path()});
  ASSERT_EQ(first.exit_code, 0) << first.out << first.err;
  const CliResult second = server.RunCli({"import", shared, "--db", server.db_path()});
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_EQ(second.out.find("stored "), std::string::npos) << second.out;
  server.Start();
  std::vector<std::string> engines;
  const Json maps = server.Get("/api/v1/maps/engine").Json()["maps"];
  for (const Json& map : maps) engines.push_back(map["name"]);
  // Issue 17: the raw ADVISOR grids are the contract JSON maps' grids, so they are not
  // stored a second time under the folder's name (limits from the speed axis); the import
  // says so, and each map says where it came from and which vehicle uses it.
  EXPECT_EQ(engines, (std::vector<std::string>{"saturn-1p9l"}));
  EXPECT_NE(first.out.find("stored  engine saturn-1p9l v1  (contract JSON " + shared + "/json/maps/engine-saturn-1p9l.json)"),
            std::string::npos) << first.out;
  EXPECT_NE(first.err.find("skipped " + shared + "/maps/engine/advisor_fc_si95_saturn_1p9l: raw grid CSVs with the same "
                           "grid as the contract JSON json/maps/engine-saturn-1p9l.json (stored as engine saturn-1p9l"),
            std::string::npos) << first.err;
  EXPECT_NE(first.err.find("skipped " + shared + "/maps/motor/advisor_mc_pm100_uqm: raw grid CSVs with the same grid"),
            std::string::npos) << first.err;
  ASSERT_EQ(maps.size(), 1u);
  EXPECT_EQ(maps[0]["sources"]["1"], "contract JSON json/maps/engine-saturn-1p9l.json, hevcal import " + shared);
  EXPECT_EQ(maps[0]["used_by"], Json::parse(R"([{"name":"p3-camaro-demo","version":1,"map_version":1}])"));
  const Json motors = server.Get("/api/v1/maps/motor").Json()["maps"];
  ASSERT_EQ(motors.size(), 1u) << motors.dump();
  EXPECT_EQ(motors[0]["name"], "uqm-pm100");
  EXPECT_EQ(server.Get("/api/v1/vehicles/p3-camaro-demo/versions/1").status, 200);
  const Json cycles = server.Get("/api/v1/cycles").Json()["cycles"];
  EXPECT_EQ(cycles.size(), 5u);
  EXPECT_EQ(server.Get("/api/v1/cycles/udds/versions/1").Json()["time_s"].size(), 1370u);
}

// Raw grid CSVs without a contract JSON of the same grid are stored, and say so: their
// speed limits come from the grid's speed axis.
TEST(HevcalCli, ImportStoresRawGridCsvsThatNoContractJsonHoldsAndRecordsWhereFrom) {
  TestServer server;
  const std::string dir = server.dir() + "/import";
  const std::string from = std::string(HEVCAL_SHARED_DIR) + "/data/maps/engine/advisor_fc_si95_saturn_1p9l";
  std::filesystem::create_directories(dir + "/maps/engine");
  std::filesystem::copy(from, dir + "/maps/engine/raw-saturn");
  const CliResult result = server.RunCli({"import", dir, "--db", server.db_path()});
  ASSERT_EQ(result.exit_code, 0) << result.out << result.err;
  EXPECT_NE(result.out.find("stored  engine raw-saturn v1  (raw grid CSVs " + dir + "/maps/engine/raw-saturn)"),
            std::string::npos) << result.out;
  server.Start();
  const Json maps = server.Get("/api/v1/maps/engine").Json()["maps"];
  ASSERT_EQ(maps.size(), 1u);
  EXPECT_EQ(maps[0]["sources"]["1"], "raw grid CSVs maps/engine/raw-saturn, hevcal import " + dir +
                                         " (min_rpm and max_rpm from the grid's speed axis: not in the data)");
  EXPECT_EQ(maps[0]["used_by"], Json::array());
}

TEST(HevcalCli, ImportReportsABadFileWithExitCode2) {
  TestServer server;
  const std::string dir = server.dir() + "/import";
  std::filesystem::create_directories(dir + "/json/maps");
  std::ofstream(dir + "/json/maps/bad.json") << R"({"kind":"engine","name":"bad","speed_rpm":[1000,900]})";
  const CliResult result = server.RunCli({"import", dir, "--db", server.db_path()});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find(dir + "/json/maps/bad.json: /"), std::string::npos) << result.err;
}

TEST(HevcalCli, MigrateRefusesADatabaseNewerThanTheBinary) {
  TestServer server;
  ASSERT_EQ(server.RunCli({"migrate", "--db", server.db_path()}).exit_code, 0);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(server.db_path().c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "PRAGMA user_version = 999", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  const CliResult migrate = server.RunCli({"migrate", "--db", server.db_path()});
  EXPECT_EQ(migrate.exit_code, 1);
  EXPECT_NE(migrate.err.find("newer"), std::string::npos) << migrate.err;
  const CliResult serve = server.RunCli({"serve", "--db", server.db_path(), "--listen", "127.0.0.1:0"});
  EXPECT_EQ(serve.exit_code, 1);
  EXPECT_NE(serve.err.find("schema version 999"), std::string::npos) << serve.err;
}

TEST(HevcalCli, BadInputExitsWith2AndAOneLineMessage) {
  TestServer server;
  const CliResult role = server.RunCli({"token", "create", "--db", server.db_path(), "--role", "king"});
  EXPECT_EQ(role.exit_code, 2);
  EXPECT_EQ(role.err, "hevcal token: /role: must be one of viewer, engineer, releaser, admin, vehicle\n");
  EXPECT_EQ(server.RunCli({"migrate"}).exit_code, 2);
  EXPECT_EQ(server.RunCli({"frobnicate"}).exit_code, 2);
  EXPECT_EQ(server.RunCli({"serve", "--bogus"}).exit_code, 2);
  const std::string config = server.dir() + "/config.json";
  std::ofstream(config) << R"({"listen":"127.0.0.1:0","body_limit_bytes":-3})";
  const CliResult bad_config = server.RunCli({"serve", "--config", config});
  EXPECT_EQ(bad_config.exit_code, 2);
  EXPECT_EQ(bad_config.err, config + ": /body_limit_bytes: out of range\n");
  EXPECT_EQ(server.RunCli({"help"}).exit_code, 0);
}

TEST(HevcalCli, SeedIsIdempotent) {
  TestServer server;
  EXPECT_EQ(server.RunCli({"seed", "--db", server.db_path()}).exit_code, 0);
  EXPECT_EQ(server.RunCli({"seed", "--db", server.db_path()}).exit_code, 0);
}

TEST(HevcalCli, ServeReadsTheExampleConfig) {
  TestServer::Options options;
  options.extra_args = {"--config", std::string(HEVCAL_SOURCE_DIR) + "/deploy/config.example.json"};
  // Flags given by the fixture (--listen, --db, --web) come before --config here, but
  // flags always win over the file, whatever their order.
  TestServer server(options);
  server.Start();
  EXPECT_EQ(server.Get("/api/v1/maps/engine").status, 200);
}

}  // namespace
}  // namespace hevcal::testing
