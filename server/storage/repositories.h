// The repositories of the versioned resources: one VersionedRepository per table, and the
// vehicle -> pinned map version references. Later resources (calibrations, runs) add their
// own repository header next to this one.
//
// The repository objects are immutable; safe to share across threads. Calls take a
// Database (thread-compatible).
#ifndef HEVCAL_SERVER_STORAGE_REPOSITORIES_H_
#define HEVCAL_SERVER_STORAGE_REPOSITORIES_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/status.h"
#include "server/storage/database.h"
#include "server/storage/versioned_repository.h"

namespace hevcal::storage {

// Maps, keyed by (kind, name) with kind in engine | motor | battery.
const VersionedRepository& MapRepository();
// Vehicles and cycles, keyed by name (pass an empty kind).
const VersionedRepository& VehicleRepository();
const VersionedRepository& CycleRepository();
// Label profiles (issue 15, migrations/0003), keyed by name.
const VersionedRepository& LabelProfileRepository();
// Measured test-cell runs, keyed by name; the uploaded file of each version beside it.
const VersionedRepository& TestRunRepository();

// True for "engine", "motor", "battery".
bool IsMapKind(std::string_view kind);
inline constexpr std::string_view kMapKinds[] = {"engine", "motor", "battery"};

struct MapRef {
  std::string kind;
  std::string name;
  std::int64_t version = 0;
};

// Records which map versions a stored vehicle version pins (inside the vehicle's write
// transaction). kFailedPrecondition when a map version does not exist.
Status RecordVehicleMaps(Database& db, std::string_view vehicle_name,
                         std::int64_t vehicle_version, const std::vector<MapRef>& maps);
Result<std::vector<MapRef>> VehicleMaps(Database& db, std::string_view vehicle_name,
                                        std::int64_t vehicle_version);

// Where a map version came from (migrations/0007), written with the version inside its
// write transaction; a version that has a source keeps its first one.
Status RecordMapSource(Database& db, std::string_view kind, std::string_view name, std::int64_t version,
                       std::string_view source);

// What the maps list says of each version of a kind: its source (empty when none was
// recorded) and the vehicle versions that pin it.
struct MapVersionUse {
  std::string name;
  std::int64_t version = 0;
  std::string source;
  std::vector<std::pair<std::string, std::int64_t>> vehicles;  // (name, version), sorted
};
// Every version of `kind`, by name and version.
Result<std::vector<MapVersionUse>> MapVersionUses(Database& db, std::string_view kind);

// The file a test-run version was decoded from (inside its write transaction; a version
// that already has its file keeps it).
struct TestRunFile {
  std::string file_name;
  std::string sha256;
  std::string bytes;
};
Status RecordTestRunFile(Database& db, std::string_view name, std::int64_t version, const TestRunFile& file);
// kNotFound when the version has no file.
Result<TestRunFile> GetTestRunFile(Database& db, std::string_view name, std::int64_t version);

}  // namespace hevcal::storage

#endif  // HEVCAL_SERVER_STORAGE_REPOSITORIES_H_
