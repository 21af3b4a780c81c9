#include "server/signing/release_signer.h"

namespace hevcal::signing {

Result<SignedRelease> SignRelease(const exports::CalibrationExport& c, const exports::ExportOptions& options,
                                  const std::optional<std::pair<std::string, std::int64_t>>& profile_ref,
                                  const KeyStore& keys) {
  if (!c.release.released()) {
    return Status::FailedPrecondition("only a released version is signed ('" + c.name + "' version " +
                                      std::to_string(c.version) + " is " + c.release.state + ")");
  }
  SignedRelease out;
  ReleaseManifest& m = out.manifest;
  m.calibration = c.name;
  m.version = c.version;
  m.state = c.release.state;
  m.released_by = c.release.released_by;
  m.released_at = c.release.released_at;
  m.note = c.release.release_note;
  m.validation_job_id = c.release.validation_job_id;
  m.override_reason = c.release.override_reason;
  m.profile = profile_ref;
  m.key_id = keys.active().kid;
  for (exports::ExportFormat format : exports::kAllExportFormats) {
    HEVCAL_ASSIGN_OR_RETURN(std::string bytes, exports::Export(c, format, options));
    std::string name = exports::FileName(c.name, c.version, format);
    m.files[std::string(exports::ExportFormatName(format))] = FileEntry(name, bytes);
    out.files[name] = std::move(bytes);
  }
  out.manifest_bytes = CanonicalManifestBytes(m);
  HEVCAL_ASSIGN_OR_RETURN(const std::string signature, keys.Sign(out.manifest_bytes));
  out.signature_base64 = Base64(signature);
  return out;
}

}  // namespace hevcal::signing
