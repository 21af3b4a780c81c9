// The "sweep" job: every calibration × cycle × initial SOC of a request simulated into one
// Table-1 style table with % differences against a reference column (core/sweep.h). It
// runs on one thread, the worker's, so that a sweep occupies one worker and the pool bounds
// the CPU the jobs take.
//
// Request: {"type": "sweep", "vehicle": REF (optional: the first calibration's source
//           vehicle), "calibrations": [REF, ...], "cycles": [CYCLE, ...],
//           "initial_soc_pct": [30, 35, 40] (or one number; default [35]), "reference": 0}
// Result:  {"table": {sweep table JSON, server/codec/run_json.h}, "csv": "..."}
#include "core/limits.h"
#include "core/sweep.h"
#include "core/units.h"
#include "server/codec/run_json.h"
#include "server/jobs/job_inputs.h"
#include "server/jobs/job_runner.h"
#include "server/storage/calibration_repository.h"

namespace hevcal::jobs {
namespace {

Result<const Json*> NonEmptyArray(const Json& request, const char* key) {
  const auto it = request.find(key);
  if (it == request.end() || !it->is_array() || it->empty()) {
    return Status::FieldError(std::string("/") + key, "expected a non-empty array");
  }
  return &*it;
}

class SweepRunner final : public JobRunner {
 public:
  std::string_view type() const override { return "sweep"; }

  Result<Json> Prepare(storage::Database& db, const Json& request) const override {
    HEVCAL_RETURN_IF_ERROR(
        CheckFields(request, {"type", "vehicle", "calibrations", "cycles", "initial_soc_pct", "reference"}));
    HEVCAL_ASSIGN_OR_RETURN(const Json* calibration_refs, NonEmptyArray(request, "calibrations"));
    HEVCAL_ASSIGN_OR_RETURN(const Json* cycle_refs, NonEmptyArray(request, "cycles"));
    HEVCAL_ASSIGN_OR_RETURN(const Json socs, InitialSocPctList(request));
    Json calibrations = Json::array();
    for (std::size_t i = 0; i < calibration_refs->size(); ++i) {
      HEVCAL_ASSIGN_OR_RETURN(
          Json resolved, ResolveCalibrationRef(db, (*calibration_refs)[i], "/calibrations/" + std::to_string(i)));
      for (const Json& earlier : calibrations) {
        if (earlier == resolved) {
          return Status::FieldError("/calibrations/" + std::to_string(i), "names a calibration version twice");
        }
      }
      calibrations.push_back(std::move(resolved));
    }
    Json cycles = Json::array();
    for (std::size_t i = 0; i < cycle_refs->size(); ++i) {
      HEVCAL_ASSIGN_OR_RETURN(Json resolved, ResolveCycleRef(db, (*cycle_refs)[i], "/cycles/" + std::to_string(i)));
      for (const Json& earlier : cycles) {
        if (earlier["name"] == resolved["name"]) {
          return Status::FieldError("/cycles/" + std::to_string(i), "names a cycle twice");
        }
      }
      cycles.push_back(std::move(resolved));
    }
    const std::size_t columns = calibrations.size() * cycles.size() * socs.size();
    HEVCAL_RETURN_IF_ERROR(CheckLimit("/", &Limits::sweep_columns, static_cast<double>(columns)));
    int reference = 0;
    if (const auto it = request.find("reference"); it != request.end() && !it->is_null()) {
      if (!it->is_number_integer() || it->get<std::int64_t>() < 0 ||
          it->get<std::int64_t>() >= static_cast<std::int64_t>(columns)) {
        return Status::FieldError("/reference", "expected a column index 0.." + std::to_string(columns - 1));
      }
      reference = it->get<int>();
    }
    Json vehicle_reference;
    if (request.contains("vehicle")) {
      vehicle_reference = request["vehicle"];
    } else {
      HEVCAL_ASSIGN_OR_RETURN(const storage::CalibrationInfo first,
                              storage::GetCalibrationInfo(db, calibrations[0]["name"].get<std::string>(),
                                                          calibrations[0]["version"].get<std::int64_t>()));
      const Json source = Json::parse(first.source, nullptr, false);
      if (!source.is_object() || !source.contains("vehicle") || !source["vehicle"].is_object()) {
        return Status::FieldError("/vehicle", "missing, and the first calibration's source names no vehicle");
      }
      vehicle_reference = source["vehicle"];
      vehicle_reference.erase("sha256");
    }
    HEVCAL_ASSIGN_OR_RETURN(const Json vehicle, ResolveVehicleRef(db, vehicle_reference, "/vehicle"));
    HEVCAL_RETURN_IF_ERROR(CheckInitialSocWindow(db, vehicle, socs));
    return Json{{"vehicle", vehicle},
                {"calibrations", calibrations},
                {"cycles", cycles},
                {"initial_soc_pct", socs},
                {"reference", reference}};
  }

  Result<Json> Run(const JobContext& context) const override {
    const Json& inputs = context.inputs();
    storage::Database& db = context.db();
    HEVCAL_ASSIGN_OR_RETURN(const LoadedVehicle vehicle, LoadVehicle(db, inputs.at("vehicle")));
    SweepSpec spec;
    for (const Json& calibration : inputs.at("calibrations")) {
      HEVCAL_ASSIGN_OR_RETURN(Calibration loaded, LoadCalibration(db, calibration));
      spec.calibrations.push_back(std::move(loaded));
    }
    for (const Json& cycle : inputs.at("cycles")) {
      HEVCAL_ASSIGN_OR_RETURN(SweepCycle loaded, LoadCycle(db, cycle));
      spec.cycles.push_back(std::move(loaded));
    }
    for (const Json& soc : inputs.at("initial_soc_pct")) spec.initial_socs.push_back(units::PctToFraction(soc.get<double>()));
    spec.reference_column = inputs.at("reference").get<int>();
    spec.threads = 1;
    spec.cancel = context.cancel_flag();
    spec.progress = [&context](int done, int total) {
      context.ReportProgress(total > 0 ? 0.99 * done / total : 0.0);
    };
    HEVCAL_ASSIGN_OR_RETURN(const SweepTable table, RunSweep(vehicle.vehicle, spec));
    return Json{{"table", codec::SweepTableToJson(table)}, {"csv", codec::SweepTableToCsv(table)}};
  }
};

}  // namespace

std::unique_ptr<JobRunner> MakeSweepRunner() { return std::make_unique<SweepRunner>(); }

}  // namespace hevcal::jobs
