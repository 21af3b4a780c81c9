#include "server/jobs/job_inputs.h"

#include <algorithm>
#include <set>
#include <vector>

#include "core/composite_cycle.h"
#include "core/units.h"
#include "server/api/catalog.h"
#include "server/codec/calibration_json.h"
#include "server/codec/model_json.h"
#include "server/storage/calibration_repository.h"
#include "server/storage/repositories.h"

namespace hevcal::jobs {
namespace {

struct Reference {
  std::string name;
  std::int64_t version = 0;  // 0: latest
  std::string keyword;       // "latest" | "released" when given as a word
};

Result<Reference> ParseReference(const Json& j, const std::string& pointer, bool allow_released) {
  Reference ref;
  if (j.is_string()) {
    ref.name = j.get<std::string>();
  } else if (j.is_object()) {
    HEVCAL_RETURN_IF_ERROR(CheckFields(j, {"name", "version"}).Prefixed(pointer));
    const auto name = j.find("name");
    if (name == j.end() || !name->is_string()) return Status::FieldError(pointer + "/name", "expected a string");
    ref.name = name->get<std::string>();
    const auto version = j.find("version");
    if (version != j.end() && !version->is_null()) {
      if (version->is_number_integer() && version->get<std::int64_t>() >= 1) {
        ref.version = version->get<std::int64_t>();
      } else if (version->is_string() && (*version == "latest" || (allow_released && *version == "released"))) {
        ref.keyword = version->get<std::string>();
      } else {
        return Status::FieldError(pointer + "/version", allow_released
                                                            ? "expected a version >= 1, \"latest\" or \"released\""
                                                            : "expected a version >= 1 or \"latest\"");
      }
    }
  } else {
    return Status::FieldError(pointer, "expected a name or {\"name\", \"version\"}");
  }
  if (ref.name.empty()) return Status::FieldError(pointer, "the name is empty");
  return ref;
}

Json Resolved(const std::string& name, std::int64_t version, const std::string& sha256) {
  return Json{{"name", name}, {"version", version}, {"sha256", sha256}};
}

// A missing stored version becomes a field error at `pointer`.
Status AsFieldError(const Status& status, const std::string& pointer) {
  if (status.code() == StatusCode::kNotFound) return Status::FieldError(pointer, status.message());
  return status;
}

Result<Json> ResolveVersioned(storage::Database& db, const storage::VersionedRepository& repository,
                              const Reference& ref, const std::string& pointer) {
  auto record = ref.version > 0 ? repository.Get(db, "", ref.name, ref.version) : repository.Latest(db, "", ref.name);
  if (!record.ok()) return AsFieldError(record.status(), pointer);
  return Resolved(record->info.name, record->info.version, record->info.sha256);
}

std::int64_t VersionOf(const Json& resolved) { return resolved.at("version").get<std::int64_t>(); }
std::string NameOf(const Json& resolved) { return resolved.at("name").get<std::string>(); }

Result<DriveCycle> LoadStoredCycle(storage::Database& db, const std::string& name, std::int64_t version) {
  HEVCAL_ASSIGN_OR_RETURN(const storage::VersionRecord record, storage::CycleRepository().Get(db, "", name, version));
  return codec::CycleFromJson(Json::parse(record.content), name);
}

}  // namespace

Status CheckFields(const Json& body, std::initializer_list<std::string_view> allowed) {
  if (!body.is_object()) return Status::FieldError("", "expected an object");
  for (const auto& [key, value] : body.items()) {
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string pointer = "/";
      pointer += key;
      return Status::FieldError(pointer, "unknown field");
    }
  }
  return Status::Ok();
}

Result<Json> ResolveVehicleRef(storage::Database& db, const Json& reference, const std::string& pointer) {
  HEVCAL_ASSIGN_OR_RETURN(const Reference ref, ParseReference(reference, pointer, false));
  return ResolveVersioned(db, storage::VehicleRepository(), ref, pointer);
}

