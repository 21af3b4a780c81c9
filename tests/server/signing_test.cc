// Release signing (server/signing): Ed25519 against RFC 8032 / RFC 8037 test vectors, the
// key store beside the database (file modes, rotation), signed releases and their
// verification (a tampered export or manifest byte fails), `hevcal verify` and the README's
// C verification example compiled and run against a signed release.
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "server/signing/ed25519.h"
#include "server/signing/key_store.h"
#include "server/signing/release_manifest.h"
#include "server/signing/release_signer.h"
#include "server/export/export_input.h"
#include "server/codec/schedule_json.h"
#include "tests/export/export_fixtures.h"
#include "tests/server/temp_dir.h"
#include "tests/testing/require.h"

namespace hevcal::signing {
namespace {

std::string Unhex(const std::string& hex) {
  std::string out;
  for (size_t i = 0; i < hex.size(); i += 2) out.push_back(static_cast<char>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  return out;
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteAll(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

unsigned Mode(const std::string& path) {
  struct stat st {};
  EXPECT_EQ(::stat(path.c_str(), &st), 0) << path;
  return st.st_mode & 0777;
}

TEST(Ed25519, VerifiesTheRfc8032TestVectorAndRejectsAChangedMessage) {
  // RFC 8032 section 7.1, TEST 2 (one-byte message 0x72).
  const std::string pub = Unhex("3d4017c3e843895a92b70aa74d1b7ebc9c982ccf2ec4968cc0cd55f12af4660c");
  const std::string sig = Unhex(
      "92a009a9f0d4cab8720e820b5f642540a2b27b5416503f8fb3762223ebdb69da"
      "085ac1e43e15996e458f3613d0f11d8c387b2eaeb4302aeeb00d291612bb0c00");
  EXPECT_TRUE(VerifyEd25519(pub, std::string("\x72", 1), sig).ok());
  EXPECT_FALSE(VerifyEd25519(pub, std::string("\x73", 1), sig).ok());
  EXPECT_FALSE(VerifyEd25519(pub, std::string("\x72", 1), sig.substr(0, 63)).ok());
}

TEST(Ed25519, KeyIdIsTheRfc7638ThumbprintOfRfc8037) {
  // RFC 8037 appendix A.3.
  auto x = Base64UrlDecode("11qYAYKxCrfVS_7TyWQHOg7hcvPapiMlrwIaaPcHURo");
  ASSERT_TRUE(x.ok());
  EXPECT_EQ(KeyId(*x), "kPrK_qmxVWaYVA9wwBF6Iuo3vVzz7TxHCTwXBygrS4k");
  const nlohmann::json jwk = PublicJwk(*x);
  EXPECT_EQ(jwk["kty"], "OKP");
  EXPECT_EQ(jwk["crv"], "Ed25519");
  EXPECT_EQ(jwk["x"], "11qYAYKxCrfVS_7TyWQHOg7hcvPapiMlrwIaaPcHURo");
}

TEST(Ed25519, SignsAndVerifiesWithAGeneratedKeyAndBase64RoundTrips) {
  auto key = GenerateEd25519Key();
  ASSERT_TRUE(key.ok()) << key.status().ToString();
  auto sig = SignEd25519(key->private_pem, "manifest bytes");
  ASSERT_TRUE(sig.ok());
  EXPECT_EQ(sig->size(), 64u);
  EXPECT_TRUE(VerifyEd25519(key->public_raw, "manifest bytes", *sig).ok());
  for (const std::string& s : {std::string(""), std::string("f"), std::string("fo"), std::string("foo"), *sig}) {
    EXPECT_EQ(*Base64Decode(Base64(s)), s);
    EXPECT_EQ(*Base64UrlDecode(Base64Url(s)), s);
  }
  EXPECT_EQ(Base64("foob"), "Zm9vYg==");
  EXPECT_FALSE(Base64Decode("Zm9vY===").ok());
  EXPECT_FALSE(Base64Decode("Zm9v!g==").ok());
}

TEST(KeyStore, CreatesAPrivateStoreBesideTheDatabaseAndReopensIt) {
  hevcal::testing::TempDir tmp;
  const std::string dir = KeyStore::DirFor(tmp.File("hevcal.db"));
  EXPECT_EQ(dir, tmp.File("hevcal.db.signing-keys"));
  EXPECT_EQ(KeyStore::Open(dir, false).status().code(), StatusCode::kNotFound);
  auto store = KeyStore::Open(dir, true);
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  ASSERT_EQ(store->keys().size(), 1u);
  EXPECT_EQ(Mode(dir), 0700u);
  EXPECT_EQ(Mode(dir + "/keys.json"), 0600u);
  EXPECT_EQ(Mode(dir + "/" + store->active().kid + ".pem"), 0600u);
  auto again = KeyStore::Open(dir, false);
  ASSERT_TRUE(again.ok()) << again.status().ToString();
  EXPECT_EQ(again->active().kid, store->active().kid);
  EXPECT_EQ(again->active().key.public_raw, store->active().key.public_raw);
  // A key file that holds another key is data loss, not a silent swap.
  auto other = GenerateEd25519Key();
  WriteAll(dir + "/" + store->active().kid + ".pem", other->private_pem);
  EXPECT_EQ(KeyStore::Open(dir, false).status().code(), StatusCode::kDataLoss);
}

exports::CalibrationExport Released(int version) {
  auto c = exports::CalibrationExportFromJson(codec::ScheduleToJson(exports::testing::HandSchedule(true)), "p3-demo",
                                              version);
  if (!c.ok()) throw std::runtime_error(c.status().ToString());
  c->release = {"released", "engineer", "2026-01-02T03:04:05.000Z", "generated", "releaser",
                "2026-01-03T04:05:06.000Z", "dyno ok", 0, ""};
  return std::move(c).value();
}

std::vector<DownloadedFile> Files(const SignedRelease& r) {
  std::vector<DownloadedFile> out;
  for (const auto& [name, bytes] : r.files) out.push_back({name, bytes});
  return out;
}

TEST(SignedRelease, ManifestListsEveryFormatAndVerifies) {
  hevcal::testing::TempDir tmp;
  auto keys = KeyStore::Open(KeyStore::DirFor(tmp.File("h.db")), true);
  ASSERT_TRUE(keys.ok());
  auto release = SignRelease(Released(3), {}, std::nullopt, *keys);
  ASSERT_TRUE(release.ok()) << release.status().ToString();
  const nlohmann::json m = nlohmann::json::parse(release->manifest_bytes);
  EXPECT_EQ(release->manifest_bytes, m.dump());  // canonical: compact, sorted keys
  EXPECT_EQ(m["calibration"], "p3-demo");
  EXPECT_EQ(m["version"], 3);
  EXPECT_EQ(m["released_by"], "releaser");
  EXPECT_EQ(m["note"], "dyno ok");
  EXPECT_EQ(m["key_id"], keys->active().kid);
  EXPECT_TRUE(m["profile"].is_null());
  EXPECT_EQ(m["files"].size(), std::size(exports::kAllExportFormats));
  EXPECT_EQ(m["files"]["dcm"]["file_name"], "p3-demo_v3.dcm");
  EXPECT_EQ(m["files"]["dcm"]["size"], release->files.at("p3-demo_v3.dcm").size());
  // The released CDFX carries the release in its history.
  EXPECT_NE(release->files.at("p3-demo_v3.cdfx").find("<STATE>released</STATE>"), std::string::npos);
  EXPECT_NE(release->files.at("p3-demo_v3.cdfx").find("<P>dyno ok</P>"), std::string::npos);
  auto ok = VerifyRelease(release->manifest_bytes, release->signature_base64, keys->Jwks(), Files(*release));
  EXPECT_TRUE(ok.ok()) << ok.status().ToString();
  // A draft is not signed.
  exports::CalibrationExport draft = Released(4);
  draft.release.state = "draft";
  EXPECT_EQ(SignRelease(draft, {}, std::nullopt, *keys).status().code(), StatusCode::kFailedPrecondition);
}

TEST(SignedRelease, ATamperedExportOrManifestByteFails) {
  hevcal::testing::TempDir tmp;
  auto keys = KeyStore::Open(KeyStore::DirFor(tmp.File("h.db")), true);
  ASSERT_TRUE(keys.ok());
  auto release = SignRelease(Released(3), {}, std::nullopt, *keys);
  ASSERT_TRUE(release.ok());
  std::string dcm = release->files.at("p3-demo_v3.dcm");
  dcm[dcm.size() / 2] ^= 1;
  auto r = VerifyRelease(release->manifest_bytes, release->signature_base64, keys->Jwks(), {{"p3-demo_v3.dcm", dcm}});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("SHA-256"), std::string::npos) << r.status().message();
  r = VerifyRelease(release->manifest_bytes, release->signature_base64, keys->Jwks(),
                    {{"p3-demo_v3.dcm", release->files.at("p3-demo_v3.dcm") + "\n"}});
  EXPECT_NE(r.status().message().find("bytes, the manifest says"), std::string::npos) << r.status().message();
  // Every byte of the manifest is covered by the signature.
  for (size_t i : {size_t{0}, release->manifest_bytes.size() / 3, release->manifest_bytes.size() - 1}) {
    std::string manifest = release->manifest_bytes;
    manifest[i] ^= 0x20;
    EXPECT_FALSE(VerifyRelease(manifest, release->signature_base64, keys->Jwks(), {}).ok()) << i;
  }
  // A file renamed still matches by its hash; an unknown file does not.
  EXPECT_TRUE(VerifyRelease(release->manifest_bytes, release->signature_base64, keys->Jwks(),
                            {{"download.bin", release->files.at("p3-demo_v3.a2l")}})
                  .ok());
  EXPECT_FALSE(VerifyRelease(release->manifest_bytes, release->signature_base64, keys->Jwks(), {{"x.txt", "hello"}}).ok());
}

TEST(SignedRelease, RotationKeepsOldSignaturesVerifiableAndSignsNewOnesWithTheNewKey) {
  hevcal::testing::TempDir tmp;
  const std::string dir = KeyStore::DirFor(tmp.File("h.db"));
  auto keys = KeyStore::Open(dir, true);
  ASSERT_TRUE(keys.ok());
  auto before = SignRelease(Released(1), {}, std::nullopt, *keys);
  ASSERT_TRUE(before.ok());
  const std::string old_kid = keys->active().kid;
  auto rotated = keys->Rotate();
  ASSERT_TRUE(rotated.ok());
  EXPECT_NE(rotated->kid, old_kid);
  EXPECT_EQ(Mode(dir + "/" + rotated->kid + ".pem"), 0600u);
  auto reopened = KeyStore::Open(dir, false);
  ASSERT_TRUE(reopened.ok());
  EXPECT_EQ(reopened->active().kid, rotated->kid);
  const nlohmann::json jwks = reopened->Jwks();
  ASSERT_EQ(jwks["keys"].size(), 2u);
  EXPECT_EQ(jwks["keys"][0]["kid"], rotated->kid);  // the active key first
  EXPECT_EQ(jwks["keys"][1]["kid"], old_kid);
  auto after = SignRelease(Released(2), {}, std::nullopt, *reopened);
  ASSERT_TRUE(after.ok());
  EXPECT_EQ(nlohmann::json::parse(after->manifest_bytes)["key_id"], rotated->kid);
  EXPECT_TRUE(VerifyRelease(before->manifest_bytes, before->signature_base64, jwks, Files(*before)).ok());
  EXPECT_TRUE(VerifyRelease(after->manifest_bytes, after->signature_base64, jwks, Files(*after)).ok());
  // Without the old key listed, the old manifest no longer verifies; the single new JWK
  // verifies the new one.
  EXPECT_FALSE(VerifyRelease(before->manifest_bytes, before->signature_base64, jwks["keys"][0], {}).ok());
  EXPECT_TRUE(VerifyRelease(after->manifest_bytes, after->signature_base64, jwks["keys"][0], {}).ok());
}

// Writes a signed release to `dir`: manifest.json, manifest.sig, keys.json and the files.
void WriteRelease(const SignedRelease& r, const nlohmann::json& jwks, const std::string& dir) {
  WriteAll(dir + "/manifest.json", r.manifest_bytes);
  WriteAll(dir + "/manifest.sig", r.signature_base64 + "\n");
  WriteAll(dir + "/keys.json", jwks.dump(2));
  for (const auto& [name, bytes] : r.files) WriteAll(dir + "/" + name, bytes);
}

// A manifest is a file from outside: members of the wrong type are field errors, never an
// exception (json::value() threw on {"kind": 5}), and a genuine one reads back the same.
TEST(ReleaseManifest, MembersOfTheWrongTypeAreFieldErrors) {
  ReleaseManifest m;
  m.calibration = "c";
  m.version = 2;
  m.state = "released";
  m.released_by = "r";
  m.released_at = "2026-12-24T00:00:00Z";
  m.key_id = "k";
  m.profile = std::pair<std::string, std::int64_t>{"tcu", 3};
  const nlohmann::json good = ManifestToJson(m);
  const auto back = ParseManifest(good.dump());
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(ManifestToJson(*back), good);
  const std::pair<nlohmann::json::json_pointer, nlohmann::json> cases[] = {
      {nlohmann::json::json_pointer("/kind"), 5},
      {nlohmann::json::json_pointer("/kind"), nullptr},
      {nlohmann::json::json_pointer("/profile/name"), 7},
      {nlohmann::json::json_pointer("/profile/version"), "3"},
  };
  for (const auto& [where, value] : cases) {
    nlohmann::json bad = good;
    bad[where] = value;
    Result<ReleaseManifest> r = Status::Ok();
    EXPECT_NO_THROW(r = ParseManifest(bad.dump())) << where;
    ASSERT_FALSE(r.ok()) << where;
    EXPECT_EQ(r.status().Pointer(), where.to_string());
  }
}

// The same for a key file: a JWK member of another type is an error, not an exception.
TEST(ReleaseManifest, AJwkWithMembersOfTheWrongTypeIsAnError) {
  const std::string x = "11qYAYKxCrfVS_7TyWQHOg7hcvPapiMlrwIaaPcHURo";
  const std::string kid = "kPrK_qmxVWaYVA9wwBF6Iuo3vVzz7TxHCTwXBygrS4k";  // its RFC 7638 thumbprint
  ASSERT_TRUE(PublicKeyFor(nlohmann::json{{"kty", "OKP"}, {"crv", "Ed25519"}, {"x", x}, {"kid", kid}}, kid).ok());
  for (const nlohmann::json& jwk : {nlohmann::json{{"kty", 1}, {"crv", "Ed25519"}, {"x", x}},
                                    nlohmann::json{{"kty", "OKP"}, {"crv", nullptr}, {"x", x}},
                                    nlohmann::json{{"keys", {{{"kty", {"OKP"}}, {"crv", "Ed25519"}, {"x", x}}}}}}) {
    Result<std::string> r = Status::Ok();
    EXPECT_NO_THROW(r = PublicKeyFor(jwk, kid)) << jwk.dump();
    EXPECT_FALSE(r.ok()) << jwk.dump();
  }
}

TEST(VerifyCommand, ExitsZeroForAGenuineReleaseAndOneWithAReasonOtherwise) {
  const std::string binary = std::string(HEVCAL_BINARY_DIR) + "/hevcal";
  HEVCAL_SKIP_OR_FAIL_UNLESS(std::filesystem::exists(binary), binary << " is not built");
  hevcal::testing::TempDir tmp;
  auto keys = KeyStore::Open(KeyStore::DirFor(tmp.File("h.db")), true);
  ASSERT_TRUE(keys.ok());
  auto release = SignRelease(Released(3), {}, std::nullopt, *keys);
  ASSERT_TRUE(release.ok());
  WriteRelease(*release, keys->Jwks(), tmp.path());
  const std::string base = binary + " verify --manifest " + tmp.File("manifest.json") + " --signature " +
                           tmp.File("manifest.sig") + " --key " + tmp.File("keys.json") + " ";
  auto run = exports::testing::RunCommand(base + tmp.File("p3-demo_v3.dcm") + " " + tmp.File("p3-demo_v3.cdfx"));
  EXPECT_EQ(run.status, 0) << run.output;
  EXPECT_EQ(run.output.rfind("OK: p3-demo version 3", 0), 0u) << run.output;
  std::string dcm = release->files.at("p3-demo_v3.dcm");
  dcm[10] ^= 1;
  WriteAll(tmp.File("p3-demo_v3.dcm"), dcm);
  run = exports::testing::RunCommand(base + tmp.File("p3-demo_v3.dcm"));
  EXPECT_EQ(run.status, 1);
  EXPECT_EQ(run.output.rfind("FAIL: p3-demo_v3.dcm: SHA-256", 0), 0u) << run.output;
  EXPECT_EQ(std::count(run.output.begin(), run.output.end(), '\n'), 1);
  WriteAll(tmp.File("manifest.json"), release->manifest_bytes + " ");
  run = exports::testing::RunCommand(base);
  EXPECT_EQ(run.status, 1);
  EXPECT_NE(run.output.find("FAIL: the signature does not match"), std::string::npos) << run.output;
  run = exports::testing::RunCommand(binary + " verify --manifest " + tmp.File("manifest.json"));
  EXPECT_EQ(run.status, 2);
}

// The ```c block after <!-- ecu-verify-example --> in README.md.
std::string ReadmeExample() {
  const std::string readme = ReadAll(std::string(HEVCAL_SOURCE_DIR) + "/README.md");
  const size_t marker = readme.find("<!-- ecu-verify-example -->");
  if (marker == std::string::npos) return "";
  const size_t begin = readme.find("```c\n", marker);
  const size_t end = readme.find("\n```", begin + 5);
  return begin == std::string::npos || end == std::string::npos ? "" : readme.substr(begin + 5, end - begin - 4);
}

TEST(ReadmeVerifyExample, CompilesAndAcceptsOnlyTheGenuineRelease) {
  HEVCAL_SKIP_OR_FAIL_UNLESS(exports::testing::HaveTool("cc"), "no C compiler (cc)");
  const std::string code = ReadmeExample();
  ASSERT_FALSE(code.empty()) << "README.md has no C block after <!-- ecu-verify-example -->";
  hevcal::testing::TempDir tmp;
  WriteAll(tmp.File("verify.c"), code);
  auto compile = exports::testing::RunCommand("cc -std=c99 -pedantic -Wall -Wextra -Werror -o " + tmp.File("verify") +
                                              " " + tmp.File("verify.c") + " -lcrypto");
  ASSERT_EQ(compile.status, 0) << compile.output;
  auto keys = KeyStore::Open(KeyStore::DirFor(tmp.File("h.db")), true);
  ASSERT_TRUE(keys.ok());
  auto release = SignRelease(Released(3), {}, std::nullopt, *keys);
  ASSERT_TRUE(release.ok());
  WriteRelease(*release, keys->Jwks(), tmp.path());
  const std::string x = keys->Jwks()["keys"][0]["x"];
  const std::string base =
      tmp.File("verify") + " " + x + " " + tmp.File("manifest.json") + " " + tmp.File("manifest.sig") + " ";
  EXPECT_EQ(exports::testing::RunCommand(base + tmp.File("p3-demo_v3.dcm")).status, 0);
  EXPECT_EQ(exports::testing::RunCommand(base).status, 0);
  std::string c = release->files.at("p3-demo_v3.c");
  c[c.size() - 5] ^= 1;
  WriteAll(tmp.File("p3-demo_v3.c"), c);
  EXPECT_EQ(exports::testing::RunCommand(base + tmp.File("p3-demo_v3.c")).status, 1);
  WriteAll(tmp.File("manifest.json"), release->manifest_bytes.substr(0, release->manifest_bytes.size() - 1) + " ");
  EXPECT_EQ(exports::testing::RunCommand(base).status, 1);
  auto other = GenerateEd25519Key();
  WriteAll(tmp.File("manifest.json"), release->manifest_bytes);
  EXPECT_EQ(exports::testing::RunCommand(tmp.File("verify") + " " + Base64Url(other->public_raw) + " " +
                                         tmp.File("manifest.json") + " " + tmp.File("manifest.sig"))
                .status,
            1);
}

}  // namespace
}  // namespace hevcal::signing
