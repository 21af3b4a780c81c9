// Release manifests (issue 15): what a releaser released, signed so that a vehicle can tell
// a released calibration from a tampered file.
//
// The manifest is a JSON object:
//   {"kind": "hevcal_release_manifest", "manifest_version": 1,
//    "calibration": NAME, "version": V, "state": "released",
//    "released_by": WHO, "released_at": ISO 8601 UTC, "note": THE RELEASE NOTE,
//    "profile": {"name": P, "version": N} or null (the label profile of the exports),
//    "key_id": KID (the signing key, RFC 7638 thumbprint),
//    "release_gate": {"validation_job_id": N or null (the validation the release relied
//                     on), "override_reason": WHY or null (released without a passed one)},
//    "files": {FORMAT: {"file_name": "p3-demo_v3.dcm", "sha256": HEX, "size": BYTES}, ...}}
// Its canonical bytes are the compact serialization with sorted keys (nlohmann's dump()),
// and the signature is Ed25519 over exactly those bytes, served as the base64 of the 64
// signature bytes. A verifier checks the signature over the bytes it received (never a
// re-serialization), then that every file's SHA-256 and size equal its manifest entry.
//
// Free functions and plain data; thread-safe / thread-compatible.
#ifndef HEVCAL_SERVER_SIGNING_RELEASE_MANIFEST_H_
#define HEVCAL_SERVER_SIGNING_RELEASE_MANIFEST_H_

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/status.h"

namespace hevcal::signing {

struct ManifestFile {
  std::string file_name;
  std::string sha256;  // hex
  std::uint64_t size = 0;
};

struct ReleaseManifest {
  std::string calibration;
  std::int64_t version = 0;
  std::string state = "released";
  std::string released_by, released_at, note;
  std::optional<std::pair<std::string, std::int64_t>> profile;  // name, version
  std::string key_id;
  std::int64_t validation_job_id = 0;  // release_gate; 0: none (null)
  std::string override_reason;         // release_gate; empty: none (null)
  std::map<std::string, ManifestFile> files;  // by export format ("dcm", ...)
};

// The entry of one export's bytes.
ManifestFile FileEntry(std::string file_name, std::string_view bytes);

nlohmann::json ManifestToJson(const ReleaseManifest& m);
// The bytes that are signed and served.
std::string CanonicalManifestBytes(const ReleaseManifest& m);
// Reads manifest bytes; kInvalidArgument naming the field for anything else.
Result<ReleaseManifest> ParseManifest(std::string_view bytes);

// The signing key of `key_id` from a JWKS ({"keys": [...]}) or a single JWK; its 32 bytes.
Result<std::string> PublicKeyFor(const nlohmann::json& jwks_or_jwk, const std::string& key_id);

// One downloaded file to check: its name (the base name, as saved) and bytes.
struct DownloadedFile {
  std::string name;
  std::string bytes;
};

// Verifies `manifest_bytes` against `signature_base64` and the key of its key_id in
// `keys`, then each file: the entry whose file_name is the file's name (else the one with
// its SHA-256) must have its size and SHA-256. The first failure is kInvalidArgument with a
// one-line reason; Ok returns the parsed manifest.
Result<ReleaseManifest> VerifyRelease(std::string_view manifest_bytes, std::string_view signature_base64,
                                      const nlohmann::json& keys, const std::vector<DownloadedFile>& files);

}  // namespace hevcal::signing

#endif  // HEVCAL_SERVER_SIGNING_RELEASE_MANIFEST_H_
