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

Result<std::vector<ValidationOverview>> LatestValidationOverviews(Database& db) {
  HEVCAL_ASSIGN_OR_RETURN(
      Statement select,
      db.Prepare("SELECT v.name, v.version, v.job_id, v.passed, v.vehicle_mismatch IS NULL, "
                 "json_array_length(v.report, '$.cases'), "
                 "(SELECT count(*) FROM json_each(v.report, '$.cases') c "
                 " WHERE json_extract(c.value, '$.passed') = 0), "
                 "v.created_at, "
                 "(SELECT json_group_array(json_object('cycle', json_extract(c.value, '$.cycle'), "
                 "   'initial_soc_pct', json_extract(c.value, '$.initial_soc_pct'), "
                 "   'gap_to_dp_pct', json_extract(c.value, '$.gap_to_dp_pct'))) "
                 " FROM json_each(v.report, '$.cases') c WHERE json_extract(c.value, '$.gap_to_dp_pct') IS NOT NULL) "
                 "FROM calibration_validations v "
                 "WHERE v.job_id = (SELECT max(w.job_id) FROM calibration_validations w "
                 "                  WHERE w.name = v.name AND w.version = v.version) "
                 "ORDER BY v.name, v.version"));
  std::vector<ValidationOverview> overviews;
  while (true) {
    HEVCAL_ASSIGN_OR_RETURN(const bool row, select.Step());
    if (!row) break;
    ValidationOverview o;
    o.name = select.ColumnString(0);
    o.version = select.ColumnInt(1);
    o.job_id = select.ColumnInt(2);
    o.passed = select.ColumnInt(3) != 0;
    o.own_vehicle = select.ColumnInt(4) != 0;
    o.cases = select.ColumnInt(5);
    o.failed_cases = select.ColumnInt(6);
    o.created_at = select.ColumnString(7);
    o.gaps = select.ColumnIsNull(8) ? "[]" : select.ColumnString(8);
    overviews.push_back(std::move(o));
  }
  return overviews;
}

}  // namespace hevcal::storage
