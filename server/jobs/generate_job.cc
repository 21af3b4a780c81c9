// The "generate" job: a shift schedule for a stored vehicle version by exhaustive search
// (core/schedule_generator.h), stored as the next version of the named calibration.
//
// Request: {"type": "generate", "vehicle": REF, "calibration": "NAME",
//           "soc_dependent": false, "params": {generation params}, "torque_split": {...},
//           "shift_logic": {"min_time_in_gear_s": 2}, "note": "..."}
// Result:  {"calibration": {"name", "version", "sha256", "created"}}  created = false when
//          the same content was already stored as that version.
// The calibration's source records the vehicle and map versions, the job id, and the
// generator.
#include "core/schedule_generator.h"
#include "server/codec/calibration_json.h"
#include "server/codec/schedule_json.h"
#include "server/jobs/job_inputs.h"
#include "server/jobs/job_runner.h"
#include "server/storage/calibration_repository.h"
#include "server/storage/versioned_repository.h"

namespace hevcal::jobs {
namespace {

struct GenerateRequest {
  bool soc_dependent = false;
  GenerationParams params;
  Calibration calibration;  // name, shift logic and torque split; the schedule comes later
  std::string note;
};

Result<GenerateRequest> ParseRequest(const Json& request) {
  HEVCAL_RETURN_IF_ERROR(CheckFields(request, {"type", "vehicle", "calibration", "soc_dependent", "params",
                                               "torque_split", "shift_logic", "note"}));
  GenerateRequest parsed;
  const auto name = request.find("calibration");
  if (name == request.end() || !name->is_string()) {
    return Status::FieldError("/calibration", "expected the calibration's name (a string)");
  }
  parsed.calibration.name = name->get<std::string>();
  HEVCAL_RETURN_IF_ERROR(storage::ValidateResourceName(parsed.calibration.name).Prefixed("/calibration"));
  if (const auto it = request.find("soc_dependent"); it != request.end()) {
    if (!it->is_boolean()) return Status::FieldError("/soc_dependent", "expected true or false");
    parsed.soc_dependent = it->get<bool>();
  }
  if (const auto it = request.find("params"); it != request.end() && !it->is_null()) {
    auto params = codec::GenerationParamsFromJson(*it);
    if (!params.ok()) return params.status().Prefixed("/params");
    parsed.params = std::move(params).value();
  }
  HEVCAL_RETURN_IF_ERROR(CheckGenerationSize(parsed.params, parsed.soc_dependent).Prefixed("/params"));
  if (const auto it = request.find("torque_split"); it != request.end() && !it->is_null()) {
    HEVCAL_ASSIGN_OR_RETURN(parsed.calibration.torque_split, codec::TorqueSplitParamsFromJson(*it, "/torque_split"));
  }
  if (const auto it = request.find("shift_logic"); it != request.end() && !it->is_null()) {
    HEVCAL_RETURN_IF_ERROR(CheckFields(*it, {"min_time_in_gear_s"}).Prefixed("/shift_logic"));
    const auto t = it->find("min_time_in_gear_s");
    if (t != it->end()) {
      if (!t->is_number() || !(t->get<double>() >= 0)) {
        return Status::FieldError("/shift_logic/min_time_in_gear_s", "expected a number >= 0");
      }
      parsed.calibration.shift_logic.min_time_in_gear_s = t->get<double>();
    }
  }
  if (const auto it = request.find("note"); it != request.end() && !it->is_null()) {
    if (!it->is_string()) return Status::FieldError("/note", "expected a string");
    parsed.note = it->get<std::string>();
  }
  return parsed;
}

class GenerateRunner final : public JobRunner {
 public:
  std::string_view type() const override { return "generate"; }

  Result<Json> Prepare(storage::Database& db, const Json& request) const override {
    HEVCAL_RETURN_IF_ERROR(ParseRequest(request).status());
    if (!request.contains("vehicle")) return Status::FieldError("/vehicle", "missing");
    HEVCAL_ASSIGN_OR_RETURN(const Json vehicle, ResolveVehicleRef(db, request["vehicle"], "/vehicle"));
    return Json{{"vehicle", vehicle}, {"calibration", request["calibration"]}};
  }

  Result<Json> Run(const JobContext& context) const override {
    HEVCAL_ASSIGN_OR_RETURN(GenerateRequest request, ParseRequest(context.request()));
    const Json& vehicle_ref = context.inputs().at("vehicle");
    HEVCAL_ASSIGN_OR_RETURN(const LoadedVehicle loaded, LoadVehicle(context.db(), vehicle_ref));
    GenerationControl control;
    control.cancel = context.cancel_flag();
    control.progress = [&context](double fraction) { context.ReportProgress(0.99 * fraction); };
    HEVCAL_ASSIGN_OR_RETURN(request.calibration.schedule,
                            GenerateSchedule(*loaded.vehicle, request.params, request.soc_dependent, control));
    Json source = loaded.maps;
    source["vehicle"] = vehicle_ref;
    source["job_id"] = context.job_id();
    source["generator"] = "hevcal generate job";
    const Json document =
        codec::CalibrationToJson(request.calibration, source, codec::GenerationParamsToJson(request.params));
    storage::NewCalibration calibration;
    calibration.name = request.calibration.name;
    calibration.content = document.dump();
    calibration.source = source.dump();
    calibration.job_id = context.job_id();
    calibration.note = request.note;
    calibration.created_by = context.created_by();
    HEVCAL_ASSIGN_OR_RETURN(const storage::CalibrationPut put, storage::PutCalibration(context.db(), calibration));
    return Json{{"calibration",
                 {{"name", put.info.name},
                  {"version", put.info.version},
                  {"sha256", put.info.sha256},
                  {"state", put.info.state},
                  {"created", put.created}}}};
  }
};

}  // namespace

std::unique_ptr<JobRunner> MakeGenerateRunner() { return std::make_unique<GenerateRunner>(); }

std::vector<std::unique_ptr<JobRunner>> DefaultRunners() {
  std::vector<std::unique_ptr<JobRunner>> runners;
  runners.push_back(MakeGenerateRunner());
  runners.push_back(MakeSimulateRunner());
  runners.push_back(MakeSweepRunner());
  runners.push_back(MakeDpRunner());
  runners.push_back(MakeOptimizeRunner());
  return runners;
}

}  // namespace hevcal::jobs
