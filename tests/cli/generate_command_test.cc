#include "server/cli/generate_command.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/testing/require.h"
#include <nlohmann/json.hpp>

#include "tests/cli/command_test.h"
#include "tests/testing/shared_data.h"

namespace hevcal::cli {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

const char kCamaro[] = "data/json/vehicles/p3-camaro-demo.json";

class GenerateCommand : public CommandTest {
 protected:
  std::string Out() const { return Path("schedule.json"); }
  int Run(const std::vector<std::string>& args) { return Capture(RunGenerate, args); }
};

TEST_F(GenerateCommand, WritesAContractScheduleForTheDemoCamaro) {
  const std::string vehicle = testing::SharedPath(kCamaro);
  ASSERT_EQ(Run({"--vehicle", vehicle, "--out", Out()}), 0) << err_.str();
  const Json j = Json::parse(testing::ReadFile(Out()));
  EXPECT_EQ(j["kind"], "shift_schedule");
  EXPECT_EQ(j["soc_dependent"], false);
  EXPECT_EQ(j["gears"], 8);
  EXPECT_EQ(j["app_pct"].size(), 51u);
  EXPECT_EQ(j["speed_kph"].back(), 131.25);
  EXPECT_EQ(j["soc_pct"], Json::array({35}));
  EXPECT_EQ(j["source"]["vehicle"]["name"], "p3-camaro-demo");
  EXPECT_EQ(j["params"]["hysteresis_kph"], 5);

  const std::string params = Write("params.json", R"({"hysteresis_kph": 8, "soc_pct": [30, 35, 40]})");
  ASSERT_EQ(Run({"--vehicle", vehicle, "--params", params, "--soc-dependent", "--out", Out()}), 0) << err_.str();
  const Json k = Json::parse(testing::ReadFile(Out()));
  EXPECT_EQ(k["soc_dependent"], true);
  EXPECT_EQ(k["soc_pct"], Json::array({30, 35, 40}));
  EXPECT_EQ(k["gear_map"].size(), 3u);
  // The target layer is the 2-D map of the same params (the hysteresis moves the shaped
  // upshifts too: each sits at least the gap above the next gear's min_rpm speed).
  ASSERT_EQ(Run({"--vehicle", vehicle, "--params", params, "--out", Path("flat.json")}), 0) << err_.str();
  const Json flat = Json::parse(testing::ReadFile(Path("flat.json")));
  EXPECT_EQ(k["gear_map"][1], flat["gear_map"][0]);
  EXPECT_EQ(k["upshift_kph"][1], flat["upshift_kph"][0]);
  EXPECT_EQ(k["raw"]["gear_map"][1], flat["raw"]["gear_map"][0]);
  EXPECT_EQ(k["params"]["shaping"]["enabled"], true);
}

// Bad vehicles: one line, "FILE: /field: reason", exit 2.
TEST_F(GenerateCommand, BadInputNamesFileAndFieldAndExitsTwo) {
  const Json camaro = Json::parse(testing::ReadShared(kCamaro));
  struct Case {
    std::string name;
    std::string text;
    std::string pointer;
  };
  std::vector<Case> cases;
  {
    Json j = camaro;
    j.erase("mass_kg");
    cases.push_back({"missing", j.dump(), "/mass_kg: missing"});
  }
  {
    Json j = camaro;
    j["mass_kg"] = -1900;
    cases.push_back({"negative-mass", j.dump(), "/mass_kg: "});
  }
  {
    Json j = camaro;
    j["gear_ratios"][3] = 0;
    cases.push_back({"zero-ratio", j.dump(), "/gear_ratios/3: "});
  }
  {
    Json j = camaro;
    j["engine"]["speed_rpm"][4] = 1000.0;
    cases.push_back({"non-monotonic", j.dump(), "/engine/speed_rpm: breakpoints must strictly increase"});
  }
  {
    Json j = camaro;
    j["engine"]["fuel_gps"][2][5] = 123456.789;
    std::string text = j.dump();
    text.replace(text.find("123456.789"), 10, "NaN");
    cases.push_back({"nan", text, "/engine/fuel_gps/2/5: "});
  }
  for (const Case& c : cases) {
    const std::string path = Write(c.name + ".json", c.text);
    EXPECT_EQ(Run({"--vehicle", path, "--out", Out()}), 2) << c.name;
    const std::string err = err_.str();
    EXPECT_EQ(err.rfind(path + ": " + c.pointer, 0), 0u) << c.name << ": " << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << c.name << ": " << err;
  }
  const std::string params = Write("params.json", R"({"app_step": 2})");
  EXPECT_EQ(Run({"--vehicle", testing::SharedPath(kCamaro), "--params", params, "--out", Out()}), 2);
  EXPECT_EQ(err_.str(), params + ": /app_step: unknown field\n");
  EXPECT_EQ(Run({"--vehicle", (dir_ / "absent.json").string(), "--out", Out()}), 2);
  EXPECT_EQ(Run({"--out", Out()}), 2);
  EXPECT_EQ(err_.str().rfind("hevcal generate: --vehicle is required", 0), 0u) << err_.str();
  EXPECT_EQ(Run({"--vehicle", testing::SharedPath(kCamaro), "--out", Out(), "--fast"}), 2);
}

// The real binary, when the tree has built it.
TEST_F(GenerateCommand, BinaryExitsTwoOnBadInput) {
  const fs::path binary = fs::path(HEVCAL_BINARY_DIR) / "hevcal";
  HEVCAL_SKIP_OR_FAIL_UNLESS(fs::exists(binary), binary << " not built");
  Json j = Json::parse(testing::ReadShared(kCamaro));
  j["gear_ratios"][0] = 0;
  const std::string path = Write("bad.json", j.dump());
  const std::string err_path = (dir_ / "err.txt").string();
  const std::string cmd = binary.string() + " generate --vehicle " + path + " --out " + Out() + " 2>" + err_path;
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_EQ(testing::ReadFile(err_path).rfind(path + ": /gear_ratios/0: ", 0), 0u) << testing::ReadFile(err_path);
  const std::string good = binary.string() + " generate --vehicle " + testing::SharedPath(kCamaro) +
                           " --soc-dependent --out " + Out();
  EXPECT_EQ(std::system(good.c_str()), 0);
  EXPECT_EQ(Json::parse(testing::ReadFile(Out()))["soc_pct"].size(), 7u);
}

}  // namespace
}  // namespace hevcal::cli
