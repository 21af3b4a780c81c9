// The "validate" job: the release gate's evidence (issue 12). It runs a calibration version
// on its vehicle over the deployment's checklist (core/validation.h; the "validation" object
// of the server config, default eec2 from 30, 35 and 40 %, udds, hwfet, us06), stores every
// case as a run (job_part = the case's index) and the report as the version's latest
// validation (storage/validation_repository.h), which POST .../release requires to have
// passed (service/releases.h).
//
// Request: {"type": "validate", "calibration": REF, "vehicle": REF (optional: the one the
//           calibration was made for), "allow_other_vehicle": false, "timeseries": true}
// Inputs:  {"calibration", "vehicle", "vehicle_mismatch"?, "cycles": [one per case],
//           "params": {the checklist and limits it ran with, codec/validation_json.h}}
// Result:  {"passed", "failures": ["udds from 35 %: charge_sustaining: ...", ...],
//           "vehicle": {"name","version","sha256"}, "vehicle_mismatch"?,
//           "cases": [{"cycle", "initial_soc_pct", "passed", "run_id", "run": "/api/v1/runs/ID",
//                      "checks": [{"name", "gated", "passed", "measured", "threshold", "unit",
//                                  "detail"}], "dp_fuel_g"?, "gap_to_dp_pct"?}]}
// A validation on another vehicle (allow_other_vehicle) is stored and shown, but does not
// open the gate.
#include <map>
#include <span>
#include <utility>

#include "core/units.h"
#include "core/validation.h"
#include "server/codec/run_json.h"
#include "server/codec/validation_json.h"
#include "server/jobs/job_fields.h"
#include "server/jobs/job_runner.h"
#include "server/storage/run_repository.h"
#include "server/storage/validation_repository.h"

namespace hevcal::jobs {
namespace {

using codec::Optional;
using codec::Required;
using codec::StructCodec;

struct ValidateRequest : JobRequest {
  VersionReference calibration;
  std::optional<VersionReference> vehicle;
  bool allow_other_vehicle = false;
  bool timeseries = true;
};

struct ValidateInputs : JobInputs {
  ResolvedVersion calibration;
  ResolvedVersion vehicle;
  std::optional<std::string> vehicle_mismatch;
  std::vector<ResolvedCycle> cycles;  // one per checklist case
  ValidationParams params;
};

struct ValidateResult {
  bool passed = false;
  Json failures = Json::array();
  ResolvedVersion vehicle;
  std::optional<std::string> vehicle_mismatch;
  Json cases = Json::array();
};

codec::ValueType<ValidationParams> ValidationParamsType() {
  return {[](const Json& v, const std::string& p, ValidationParams& out) -> Status {
            auto params = codec::ValidationParamsFromJson(v);
            if (!params.ok()) return params.status().Prefixed(p);
            out = std::move(params).value();
            return Status::Ok();
          },
          [](const ValidationParams& params) { return codec::ValidationParamsToJson(params); },
          Json{{"type", "object"},
               {"description", "the checklist and limits (the server config's \"validation\", README \"Release gate\")"}}};
}

Json CheckSchema() {
  Json number_or_null = {{"type", {"number", "null"}}};
  return {{"type", "object"},
          {"required", {"name", "gated", "passed", "measured", "threshold", "unit", "detail"}},
          {"properties",
           {{"name", {{"enum", {"charge_sustaining", "trace", "hunting", "energy_balance", "gap_to_dp"}}}},
            {"gated", {{"type", "boolean"}, {"description", "false: reported, never fails the case"}}},
            {"passed", {{"type", "boolean"}}},
            {"measured", number_or_null},
            {"threshold", number_or_null},
            {"unit", {{"type", "string"}}},
            {"detail", {{"type", "string"}, {"description", "one sentence with the numbers"}}}}}};
}

Json CasesSchema() {
  return {{"type", "array"},
          {"items",
           {{"type", "object"},
            {"required", {"cycle", "initial_soc_pct", "passed", "checks", "run_id", "run"}},
            {"properties",
             {{"cycle", {{"type", "string"}}},
              {"initial_soc_pct", {{"type", "number"}}},
              {"passed", {{"type", "boolean"}, {"description", "every gated check passed"}}},
              {"run_id", {{"type", "integer"}, {"description", "the stored run of the case"}}},
              {"run", {{"type", "string"}, {"description", "its location, /api/v1/runs/{id}"}}},
              {"checks", {{"type", "array"}, {"items", CheckSchema()}}},
              {"dp_fuel_g", {{"type", {"number", "null"}}}},
              {"gap_to_dp_pct", {{"type", {"number", "null"}}}}}}}}};
}

const StructCodec<ValidateRequest>& RequestFields() {
  static const auto* codec = [] {
    auto* c = new StructCodec<ValidateRequest>();
    c->Member("calibration", &ValidateRequest::calibration, ReferenceType(true), Required(),
              "the calibration version (name, {name, version}; version may be \"released\")")
        .Member("vehicle", &ValidateRequest::vehicle, ReferenceType(),
                "the vehicle; default the one the calibration was made for")
        .Member("allow_other_vehicle", &ValidateRequest::allow_other_vehicle, codec::BoolType(), Optional(false),
                std::string(kAllowOtherVehicleDoc) + " (such a validation never opens the release gate)")
        .Member("timeseries", &ValidateRequest::timeseries, codec::BoolType(), Optional(false),
                "store each case's per-step time series with its run; default true");
    return c;
  }();
  return *codec;
}

const StructCodec<ValidateInputs>& InputFields() {
  static const auto* codec = [] {
    auto* c = new StructCodec<ValidateInputs>();
    c->Member("calibration", &ValidateInputs::calibration, ResolvedVersionType(), Required(),
              "the calibration version")
        .Member("vehicle", &ValidateInputs::vehicle, ResolvedVersionType(), Required(), "the vehicle version")
        .Member("vehicle_mismatch", &ValidateInputs::vehicle_mismatch, codec::StringType(),
                "set when the vehicle is not the calibration's own")
        .Member("cycles", &ValidateInputs::cycles, codec::ArrayType(ResolvedCycleType(), "expected cycles"),
                Required(), "the cycle version(s) of each checklist case")
        .Member("params", &ValidateInputs::params, ValidationParamsType(), Required(),
                "the checklist and limits it ran with");
    return c;
  }();
  return *codec;
}

const StructCodec<ValidateResult>& ResultFields() {
  static const auto* codec = [] {
    auto* c = new StructCodec<ValidateResult>();
    c->Member("passed", &ValidateResult::passed, codec::BoolType(), Required(),
              "every gated check of every case passed")
        .Member("failures", &ValidateResult::failures,
                codec::JsonType({{"type", "array"}, {"items", {{"type", "string"}}}}), Required(),
                "one line per failing check: \"udds from 35 %: charge_sustaining: ...\"")
        .Member("vehicle", &ValidateResult::vehicle, ResolvedVersionType(), Required(), "the vehicle it ran on")
        .Member("vehicle_mismatch", &ValidateResult::vehicle_mismatch, codec::StringType(),
                "set when that is not the calibration's own vehicle (the gate stays closed)")
        .Member("cases", &ValidateResult::cases, codec::JsonType(CasesSchema()), Required(),
                "each case with its checks and its stored run");
    return c;
  }();
  return *codec;
}

class ValidateRunner final : public TypedJobRunner<ValidateRequest, ValidateInputs, ValidateResult> {
 public:
  explicit ValidateRunner(ValidationParams params) : params_(std::move(params)) {}

