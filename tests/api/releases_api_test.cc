// Label profiles and signed releases through the real HTTP API (issue 15): profiles stored
// and versioned under /api/v1/profiles, exports through ?profile=, a release made with a
// profile and signed at release, the manifest and its signature beside the release's
// exports, the JWKS of /api/v1/signing-keys, and what a vehicle does with them: download
// every format, verify the signature over the manifest bytes with the published key and
// every file against the manifest (a tampered byte fails), also with `hevcal verify` (the
// README's vehicle-side step) and after a restart (the key is loaded, not made again).
#include <sys/stat.h>

#include <fstream>

#include <gtest/gtest.h>

#include "server/signing/release_manifest.h"
#include "server/util/sha256.h"
#include "tests/api/job_helpers.h"
#include "tests/api/server_fixture.h"
#include "tests/export/export_checks.h"

namespace hevcal::testing {
namespace {

using Json = nlohmann::json;
using exports::testing::ParseDcm;

constexpr const char* kCal = "p3-release";

// Shared axes, ECU labels, FLOAT32 tables: holds any generated calibration.
constexpr const char* kProfile = R"json({
  "kind": "label_profile", "description": "TCU with shared axes",
  "functions": {"shift": "TcuShift", "params": "TcuPar"},
  "axes": {"app": {"shared": true, "label": "TCU_AppAx", "type": "FLOAT32_IEEE"},
           "speed": {"shared": true, "label": "TCU_SpdAx", "type": "FLOAT32_IEEE"},
           "soc": {"shared": true, "label": "TCU_SocAx", "type": "FLOAT32_IEEE"}},
  "tables": {"gear_map": {"label": "TCU_GearMap{layer}", "type": "UBYTE"},
             "upshift": {"label": "TCU_Up_{from}{to}{layer}", "type": "FLOAT32_IEEE"},
             "downshift": {"label": "TCU_Dn_{from}{to}{layer}", "type": "FLOAT32_IEEE"}}
})json";

std::string Cal(const std::string& rest) { return std::string("/api/v1/calibrations/") + kCal + rest; }

class ReleasesApiTest : public ApiTest {
 protected:
  void SetUp() override {
    ApiTest::SetUp();
    UploadDemoVehicle(server());
  }
};

TEST_F(ReleasesApiTest, ProfilesAreVersionedDocumentsWithFieldErrors) {
  const HttpResult stored = server().Post("/api/v1/profiles/tcu", kProfile, "application/json");
  ASSERT_EQ(stored.status, 201) << stored.body;
  EXPECT_EQ(stored.Json()["version"], 1);
  EXPECT_EQ(server().Post("/api/v1/profiles/tcu", kProfile, "application/json").status, 200);  // same content
  Json changed = Json::parse(kProfile);
  changed["never_shift_kph"] = 500;
  EXPECT_EQ(server().Post("/api/v1/profiles/tcu", changed.dump(), "application/json").Json()["version"], 2);

  // Stored canonical: every field written out, the name from the URL.
  const Json v1 = server().Get("/api/v1/profiles/tcu/versions/1").Json();
  EXPECT_EQ(v1["name"], "tcu");
  EXPECT_EQ(v1["tables"]["upshift"]["label"], "TCU_Up_{from}{to}{layer}");
  EXPECT_EQ(v1["precision"], "default");
  EXPECT_EQ(server().Get("/api/v1/profiles").Json()["profiles"][0]["latest_version"], 2);

  Json bad = Json::parse(kProfile);
  bad["tables"]["upshift"]["type"] = "INT24";
  const HttpResult refused = server().Post("/api/v1/profiles/bad", bad.dump(), "application/json");
  EXPECT_EQ(refused.status, 400);
  EXPECT_EQ(refused.Json()["errors"][0]["pointer"], "/tables/upshift/type") << refused.body;
  const HttpResult reserved = server().Post("/api/v1/profiles/default", kProfile, "application/json");
  EXPECT_EQ(reserved.status, 400);
  EXPECT_EQ(reserved.Json()["errors"][0]["pointer"], "/name") << reserved.body;
  EXPECT_EQ(server().Get("/api/v1/profiles/bad").status, 404);
  EXPECT_EQ(server().Post("/api/v1/profiles/x", kProfile, "application/json", "viewer").status, 403);
}

