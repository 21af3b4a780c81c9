// Releases and the exports of stored calibration versions through label profiles (issue 15).
//
// Release(): draft -> released with a note, the label profile the release's exports go
// through, and the signed manifest over every export format (server/signing/), all in one
// write transaction: a version is released with its manifest or not at all.
//
// The release gate (issue 12): a version is released only when its latest validation
// (a validate job, storage/validation_repository.h) passed on the calibration's own vehicle,
// or when the releaser gives an override reason. Otherwise kFailedPrecondition (409) with
// field issues: the first at "/validation" says why (no validation, a failed one, one on
// another vehicle), then one per failing check at "/validation/cases/{i}/checks/{j}" (the
// pointers of the version's "validation" object, GET .../versions/{v}). The release row
// records the validation it relied on and the override reason. The manifest's
// files are byte for byte what GET .../versions/{v}/export?format=F serves for the version
// without ?profile, because both build the export input with ExportInput() and the profile
// with ExportProfile().
//
// Export inputs carry the version's state and history from storage (CDFX SW-CS-HISTORY,
// the tidy csv's state row), so a draft's export bytes differ from the same version's bytes
// once released; callers that cache bytes must not serve a draft's after the release
// (server/api/calibration_routes.cc re-checks the state of cached draft entries).
//
// Thread-safe (the key store is read-only here; it is rotated by the CLI, not the server).
#ifndef HEVCAL_SERVER_SERVICE_RELEASES_H_
#define HEVCAL_SERVER_SERVICE_RELEASES_H_

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "core/status.h"
#include "server/codec/reference_json.h"
#include "server/export/calibration_export.h"
#include "server/service/catalog.h"
#include "server/signing/key_store.h"
#include "server/storage/calibration_repository.h"
#include "server/storage/database.h"
#include "server/storage/validation_repository.h"

namespace hevcal::service {

// The export input of a stored version: its decoded document, with the state and history of
// `info` (the same version's row, read when the bytes are built).
Result<exports::CalibrationExport> ExportInput(const CalibrationVersion& decoded, const storage::CalibrationInfo& info);

// OK when the release gate is open for the version (its latest validation, nullopt when it
// has none, passed on its own vehicle); else the kFailedPrecondition described above.
Status CheckReleaseGate(std::string_view name, std::int64_t version,
                        const std::optional<storage::ValidationRecord>& latest);

// The name that asks for the built-in default profile explicitly (?profile=default).
inline constexpr std::string_view kDefaultProfileName = "default";

// The label profile of an export of version `info`: `requested` (a stored profile, version 0
// = its latest; the name "default" = the built-in one) or, when nothing is requested, the
// profile the version was released with (the built-in one for drafts and for versions
// released before releases were signed). nullptr stands for the built-in default profile. A
// requested profile that is not stored is a field error at `pointer`.
Result<std::shared_ptr<const ProfileVersion>> ExportProfile(Catalog& catalog, storage::Database& db,
                                                            const storage::CalibrationInfo& info,
                                                            const std::optional<codec::VersionReference>& requested,
                                                            const std::string& pointer);

struct ReleaseOutcome {
  storage::CalibrationInfo info;   // released
  storage::ReleaseRecord record;  // the profile and the signed manifest
};

class Releases {
 public:
  Releases(Catalog* catalog, const signing::KeyStore* keys) : catalog_(catalog), keys_(keys) {}

  // `profile`: a stored label profile (version 0 = its latest, pinned at release), or
  // nullopt / "default" for the built-in one. `override_reason`: empty, or why the version
  // is released without a passed validation. kNotFound for no such version,
  // kFailedPrecondition when it is released already or the gate is closed (see above), a
  // field error at /profile when the profile is not stored or cannot hold the calibration's
  // values.
  Result<ReleaseOutcome> Release(storage::Database& db, std::string_view name, std::int64_t version,
                                 std::string_view released_by, std::string_view note,
                                 const std::optional<codec::VersionReference>& profile,
                                 std::string_view override_reason = {}) const;

  const signing::KeyStore& keys() const { return *keys_; }

 private:
  Catalog* catalog_;
  const signing::KeyStore* keys_;
};

}  // namespace hevcal::service

#endif  // HEVCAL_SERVER_SERVICE_RELEASES_H_
