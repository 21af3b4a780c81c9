#include "server/jobs/job_fields.h"

#include "server/codec/calibration_json.h"
#include "server/codec/schedule_json.h"
#include "server/service/catalog.h"
#include "server/storage/versioned_repository.h"

namespace hevcal::jobs {

using codec::Json;
using codec::ValueType;

ValueType<VersionReference> ReferenceType(bool allow_released) {
  return {[allow_released](const Json& v, const std::string& p, VersionReference& out) -> Status {
            HEVCAL_ASSIGN_OR_RETURN(out, codec::VersionReferenceFromJson(v, p, allow_released));
            return Status::Ok();
          },
          [](const VersionReference& r) { return codec::VersionReferenceToJson(r); },
          codec::VersionReferenceSchema(allow_released)};
}

ValueType<ResolvedVersion> ResolvedVersionType() {
  return {[](const Json& v, const std::string& p, ResolvedVersion& out) -> Status {
            HEVCAL_ASSIGN_OR_RETURN(out, codec::ResolvedVersionFromJson(v, p));
            return Status::Ok();
          },
          [](const ResolvedVersion& r) { return codec::ResolvedVersionToJson(r); }, codec::ResolvedVersionSchema()};
}

ValueType<ResolvedCycle> ResolvedCycleType() {
  return {[](const Json& v, const std::string& p, ResolvedCycle& out) -> Status {
            HEVCAL_ASSIGN_OR_RETURN(out, codec::ResolvedCycleFromJson(v, p));
            return Status::Ok();
          },
          [](const ResolvedCycle& c) { return codec::ResolvedCycleToJson(c); }, codec::ResolvedCycleSchema()};
}

ValueType<std::string> NameType(std::string wrong_type) {
  return {[wrong_type](const Json& v, const std::string& p, std::string& out) -> Status {
            if (!v.is_string()) return Status::FieldError(p, wrong_type);
            HEVCAL_RETURN_IF_ERROR(storage::ValidateResourceName(v.get<std::string>()).Prefixed(p));
            out = v.get<std::string>();
            return Status::Ok();
          },
          [](const std::string& s) { return Json(s); },
          Json{{"type", "string"}, {"pattern", "^[A-Za-z0-9][A-Za-z0-9._-]{0,127}$"}}};
}

ValueType<std::vector<double>> SocListType() {
  return {[](const Json& v, const std::string& p, std::vector<double>& out) -> Status {
            Json list = Json::array();
            if (v.is_number()) {
              list.push_back(v);
            } else if (v.is_array() && !v.empty()) {
              list = v;
            } else {
              return Status::FieldError(p, "expected a number or a non-empty array of numbers");
            }
            std::vector<double> socs;
            for (std::size_t i = 0; i < list.size(); ++i) {
              if (!list[i].is_number() || !(list[i].get<double>() > 0 && list[i].get<double>() < 100)) {
                return Status::FieldError(p + "/" + std::to_string(i), "expected a number between 0 and 100");
              }
              socs.push_back(list[i].get<double>());
            }
            out = std::move(socs);
            return Status::Ok();
          },
          [](const std::vector<double>& socs) { return Json(socs); },
          Json{{"oneOf",
                {Json{{"type", "number"}, {"exclusiveMinimum", 0}, {"exclusiveMaximum", 100}},
                 Json{{"type", "array"},
                      {"minItems", 1},
                      {"items", {{"type", "number"}, {"exclusiveMinimum", 0}, {"exclusiveMaximum", 100}}}}}}}};
}

ValueType<GenerationParams> GenerationParamsType() {
  return {[](const Json& v, const std::string& p, GenerationParams& out) -> Status {
            auto params = codec::GenerationParamsFromJson(v);
            if (!params.ok()) return params.status().Prefixed(p);
            out = std::move(params).value();
            return Status::Ok();
          },
          [](const GenerationParams& params) { return codec::GenerationParamsToJson(params); },
          Json{{"type", "object"},
               {"description", "generation parameters (core/schedule_generator.h; README \"Data formats\")"}}};
}

ValueType<TorqueSplitParams> TorqueSplitType() {
  return {[](const Json& v, const std::string& p, TorqueSplitParams& out) -> Status {
            HEVCAL_ASSIGN_OR_RETURN(out, codec::TorqueSplitParamsFromJson(v, p));
            return Status::Ok();
          },
          [](const TorqueSplitParams& params) { return codec::TorqueSplitParamsToJson(params); },
          Json{{"type", "object"}, {"description", "torque-split parameters (cost_function or ecms)"}}};
}

ValueType<ShiftLogicParams> ShiftLogicType() {
  return {[](const Json& v, const std::string& p, ShiftLogicParams& out) -> Status {
            if (!v.is_object()) return Status::FieldError("", "expected an object").Prefixed(p);
            for (const auto& [key, value] : v.items()) {
              if (key != "min_time_in_gear_s") return Status::FieldError(p + "/" + key, "unknown field");
            }
            const auto t = v.find("min_time_in_gear_s");
            if (t != v.end()) {
              if (!t->is_number() || !(t->get<double>() >= 0)) {
                return Status::FieldError(p + "/min_time_in_gear_s", "expected a number >= 0");
              }
              out.min_time_in_gear_s = t->get<double>();
            }
            return Status::Ok();
          },
          [](const ShiftLogicParams& s) { return Json{{"min_time_in_gear_s", s.min_time_in_gear_s}}; },
          Json{{"type", "object"},
               {"additionalProperties", false},
               {"properties", {{"min_time_in_gear_s", {{"type", "number"}, {"minimum", 0}}}}}}};
}

Result<RunVehicle> ResolveRunVehicle(service::Catalog& catalog, storage::Database& db,
                                     const ResolvedVersion& calibration,
                                     const std::optional<VersionReference>& requested, bool allow_other,
                                     const std::string& pointer) {
  std::optional<VersionReference> own;
  {
    auto source = catalog.SourceVehicle(db, calibration, pointer, "");
    if (source.ok()) {
      own = *source;
    } else if (source.status().code() != StatusCode::kInvalidArgument) {
      return source.status();
    }
  }
  if (!requested && !own) {
    return Status::FieldError(pointer, "missing, and the calibration's source names no vehicle");
  }
  RunVehicle out;
  HEVCAL_ASSIGN_OR_RETURN(out.vehicle, catalog.ResolveVehicle(db, requested ? *requested : *own, pointer));
  if (requested && own) {
    // The calibration's vehicle version; a source naming no version means its latest. An
    // uploaded calibration may name a vehicle this database does not hold.
    auto made_for = catalog.ResolveVehicle(db, *own, pointer);
    if (!made_for.ok() && made_for.status().code() != StatusCode::kInvalidArgument) return made_for.status();
    const std::string made_for_label =
        made_for.ok() ? codec::VersionLabel(*made_for)
                      : own->name + (own->version > 0 ? " v" + std::to_string(own->version) : "") + " (not stored)";
    if (!made_for.ok() || made_for->name != out.vehicle.name || made_for->version != out.vehicle.version) {
      out.mismatch = "calibration '" + calibration.name + "' v" + std::to_string(calibration.version) +
                     " was made for " + made_for_label + "; run on " + codec::VersionLabel(out.vehicle);
      if (!allow_other) {
        return Status::FieldError(pointer, out.mismatch +
                                               ". Leave the vehicle out to run on its own vehicle, or set "
                                               "\"allow_other_vehicle\": true");
      }
    }
  }
  HEVCAL_ASSIGN_OR_RETURN(const auto vehicle, catalog.Vehicle(db, out.vehicle.name, out.vehicle.version));
  HEVCAL_ASSIGN_OR_RETURN(const auto decoded, catalog.Calibration(db, calibration.name, calibration.version));
  const int vehicle_gears = vehicle->model->gear_count();
  const int schedule_gears = decoded->document.calibration.schedule.gears;
  if (vehicle_gears != schedule_gears) {
    return Status::FieldError(pointer, codec::VersionLabel(out.vehicle) + " has " + std::to_string(vehicle_gears) +
                                           " gears, calibration '" + calibration.name + "' v" +
                                           std::to_string(calibration.version) + " schedules " +
                                           std::to_string(schedule_gears));
  }
  return out;
}

StoredCalibration StoredCalibrationOf(const storage::CalibrationPut& put) {
  return {put.info.name, put.info.version, put.info.sha256, put.info.state, put.created};
}

const codec::StructCodec<StoredCalibration>& StoredCalibrationCodec() {
  static const codec::StructCodec<StoredCalibration>* codec = [] {
    auto* c = new codec::StructCodec<StoredCalibration>();
    c->Member("name", &StoredCalibration::name, codec::StringType(), codec::Required(), "the calibration's name")
        .Member("version", &StoredCalibration::version, codec::IntegerType(1, "expected a version"), codec::Required(),
                "its version")
        .Member("sha256", &StoredCalibration::sha256, codec::StringType(), codec::Required(), "SHA-256 of its content")
        .Member("state", &StoredCalibration::state, codec::StringType(), codec::Required(), "draft or released")
        .Member("created", &StoredCalibration::created, codec::BoolType(), codec::Required(),
                "false when that content was already stored as that version");
    return c;
  }();
  return *codec;
}

Result<StoredCalibration> PutJobCalibration(service::Catalog& catalog, storage::Database& db, std::int64_t job_id,
                                            const std::string& created_by, const std::string& name,
                                            const Json& document, const std::string& note) {
  storage::NewCalibration record;
  record.name = name;
  record.content = document.dump();
  record.source = document.value("source", Json::object()).dump();
  record.job_id = job_id;
  record.note = note;
  record.created_by = created_by;
  HEVCAL_ASSIGN_OR_RETURN(const storage::CalibrationPut put, catalog.StoreCalibration(db, record));
  return StoredCalibrationOf(put);
}

Result<std::vector<ResolvedCycle>> ResolveCycleList(service::Catalog& catalog, storage::Database& db,
                                                    const std::vector<VersionReference>& references,
                                                    const std::string& field) {
  std::vector<ResolvedCycle> cycles;
  for (std::size_t i = 0; i < references.size(); ++i) {
    const std::string pointer = field + "/" + std::to_string(i);
    HEVCAL_ASSIGN_OR_RETURN(ResolvedCycle resolved, catalog.ResolveCycle(db, references[i], pointer));
    for (const ResolvedCycle& earlier : cycles) {
      if (earlier.name == resolved.name) return Status::FieldError(pointer, "names cycle '" + resolved.name + "' twice");
    }
    cycles.push_back(std::move(resolved));
  }
  return cycles;
}

Result<std::vector<ResolvedVersion>> ResolveCalibrationList(service::Catalog& catalog, storage::Database& db,
                                                            const std::vector<VersionReference>& references,
                                                            const std::string& field) {
  std::vector<ResolvedVersion> calibrations;
  for (std::size_t i = 0; i < references.size(); ++i) {
    const std::string pointer = field + "/" + std::to_string(i);
    HEVCAL_ASSIGN_OR_RETURN(ResolvedVersion resolved, catalog.ResolveCalibration(db, references[i], pointer));
    for (const ResolvedVersion& earlier : calibrations) {
      if (earlier.name == resolved.name && earlier.version == resolved.version) {
        return Status::FieldError(pointer, "names a calibration version twice");
      }
    }
    calibrations.push_back(std::move(resolved));
  }
  return calibrations;
}

Result<std::vector<ReadyCycle>> ReadyCycles(service::Catalog& catalog, storage::Database& db,
                                            const std::vector<ResolvedCycle>& cycles) {
  std::vector<ReadyCycle> ready;
  ready.reserve(cycles.size());
  for (const ResolvedCycle& c : cycles) {
    HEVCAL_ASSIGN_OR_RETURN(const auto cycle, catalog.Ready(db, c));
    ready.push_back(*cycle);
  }
  return ready;
}

}  // namespace hevcal::jobs