  std::string_view type() const override { return "validate"; }
  std::string_view summary() const override {
    return "the release gate's evidence: a calibration on its vehicle over the deployment's checklist, each case "
           "stored as a run, the report stored as the version's latest validation";
  }

 protected:
  const StructCodec<ValidateRequest>& RequestCodec() const override { return RequestFields(); }
  const StructCodec<ValidateInputs>& InputsCodec() const override { return InputFields(); }
  const StructCodec<ValidateResult>& ResultCodec() const override { return ResultFields(); }

  Result<ValidateInputs> PrepareTyped(service::Catalog& catalog, storage::Database& db,
                                      const ValidateRequest& request) const override {
    ValidateInputs inputs;
    inputs.params = params_;
    HEVCAL_ASSIGN_OR_RETURN(inputs.calibration, catalog.ResolveCalibration(db, request.calibration, "/calibration"));
    HEVCAL_ASSIGN_OR_RETURN(RunVehicle vehicle, ResolveRunVehicle(catalog, db, inputs.calibration, request.vehicle,
                                                                  request.allow_other_vehicle));
    inputs.vehicle = vehicle.vehicle;
    if (!vehicle.mismatch.empty()) inputs.vehicle_mismatch = vehicle.mismatch;
    HEVCAL_ASSIGN_OR_RETURN(const auto calibration,
                            catalog.Calibration(db, inputs.calibration.name, inputs.calibration.version));
    const double target_pct = units::FractionToPct(calibration->document.calibration.torque_split.soc_target);
    // The checklist is the deployment's: what it lacks is the server's to fix, not the request's.
    for (std::size_t i = 0; i < params_.checklist.size(); ++i) {
      const ValidationCase& c = params_.checklist[i];
      const std::string what = "the deployment's validation checklist (config \"validation\", case " +
                               std::to_string(i) + ", " + c.cycle + ")";
      codec::VersionReference ref;
      ref.name = c.cycle;
      auto cycle = catalog.ResolveCycle(db, ref, "/validation/checklist/" + std::to_string(i) + "/cycle");
      if (!cycle.ok()) {
        if (cycle.status().code() != StatusCode::kInvalidArgument) return cycle.status();
        return Status::FailedPrecondition(what + ": " + cycle.status().Reason());
      }
      inputs.cycles.push_back(std::move(cycle).value());
      const double soc_pct = c.initial_soc ? units::FractionToPct(*c.initial_soc) : target_pct;
      const Status in_window = catalog.CheckSocInWindow(db, inputs.vehicle, soc_pct, "/initial_soc_pct");
      if (!in_window.ok()) return Status::FailedPrecondition(what + ": " + in_window.Reason());
    }
    return inputs;
  }

