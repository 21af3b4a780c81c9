// Calibration versions (table `calibrations`, migrations/0002): immutable numbered
// versions of a named calibration, each with the SHA-256 of its canonical content, the
// versions it was made from (`source`), the job that made it, and a state: draft, then
// released (once, by a releaser, with a note). The database refuses any other change
// (triggers in 0002).
//
// PutCalibration() of content already stored under the name returns that version
// (created = false); other content becomes latest + 1, a draft.
//
// Free functions over a Database; thread-compatible.
#ifndef HEVCAL_SERVER_STORAGE_CALIBRATION_REPOSITORY_H_
#define HEVCAL_SERVER_STORAGE_CALIBRATION_REPOSITORY_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"
#include "server/storage/database.h"

namespace hevcal::storage {

struct CalibrationInfo {
  std::string name;
  std::int64_t version = 0;
  std::string sha256;
  std::string state;   // draft | released
  std::string source;  // JSON text
  std::int64_t job_id = 0;  // 0 when uploaded
  std::string note;
  std::string created_by;
  std::string created_at;
  std::string released_by;  // empty while a draft
  std::string released_at;
  std::string release_note;

  bool released() const { return state == "released"; }
};

struct CalibrationRecord {
  CalibrationInfo info;
  std::string content;  // canonical calibration JSON
};

struct CalibrationPut {
  CalibrationInfo info;
  bool created = false;
};

struct NewCalibration {
  std::string name;
  std::string content;      // canonical JSON
  std::string source;       // JSON text
  std::int64_t job_id = 0;  // 0: none
  std::string note;
  std::string created_by;
};
// Runs its own write transaction unless `db` is inside one.
Result<CalibrationPut> PutCalibration(Database& db, const NewCalibration& calibration);

// kNotFound when absent.
Result<CalibrationRecord> GetCalibration(Database& db, std::string_view name, std::int64_t version);
Result<CalibrationInfo> GetCalibrationInfo(Database& db, std::string_view name, std::int64_t version);
Result<CalibrationInfo> LatestCalibrationInfo(Database& db, std::string_view name);
// The newest released version; kNotFound when none is released.
Result<CalibrationInfo> LatestReleasedCalibrationInfo(Database& db, std::string_view name);
// Oldest first; kNotFound when the name has no versions.
Result<std::vector<CalibrationInfo>> CalibrationVersions(Database& db, std::string_view name);

struct CalibrationName {
  std::string name;
  std::int64_t latest_version = 0;
  std::int64_t released_version = 0;  // 0: none released
  std::string updated_at;             // the latest version's created_at
  // The latest version's overview: its state, its source (JSON text: the vehicle and maps
  // it came from), and whether its schedule is SOC-dependent (3-D).
  std::string latest_state;
  std::string latest_source;
  bool soc_dependent = false;
};
Result<std::vector<CalibrationName>> ListCalibrations(Database& db);

// draft -> released. kNotFound, or kFailedPrecondition when it is released already. Runs
// its own write transaction unless `db` is inside one.
Result<CalibrationInfo> ReleaseCalibration(Database& db, std::string_view name, std::int64_t version,
                                           std::string_view released_by, std::string_view note);

// What a release was signed with (table `calibration_releases`, migrations/0003): the label
// profile of its exports and the signed manifest, and what the release gate saw (0006): the
// passed validation it relied on, or the releaser's reason to release without one. Written
// with the release, never changed.
struct ReleaseRecord {
  std::string name;
  std::int64_t version = 0;
  std::string profile_name;         // empty: the built-in default profile
  std::int64_t profile_version = 0;  // 0 with an empty profile_name
  std::string key_id;
  std::string manifest;   // the exact bytes the signature signs
  std::string signature;  // base64 of the 64 Ed25519 bytes
  std::int64_t validation_job_id = 0;  // the latest validation at release (0: none)
  std::string override_reason;         // empty: released on a passed validation
};
// Inside the release's write transaction. kFailedPrecondition when the version is not
// released or the profile version does not exist; kAlreadyExists when it has a record.
Status PutReleaseRecord(Database& db, const ReleaseRecord& record);
// kNotFound when the version has none (a draft, or released before signing existed).
Result<ReleaseRecord> GetReleaseRecord(Database& db, std::string_view name, std::int64_t version);

}  // namespace hevcal::storage

#endif  // HEVCAL_SERVER_STORAGE_CALIBRATION_REPOSITORY_H_
