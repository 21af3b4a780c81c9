// `hevcal verify`'s inputs, files that come from outside (downloaded beside a release): the
// manifest's reader, the key lookup in a JWKS or a single JWK, and the whole verification
// answer with an error, never throw or crash. The input is the manifest's bytes and, read
// as JSON, the keys document; a made-up signature never verifies.
#include <nlohmann/json.hpp>

#include "server/signing/release_manifest.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = hevcal::fuzz::Text(data, size);
  const auto manifest = hevcal::signing::ParseManifest(text);
  if (manifest.ok()) {
    FUZZ_CHECK(hevcal::signing::ParseManifest(hevcal::signing::CanonicalManifestBytes(*manifest)).ok());
  } else {
    hevcal::fuzz::CheckError(manifest.status());
  }
  nlohmann::json keys = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (keys.is_discarded()) keys = nlohmann::json::object();
  const auto key = hevcal::signing::PublicKeyFor(keys, manifest.ok() ? manifest->key_id : "k");
  if (key.ok()) {
    FUZZ_CHECK(key->size() == 32);
  } else {
    hevcal::fuzz::CheckError(key.status());
  }
  const auto verified = hevcal::signing::VerifyRelease(text, "c2lnbmF0dXJl", keys, {{"f.dcm", "bytes"}});
  FUZZ_CHECK(!verified.ok());
  hevcal::fuzz::CheckError(verified.status());
  return 0;
}
