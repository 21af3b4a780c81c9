#include "server/storage/validation_repository.h"

namespace hevcal::storage {
namespace {

constexpr std::string_view kColumns =
    "job_id, name, version, vehicle_name, vehicle_version, coalesce(vehicle_mismatch, ''), passed, report, params, "
    "created_by, created_at";

ValidationRecord ReadValidation(const Statement& row) {
  ValidationRecord v;
  v.job_id = row.ColumnInt(0);
  v.name = row.ColumnString(1);
  v.version = row.ColumnInt(2);
  v.vehicle_name = row.ColumnString(3);
  v.vehicle_version = row.ColumnInt(4);
  v.vehicle_mismatch = row.ColumnString(5);
  v.passed = row.ColumnInt(6) != 0;
  v.report = row.ColumnString(7);
  v.params = row.ColumnString(8);
  v.created_by = row.ColumnString(9);
  v.created_at = row.ColumnString(10);
  return v;
}

}  // namespace

Result<ValidationRecord> GetValidation(Database& db, std::int64_t job_id) {
  HEVCAL_ASSIGN_OR_RETURN(Statement select, db.Prepare("SELECT " + std::string(kColumns) +
                                                       " FROM calibration_validations WHERE job_id = ?1"));
  select.Bind(1, job_id);
  HEVCAL_ASSIGN_OR_RETURN(const bool row, select.Step());
  if (!row) return Status::NotFound("job " + std::to_string(job_id) + " stored no validation");
  return ReadValidation(select);
}

Result<ValidationRecord> PutValidation(Database& db, const ValidationRecord& v) {
  HEVCAL_ASSIGN_OR_RETURN(Transaction transaction, Transaction::Begin(db));
  auto existing = GetValidation(db, v.job_id);
  if (existing.ok() || existing.status().code() != StatusCode::kNotFound) return existing;
  HEVCAL_ASSIGN_OR_RETURN(
      Statement insert,
      db.Prepare("INSERT INTO calibration_validations (job_id, name, version, vehicle_name, vehicle_version, "
                 "vehicle_mismatch, passed, report, params, created_by, created_at) "
                 "VALUES (?1, ?2, ?3, ?4, ?5, NULLIF(?6, ''), ?7, ?8, ?9, ?10, ?11)"));
  insert.BindAll(v.job_id, v.name, v.version, v.vehicle_name, v.vehicle_version, v.vehicle_mismatch,
                 static_cast<std::int64_t>(v.passed ? 1 : 0), v.report, v.params, v.created_by,
                 db.clock().NowRfc3339());
  HEVCAL_RETURN_IF_ERROR(insert.Run());
  HEVCAL_ASSIGN_OR_RETURN(ValidationRecord stored, GetValidation(db, v.job_id));
  HEVCAL_RETURN_IF_ERROR(transaction.Commit());
  return stored;
}

Result<ValidationRecord> LatestValidation(Database& db, std::string_view name, std::int64_t version) {
  HEVCAL_ASSIGN_OR_RETURN(Statement select,
                          db.Prepare("SELECT " + std::string(kColumns) +
                                     " FROM calibration_validations WHERE name = ?1 AND version = ?2 "
                                     "ORDER BY job_id DESC LIMIT 1"));
  select.BindAll(name, version);
  HEVCAL_ASSIGN_OR_RETURN(const bool row, select.Step());
  if (!row) {
    return Status::NotFound("calibration '" + std::string(name) + "' version " + std::to_string(version) +
                            " has no validation");
  }
  return ReadValidation(select);
}

}  // namespace hevcal::storage