TEST_F(ReleasesApiTest, AReleaseIsSignedWithItsProfileAndVerifiesOnTheVehicle) {
  ASSERT_EQ(server().Post("/api/v1/profiles/tcu", kProfile, "application/json").status, 201);
  ASSERT_EQ(GenerateCalibration(server(), kCal, /*soc_dependent=*/false), 1);

  // A draft: exports through ?profile=, no manifest yet.
  const HttpResult draft_dcm = server().Get(Cal("/versions/1/export?format=dcm&profile=tcu"));
  ASSERT_EQ(draft_dcm.status, 200) << draft_dcm.body;
  EXPECT_TRUE(ParseDcm(draft_dcm.body).blocks.count("TCU_Up_12")) << draft_dcm.body.substr(0, 2000);
  EXPECT_FALSE(ParseDcm(server().Get(Cal("/versions/1/export?format=dcm")).body).blocks.count("TCU_Up_12"));
  EXPECT_EQ(server().Get(Cal("/versions/1/export?format=dcm&profile=nope")).status, 400);
  EXPECT_EQ(server().Get(Cal("/versions/1/export?format=dcm&profile=tcu&profile_version=9")).status, 400);
  const HttpResult draft_cdfx = server().Get(Cal("/versions/1/export?format=cdfx"));  // cached as a draft's
  ASSERT_EQ(draft_cdfx.status, 200);
  EXPECT_EQ(draft_cdfx.body.find("wheel-speed check passed"), std::string::npos);
  EXPECT_EQ(server().Get(Cal("/versions/1/manifest")).status, 404);

  const HttpResult unknown = server().Post(Cal("/versions/1/release"), R"({"note":"x","override_reason":"test","profile":"nope"})",
                                           "application/json", "releaser");
  EXPECT_EQ(unknown.status, 400);
  EXPECT_EQ(unknown.Json()["errors"][0]["pointer"], "/profile") << unknown.body;
  EXPECT_EQ(server().Get(Cal("/versions/1")).Json()["state"], "draft");  // nothing stored on the error

  const HttpResult released = server().Post(
      Cal("/versions/1/release"), R"({"note":"wheel-speed check passed","override_reason":"test","profile":"tcu"})", "application/json",
      "releaser");
  ASSERT_EQ(released.status, 200) << released.body;
  EXPECT_EQ(released.Json()["profile"], (Json{{"name", "tcu"}, {"version", 1}}));
  const Json jwks = server().Get("/api/v1/signing-keys", "vehicle").Json();
  ASSERT_EQ(jwks["keys"].size(), 1u) << jwks.dump();
  EXPECT_EQ(jwks["keys"][0]["kty"], "OKP");
  EXPECT_EQ(jwks["keys"][0]["crv"], "Ed25519");
  EXPECT_EQ(released.Json()["key_id"], jwks["keys"][0]["kid"]);

  // The cached draft bytes are not served after the release: the CDFX carries the release.
  const HttpResult cdfx = server().Get(Cal("/versions/1/export?format=cdfx"));
  EXPECT_NE(cdfx.body, draft_cdfx.body);
  EXPECT_NE(cdfx.body.find("wheel-speed check passed"), std::string::npos);
  EXPECT_NE(cdfx.body.find("releaser"), std::string::npos);

  // The vehicle: manifest, signature, every file of the manifest.
  const HttpResult manifest = server().Get(Cal("/released/manifest"), "vehicle");
  ASSERT_EQ(manifest.status, 200) << manifest.body;
  EXPECT_EQ(manifest.Header("content-type"), "application/json");
  const HttpResult signature = server().Get(Cal("/released/manifest.sig"), "vehicle");
  ASSERT_EQ(signature.status, 200);
  EXPECT_EQ(server().Get(Cal("/versions/1/manifest")).body, manifest.body);
  const Json m = manifest.Json();
  EXPECT_EQ(m["calibration"], kCal);
  EXPECT_EQ(m["released_by"], "releaser");
  EXPECT_EQ(m["note"], "wheel-speed check passed");
  EXPECT_EQ(m["profile"], (Json{{"name", "tcu"}, {"version", 1}}));
  std::vector<signing::DownloadedFile> files;
  for (const auto& [format, entry] : m["files"].items()) {
    const HttpResult file = server().Get(Cal("/released/export?format=" + format), "vehicle");
    ASSERT_EQ(file.status, 200) << format;
    files.push_back({entry["file_name"].get<std::string>(), file.body});
  }
  ASSERT_EQ(files.size(), 9u);
  const auto verified = signing::VerifyRelease(manifest.body, signature.body, jwks, files);
  ASSERT_TRUE(verified.ok()) << verified.status().ToString();
  EXPECT_TRUE(ParseDcm(server().Get(Cal("/released/export?format=dcm"), "vehicle").body).blocks.count("TCU_Up_12"));

  // A tampered file, a tampered manifest byte, a foreign key: refused.
  std::vector<signing::DownloadedFile> tampered = files;
  tampered[3].bytes[tampered[3].bytes.size() / 2] ^= 1;
  EXPECT_FALSE(signing::VerifyRelease(manifest.body, signature.body, jwks, tampered).ok());
  std::string manifest_bytes = manifest.body;
  manifest_bytes[manifest_bytes.find("releaser")] = 'R';
  EXPECT_FALSE(signing::VerifyRelease(manifest_bytes, signature.body, jwks, files).ok());

  // The README's vehicle-side step: hevcal verify over the saved downloads.
  const std::string dir = server().dir() + "/download";
  ASSERT_EQ(::mkdir(dir.c_str(), 0700), 0);
  const auto save = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(dir + "/" + name, std::ios::binary) << bytes;
    return dir + "/" + name;
  };
  std::vector<std::string> args = {"verify", "--manifest", save("manifest.json", manifest.body), "--signature",
                                   save("manifest.sig", signature.body), "--key", save("keys.json", jwks.dump())};
  for (const auto& file : files) args.push_back(save(file.name, file.bytes));
  const CliResult ok = server().RunCli(args);
  EXPECT_EQ(ok.exit_code, 0) << ok.out << ok.err;
  save(files[3].name, tampered[3].bytes);
  EXPECT_NE(server().RunCli(args).exit_code, 0);

  // The key is kept beside the database (0600) and loaded again at the next start.
  struct stat st {};
  const std::string pem = server().db_path() + ".signing-keys/" + jwks["keys"][0]["kid"].get<std::string>() + ".pem";
  ASSERT_EQ(::stat(pem.c_str(), &st), 0) << pem;
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  server().Stop();
  server().Start();
  EXPECT_EQ(server().Get("/api/v1/signing-keys").Json(), jwks);
  EXPECT_EQ(server().Get(Cal("/released/manifest.sig"), "vehicle").body, signature.body);
}

TEST_F(ReleasesApiTest, AVersionReleasedWithoutAProfileIsSignedThroughTheBuiltInOne) {
  ASSERT_EQ(GenerateCalibration(server(), kCal, /*soc_dependent=*/false), 1);
  const HttpResult released =
      server().Post(Cal("/versions/1/release"), R"({"note":"plain","override_reason":"test"})", "application/json", "releaser");
  ASSERT_EQ(released.status, 200) << released.body;
  EXPECT_TRUE(released.Json()["profile"].is_null());
  const Json m = server().Get(Cal("/versions/1/manifest")).Json();
  EXPECT_TRUE(m["profile"].is_null());
  const HttpResult dcm = server().Get(Cal("/released/export?format=dcm"), "vehicle");
  EXPECT_EQ(m["files"]["dcm"]["sha256"], util::Sha256Hex(dcm.body));
  EXPECT_EQ(m["files"]["dcm"]["size"], dcm.body.size());
}

}  // namespace
}  // namespace hevcal::testing
