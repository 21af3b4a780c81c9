// hevcal verify --manifest MANIFEST.json --signature MANIFEST.sig --key KEYS.json [FILE...]
//   Checks that the manifest's bytes are signed (Ed25519) by the key its key_id names in
//   KEYS.json (a JWKS, GET /api/v1/signing-keys, or a single JWK), and that every FILE's
//   SHA-256 and size equal the manifest's entry for it (by file name, else by hash). Exit 0
//   with "OK: ..." on stdout, or 1 with one line "FAIL: <reason>" on stderr; 2 for a usage
//   error.
// hevcal signing-key list|rotate|jwks --db PATH
//   The key store beside the database (server/signing/key_store.h): list prints one line per
//   key (kid, created_at, "active"); rotate makes a new active key and keeps the old ones
//   for verification; jwks prints the public keys. list and jwks create the store with a
//   first key when there is none.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "server/cli/args.h"
#include "server/cli/command.h"
#include "server/signing/key_store.h"
#include "server/signing/release_manifest.h"

namespace hevcal::cli {
namespace {

Result<std::string> ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::NotFound(path + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

int Fail(const std::string& reason) {
  std::cerr << "FAIL: " << reason << std::endl;
  return kExitFailure;
}

}  // namespace

int RunVerify(const std::vector<std::string>& argv) {
  constexpr const char* kWhere = "hevcal verify";
  auto args = Args::Parse(argv, {"manifest", "signature", "key"});
  if (!args.ok()) return ReportError(args.status(), kWhere);
  std::string paths[3];
  const char* flags[] = {"manifest", "signature", "key"};
  for (int i = 0; i < 3; ++i) {
    auto value = args->Require(flags[i]);
    if (!value.ok()) return ReportError(value.status(), kWhere);
    paths[i] = *value;
  }
  auto manifest = ReadBytes(paths[0]);
  if (!manifest.ok()) return Fail(manifest.status().message());
  auto signature = ReadBytes(paths[1]);
  if (!signature.ok()) return Fail(signature.status().message());
  auto key_text = ReadBytes(paths[2]);
  if (!key_text.ok()) return Fail(key_text.status().message());
  const nlohmann::json keys = nlohmann::json::parse(*key_text, nullptr, false);
  if (keys.is_discarded()) return Fail(paths[2] + ": not JSON (expected a JWKS or a JWK)");
  std::vector<signing::DownloadedFile> files;
  for (const std::string& path : args->positional()) {
    auto bytes = ReadBytes(path);
    if (!bytes.ok()) return Fail(bytes.status().message());
    files.push_back({std::filesystem::path(path).filename().string(), std::move(bytes).value()});
  }
  auto verified = signing::VerifyRelease(*manifest, *signature, keys, files);
  if (!verified.ok()) return Fail(verified.status().message());
  std::cout << "OK: " << verified->calibration << " version " << verified->version << " released by "
            << verified->released_by << " at " << verified->released_at << ", signed by key " << verified->key_id
            << "; " << files.size() << " file(s) match the manifest" << std::endl;
  return kExitOk;
}

int RunSigningKey(const std::vector<std::string>& argv) {
  constexpr const char* kWhere = "hevcal signing-key";
  if (argv.empty() || (argv[0] != "list" && argv[0] != "rotate" && argv[0] != "jwks")) {
    return ReportUsage(kWhere, "expected list, rotate or jwks", std::cerr);
  }
  auto args = Args::Parse(std::vector<std::string>(argv.begin() + 1, argv.end()), {"db"});
  if (!args.ok()) return ReportError(args.status(), kWhere);
  auto db = args->Require("db");
  if (!db.ok()) return ReportError(db.status(), kWhere);
  auto store = signing::KeyStore::Open(signing::KeyStore::DirFor(*db), true);
  if (!store.ok()) return ReportError(store.status(), kWhere);
  if (argv[0] == "rotate") {
    auto key = store->Rotate();
    if (!key.ok()) return ReportError(key.status(), kWhere);
    std::cout << key->kid << std::endl;
    return kExitOk;
  }
  if (argv[0] == "jwks") {
    std::cout << store->Jwks().dump(2) << std::endl;
    return kExitOk;
  }
  for (const signing::SigningKey& key : store->keys()) {
    std::cout << key.kid << " " << key.created_at << (key.kid == store->active().kid ? " active" : "") << "\n";
  }
  return std::cout.flush() ? kExitOk : kExitFailure;
}

}  // namespace hevcal::cli
