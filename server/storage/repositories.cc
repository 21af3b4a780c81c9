#include "server/storage/repositories.h"

namespace hevcal::storage {

const VersionedRepository& MapRepository() {
  static const VersionedRepository repository("maps", /*has_kind=*/true);
  return repository;
}

const VersionedRepository& VehicleRepository() {
  static const VersionedRepository repository("vehicles", /*has_kind=*/false);
  return repository;
}

const VersionedRepository& CycleRepository() {
  static const VersionedRepository repository("cycles", /*has_kind=*/false);
  return repository;
}

const VersionedRepository& LabelProfileRepository() {
  static const VersionedRepository repository("label_profiles", /*has_kind=*/false);
  return repository;
}


const VersionedRepository& TestRunRepository() {
  static const VersionedRepository repository("testruns", /*has_kind=*/false);
  return repository;
}

Status RecordTestRunFile(Database& db, std::string_view name, std::int64_t version, const TestRunFile& file) {
  HEVCAL_ASSIGN_OR_RETURN(Statement insert,
                          db.Prepare("INSERT OR IGNORE INTO testrun_files (name, version, file_name, sha256, bytes) "
                                     "VALUES (?1, ?2, ?3, ?4, ?5)"));
  insert.BindAll(name, version, file.file_name, file.sha256);
  insert.BindBlob(5, file.bytes);
  return insert.Run();
}

Result<TestRunFile> GetTestRunFile(Database& db, std::string_view name, std::int64_t version) {
  HEVCAL_ASSIGN_OR_RETURN(Statement select,
                          db.Prepare("SELECT file_name, sha256, bytes FROM testrun_files WHERE name = ?1 AND version = ?2"));
  select.BindAll(name, version);
  HEVCAL_ASSIGN_OR_RETURN(const bool row, select.Step());
  if (!row) {
    return Status::NotFound("test run '" + std::string(name) + "' version " + std::to_string(version) + " has no file");
  }
  return TestRunFile{select.ColumnString(0), select.ColumnString(1), select.ColumnString(2)};
}

bool IsMapKind(std::string_view kind) {
  for (const auto k : kMapKinds) {
    if (k == kind) return true;
  }
  return false;
}

Status RecordVehicleMaps(Database& db, std::string_view vehicle_name,
                         std::int64_t vehicle_version, const std::vector<MapRef>& maps) {
  for (const MapRef& ref : maps) {
    HEVCAL_ASSIGN_OR_RETURN(
        Statement insert,
        db.Prepare("INSERT OR IGNORE INTO vehicle_maps "
                   "(vehicle_name, vehicle_version, kind, map_name, map_version) "
                   "VALUES (?1, ?2, ?3, ?4, ?5)"));
    insert.BindAll(vehicle_name, vehicle_version, ref.kind, ref.name, ref.version);
    Status status = insert.Run();
    if (status.code() == StatusCode::kFailedPrecondition) {
      return Status::FieldError("/" + ref.kind, ref.kind + " map '" + ref.name + "' version " +
                                                    std::to_string(ref.version) + " not found");
    }
    HEVCAL_RETURN_IF_ERROR(status);
  }
  return Status::Ok();
}

Result<std::vector<MapRef>> VehicleMaps(Database& db, std::string_view vehicle_name,
                                        std::int64_t vehicle_version) {
  HEVCAL_ASSIGN_OR_RETURN(Statement select,
                          db.Prepare("SELECT kind, map_name, map_version FROM vehicle_maps "
                                     "WHERE vehicle_name = ?1 AND vehicle_version = ?2 "
                                     "ORDER BY kind"));
  select.BindAll(vehicle_name, vehicle_version);
  std::vector<MapRef> refs;
  while (true) {
    HEVCAL_ASSIGN_OR_RETURN(const bool row, select.Step());
    if (!row) break;
    refs.push_back({select.ColumnString(0), select.ColumnString(1), select.ColumnInt(2)});
  }
  return refs;
}

Status RecordMapSource(Database& db, std::string_view kind, std::string_view name, std::int64_t version,
                       std::string_view source) {
  HEVCAL_ASSIGN_OR_RETURN(Statement insert,
                          db.Prepare("INSERT OR IGNORE INTO map_sources (kind, name, version, source) "
                                     "VALUES (?1, ?2, ?3, ?4)"));
  insert.BindAll(kind, name, version, source);
  return insert.Run();
}

Result<std::vector<MapVersionUse>> MapVersionUses(Database& db, std::string_view kind) {
  // One row per (version, vehicle) with the version's source; a version no vehicle pins has one row.
  HEVCAL_ASSIGN_OR_RETURN(
      Statement select,
      db.Prepare("SELECT m.name, m.version, s.source, u.vehicle_name, u.vehicle_version FROM maps m "
                 "LEFT JOIN map_sources s ON s.kind = m.kind AND s.name = m.name AND s.version = m.version "
                 "LEFT JOIN vehicle_maps u ON u.kind = m.kind AND u.map_name = m.name AND u.map_version = m.version "
                 "WHERE m.kind = ?1 "
                 "ORDER BY m.name, m.version, u.vehicle_name, u.vehicle_version"));
  select.BindAll(kind);
  std::vector<MapVersionUse> uses;
  while (true) {
    HEVCAL_ASSIGN_OR_RETURN(const bool row, select.Step());
    if (!row) break;
    const std::string name = select.ColumnString(0);
    const std::int64_t version = select.ColumnInt(1);
    if (uses.empty() || uses.back().name != name || uses.back().version != version) {
      uses.push_back({name, version, select.ColumnIsNull(2) ? std::string() : select.ColumnString(2), {}});
    }
    if (!select.ColumnIsNull(3)) uses.back().vehicles.emplace_back(select.ColumnString(3), select.ColumnInt(4));
  }
  return uses;
}

}  // namespace hevcal::storage