Result<Json> ResolveCalibrationRef(storage::Database& db, const Json& reference, const std::string& pointer) {
  HEVCAL_ASSIGN_OR_RETURN(const Reference ref, ParseReference(reference, pointer, true));
  Result<storage::CalibrationInfo> info =
      ref.version > 0             ? storage::GetCalibrationInfo(db, ref.name, ref.version)
      : ref.keyword == "released" ? storage::LatestReleasedCalibrationInfo(db, ref.name)
                                  : storage::LatestCalibrationInfo(db, ref.name);
  if (!info.ok()) return AsFieldError(info.status(), pointer);
  return Resolved(info->name, info->version, info->sha256);
}

Result<Json> ResolveCycleRef(storage::Database& db, const Json& reference, const std::string& pointer) {
  HEVCAL_ASSIGN_OR_RETURN(const Reference ref, ParseReference(reference, pointer, false));
  const std::optional<CompositeCycle> composite = BuiltInComposite(ref.name);
  if (!composite) return ResolveVersioned(db, storage::CycleRepository(), ref, pointer);
  if (ref.version > 0) {
    return Status::FieldError(pointer, "'" + ref.name + "' is a built-in composite and has no versions");
  }
  std::vector<std::string> names;
  for (const CompositeSegment& segment : composite->segments) {
    for (const CyclePiece& piece : segment.pieces) {
      if (std::find(names.begin(), names.end(), piece.cycle) == names.end()) names.push_back(piece.cycle);
    }
  }
  Json cycles = Json::array();
  for (const std::string& name : names) {
    auto latest = storage::CycleRepository().Latest(db, "", name);
    if (!latest.ok()) {
      if (latest.status().code() != StatusCode::kNotFound) return latest.status();
      return Status::FieldError(pointer, "composite '" + ref.name + "' needs the stored cycle '" + name +
                                             "', which does not exist; upload it with POST /api/v1/cycles/" + name);
    }
    cycles.push_back(Resolved(name, latest->info.version, latest->info.sha256));
  }
  return Json{{"name", ref.name}, {"composite", true}, {"cycles", std::move(cycles)}};
}

Result<LoadedVehicle> LoadVehicle(storage::Database& db, const Json& resolved) {
  const std::string name = NameOf(resolved);
  const std::int64_t version = VersionOf(resolved);
  HEVCAL_ASSIGN_OR_RETURN(const Json vehicle_json, api::LoadResolvedVehicle(db, name, version));
  HEVCAL_ASSIGN_OR_RETURN(Vehicle vehicle, codec::VehicleModelFromJson(vehicle_json));
  LoadedVehicle loaded;
  loaded.vehicle = std::make_shared<const Vehicle>(std::move(vehicle));
  HEVCAL_ASSIGN_OR_RETURN(const std::vector<storage::MapRef> maps, storage::VehicleMaps(db, name, version));
  for (const storage::MapRef& map : maps) loaded.maps[map.kind] = Json{{"name", map.name}, {"version", map.version}};
  return loaded;
}

Result<Calibration> LoadCalibration(storage::Database& db, const Json& resolved) {
  HEVCAL_ASSIGN_OR_RETURN(codec::CalibrationDocument document, LoadCalibrationDocument(db, resolved));
  return std::move(document.calibration);
}

Result<codec::CalibrationDocument> LoadCalibrationDocument(storage::Database& db, const Json& resolved) {
  const std::string name = NameOf(resolved);
  const std::int64_t version = VersionOf(resolved);
  HEVCAL_ASSIGN_OR_RETURN(const storage::CalibrationRecord record, storage::GetCalibration(db, name, version));
  HEVCAL_ASSIGN_OR_RETURN(codec::CalibrationDocument document,
                          codec::CalibrationDocumentFromJson(Json::parse(record.content)));
  document.calibration.name = RefLabel(resolved);
  return document;
}

Result<Json> CalibrationSourceVehicle(storage::Database& db, const Json& resolved_calibration,
                                      const std::string& pointer) {
  HEVCAL_ASSIGN_OR_RETURN(const storage::CalibrationInfo info,
                          storage::GetCalibrationInfo(db, NameOf(resolved_calibration), VersionOf(resolved_calibration)));
  const Json source = Json::parse(info.source, nullptr, false);
  if (!source.is_object() || !source.contains("vehicle") || !source["vehicle"].is_object() ||
      !source["vehicle"].contains("name")) {
    return Status::FieldError(pointer, "missing, and the calibration's source names no vehicle");
  }
  Json reference{{"name", source["vehicle"]["name"]}};
  if (source["vehicle"].contains("version")) reference["version"] = source["vehicle"]["version"];
  return reference;
}

