// The service layer's document service, between the entry points (server/api, server/jobs,
// server/cli) and storage, the codecs and the core: it stores the versioned documents
// (maps, vehicles, cycles, calibrations), resolves a request's references to stored
// versions, and hands out stored versions as immutable domain objects (versions.h), each
// decoded once per process and cached by (kind, name, version), since versions never
// change. It also owns the caches of stored bytes (GET .../versions/{v}) and of export
// bytes (downloads), and counts the decodes per kind (hevcal_documents_decoded_total).
//
// Storing: canonical content is the codec's FromJson -> ToJson round trip (defaults filled
// in, converted units rounded to 12 significant digits), dumped as compact JSON with sorted
// keys; its SHA-256 identifies the content. A stored vehicle holds its maps as pinned
// references {"name", "version"}: inline maps in an upload are stored as map versions first
// (in the same transaction), a reference without a version pins the latest. Nothing is
// stored when any part fails validation. `hevcal import`, `hevcal seed` and the HTTP
// uploads all store through here, so a document stored one way is byte-for-byte the one
// stored the other way.
//
// Resolving (at job submit): references are "name" | {"name", "version"} (codec/reference_json.h);
// a version absent or "latest" becomes the latest number, "released" (calibrations) the
// newest released one. A composite cycle (eec, eec2) resolves every stored cycle it is built
// from to its latest version. A reference to something not stored is a field error at the
// reference's pointer ("/cycle: composite 'eec' needs the stored cycle 'hwfet', which does
// not exist; upload it with POST /api/v1/cycles/hwfet").
//
// Every call takes the caller's Database (a handler's or a worker's connection).
// Thread-safe.
#ifndef HEVCAL_SERVER_SERVICE_CATALOG_H_
#define HEVCAL_SERVER_SERVICE_CATALOG_H_

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/composite_cycle.h"
#include "core/status.h"
#include "server/codec/reference_json.h"
#include "server/service/content_cache.h"
#include "server/service/decoded_cache.h"
#include "server/service/export_cache.h"
#include "server/service/versions.h"
#include "server/storage/calibration_repository.h"
#include "server/storage/database.h"
#include "server/storage/versioned_repository.h"
#include "server/testcell/testrun.h"

namespace hevcal::service {

struct CatalogOptions {
  std::size_t content_cache_bytes = 64u << 20;  // stored bytes kept for GET .../versions/{v}
  std::size_t decoded_entries = 1024;           // decoded versions kept per kind
};

// An uploaded test-run file with its meta JSON (an object).
struct TestRunUpload {
  std::string file_name;  // for messages and the stored record ("run.csv")
  std::string bytes;
  Json meta;
};

class Catalog {
 public:
  explicit Catalog(CatalogOptions options = {});
  Catalog(const Catalog&) = delete;
  Catalog& operator=(const Catalog&) = delete;

  // --- Storing ---------------------------------------------------------------------------
  // Each runs its own write transaction unless `db` is already inside one. `name`, when not
  // empty, must equal the body's "name" (which it fills in when absent).
  // `source` says where the content came from (migrations/0007: "JSON upload", "contract
  // JSON json/maps/x.json, hevcal import ..."); recorded with the version unless it has one.
  Result<storage::PutOutcome> StoreMap(storage::Database& db, std::string_view kind, std::string_view name,
                                       const Json& body, std::string_view created_by, std::string_view source = "");
  Result<storage::PutOutcome> StoreVehicle(storage::Database& db, std::string_view name, const Json& body,
                                           std::string_view created_by);
  Result<storage::PutOutcome> StoreCycle(storage::Database& db, std::string_view name, const Json& body,
                                         std::string_view created_by);
  // A cycle from its text: JSON, CSV (time_s,speed_mps|kph|mph) or EPA text.
  Result<storage::PutOutcome> StoreCycleText(storage::Database& db, std::string_view name, std::string_view text,
                                             std::string_view created_by);
  // A measured test-cell run (issue 14) from its file and meta (testcell/testrun_meta.h):
  // the meta's vehicle (required), calibration (optional) and cycle (required: a stored
  // cycle or a composite) are resolved to stored versions, the file is decoded and its
  // measured metrics computed; any error stores nothing. Errors: the meta's at
  // "/meta/...", the file's at "/file" ("run.csv: line 12, channel 'VehSpd' (speed): ...").
  // Content: {"name", "vehicle", "calibration", "cycle" (resolved), "file": {"name",
  // "format", "sha256", "bytes"}, "channels", "meta", "measured"} (testcell/testrun.h).
  Result<storage::PutOutcome> StoreTestRun(storage::Database& db, std::string_view name, const TestRunUpload& upload,
                                           std::string_view created_by);
  // A label profile (codec/label_profile_json.h); the name "default" is the built-in
  // profile's and cannot be stored.
  Result<storage::PutOutcome> StoreLabelProfile(storage::Database& db, std::string_view name, const Json& body,
                                                std::string_view created_by);
  // A calibration version (content: its canonical JSON document).
  Result<storage::CalibrationPut> StoreCalibration(storage::Database& db, const storage::NewCalibration& calibration);

