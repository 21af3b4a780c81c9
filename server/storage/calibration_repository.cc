#include "server/storage/calibration_repository.h"

#include "core/limits.h"
#include "server/storage/versioned_repository.h"
#include "server/util/sha256.h"

namespace hevcal::storage {
namespace {

constexpr std::string_view kInfoColumns =
    "name, version, sha256, state, source, coalesce(job_id, 0), coalesce(note, ''), created_by, created_at, "
    "coalesce(released_by, ''), coalesce(released_at, ''), coalesce(release_note, '')";

CalibrationInfo ReadInfo(const Statement& row) {
  CalibrationInfo info;
  info.name = row.ColumnString(0);
  info.version = row.ColumnInt(1);
  info.sha256 = row.ColumnString(2);
  info.state = row.ColumnString(3);
  info.source = row.ColumnString(4);
  info.job_id = row.ColumnInt(5);
  info.note = row.ColumnString(6);
  info.created_by = row.ColumnString(7);
  info.created_at = row.ColumnString(8);
  info.released_by = row.ColumnString(9);
  info.released_at = row.ColumnString(10);
  info.release_note = row.ColumnString(11);
  return info;
}

Status NotFound(std::string_view name, std::int64_t version) {
  std::string what = "calibration '" + std::string(name) + "'";
  if (version > 0) what += " version " + std::to_string(version);
  return Status::NotFound(what + " not found");
}

Result<CalibrationInfo> SelectInfo(Database& db, const std::string& where, std::string_view name,
                                   std::int64_t version) {
  HEVCAL_ASSIGN_OR_RETURN(Statement select, db.Prepare("SELECT " + std::string(kInfoColumns) +
                                                       " FROM calibrations WHERE " + where));
  select.Bind(1, name);
  if (version > 0) select.Bind(2, version);
  HEVCAL_ASSIGN_OR_RETURN(const bool row, select.Step());
  if (!row) return NotFound(name, version);
  return ReadInfo(select);
}

Result<CalibrationPut> PutInTransaction(Database& db, const NewCalibration& c) {
  HEVCAL_RETURN_IF_ERROR(ValidateResourceName(c.name));
  const std::string sha256 = util::Sha256Hex(c.content);
  {
    HEVCAL_ASSIGN_OR_RETURN(Statement find,
                            db.Prepare("SELECT " + std::string(kInfoColumns) +
                                       " FROM calibrations WHERE name = ?1 AND sha256 = ?2"));
    find.BindAll(c.name, sha256);
    HEVCAL_ASSIGN_OR_RETURN(const bool found, find.Step());
    if (found) return CalibrationPut{ReadInfo(find), false};
  }
  std::int64_t latest = 0;
  {
    HEVCAL_ASSIGN_OR_RETURN(Statement max,
                            db.Prepare("SELECT coalesce(max(version), 0) FROM calibrations WHERE name = ?1"));
    max.Bind(1, c.name);
    HEVCAL_ASSIGN_OR_RETURN(const bool row, max.Step());
    if (row) latest = max.ColumnInt(0);
  }
  CalibrationInfo info;
  info.name = c.name;
  info.version = latest + 1;
  info.sha256 = sha256;
  info.state = "draft";
  info.source = c.source.empty() ? "{}" : c.source;
  info.job_id = c.job_id;
  info.note = c.note;
  info.created_by = c.created_by;
  info.created_at = db.clock().NowRfc3339();
  HEVCAL_ASSIGN_OR_RETURN(
      Statement insert,
      db.Prepare("INSERT INTO calibrations (name, version, sha256, content, source, state, job_id, note, "
                 "created_by, created_at) VALUES (?1, ?2, ?3, ?4, ?5, 'draft', nullif(?6, 0), nullif(?7, ''), ?8, ?9)"));
  insert.BindAll(info.name, info.version, info.sha256, c.content, info.source, info.job_id, info.note,
                 info.created_by, info.created_at);
  HEVCAL_RETURN_IF_ERROR(insert.Run());
  return CalibrationPut{std::move(info), true};
}

}  // namespace

Result<CalibrationPut> PutCalibration(Database& db, const NewCalibration& calibration) {
  HEVCAL_RETURN_IF_ERROR(CheckLimit("/", &Limits::document_bytes,
                                    static_cast<double>(calibration.content.size() + calibration.source.size())));
  if (db.InTransaction()) return PutInTransaction(db, calibration);
  HEVCAL_ASSIGN_OR_RETURN(Transaction transaction, Transaction::Begin(db));
  HEVCAL_ASSIGN_OR_RETURN(CalibrationPut put, PutInTransaction(db, calibration));
  HEVCAL_RETURN_IF_ERROR(transaction.Commit());
  return put;
}

Result<CalibrationRecord> GetCalibration(Database& db, std::string_view name, std::int64_t version) {
  if (version < 1) return NotFound(name, version);
  HEVCAL_ASSIGN_OR_RETURN(Statement select,
                          db.Prepare("SELECT " + std::string(kInfoColumns) +
                                     ", content FROM calibrations WHERE name = ?1 AND version = ?2"));
  select.BindAll(name, version);
  HEVCAL_ASSIGN_OR_RETURN(const bool row, select.Step());
  if (!row) return NotFound(name, version);
  CalibrationRecord record;
  record.info = ReadInfo(select);
  record.content = select.ColumnString(12);
  return record;
}

Result<CalibrationInfo> GetCalibrationInfo(Database& db, std::string_view name, std::int64_t version) {
  if (version < 1) return NotFound(name, version);
  return SelectInfo(db, "name = ?1 AND version = ?2", name, version);
}

Result<CalibrationInfo> LatestCalibrationInfo(Database& db, std::string_view name) {
  return SelectInfo(db, "name = ?1 ORDER BY version DESC LIMIT 1", name, 0);
}

Result<CalibrationInfo> LatestReleasedCalibrationInfo(Database& db, std::string_view name) {
  auto info = SelectInfo(db, "name = ?1 AND state = 'released' ORDER BY version DESC LIMIT 1", name, 0);
  if (!info.ok() && info.status().code() == StatusCode::kNotFound) {
    return Status::NotFound("calibration '" + std::string(name) + "' has no released version");
  }
  return info;
}

Result<std::vector<CalibrationInfo>> CalibrationVersions(Database& db, std::string_view name) {
  HEVCAL_ASSIGN_OR_RETURN(Statement select, db.Prepare("SELECT " + std::string(kInfoColumns) +
                                                       " FROM calibrations WHERE name = ?1 ORDER BY version"));
  select.Bind(1, name);
  std::vector<CalibrationInfo> versions;
  while (true) {
    HEVCAL_ASSIGN_OR_RETURN(const bool row, select.Step());
    if (!row) break;
    versions.push_back(ReadInfo(select));
  }
  if (versions.empty()) return NotFound(name, 0);
  return versions;
}

Result<std::vector<CalibrationName>> ListCalibrations(Database& db) {
  HEVCAL_ASSIGN_OR_RETURN(
      Statement select,
      db.Prepare("SELECT c.name, c.version, "
                 "coalesce((SELECT max(r.version) FROM calibrations r WHERE r.name = c.name AND r.state = 'released'), 0), "
                 "c.created_at, c.state, c.source, "
                 "coalesce(json_extract(c.content, '$.schedule.soc_dependent'), 0) FROM calibrations c "
                 "JOIN (SELECT name, max(version) AS v FROM calibrations GROUP BY name) l "
                 "ON c.name = l.name AND c.version = l.v ORDER BY c.name"));
  std::vector<CalibrationName> names;
  while (true) {
    HEVCAL_ASSIGN_OR_RETURN(const bool row, select.Step());
    if (!row) break;
    names.push_back({select.ColumnString(0), select.ColumnInt(1), select.ColumnInt(2), select.ColumnString(3),
                     select.ColumnString(4), select.ColumnString(5), select.ColumnInt(6) != 0});
  }
  return names;
}

Result<CalibrationInfo> ReleaseCalibration(Database& db, std::string_view name, std::int64_t version,
                                           std::string_view released_by, std::string_view note) {
  if (!db.InTransaction()) {
    HEVCAL_ASSIGN_OR_RETURN(Transaction transaction, Transaction::Begin(db));
    HEVCAL_ASSIGN_OR_RETURN(CalibrationInfo info, ReleaseCalibration(db, name, version, released_by, note));
    HEVCAL_RETURN_IF_ERROR(transaction.Commit());
    return info;
  }
  HEVCAL_ASSIGN_OR_RETURN(CalibrationInfo info, GetCalibrationInfo(db, name, version));
  if (info.released()) {
    return Status::FailedPrecondition("calibration '" + std::string(name) + "' version " + std::to_string(version) +
                                      " was released already (" + info.released_at + " by " + info.released_by + ")");
  }
  info.state = "released";
  info.released_by = std::string(released_by);
  info.released_at = db.clock().NowRfc3339();
  info.release_note = std::string(note);
  HEVCAL_ASSIGN_OR_RETURN(Statement update,
                          db.Prepare("UPDATE calibrations SET state = 'released', released_by = ?3, released_at = ?4, "
                                     "release_note = ?5 WHERE name = ?1 AND version = ?2 AND state = 'draft'"));
  update.BindAll(name, version, info.released_by, info.released_at, info.release_note);
  HEVCAL_RETURN_IF_ERROR(update.Run());
  return info;
}

Status PutReleaseRecord(Database& db, const ReleaseRecord& r) {
  HEVCAL_ASSIGN_OR_RETURN(const CalibrationInfo info, GetCalibrationInfo(db, r.name, r.version));
  if (!info.released()) {
    return Status::FailedPrecondition("calibration '" + r.name + "' version " + std::to_string(r.version) +
                                      " is not released; only a release is signed");
  }
  if (GetReleaseRecord(db, r.name, r.version).ok()) {
    return Status::AlreadyExists("calibration '" + r.name + "' version " + std::to_string(r.version) +
                                 " has a signed manifest already");
  }
  HEVCAL_ASSIGN_OR_RETURN(Statement insert,
                          db.Prepare("INSERT INTO calibration_releases (name, version, profile_name, profile_version, "
                                     "key_id, manifest, signature, validation_job_id, override_reason) "
                                     "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)"));
  insert.Bind(1, r.name).Bind(2, r.version);
  if (r.profile_name.empty()) {
    insert.BindNull(3).BindNull(4);
  } else {
    insert.Bind(3, r.profile_name).Bind(4, r.profile_version);
  }
  insert.Bind(5, r.key_id).Bind(6, r.manifest).Bind(7, r.signature);
  if (r.validation_job_id > 0) {
    insert.Bind(8, r.validation_job_id);
  } else {
    insert.BindNull(8);
  }
  if (r.override_reason.empty()) {
    insert.BindNull(9);
  } else {
    insert.Bind(9, r.override_reason);
  }
  Status status = insert.Run();
  if (status.code() == StatusCode::kFailedPrecondition && !r.profile_name.empty()) {
    return Status::FailedPrecondition("label profile '" + r.profile_name + "' version " +
                                      std::to_string(r.profile_version) + " not found");
  }
  return status;
}

Result<ReleaseRecord> GetReleaseRecord(Database& db, std::string_view name, std::int64_t version) {
  HEVCAL_ASSIGN_OR_RETURN(Statement select,
                          db.Prepare("SELECT coalesce(profile_name, ''), coalesce(profile_version, 0), key_id, "
                                     "manifest, signature, coalesce(validation_job_id, 0), coalesce(override_reason, '') "
                                     "FROM calibration_releases WHERE name = ?1 AND version = ?2"));
  select.BindAll(name, version);
  HEVCAL_ASSIGN_OR_RETURN(const bool row, select.Step());
  if (!row) {
    return Status::NotFound("calibration '" + std::string(name) + "' version " + std::to_string(version) +
                            " has no signed manifest (not released, or released before releases were signed)");
  }
  ReleaseRecord r;
  r.name = std::string(name);
  r.version = version;
  r.profile_name = select.ColumnString(0);
  r.profile_version = select.ColumnInt(1);
  r.key_id = select.ColumnString(2);
  r.manifest = select.ColumnString(3);
  r.signature = select.ColumnString(4);
  r.validation_job_id = select.ColumnInt(5);
  r.override_reason = select.ColumnString(6);
  return r;
}

}  // namespace hevcal::storage
