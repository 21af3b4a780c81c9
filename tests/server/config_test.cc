#include "server/config.h"

#include <fstream>

#include <gtest/gtest.h>

#include "server/cli/args.h"
#include "server/http/static_files.h"
#include "tests/server/temp_dir.h"

namespace hevcal {
namespace {

using Json = nlohmann::json;

TEST(Config, DefaultsAreValidAndTheExampleFileHoldsEveryField) {
  Config config;
  EXPECT_TRUE(ValidateConfig(config).ok());
  std::ifstream in(std::string(HEVCAL_SOURCE_DIR) + "/deploy/config.example.json");
  const Json example = Json::parse(in);
  const Json defaults = ConfigToJson(config);
  for (const auto& [key, value] : defaults.items()) {
    EXPECT_EQ(example[key], value) << key;
    EXPECT_TRUE(example["_doc"].contains(key)) << key << " is not documented";
  }
  for (const auto& [key, value] : example.items()) {
    if (!key.starts_with('_')) {
      EXPECT_TRUE(defaults.contains(key)) << key;
    }
  }
  EXPECT_TRUE(ApplyConfigJson(example, &config).ok());
}

TEST(Config, RejectsUnknownFieldsWrongTypesAndBadValues) {
  Config config;
  EXPECT_EQ(ApplyConfigJson(Json{{"workerz", 2}}, &config).Pointer(), "/workerz");
  EXPECT_EQ(ApplyConfigJson(Json{{"workers", "2"}}, &config).Pointer(), "/workers");
  EXPECT_EQ(ApplyConfigJson(Json{{"body_limit_bytes", -1}}, &config).Pointer(), "/body_limit_bytes");
  ASSERT_TRUE(ApplyConfigJson(Json{{"listen", "0.0.0.0:99999"}}, &config).ok());
  EXPECT_EQ(ValidateConfig(config).Pointer(), "/listen");
  config = Config{};
  config.log_level = "loud";
  EXPECT_EQ(ValidateConfig(config).Pointer(), "/log_level");
  config = Config{};
  config.pipeline_limit = 0;
  EXPECT_EQ(ValidateConfig(config).Pointer(), "/pipeline_limit");
  config = Config{};
  config.listen = "[::1]:8080";
  auto endpoint = config.ListenEndpoint();
  ASSERT_TRUE(endpoint.ok());
  EXPECT_EQ(endpoint->first, "::1");
  EXPECT_EQ(endpoint->second, 8080);
}

TEST(Config, TheValidationChecklistIsReadWithPointersIntoIt) {
  Config config;
  ASSERT_TRUE(ApplyConfigJson(Json::parse(R"({"validation": {"checklist": [{"cycle": "udds", "initial_soc_pct": 40}],
                                                             "max_hunting_per_100km": 12}})"),
                              &config)
                  .ok());
  ASSERT_EQ(config.validation.checklist.size(), 1u);
  EXPECT_EQ(config.validation.checklist[0].cycle, "udds");
  EXPECT_DOUBLE_EQ(*config.validation.checklist[0].initial_soc, 0.40);
  EXPECT_DOUBLE_EQ(config.validation.max_hunting_per_100km, 12);
  EXPECT_EQ(ConfigToJson(config)["validation"]["checklist"], Json::parse(R"([{"cycle":"udds","initial_soc_pct":40}])"));
  Config bad;
  EXPECT_EQ(ApplyConfigJson(Json::parse(R"({"validation": {"checklist": [{"cycle": ""}]}})"), &bad).Pointer(),
            "/validation/checklist/0/cycle");
  EXPECT_EQ(ApplyConfigJson(Json::parse(R"({"validation": {"checklist": []}})"), &bad).Pointer(),
            "/validation/checklist");
  EXPECT_EQ(ApplyConfigJson(Json::parse(R"({"validation": {"hunting": 3}})"), &bad).Pointer(), "/validation/hunting");
  EXPECT_EQ(bad.validation.checklist.size(), 6u);  // nothing applied on an error
}

TEST(Args, ParsesFlagsSwitchesAndPositionals) {
  auto args = cli::Args::Parse({"DIR", "--db", "x.db", "--name=a=b", "--soc-dependent", "--n", "3"},
                               {"db", "name", "n"}, {"soc-dependent"});
  ASSERT_TRUE(args.ok());
  EXPECT_EQ(args->positional(), (std::vector<std::string>{"DIR"}));
  EXPECT_EQ(*args->Get("db"), "x.db");
  EXPECT_EQ(*args->Get("name"), "a=b");
  EXPECT_TRUE(args->Has("soc-dependent"));
  EXPECT_EQ(**args->GetInt("n"), 3);
  EXPECT_FALSE(args->Require("out").ok());
  EXPECT_FALSE(cli::Args::Parse({"--bogus"}, {"db"}).ok());
  EXPECT_FALSE(cli::Args::Parse({"--db"}, {"db"}).ok());
  EXPECT_FALSE(cli::Args::Parse({"--n", "x"}, {"n"})->GetInt("n").ok());
}

TEST(StaticFiles, AllowListOfTheFolder) {
  testing::TempDir dir;
  std::filesystem::create_directories(dir.File("vendor/lib"));
  std::ofstream(dir.File("index.html")) << "<p>hi</p>";
  std::ofstream(dir.File("vendor/lib/x.mjs")) << "export {}";
  std::filesystem::create_directories(dir.File(".git"));
  std::ofstream(dir.File(".git/config")) << "secret";
  auto files = http::StaticFiles::Load(dir.path());
  ASSERT_TRUE(files.ok());
  EXPECT_EQ((*files)->size(), 2u);
  ASSERT_NE((*files)->Find("/"), nullptr);
  EXPECT_EQ(*(*files)->Find("/")->content, "<p>hi</p>");
  // Served from the loaded bytes, not a copy of them.
  http::Request get(http::Verb::get, "/", 11);
  const http::Response served = (*files)->Serve(get, "/");
  EXPECT_EQ(served.result(), http::HttpStatus::ok);
  EXPECT_TRUE(served.body().is_shared());
  EXPECT_EQ(served.body().view().data(), (*files)->Find("/")->content->data());
  EXPECT_EQ((*files)->Find("/vendor/lib/x.mjs")->content_type, "text/javascript; charset=utf-8");
  EXPECT_EQ((*files)->Find("/.git/config"), nullptr);
  EXPECT_EQ((*files)->Find("/vendor/lib/../../index.html"), nullptr);
  EXPECT_EQ(http::ContentTypeFor("a.SVG"), "image/svg+xml");
  EXPECT_EQ(http::ContentTypeFor("noext"), "application/octet-stream");
  auto missing = http::StaticFiles::Load(dir.File("nope"));
  ASSERT_TRUE(missing.ok());
  EXPECT_EQ((*missing)->size(), 0u);
}

}  // namespace
}  // namespace hevcal
