// Signs a release: every export format of one released calibration version (through one
// label profile), their manifest (server/signing/release_manifest.h) and its signature by
// the key store's active key. This is what the release step calls; the files it returns are
// byte for byte what the export routes serve for that version.
//
// Free function; thread-safe as long as the key store is not rotated meanwhile.
#ifndef HEVCAL_SERVER_SIGNING_RELEASE_SIGNER_H_
#define HEVCAL_SERVER_SIGNING_RELEASE_SIGNER_H_

#include <map>
#include <optional>
#include <string>

#include "core/status.h"
#include "server/export/calibration_export.h"
#include "server/signing/key_store.h"
#include "server/signing/release_manifest.h"

namespace hevcal::signing {

struct SignedRelease {
  ReleaseManifest manifest;
  std::string manifest_bytes;                // canonical; what is signed and served
  std::string signature_base64;              // of the 64 signature bytes
  std::map<std::string, std::string> files;  // file name -> bytes, every format
};

// `calibration.release` must be a released state (who, when, note). `profile_ref` names
// the label profile's stored version (nullopt: the default profile).
Result<SignedRelease> SignRelease(const exports::CalibrationExport& calibration, const exports::ExportOptions& options,
                                  const std::optional<std::pair<std::string, std::int64_t>>& profile_ref,
                                  const KeyStore& keys);

}  // namespace hevcal::signing

#endif  // HEVCAL_SERVER_SIGNING_RELEASE_SIGNER_H_