  // --- Decoded versions (cached) ---------------------------------------------------------
  // kNotFound when absent.
  Result<std::shared_ptr<const MapVersion>> Map(storage::Database& db, codec::MapKind kind, std::string_view name,
                                                std::int64_t version);
  Result<std::shared_ptr<const VehicleVersion>> Vehicle(storage::Database& db, std::string_view name,
                                                        std::int64_t version);
  Result<std::shared_ptr<const CycleVersion>> Cycle(storage::Database& db, std::string_view name,
                                                    std::int64_t version);
  Result<std::shared_ptr<const CalibrationVersion>> Calibration(storage::Database& db, std::string_view name,
                                                                std::int64_t version);
  Result<std::shared_ptr<const TestRunVersion>> TestRun(storage::Database& db, std::string_view name,
                                                        std::int64_t version);
  // What testcell::EvaluateTestRun needs for a stored test run: its vehicle model, its
  // cycle laid out and its meta (no calibration: set one to simulate).
  Result<testcell::TestRunInputs> TestRunInputsFor(storage::Database& db, const TestRunVersion& run);
  // `version` 0: the latest (looked up, not cached under 0).
  Result<std::shared_ptr<const ProfileVersion>> LabelProfile(storage::Database& db, std::string_view name,
                                                             std::int64_t version);
  // A resolved cycle ready to run (plain or composite, laid out once and cached).
  Result<std::shared_ptr<const ReadyCycle>> Ready(storage::Database& db, const codec::ResolvedCycle& cycle);

  // --- Stored bytes (cached) -------------------------------------------------------------
  // A version's info and canonical content, for GET .../versions/{v} (no decoding).
  Result<std::shared_ptr<const storage::VersionRecord>> Content(storage::Database& db,
                                                               const storage::VersionedRepository& repository,
                                                               std::string_view kind, std::string_view name,
                                                               std::int64_t version);
  // The cached bytes only (no database), or nullptr.
  std::shared_ptr<const storage::VersionRecord> CachedContent(const storage::VersionedRepository& repository,
                                                              std::string_view kind, std::string_view name,
                                                              std::int64_t version) const {
    return contents_.Find(repository.table(), kind, name, version);
  }
  // A stored vehicle version with its map references replaced by the maps' content
  // (GET .../versions/{v}?resolve=true), from the decoded versions.
  Result<Json> ResolvedVehicleJson(storage::Database& db, std::string_view name, std::int64_t version);
  // Export and plot bytes of calibration versions.
  ExportCache& exports() { return exports_; }

  // --- Resolving references (job submit) ---------------------------------------------------
  // `pointer` locates the reference in the request ("/vehicle").
  Result<codec::ResolvedVersion> ResolveVehicle(storage::Database& db, const codec::VersionReference& reference,
                                                const std::string& pointer);
  Result<codec::ResolvedVersion> ResolveCalibration(storage::Database& db, const codec::VersionReference& reference,
                                                    const std::string& pointer);
  Result<codec::ResolvedCycle> ResolveCycle(storage::Database& db, const codec::VersionReference& reference,
                                            const std::string& pointer);
  // The vehicle a resolved calibration's source names (what it was generated for); a field
  // error at `pointer` with `missing_message` when it names none.
  Result<codec::VersionReference> SourceVehicle(storage::Database& db, const codec::ResolvedVersion& calibration,
                                                const std::string& pointer, const std::string& missing_message);
  // OK when `soc_pct` (percent) lies inside the vehicle's battery window; else a field error
  // at `pointer` naming the window. Reads the decoded vehicle (no rebuild).
  Status CheckSocInWindow(storage::Database& db, const codec::ResolvedVersion& vehicle, double soc_pct,
                          const std::string& pointer);

  // Decodes of stored documents of `kind` since start (each version once while cached).
  std::uint64_t decodes(DocumentKind kind) const;
  // Prometheus text: hevcal_documents_decoded_total{kind=...}.
  void AppendMetrics(std::string& out) const;

 private:
  Result<Json> ParseStored(DocumentKind kind, const storage::VersionRecord& record) const;

  ContentCache contents_;
  ExportCache exports_;
  DecodedCache<MapVersion> maps_;
  DecodedCache<VehicleVersion> vehicles_;
  DecodedCache<CycleVersion> cycles_;
  DecodedCache<CalibrationVersion> calibrations_;
  DecodedCache<ProfileVersion> profiles_;
  DecodedCache<ReadyCycle> ready_;
  DecodedCache<TestRunVersion> testruns_;
  mutable std::atomic<std::uint64_t> decodes_[std::size(kDocumentKinds)] = {};
};

// {"kind","name","version","sha256","created_by","created_at"} ("kind" only for maps).
Json VersionInfoJson(const storage::VersionInfo& info);

// The canonical JSON of a map of `kind` after full validation (codec and core factory):
// what StoreMap stores. `name`, when not empty, must equal the body's "name".
Result<Json> CanonicalMap(std::string_view kind, std::string_view name, const Json& body);
// The bytes that are stored and hashed.
std::string CanonicalBytes(const Json& canonical);

}  // namespace hevcal::service

#endif  // HEVCAL_SERVER_SERVICE_CATALOG_H_