Result<Json> PutJobCalibration(storage::Database& db, std::int64_t job_id, const std::string& created_by,
                               const std::string& name, const Json& document, const std::string& note) {
  storage::NewCalibration record;
  record.name = name;
  record.content = document.dump();
  record.source = document.value("source", Json::object()).dump();
  record.job_id = job_id;
  record.note = note;
  record.created_by = created_by;
  HEVCAL_ASSIGN_OR_RETURN(const storage::CalibrationPut put, storage::PutCalibration(db, record));
  return Json{{"name", put.info.name},
              {"version", put.info.version},
              {"sha256", put.info.sha256},
              {"state", put.info.state},
              {"created", put.created}};
}

Result<Json> InitialSocPctList(const Json& request) {
  const auto it = request.find("initial_soc_pct");
  Json list = Json::array();
  if (it == request.end() || it->is_null()) {
    list.push_back(35.0);
  } else if (it->is_number()) {
    list.push_back(*it);
  } else if (it->is_array() && !it->empty()) {
    list = *it;
  } else {
    return Status::FieldError("/initial_soc_pct", "expected a number or a non-empty array of numbers");
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (!list[i].is_number() || !(list[i].get<double>() > 0 && list[i].get<double>() < 100)) {
      return Status::FieldError("/initial_soc_pct/" + std::to_string(i), "expected a number between 0 and 100");
    }
  }
  return list;
}

Status CheckInitialSocWindow(storage::Database& db, const Json& resolved_vehicle, const Json& soc_pct) {
  HEVCAL_ASSIGN_OR_RETURN(const LoadedVehicle loaded, LoadVehicle(db, resolved_vehicle));
  const BatteryModel& battery = loaded.vehicle->battery();
  if (!soc_pct.is_array()) {
    return battery.CheckInWindow(units::PctToFraction(soc_pct.get<double>()), "/initial_soc_pct");
  }
  for (std::size_t i = 0; i < soc_pct.size(); ++i) {
    HEVCAL_RETURN_IF_ERROR(battery.CheckInWindow(units::PctToFraction(soc_pct[i].get<double>()),
                                                 "/initial_soc_pct/" + std::to_string(i)));
  }
  return Status::Ok();
}

Result<SweepCycle> LoadCycle(storage::Database& db, const Json& resolved) {
  SweepCycle loaded;
  loaded.name = NameOf(resolved);
  if (!resolved.value("composite", false)) {
    HEVCAL_ASSIGN_OR_RETURN(loaded.cycle, LoadStoredCycle(db, loaded.name, VersionOf(resolved)));
    return loaded;
  }
  const std::optional<CompositeCycle> composite = BuiltInComposite(loaded.name);
  if (!composite) return Status::Internal("'" + loaded.name + "' is no longer a built-in composite");
  const Json& versions = resolved.at("cycles");
  const CycleLookup lookup = [&](const std::string& name) -> Result<DriveCycle> {
    for (const Json& cycle : versions) {
      if (NameOf(cycle) == name) return LoadStoredCycle(db, name, VersionOf(cycle));
    }
    return Status::NotFound("composite '" + loaded.name + "': cycle '" + name + "' was not resolved");
  };
  HEVCAL_ASSIGN_OR_RETURN(ResolvedComposite laid_out, ResolveComposite(*composite, lookup));
  loaded.cycle = std::move(laid_out.cycle);
  loaded.segments = std::move(laid_out.spans);
  loaded.segment_names = std::move(laid_out.segment_names);
  loaded.weights = std::move(laid_out.weights);
  return loaded;
}

std::string RefLabel(const Json& resolved) {
  if (resolved.value("composite", false) || !resolved.contains("version")) return NameOf(resolved);
  return NameOf(resolved) + " v" + std::to_string(VersionOf(resolved));
}

}  // namespace hevcal::jobs
