// The "generate" job: a shift schedule for a stored vehicle version by exhaustive search
// (core/schedule_generator.h), stored as the next version of the named calibration.
//
// Request: {"type": "generate", "vehicle": REF, "calibration": "NAME",
//           "soc_dependent": false, "params": {generation params}, "torque_split": {...},
//           "shift_logic": {"min_time_in_gear_s": 2}, "note": "..."}
// Inputs:  {"vehicle": {"name", "version", "sha256"}, "calibration": "NAME"}
// Result:  {"calibration": {"name", "version", "sha256", "state", "created"}}  created = false
//          when the same content was already stored as that version.
// The calibration's source records the vehicle and map versions, the job id, and the
// generator.
#include "core/schedule_generator.h"
#include "server/codec/calibration_json.h"
#include "server/codec/schedule_json.h"
#include "server/jobs/job_fields.h"
#include "server/jobs/job_runner.h"

namespace hevcal::jobs {
namespace {

using codec::Optional;
using codec::Required;
using codec::StructCodec;

struct GenerateRequest : JobRequest {
  VersionReference vehicle;
  std::string calibration;
  bool soc_dependent = false;
  GenerationParams params;
  TorqueSplitParams torque_split;
  ShiftLogicParams shift_logic;
  std::string note;
};

struct GenerateInputs : JobInputs {
  ResolvedVersion vehicle;
  std::string calibration;
};

struct GenerateResult {
  StoredCalibration calibration;
};

// The order of the fields is the order their errors are reported in.
const StructCodec<GenerateRequest>& RequestFields() {
  static const auto* codec = [] {
    auto* c = new StructCodec<GenerateRequest>();
    c->Member("calibration", &GenerateRequest::calibration, NameType("expected the calibration's name (a string)"),
              Required("expected the calibration's name (a string)"),
              "the calibration to store the schedule as (its next version)")
        .Member("soc_dependent", &GenerateRequest::soc_dependent, codec::BoolType(), Optional(false),
                "true: a SOC-dependent (3-D) schedule; default false")
        .Member("params", &GenerateRequest::params, GenerationParamsType(), Optional(),
                "generation parameters; defaults of core/schedule_generator.h")
        .Member("torque_split", &GenerateRequest::torque_split, TorqueSplitType(), Optional(),
                "the torque split stored with the calibration; default the paper's cost function")
        .Member("shift_logic", &GenerateRequest::shift_logic, ShiftLogicType(), Optional(), "the shift logic")
        .Member("note", &GenerateRequest::note, codec::StringType(), Optional(), "a note stored with the version")
        .Member("vehicle", &GenerateRequest::vehicle, ReferenceType(), Required(), "the vehicle (name or {name, version})");
    return c;
  }();
  return *codec;
}

const StructCodec<GenerateInputs>& InputFields() {
  static const auto* codec = [] {
    auto* c = new StructCodec<GenerateInputs>();
    c->Member("vehicle", &GenerateInputs::vehicle, ResolvedVersionType(), Required(), "the vehicle version")
        .Member("calibration", &GenerateInputs::calibration, codec::StringType(), Required(), "the calibration name");
    return c;
  }();
  return *codec;
}

const StructCodec<GenerateResult>& ResultFields() {
  static const auto* codec = [] {
    auto* c = new StructCodec<GenerateResult>();
    c->Member("calibration", &GenerateResult::calibration, codec::StructType(StoredCalibrationCodec()), Required(),
              "the stored calibration version");
    return c;
  }();
  return *codec;
}

class GenerateRunner final : public TypedJobRunner<GenerateRequest, GenerateInputs, GenerateResult> {
 public:
  std::string_view type() const override { return "generate"; }
  std::string_view summary() const override {
    return "a shift schedule for a vehicle by exhaustive search, stored as the next version of a calibration";
  }

 protected:
  const StructCodec<GenerateRequest>& RequestCodec() const override { return RequestFields(); }
  const StructCodec<GenerateInputs>& InputsCodec() const override { return InputFields(); }
  const StructCodec<GenerateResult>& ResultCodec() const override { return ResultFields(); }

  Result<GenerateInputs> PrepareTyped(service::Catalog& catalog, storage::Database& db,
                                      const GenerateRequest& request) const override {
    // The schedule's size (core/limits.h) before it is queued.
    HEVCAL_RETURN_IF_ERROR(CheckGenerationSize(request.params, request.soc_dependent).Prefixed("/params"));
    GenerateInputs inputs;
    HEVCAL_ASSIGN_OR_RETURN(inputs.vehicle, catalog.ResolveVehicle(db, request.vehicle, "/vehicle"));
    inputs.calibration = request.calibration;
    return inputs;
  }

  Result<GenerateResult> RunTyped(const JobContext& context, const GenerateRequest& request,
                                  const GenerateInputs& inputs) const override {
    HEVCAL_ASSIGN_OR_RETURN(const auto vehicle,
                            context.catalog().Vehicle(context.db(), inputs.vehicle.name, inputs.vehicle.version));
    GenerationControl control;
    control.cancel = context.cancel_flag();
    control.progress = [&context](double fraction) { context.ReportProgress(0.99 * fraction); };
    Calibration calibration;
    calibration.name = request.calibration;
    calibration.torque_split = request.torque_split;
    calibration.shift_logic = request.shift_logic;
    HEVCAL_ASSIGN_OR_RETURN(calibration.schedule,
                            GenerateSchedule(*vehicle->model, request.params, request.soc_dependent, control));
    Json source = vehicle->MapsJson();
    source["vehicle"] = codec::ResolvedVersionToJson(inputs.vehicle);
    source["job_id"] = context.job_id();
    source["generator"] = "hevcal generate job";
    const Json document = codec::CalibrationToJson(calibration, source, codec::GenerationParamsToJson(request.params));
    GenerateResult result;
    HEVCAL_ASSIGN_OR_RETURN(result.calibration,
                            PutJobCalibration(context.catalog(), context.db(), context.job_id(), context.created_by(),
                                              request.calibration, document, request.note));
    return result;
  }
};

}  // namespace

std::unique_ptr<JobRunner> MakeGenerateRunner() { return std::make_unique<GenerateRunner>(); }

std::vector<std::unique_ptr<JobRunner>> DefaultRunners(const RunnerOptions& options) {
  std::vector<std::unique_ptr<JobRunner>> runners;
  runners.push_back(MakeGenerateRunner());
  runners.push_back(MakeSimulateRunner());
  runners.push_back(MakeSweepRunner());
  runners.push_back(MakeDpRunner());
  runners.push_back(MakeOptimizeRunner());
  runners.push_back(MakeCalibrateRunner());
  runners.push_back(MakeCompareRunner());
  runners.push_back(MakeTestRunRunner());
  runners.push_back(MakeValidateRunner(options.validation));
  return runners;
}

}  // namespace hevcal::jobs
