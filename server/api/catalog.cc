#include "server/api/catalog.h"

#include <optional>
#include <vector>

#include "server/codec/json_parse.h"
#include "server/codec/model_json.h"
#include "server/storage/repositories.h"

namespace hevcal::api {
namespace {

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

Status CheckName(std::string_view url_name, Json& body) {
  if (!body.is_object()) return Status::InvalidArgument("expected a JSON object");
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

Result<codec::MapKind> ParseKind(std::string_view kind) {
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

}  // namespace

std::string CanonicalBytes(const Json& canonical) { return canonical.dump(); }

Result<Json> CanonicalMap(std::string_view kind, std::string_view name, const Json& input) {
  HEVCAL_ASSIGN_OR_RETURN(const codec::MapKind map_kind, ParseKind(kind));
  Json body = input;
  HEVCAL_RETURN_IF_ERROR(CheckName(name, body));
  HEVCAL_RETURN_IF_ERROR(storage::ValidateResourceName(body.value("name", std::string())));
  HEVCAL_RETURN_IF_ERROR(codec::ValidateMap(map_kind, body));
  switch (map_kind) {
    case codec::MapKind::kEngine: {
      HEVCAL_ASSIGN_OR_RETURN(const EngineSpec spec, codec::EngineFromJson(body));
      return codec::EngineToJson(spec);
    }
    case codec::MapKind::kMotor: {
      HEVCAL_ASSIGN_OR_RETURN(const MotorSpec spec, codec::MotorFromJson(body));
      return codec::MotorToJson(spec);
    }
    case codec::MapKind::kBattery: {
      HEVCAL_ASSIGN_OR_RETURN(const BatterySpec spec, codec::BatteryFromJson(body));
      return codec::BatteryToJson(spec);
    }
  }
  return Status::Internal("unknown map kind");
}

Result<storage::PutOutcome> StoreMap(storage::Database& db, std::string_view kind,
                                     std::string_view name, const Json& body,
                                     std::string_view created_by) {
  HEVCAL_ASSIGN_OR_RETURN(const Json canonical, CanonicalMap(kind, name, body));
  const std::string stored_name = canonical.at("name").get<std::string>();
  return InWriteTransaction(db, [&]() -> Result<storage::PutOutcome> {
    return storage::MapRepository().Put(db, kind, stored_name, CanonicalBytes(canonical), created_by);
  });
}

Result<storage::PutOutcome> StoreVehicle(storage::Database& db, std::string_view name,
                                         const Json& input, std::string_view created_by) {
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
          if (!found.ok()) return Status(found.status().code(), pointer + ": " + found.status().message());
        } else {
          auto latest = storage::MapRepository().Latest(db, key, ref.name);
          if (!latest.ok()) return Status(latest.status().code(), pointer + ": " + latest.status().message());
          ref.version = latest->info.version;
        }
      } else {
        auto stored = StoreMap(db, key, "", *it, created_by);
        if (!stored.ok()) return stored.status().Prefixed(pointer);
        ref.name = stored->info.name;
        ref.version = stored->info.version;
      }
      *it = Json{{"name", ref.name}, {"version", ref.version}};
      refs.push_back(std::move(ref));
    }
    // Validate the whole vehicle with its pinned maps, then store the canonical form.
    const codec::MapResolver resolver = [&db](codec::MapKind kind, const std::string& map_name,
                                              std::optional<int> version) -> Result<Json> {
      auto record = version ? storage::MapRepository().Get(db, codec::MapKindName(kind), map_name, *version)
                            : storage::MapRepository().Latest(db, codec::MapKindName(kind), map_name);
      if (!record.ok()) return record.status();
      return Json::parse(record->content);
    };
    HEVCAL_ASSIGN_OR_RETURN(const Vehicle vehicle, codec::VehicleModelFromJson(body, resolver));
    (void)vehicle;
    HEVCAL_ASSIGN_OR_RETURN(const VehicleSpec spec, codec::VehicleFromJson(body, resolver));
    Json canonical = codec::VehicleToJson(spec);
    for (const storage::MapRef& ref : refs) {
      canonical[ref.kind] = Json{{"name", ref.name}, {"version", ref.version}};
    }
    HEVCAL_ASSIGN_OR_RETURN(storage::PutOutcome outcome,
                            storage::VehicleRepository().Put(db, "", vehicle_name,
                                                             CanonicalBytes(canonical), created_by));
    if (outcome.created) {
      HEVCAL_RETURN_IF_ERROR(storage::RecordVehicleMaps(db, vehicle_name, outcome.info.version, refs));
    }
    return outcome;
  });
}

Result<storage::PutOutcome> StoreCycle(storage::Database& db, std::string_view name,
                                       const Json& input, std::string_view created_by) {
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

Result<storage::PutOutcome> StoreCycleText(storage::Database& db, std::string_view name,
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

Result<Json> ResolveVehicle(storage::Database& db, const Json& stored_vehicle) {
  Json resolved = stored_vehicle;
  for (const std::string_view key : kVehicleMapKeys) {
    const auto it = resolved.find(std::string(key));
    if (it == resolved.end() || !codec::IsMapReference(*it)) continue;
    const std::string map_name = it->at("name").get<std::string>();
    auto record = it->contains("version")
                      ? storage::MapRepository().Get(db, key, map_name, it->at("version").get<std::int64_t>())
                      : storage::MapRepository().Latest(db, key, map_name);
    if (!record.ok()) return record.status().Prefixed(PointerTo(key));
    *it = Json::parse(record->content);
  }
  return resolved;
}

Result<Json> LoadResolvedVehicle(storage::Database& db, std::string_view name, std::int64_t version) {
  HEVCAL_ASSIGN_OR_RETURN(const storage::VersionRecord record,
                          storage::VehicleRepository().Get(db, "", name, version));
  return ResolveVehicle(db, Json::parse(record.content));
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

}  // namespace hevcal::api