  Result<ValidateResult> RunTyped(const JobContext& context, const ValidateRequest& request,
                                  const ValidateInputs& inputs) const override {
    service::Catalog& catalog = context.catalog();
    storage::Database& db = context.db();
    HEVCAL_ASSIGN_OR_RETURN(const auto vehicle, catalog.Vehicle(db, inputs.vehicle.name, inputs.vehicle.version));
    HEVCAL_ASSIGN_OR_RETURN(const auto calibration,
                            catalog.Calibration(db, inputs.calibration.name, inputs.calibration.version));
    const Calibration& cal = calibration->document.calibration;
    if (inputs.cycles.size() != inputs.params.checklist.size()) {
      return Status::DataLoss("the stored inputs have " + std::to_string(inputs.cycles.size()) + " cycles for " +
                              std::to_string(inputs.params.checklist.size()) + " checklist cases");
    }
    // The cycle versions resolved at submit, by name (a composite's stored cycles too).
    std::map<std::string, ResolvedVersion, std::less<>> pinned;
    for (const ResolvedCycle& c : inputs.cycles) {
      if (!c.composite) pinned[c.name] = c.stored;
      for (const ResolvedVersion& v : c.cycles) pinned[v.name] = v;
    }
    const CycleLookup lookup = [&](const std::string& name) -> Result<DriveCycle> {
      const auto it = pinned.find(name);
      if (it == pinned.end()) return Status::NotFound("cycle '" + name + "' was not resolved at submit");
      HEVCAL_ASSIGN_OR_RETURN(const auto stored, catalog.Cycle(db, it->second.name, it->second.version));
      return stored->cycle;
    };
    ValidationParams params = inputs.params;
    params.record_timeseries = request.timeseries;
    params.cancel = context.cancel_flag();
    HEVCAL_ASSIGN_OR_RETURN(const Powertrain powertrain, Powertrain::Create(vehicle->model));
    HEVCAL_ASSIGN_OR_RETURN(const ValidationReport report, RunValidation(powertrain, cal, params, lookup));
    context.ReportProgress(0.9);

    ValidateResult out;
    out.passed = report.passed;
    out.failures = report.failures;
    out.vehicle = inputs.vehicle;
    out.vehicle_mismatch = inputs.vehicle_mismatch;
    Json cases = codec::ValidationReportToJson(report)["cases"];
    const std::string strategy(StrategyName(cal.torque_split.strategy));
    for (std::size_t i = 0; i < report.cases.size(); ++i) {
      const ValidationCaseResult& c = report.cases[i];
      HEVCAL_ASSIGN_OR_RETURN(const auto cycle, catalog.Ready(db, inputs.cycles[i]));
      const codec::RunLabels labels = codec::LabelsFor(*cycle, cal.name, strategy);
      storage::RunRecord run;
      run.job_id = context.job_id();
      run.job_part = static_cast<std::int64_t>(i);
      run.vehicle_name = inputs.vehicle.name;
      run.vehicle_version = inputs.vehicle.version;
      run.calibration_name = inputs.calibration.name;
      run.calibration_version = inputs.calibration.version;
      run.cycle = cycle->name;
      run.cycle_inputs = codec::ResolvedCycleToJson(inputs.cycles[i]).dump();
      run.initial_soc_pct = units::FractionToPct(c.initial_soc);
      run.summary = codec::SimulationSummaryToJson(c.run, labels, params.metrics).dump();
      run.vehicle_mismatch = inputs.vehicle_mismatch.value_or("");
      run.created_by = context.created_by();
      const std::span<const TimeSeriesRow> rows(c.run.timeseries);
      const std::string csv = request.timeseries ? codec::TimeSeriesToCsv(c.run.timeseries) : std::string();
      HEVCAL_ASSIGN_OR_RETURN(const std::int64_t run_id,
                              storage::InsertRun(db, run, csv, codec::TimeSeriesColumnsJson(rows).dump()));
      Json& e = cases[i];
      e.erase("summary");  // the run has it
      e["run_id"] = run_id;
      e["run"] = "/api/v1/runs/" + std::to_string(run_id);
    }
    out.cases = std::move(cases);

    storage::ValidationRecord record;
    record.job_id = context.job_id();
    record.name = inputs.calibration.name;
    record.version = inputs.calibration.version;
    record.vehicle_name = inputs.vehicle.name;
    record.vehicle_version = inputs.vehicle.version;
    record.vehicle_mismatch = inputs.vehicle_mismatch.value_or("");
    record.passed = out.passed;
    record.report = ResultFields().Write(out).dump();
    record.params = codec::ValidationParamsToJson(inputs.params).dump();
    record.created_by = context.created_by();
    HEVCAL_RETURN_IF_ERROR(storage::PutValidation(db, record).status());
    return out;
  }

 private:
  const ValidationParams params_;
};

}  // namespace

std::unique_ptr<JobRunner> MakeValidateRunner(ValidationParams params) {
  return std::make_unique<ValidateRunner>(std::move(params));
}

}  // namespace hevcal::jobs
