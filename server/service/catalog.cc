#include "server/service/catalog.h"

#include <algorithm>
#include <optional>
#include <vector>

#include "core/units.h"
#include "server/codec/json_parse.h"
#include "server/codec/json_reader.h"
#include "server/codec/label_profile_json.h"
#include "server/codec/model_json.h"
#include "server/storage/repositories.h"
#include "server/util/sha256.h"

namespace hevcal::service {
namespace {

using codec::MapKind;
using codec::ResolvedCycle;
using codec::ResolvedVersion;
using codec::VersionReference;

// Runs `fn` inside a write transaction, or inside the caller's when there is one.
template <typename Fn>
auto InWriteTransaction(storage::Database& db, Fn fn) -> decltype(fn()) {
  if (db.InTransaction()) return fn();
  HEVCAL_ASSIGN_OR_RETURN(storage::Transaction transaction, storage::Transaction::Begin(db));
  auto result = fn();
  if (!result.ok()) return result;
  HEVCAL_RETURN_IF_ERROR(transaction.Commit());
  return result;
}

// Cached lookups inside a transaction may read rows that are not committed yet (a map
// stored moments ago by the same upload); those must not be cached, since a rollback
// would leave a version in the cache that the database does not have.
template <typename T, typename Load>
Result<std::shared_ptr<const T>> Cached(DecodedCache<T>& cache, storage::Database& db, const std::string& key,
                                        Load load) {
  if (db.InTransaction()) {
    if (auto hit = cache.Find(key)) return hit;
    return load();
  }
  return cache.Get(key, load);
}

std::string Key(std::string_view a, std::string_view b, std::int64_t version) {
  std::string key(a);
  key.push_back('\n');
  key += b;
  key.push_back('\n');
  key += std::to_string(version);
  return key;
}

Status CheckName(std::string_view url_name, Json& body) {
  if (!body.is_object()) return Status::InvalidArgument("expected a JSON object");
  // Checked before anything reads it as a string (a map inline in a vehicle has no URL
  // name: `"name": 5` there threw instead of answering 400; the map_json fuzz target).
  if (const auto it = body.find("name"); it != body.end() && !it->is_string()) {
    return Status::FieldError("/name", "expected a string, got " + codec::JsonTypeName(*it));
  }
  if (url_name.empty()) return Status::Ok();
  const auto it = body.find("name");
  if (it == body.end()) {
    body["name"] = std::string(url_name);
    return Status::Ok();
  }
  if (!it->is_string() || it->get<std::string>() != url_name) {
    return Status::FieldError("/name", "must equal the name in the URL ('" + std::string(url_name) + "')");
  }
  return Status::Ok();
}

Result<MapKind> ParseKind(std::string_view kind) {
  const auto parsed = codec::ParseMapKind(kind);
  if (!parsed) return Status::NotFound("no map kind '" + std::string(kind) + "' (engine, motor, battery)");
  return *parsed;
}

constexpr std::string_view kVehicleMapKeys[] = {"engine", "motor", "battery"};

// "/" + key, spelled so that GCC 12's -Wrestrict false positive (PR 105329) stays quiet.
std::string PointerTo(std::string_view key) {
  std::string pointer(1, '/');
  pointer += key;
  return pointer;
}

// A map's spec from its JSON, validated by the core factory (a map that passes can be
// simulated).
Result<std::variant<EngineSpec, MotorSpec, BatterySpec>> DecodeMap(MapKind kind, const Json& j) {
  switch (kind) {
    case MapKind::kEngine: {
      HEVCAL_ASSIGN_OR_RETURN(EngineSpec spec, codec::EngineFromJson(j));
      HEVCAL_RETURN_IF_ERROR(EngineModel::Create(spec).status());
      return std::variant<EngineSpec, MotorSpec, BatterySpec>(std::move(spec));
    }
    case MapKind::kMotor: {
      HEVCAL_ASSIGN_OR_RETURN(MotorSpec spec, codec::MotorFromJson(j));
      HEVCAL_RETURN_IF_ERROR(MotorModel::Create(spec).status());
      return std::variant<EngineSpec, MotorSpec, BatterySpec>(std::move(spec));
    }
    case MapKind::kBattery: {
      HEVCAL_ASSIGN_OR_RETURN(BatterySpec spec, codec::BatteryFromJson(j));
      HEVCAL_RETURN_IF_ERROR(BatteryModel::Create(spec).status());
      return std::variant<EngineSpec, MotorSpec, BatterySpec>(std::move(spec));
    }
  }
  return Status::Internal("unknown map kind");
}

Json MapToJson(const std::variant<EngineSpec, MotorSpec, BatterySpec>& spec) {
  if (const auto* e = std::get_if<EngineSpec>(&spec)) return codec::EngineToJson(*e);
  if (const auto* m = std::get_if<MotorSpec>(&spec)) return codec::MotorToJson(*m);
  return codec::BatteryToJson(std::get<BatterySpec>(spec));
}

void SetMapSpec(const std::variant<EngineSpec, MotorSpec, BatterySpec>& spec, VehicleSpec& vehicle) {
  if (const auto* e = std::get_if<EngineSpec>(&spec)) vehicle.engine = *e;
  if (const auto* m = std::get_if<MotorSpec>(&spec)) vehicle.motor = *m;
  if (const auto* b = std::get_if<BatterySpec>(&spec)) vehicle.battery = *b;
}

// A missing stored version becomes a field error at `pointer`.
Status AsFieldError(const Status& status, const std::string& pointer) {
  if (status.code() == StatusCode::kNotFound) return Status::FieldError(pointer, status.message());
  return status;
}

ResolvedVersion Resolved(const storage::VersionInfo& info) { return {info.name, info.version, info.sha256}; }

}  // namespace

std::string_view DocumentKindName(DocumentKind kind) {
  switch (kind) {
    case DocumentKind::kEngine: return "engine";
    case DocumentKind::kMotor: return "motor";
    case DocumentKind::kBattery: return "battery";
    case DocumentKind::kVehicle: return "vehicle";
    case DocumentKind::kCycle: return "cycle";
    case DocumentKind::kCalibration: return "calibration";
    case DocumentKind::kTestRun: return "testrun";
    case DocumentKind::kLabelProfile: return "label_profile";
  }
  return "?";
}

DocumentKind MapDocumentKind(MapKind kind) {
  switch (kind) {
    case MapKind::kEngine: return DocumentKind::kEngine;
    case MapKind::kMotor: return DocumentKind::kMotor;
    case MapKind::kBattery: return DocumentKind::kBattery;
  }
  return DocumentKind::kEngine;
}

Json VehicleVersion::MapsJson() const {
  Json maps = Json::object();
  maps["engine"] = Json{{"name", engine.name}, {"version", engine.version}};
  maps["motor"] = Json{{"name", motor.name}, {"version", motor.version}};
  maps["battery"] = Json{{"name", battery.name}, {"version", battery.version}};
  return maps;
}

std::string CanonicalBytes(const Json& canonical) { return canonical.dump(); }

Result<Json> CanonicalMap(std::string_view kind, std::string_view name, const Json& input) {
  HEVCAL_ASSIGN_OR_RETURN(const MapKind map_kind, ParseKind(kind));
  Json body = input;
  HEVCAL_RETURN_IF_ERROR(CheckName(name, body));
  HEVCAL_RETURN_IF_ERROR(storage::ValidateResourceName(body.value("name", std::string())));
  HEVCAL_ASSIGN_OR_RETURN(const auto spec, DecodeMap(map_kind, body));
  return MapToJson(spec);
}

Json VersionInfoJson(const storage::VersionInfo& info) {
  Json j = Json::object();
  if (!info.kind.empty()) j["kind"] = info.kind;
  j["name"] = info.name;
  j["version"] = info.version;
  j["sha256"] = info.sha256;
  j["created_by"] = info.created_by;
  j["created_at"] = info.created_at;
  return j;
}

Catalog::Catalog(CatalogOptions options)
    : contents_(options.content_cache_bytes),
      maps_(options.decoded_entries),
      vehicles_(options.decoded_entries),
      cycles_(options.decoded_entries),
      calibrations_(options.decoded_entries),
      profiles_(options.decoded_entries),
      ready_(options.decoded_entries),
      testruns_(options.decoded_entries) {}

Result<Json> Catalog::ParseStored(DocumentKind kind, const storage::VersionRecord& record) const {
  decodes_[static_cast<std::size_t>(kind)].fetch_add(1, std::memory_order_relaxed);
  auto parsed = codec::ParseJson(record.content);
  if (!parsed.ok()) {
    return Status::DataLoss(std::string(DocumentKindName(kind)) + " '" + record.info.name + "' version " +
                            std::to_string(record.info.version) + " is unreadable: " + parsed.status().message());
  }
  return std::move(parsed).value();
}

std::uint64_t Catalog::decodes(DocumentKind kind) const {
  return decodes_[static_cast<std::size_t>(kind)].load(std::memory_order_relaxed);
}

void Catalog::AppendMetrics(std::string& out) const {
  out += "# HELP hevcal_documents_decoded_total Stored documents decoded since start (each version once while cached).\n"
         "# TYPE hevcal_documents_decoded_total counter\n";
  for (const DocumentKind kind : kDocumentKinds) {
    out += "hevcal_documents_decoded_total{kind=\"" + std::string(DocumentKindName(kind)) + "\"} " +
           std::to_string(decodes(kind)) + "\n";
  }
}

// --- Storing ----------------------------------------------------------------------------

Result<storage::PutOutcome> Catalog::StoreMap(storage::Database& db, std::string_view kind, std::string_view name,
                                              const Json& input, std::string_view created_by,
                                              std::string_view source) {
  HEVCAL_ASSIGN_OR_RETURN(const Json canonical, CanonicalMap(kind, name, input));
  const std::string stored_name = canonical.at("name").get<std::string>();
  return InWriteTransaction(db, [&]() -> Result<storage::PutOutcome> {
    HEVCAL_ASSIGN_OR_RETURN(storage::PutOutcome outcome,
                            storage::MapRepository().Put(db, kind, stored_name, CanonicalBytes(canonical), created_by));
    if (!source.empty()) {
      HEVCAL_RETURN_IF_ERROR(storage::RecordMapSource(db, kind, stored_name, outcome.info.version, source));
    }
    return outcome;
  });
}

Result<storage::PutOutcome> Catalog::StoreVehicle(storage::Database& db, std::string_view name, const Json& input,
                                                  std::string_view created_by) {
  Json body = input;
  HEVCAL_RETURN_IF_ERROR(CheckName(name, body));
  HEVCAL_RETURN_IF_ERROR(storage::ValidateResourceName(body.value("name", std::string())));
  const std::string vehicle_name = body.at("name").get<std::string>();
  return InWriteTransaction(db, [&]() -> Result<storage::PutOutcome> {
    // Inline maps become map versions; references are pinned to a version.
    std::vector<storage::MapRef> refs;
    for (const std::string_view key : kVehicleMapKeys) {
      const std::string pointer = PointerTo(key);
      auto it = body.find(std::string(key));
      if (it == body.end()) return Status::FieldError(pointer, "missing");
      if (!it->is_object()) return Status::FieldError(pointer, "expected an object (a map or {\"name\",\"version\"})");
      storage::MapRef ref;
      ref.kind = std::string(key);
      if (codec::IsMapReference(*it)) {
        const Json& ref_name = (*it)["name"];
        if (!ref_name.is_string()) return Status::FieldError(pointer + "/name", "expected a string");
        ref.name = ref_name.get<std::string>();
        if (it->contains("kind") && (*it)["kind"] != key) {
          return Status::FieldError(pointer + "/kind", "expected \"" + std::string(key) + "\"");
        }
        if (it->contains("version")) {
          const Json& v = (*it)["version"];
          if (!v.is_number_integer() || v.get<std::int64_t>() < 1) {
            return Status::FieldError(pointer + "/version", "expected a version number >= 1");
          }
          ref.version = v.get<std::int64_t>();
          auto found = storage::MapRepository().Get(db, key, ref.name, ref.version);
          if (!found.ok()) return found.status().Prefixed(pointer);
        } else {
          auto latest = storage::MapRepository().Latest(db, key, ref.name);
          if (!latest.ok()) return latest.status().Prefixed(pointer);
          ref.version = latest->info.version;
        }
      } else {
        auto stored = StoreMap(db, key, "", *it, created_by, "inline in vehicle '" + vehicle_name + "'");
        if (!stored.ok()) return stored.status().Prefixed(pointer);
        ref.name = stored->info.name;
        ref.version = stored->info.version;
      }
      *it = Json{{"name", ref.name}, {"version", ref.version}};
      refs.push_back(std::move(ref));
    }
    // Validate the whole vehicle with its pinned maps (decoded once, from the cache when
    // they were), then store the canonical form.
    const codec::MapSpecResolver resolver = [&](MapKind kind, const std::string& map_name, std::optional<int> version,
                                                VehicleSpec& spec) -> Status {
      HEVCAL_ASSIGN_OR_RETURN(const auto map, Map(db, kind, map_name, version.value_or(0)));
      SetMapSpec(map->spec, spec);
      return Status::Ok();
    };
    HEVCAL_ASSIGN_OR_RETURN(VehicleSpec spec, codec::VehicleFromJsonWithSpecs(body, resolver));
    HEVCAL_RETURN_IF_ERROR(hevcal::Vehicle::Create(spec).status());
    Json canonical = codec::VehicleToJson(spec);
    for (const storage::MapRef& ref : refs) {
      canonical[ref.kind] = Json{{"name", ref.name}, {"version", ref.version}};
    }
    HEVCAL_ASSIGN_OR_RETURN(storage::PutOutcome outcome,
                            storage::VehicleRepository().Put(db, "", vehicle_name, CanonicalBytes(canonical),
                                                             created_by));
    if (outcome.created) {
      HEVCAL_RETURN_IF_ERROR(storage::RecordVehicleMaps(db, vehicle_name, outcome.info.version, refs));
    }
    return outcome;
  });
}

Result<storage::PutOutcome> Catalog::StoreCycle(storage::Database& db, std::string_view name, const Json& input,
                                                std::string_view created_by) {
  Json body = input;
  HEVCAL_RETURN_IF_ERROR(CheckName(name, body));
  const std::string cycle_name = body.at("name").get<std::string>();
  HEVCAL_RETURN_IF_ERROR(storage::ValidateResourceName(cycle_name));
  HEVCAL_ASSIGN_OR_RETURN(const DriveCycle cycle, codec::CycleFromJson(body, cycle_name));
  const Json canonical = codec::CycleToJson(cycle);
  return InWriteTransaction(db, [&]() -> Result<storage::PutOutcome> {
    return storage::CycleRepository().Put(db, "", cycle_name, CanonicalBytes(canonical), created_by);
  });
}

Result<storage::PutOutcome> Catalog::StoreCycleText(storage::Database& db, std::string_view name,
                                                    std::string_view text, std::string_view created_by) {
  HEVCAL_RETURN_IF_ERROR(storage::ValidateResourceName(name));
  const auto first = text.find_first_not_of(" \t\r\n\xef\xbb\xbf");
  if (first != std::string_view::npos && text[first] == '{') {
    HEVCAL_ASSIGN_OR_RETURN(const Json body, codec::ParseJson(text));
    return StoreCycle(db, name, body, created_by);
  }
  HEVCAL_ASSIGN_OR_RETURN(const DriveCycle cycle, codec::CycleFromText(text, std::string(name)));
  const Json canonical = codec::CycleToJson(cycle);
  return InWriteTransaction(db, [&]() -> Result<storage::PutOutcome> {
    return storage::CycleRepository().Put(db, "", name, CanonicalBytes(canonical), created_by);
  });
}

Result<storage::PutOutcome> Catalog::StoreLabelProfile(storage::Database& db, std::string_view name,
                                                       const Json& input, std::string_view created_by) {
  Json body = input;
  HEVCAL_RETURN_IF_ERROR(CheckName(name, body));
  if (!body.contains("name")) return Status::FieldError("/name", "missing");
  if (!body["name"].is_string()) return Status::FieldError("/name", "expected a string");
  const std::string profile_name = body["name"].get<std::string>();
  HEVCAL_RETURN_IF_ERROR(storage::ValidateResourceName(profile_name));
  if (profile_name == codec::DefaultLabelProfile().name) {
    return Status::FieldError("/name", "'" + profile_name + "' is the built-in profile's name; choose another");
  }
  HEVCAL_ASSIGN_OR_RETURN(const codec::LabelProfile profile, codec::LabelProfileFromJson(body));
  const Json canonical = codec::LabelProfileToJson(profile);
  return InWriteTransaction(db, [&]() -> Result<storage::PutOutcome> {
    return storage::LabelProfileRepository().Put(db, "", profile_name, CanonicalBytes(canonical), created_by);
  });
}

Result<storage::CalibrationPut> Catalog::StoreCalibration(storage::Database& db,
                                                          const storage::NewCalibration& calibration) {
  return storage::PutCalibration(db, calibration);
}

// --- Decoded versions -------------------------------------------------------------------

Result<std::shared_ptr<const MapVersion>> Catalog::Map(storage::Database& db, MapKind kind, std::string_view name,
                                                       std::int64_t version) {
  const std::string_view kind_name = codec::MapKindName(kind);
  const auto load = [&]() -> Result<std::shared_ptr<const MapVersion>> {
    HEVCAL_ASSIGN_OR_RETURN(storage::VersionRecord record,
                            version > 0 ? storage::MapRepository().Get(db, kind_name, name, version)
                                        : storage::MapRepository().Latest(db, kind_name, name));
    HEVCAL_ASSIGN_OR_RETURN(Json content, ParseStored(MapDocumentKind(kind), record));
    HEVCAL_ASSIGN_OR_RETURN(auto spec, DecodeMap(kind, content));
    return std::make_shared<const MapVersion>(
        MapVersion{std::move(record.info), std::make_shared<const Json>(std::move(content)), std::move(spec)});
  };
  // "Latest" is not a version: it is looked up, never cached.
  if (version < 1) return load();
  return Cached(maps_, db, Key(kind_name, name, version), load);
}

Result<std::shared_ptr<const VehicleVersion>> Catalog::Vehicle(storage::Database& db, std::string_view name,
                                                               std::int64_t version) {
  return Cached(vehicles_, db, Key("vehicle", name, version), [&]() -> Result<std::shared_ptr<const VehicleVersion>> {
    HEVCAL_ASSIGN_OR_RETURN(storage::VersionRecord record, storage::VehicleRepository().Get(db, "", name, version));
    HEVCAL_ASSIGN_OR_RETURN(Json content, ParseStored(DocumentKind::kVehicle, record));
    auto decoded = std::make_shared<VehicleVersion>();
    const codec::MapSpecResolver resolver = [&](MapKind kind, const std::string& map_name,
                                                std::optional<int> map_version, VehicleSpec& spec) -> Status {
      HEVCAL_ASSIGN_OR_RETURN(const auto map, Map(db, kind, map_name, map_version.value_or(0)));
      SetMapSpec(map->spec, spec);
      PinnedMap pinned{map->info.name, map->info.version};
      (kind == MapKind::kEngine ? decoded->engine : kind == MapKind::kMotor ? decoded->motor : decoded->battery) =
          std::move(pinned);
      return Status::Ok();
    };
    HEVCAL_ASSIGN_OR_RETURN(VehicleSpec spec, codec::VehicleFromJsonWithSpecs(content, resolver));
    HEVCAL_ASSIGN_OR_RETURN(hevcal::Vehicle model, hevcal::Vehicle::Create(std::move(spec)));
    decoded->info = std::move(record.info);
    decoded->content = std::make_shared<const Json>(std::move(content));
    decoded->model = std::make_shared<const hevcal::Vehicle>(std::move(model));
    return std::shared_ptr<const VehicleVersion>(std::move(decoded));
  });
}

Result<std::shared_ptr<const CycleVersion>> Catalog::Cycle(storage::Database& db, std::string_view name,
                                                           std::int64_t version) {
  return Cached(cycles_, db, Key("cycle", name, version), [&]() -> Result<std::shared_ptr<const CycleVersion>> {
    HEVCAL_ASSIGN_OR_RETURN(storage::VersionRecord record, storage::CycleRepository().Get(db, "", name, version));
    HEVCAL_ASSIGN_OR_RETURN(Json content, ParseStored(DocumentKind::kCycle, record));
    HEVCAL_ASSIGN_OR_RETURN(DriveCycle cycle, codec::CycleFromJson(content, std::string(name)));
    return std::make_shared<const CycleVersion>(
        CycleVersion{std::move(record.info), std::make_shared<const Json>(std::move(content)), std::move(cycle)});
  });
}

Result<std::shared_ptr<const CalibrationVersion>> Catalog::Calibration(storage::Database& db, std::string_view name,
                                                                       std::int64_t version) {
  return Cached(calibrations_, db, Key("calibration", name, version),
                [&]() -> Result<std::shared_ptr<const CalibrationVersion>> {
                  HEVCAL_ASSIGN_OR_RETURN(storage::CalibrationRecord record,
                                          storage::GetCalibration(db, name, version));
                  storage::VersionRecord as_version;
                  as_version.info.name = record.info.name;
                  as_version.info.version = record.info.version;
                  as_version.content = std::move(record.content);
                  HEVCAL_ASSIGN_OR_RETURN(Json content, ParseStored(DocumentKind::kCalibration, as_version));
                  HEVCAL_ASSIGN_OR_RETURN(codec::CalibrationDocument document,
                                          codec::CalibrationDocumentFromJson(content));
                  document.calibration.name = record.info.name + " v" + std::to_string(record.info.version);
                  auto decoded = std::make_shared<CalibrationVersion>();
                  decoded->name = record.info.name;
                  decoded->version = record.info.version;
                  decoded->sha256 = record.info.sha256;
                  decoded->created_by = record.info.created_by;
                  decoded->created_at = record.info.created_at;
                  decoded->job_id = record.info.job_id;
                  decoded->note = record.info.note;
                  decoded->content = std::make_shared<const Json>(std::move(content));
                  decoded->document = std::move(document);
                  return std::shared_ptr<const CalibrationVersion>(std::move(decoded));
                });
}

Result<std::shared_ptr<const ProfileVersion>> Catalog::LabelProfile(storage::Database& db, std::string_view name,
                                                                    std::int64_t version) {
  const auto load = [&]() -> Result<std::shared_ptr<const ProfileVersion>> {
    HEVCAL_ASSIGN_OR_RETURN(storage::VersionRecord record,
                            version > 0 ? storage::LabelProfileRepository().Get(db, "", name, version)
                                        : storage::LabelProfileRepository().Latest(db, "", name));
    HEVCAL_ASSIGN_OR_RETURN(Json content, ParseStored(DocumentKind::kLabelProfile, record));
    auto profile = codec::LabelProfileFromJson(content);
    if (!profile.ok()) {
      return Status::DataLoss("label profile '" + record.info.name + "' version " +
                              std::to_string(record.info.version) + " no longer decodes: " + profile.status().ToString());
    }
    return std::make_shared<const ProfileVersion>(ProfileVersion{
        std::move(record.info), std::make_shared<const Json>(std::move(content)), std::move(profile).value()});
  };
  if (version < 1) return load();
  return Cached(profiles_, db, Key("label_profile", name, version), load);
}

Result<std::shared_ptr<const ReadyCycle>> Catalog::Ready(storage::Database& db, const ResolvedCycle& resolved) {
  if (!resolved.composite) {
    return Cached(ready_, db, Key("cycle", resolved.stored.name, resolved.stored.version),
                  [&]() -> Result<std::shared_ptr<const ReadyCycle>> {
                    HEVCAL_ASSIGN_OR_RETURN(const auto stored, Cycle(db, resolved.stored.name, resolved.stored.version));
                    ReadyCycle ready = PlainReadyCycle(stored->cycle);
                    ready.name = resolved.stored.name;
                    return std::make_shared<const ReadyCycle>(std::move(ready));
                  });
  }
  std::string key = "composite\n" + resolved.name;
  for (const ResolvedVersion& c : resolved.cycles) key += "\n" + c.name + ":" + std::to_string(c.version);
  return Cached(ready_, db, key, [&]() -> Result<std::shared_ptr<const ReadyCycle>> {
    const std::optional<CompositeCycle> composite = BuiltInComposite(resolved.name);
    if (!composite) return Status::Internal("'" + resolved.name + "' is no longer a built-in composite");
    const CycleLookup lookup = [&](const std::string& cycle_name) -> Result<DriveCycle> {
      for (const ResolvedVersion& c : resolved.cycles) {
        if (c.name == cycle_name) {
          HEVCAL_ASSIGN_OR_RETURN(const auto stored, Cycle(db, c.name, c.version));
          return stored->cycle;
        }
      }
      return Status::NotFound("composite '" + resolved.name + "': cycle '" + cycle_name + "' was not resolved");
    };
    HEVCAL_ASSIGN_OR_RETURN(ResolvedComposite laid_out, ResolveComposite(*composite, lookup));
    return std::make_shared<const ReadyCycle>(CompositeReadyCycle(resolved.name, std::move(laid_out)));
  });
}

// --- Stored bytes -----------------------------------------------------------------------

Result<std::shared_ptr<const storage::VersionRecord>> Catalog::Content(storage::Database& db,
                                                                      const storage::VersionedRepository& repository,
                                                                      std::string_view kind, std::string_view name,
                                                                      std::int64_t version) {
  if (auto hit = contents_.Find(repository.table(), kind, name, version)) return hit;
  HEVCAL_ASSIGN_OR_RETURN(storage::VersionRecord record, repository.Get(db, kind, name, version));
  if (db.InTransaction()) return std::make_shared<const storage::VersionRecord>(std::move(record));
  return contents_.Insert(repository.table(), std::move(record));
}

Result<Json> Catalog::ResolvedVehicleJson(storage::Database& db, std::string_view name, std::int64_t version) {
  HEVCAL_ASSIGN_OR_RETURN(const auto vehicle, Vehicle(db, name, version));
  Json resolved = *vehicle->content;
  const std::pair<MapKind, const PinnedMap*> maps[] = {
      {MapKind::kEngine, &vehicle->engine}, {MapKind::kMotor, &vehicle->motor}, {MapKind::kBattery, &vehicle->battery}};
  for (const auto& [kind, pinned] : maps) {
    HEVCAL_ASSIGN_OR_RETURN(const auto map, Map(db, kind, pinned->name, pinned->version));
    resolved[std::string(codec::MapKindName(kind))] = *map->content;
  }
  return resolved;
}

// --- Resolving --------------------------------------------------------------------------

Result<ResolvedVersion> Catalog::ResolveVehicle(storage::Database& db, const VersionReference& ref,
                                                const std::string& pointer) {
  auto record = ref.version > 0 ? storage::VehicleRepository().Get(db, "", ref.name, ref.version)
                                : storage::VehicleRepository().Latest(db, "", ref.name);
  if (!record.ok()) return AsFieldError(record.status(), pointer);
  return Resolved(record->info);
}

Result<ResolvedVersion> Catalog::ResolveCalibration(storage::Database& db, const VersionReference& ref,
                                                    const std::string& pointer) {
  Result<storage::CalibrationInfo> info =
      ref.version > 0 ? storage::GetCalibrationInfo(db, ref.name, ref.version)
      : ref.keyword == VersionReference::Keyword::kReleased ? storage::LatestReleasedCalibrationInfo(db, ref.name)
                                                             : storage::LatestCalibrationInfo(db, ref.name);
  if (!info.ok()) return AsFieldError(info.status(), pointer);
  return ResolvedVersion{info->name, info->version, info->sha256};
}

Result<ResolvedCycle> Catalog::ResolveCycle(storage::Database& db, const VersionReference& ref,
                                            const std::string& pointer) {
  const std::optional<CompositeCycle> composite = BuiltInComposite(ref.name);
  ResolvedCycle resolved;
  resolved.name = ref.name;
  if (!composite) {
    auto record = ref.version > 0 ? storage::CycleRepository().Get(db, "", ref.name, ref.version)
                                  : storage::CycleRepository().Latest(db, "", ref.name);
    if (!record.ok()) return AsFieldError(record.status(), pointer);
    resolved.stored = Resolved(record->info);
    return resolved;
  }
  if (ref.version > 0) {
    return Status::FieldError(pointer, "'" + ref.name + "' is a built-in composite and has no versions");
  }
  std::vector<std::string> names;
  for (const CompositeSegment& segment : composite->segments) {
    for (const CyclePiece& piece : segment.pieces) {
      if (std::find(names.begin(), names.end(), piece.cycle) == names.end()) names.push_back(piece.cycle);
    }
  }
  resolved.composite = true;
  for (const std::string& name : names) {
    auto latest = storage::CycleRepository().Latest(db, "", name);
    if (!latest.ok()) {
      if (latest.status().code() != StatusCode::kNotFound) return latest.status();
      return Status::FieldError(pointer, "composite '" + ref.name + "' needs the stored cycle '" + name +
                                             "', which does not exist; upload it with POST /api/v1/cycles/" + name);
    }
    resolved.cycles.push_back(Resolved(latest->info));
  }
  return resolved;
}

Result<VersionReference> Catalog::SourceVehicle(storage::Database& db, const ResolvedVersion& calibration,
                                                const std::string& pointer, const std::string& missing_message) {
  HEVCAL_ASSIGN_OR_RETURN(const auto decoded, Calibration(db, calibration.name, calibration.version));
  const Json& source = decoded->document.source;
  const auto vehicle = source.find("vehicle");
  if (vehicle == source.end() || !vehicle->is_object() || !vehicle->contains("name") ||
      !(*vehicle)["name"].is_string()) {
    return Status::FieldError(pointer, missing_message);
  }
  VersionReference ref;
  ref.name = (*vehicle)["name"].get<std::string>();
  if (const auto v = vehicle->find("version"); v != vehicle->end() && v->is_number_integer()) {
    ref.version = v->get<std::int64_t>();
  }
  return ref;
}

Status Catalog::CheckSocInWindow(storage::Database& db, const ResolvedVersion& vehicle, double soc_pct,
                                 const std::string& pointer) {
  HEVCAL_ASSIGN_OR_RETURN(const auto decoded, Vehicle(db, vehicle.name, vehicle.version));
  return decoded->model->battery().CheckInWindow(units::PctToFraction(soc_pct), pointer);
}

// --- Test runs --------------------------------------------------------------------------

namespace {

// A testcell error: one with a location is about the meta's mapping or fields, one without
// is about the file ("run.csv: line 12, channel 'VehSpd' (speed): ...").
Status UploadError(const Status& status, const std::string& file_name) {
  if (status.ok() || status.code() != StatusCode::kInvalidArgument) return status;
  if (!status.issues().empty()) return status.Prefixed("/meta");
  return Status::FieldError("/file", file_name + ": " + status.message());
}

Result<Json> FromContent(const Json& content, const char* key) {
  const auto it = content.find(key);
  if (it == content.end()) return Status::DataLoss(std::string("stored test run has no \"") + key + "\"");
  return *it;
}

}  // namespace

Result<storage::PutOutcome> Catalog::StoreTestRun(storage::Database& db, std::string_view name,
                                                  const TestRunUpload& upload, std::string_view created_by) {
  HEVCAL_RETURN_IF_ERROR(storage::ValidateResourceName(name));
  if (!upload.meta.is_object()) return Status::FieldError("/meta", "expected a JSON object");
  if (upload.bytes.empty()) return Status::FieldError("/file", "is empty (" + upload.file_name + ")");
  auto meta = testcell::TestRunMetaFromJson(upload.meta);
  if (!meta.ok()) return meta.status().Prefixed("/meta");
  if (meta->vehicle.is_null()) return Status::FieldError("/meta/vehicle", "is required (the vehicle the car is)");
  if (meta->cycle.is_null()) return Status::FieldError("/meta/cycle", "is required (the cycle the car drove)");
  if (meta->cycle.is_object() && !meta->cycle.contains("version") && meta->cycle.contains("time_s")) {
    return Status::FieldError("/meta/cycle", "must name a stored cycle (\"udds\", {\"name\", \"version\"} or a "
                                             "composite); store an inline cycle with POST /api/v1/cycles/{name} first");
  }
  return InWriteTransaction(db, [&]() -> Result<storage::PutOutcome> {
    HEVCAL_ASSIGN_OR_RETURN(const VersionReference vehicle_ref,
                            codec::VersionReferenceFromJson(meta->vehicle, "/meta/vehicle", false));
    HEVCAL_ASSIGN_OR_RETURN(const ResolvedVersion vehicle, ResolveVehicle(db, vehicle_ref, "/meta/vehicle"));
    std::optional<ResolvedVersion> calibration;
    if (!meta->calibration.is_null()) {
      HEVCAL_ASSIGN_OR_RETURN(const VersionReference cal_ref,
                              codec::VersionReferenceFromJson(meta->calibration, "/meta/calibration", true));
      HEVCAL_ASSIGN_OR_RETURN(calibration, ResolveCalibration(db, cal_ref, "/meta/calibration"));
    }
    HEVCAL_ASSIGN_OR_RETURN(const VersionReference cycle_ref,
                            codec::VersionReferenceFromJson(meta->cycle, "/meta/cycle", false));
    HEVCAL_ASSIGN_OR_RETURN(const ResolvedCycle cycle, ResolveCycle(db, cycle_ref, "/meta/cycle"));

    HEVCAL_ASSIGN_OR_RETURN(const auto vehicle_version, Vehicle(db, vehicle.name, vehicle.version));
    HEVCAL_ASSIGN_OR_RETURN(const auto ready, Ready(db, cycle));
    testcell::TestRunInputs inputs;
    inputs.vehicle = vehicle_version->model;
    inputs.cycle = *ready;
    inputs.meta = *meta;
    auto report = testcell::EvaluateTestRun(upload.bytes, inputs);
    if (!report.ok()) return UploadError(report.status(), upload.file_name);
    Json evaluated = testcell::TestRunReportToJson(*report, inputs);

    const std::string file_sha256 = util::Sha256Hex(upload.bytes);
    Json content = Json::object();
    content["name"] = std::string(name);
    content["vehicle"] = codec::ResolvedVersionToJson(vehicle);
    content["calibration"] = calibration ? codec::ResolvedVersionToJson(*calibration) : Json(nullptr);
    content["cycle"] = codec::ResolvedCycleToJson(cycle);
    content["file"] = {{"name", upload.file_name},
                       {"format", report->decoded.format},
                       {"sha256", file_sha256},
                       {"bytes", upload.bytes.size()}};
    content["channels"] = std::move(evaluated["channels"]);
    content["meta"] = std::move(evaluated["meta"]);
    content["measured"] = std::move(evaluated["measured"]);
    HEVCAL_ASSIGN_OR_RETURN(storage::PutOutcome put, storage::TestRunRepository().Put(db, "", name, CanonicalBytes(content),
                                                                                      created_by));
    HEVCAL_RETURN_IF_ERROR(storage::RecordTestRunFile(db, name, put.info.version,
                                                      {upload.file_name, file_sha256, upload.bytes}));
    return put;
  });
}

Result<std::shared_ptr<const TestRunVersion>> Catalog::TestRun(storage::Database& db, std::string_view name,
                                                               std::int64_t version) {
  return Cached(testruns_, db, Key("testrun", name, version), [&]() -> Result<std::shared_ptr<const TestRunVersion>> {
    HEVCAL_ASSIGN_OR_RETURN(storage::VersionRecord record, storage::TestRunRepository().Get(db, "", name, version));
    HEVCAL_ASSIGN_OR_RETURN(Json content, ParseStored(DocumentKind::kTestRun, record));
    auto run = std::make_shared<TestRunVersion>();
    const auto unreadable = [&](const Status& s) {
      return Status::DataLoss("test run '" + std::string(name) + "' version " + std::to_string(version) +
                              " is unreadable: " + s.message());
    };
    HEVCAL_ASSIGN_OR_RETURN(const Json vehicle, FromContent(content, "vehicle"));
    auto vehicle_ref = codec::ResolvedVersionFromJson(vehicle, "/vehicle");
    if (!vehicle_ref.ok()) return unreadable(vehicle_ref.status());
    run->vehicle = std::move(vehicle_ref).value();
    HEVCAL_ASSIGN_OR_RETURN(const Json calibration, FromContent(content, "calibration"));
    if (!calibration.is_null()) {
      auto cal_ref = codec::ResolvedVersionFromJson(calibration, "/calibration");
      if (!cal_ref.ok()) return unreadable(cal_ref.status());
      run->calibration = std::move(cal_ref).value();
    }
    HEVCAL_ASSIGN_OR_RETURN(const Json cycle, FromContent(content, "cycle"));
    auto cycle_ref = codec::ResolvedCycleFromJson(cycle, "/cycle");
    if (!cycle_ref.ok()) return unreadable(cycle_ref.status());
    run->cycle = std::move(cycle_ref).value();
    HEVCAL_ASSIGN_OR_RETURN(const Json meta, FromContent(content, "meta"));
    auto decoded_meta = testcell::TestRunMetaFromJson(meta);
    if (!decoded_meta.ok()) return unreadable(decoded_meta.status());
    run->meta = std::move(decoded_meta).value();
    HEVCAL_ASSIGN_OR_RETURN(storage::TestRunFile file, storage::GetTestRunFile(db, name, version));
    run->file_name = std::move(file.file_name);
    run->file = std::make_shared<const std::string>(std::move(file.bytes));
    run->info = std::move(record.info);
    run->content = std::make_shared<const Json>(std::move(content));
    return std::shared_ptr<const TestRunVersion>(std::move(run));
  });
}

Result<testcell::TestRunInputs> Catalog::TestRunInputsFor(storage::Database& db, const TestRunVersion& run) {
  HEVCAL_ASSIGN_OR_RETURN(const auto vehicle, Vehicle(db, run.vehicle.name, run.vehicle.version));
  HEVCAL_ASSIGN_OR_RETURN(const auto ready, Ready(db, run.cycle));
  testcell::TestRunInputs inputs;
  inputs.vehicle = vehicle->model;
  inputs.cycle = *ready;
  inputs.meta = run.meta;
  return inputs;
}

}  // namespace hevcal::service
