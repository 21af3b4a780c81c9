// Validations of calibration versions (table `calibration_validations`, migrations/0006):
// the release gate's evidence. A validate job (server/jobs/validate_job.cc) writes one row
// when it finishes: the checklist report, whether it passed, the params it ran with and the
// vehicle it ran on. The newest row of a version is its latest validation
// (services::Releases gates the release on it). Rows never change (triggers in 0006).
//
// Free functions over a Database; thread-compatible.
#ifndef HEVCAL_SERVER_STORAGE_VALIDATION_REPOSITORY_H_
#define HEVCAL_SERVER_STORAGE_VALIDATION_REPOSITORY_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"
#include "server/storage/database.h"

namespace hevcal::storage {

struct ValidationRecord {
  std::int64_t job_id = 0;
  std::string name;  // the calibration
  std::int64_t version = 0;
  std::string vehicle_name;
  std::int64_t vehicle_version = 0;
  std::string vehicle_mismatch;  // empty: the calibration's own vehicle
  bool passed = false;
  std::string report;  // JSON text
  std::string params;  // JSON text
  std::string created_by;
  std::string created_at;  // set by PutValidation
};

// Stores the validation of job `record.job_id`; a job that has one already (an attempt cut
// short by a crash after storing it) keeps it, and that one is returned.
Result<ValidationRecord> PutValidation(Database& db, const ValidationRecord& record);
// The newest validation of a version; kNotFound when it has none.
Result<ValidationRecord> LatestValidation(Database& db, std::string_view name, std::int64_t version);
// The validation of a job; kNotFound when it has none.
Result<ValidationRecord> GetValidation(Database& db, std::int64_t job_id);

// What the calibrations list shows of a version's latest validation (issue 17): small, read
// from the stored report in SQL without decoding it.
struct ValidationOverview {
  std::string name;  // the calibration
  std::int64_t version = 0;
  std::int64_t job_id = 0;
  bool passed = false;
  bool own_vehicle = true;  // false: run on another vehicle (allow_other_vehicle)
  std::int64_t cases = 0;
  std::int64_t failed_cases = 0;
  std::string created_at;
  std::string gaps;  // JSON array [{"cycle","initial_soc_pct","gap_to_dp_pct"}] of the cases that recorded one
};
// The latest validation of every version that has one, by name and version.
Result<std::vector<ValidationOverview>> LatestValidationOverviews(Database& db);

}  // namespace hevcal::storage

#endif  // HEVCAL_SERVER_STORAGE_VALIDATION_REPOSITORY_H_
