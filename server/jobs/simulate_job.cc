// The "simulate" job: one drive-cycle simulation (core/simulator.h) of a stored
// calibration version on a stored vehicle version, stored as a run with its time series.
//
// Request: {"type": "simulate", "vehicle": REF (optional: the vehicle version the
//           calibration was made for), "allow_other_vehicle": false, "calibration": REF,
//           "cycle": "udds" | {"name","version"} | "eec" | "eec2", "initial_soc_pct": 35,
//           "timeseries": true}
// Inputs:  {"vehicle", "calibration", "cycle" (resolved), "initial_soc_pct", "vehicle_mismatch"?}
// Result:  {"run_id": 42, "summary": {summary JSON, server/codec/run_json.h}, "vehicle_mismatch"?}
// Another vehicle than the calibration's is a 400 unless allow_other_vehicle; the run then
// records the mismatch (job_fields.h ResolveRunVehicle).
#include <span>
#include <utility>

#include "core/simulator.h"
#include "core/units.h"
#include "server/codec/run_json.h"
#include "server/jobs/job_fields.h"
#include "server/jobs/job_runner.h"
#include "server/storage/run_repository.h"

namespace hevcal::jobs {
namespace {

using codec::Optional;
using codec::Required;
using codec::StructCodec;

struct SimulateRequest : JobRequest {
  std::optional<VersionReference> vehicle;
  VersionReference calibration;
  VersionReference cycle;
  double initial_soc_pct = 35.0;
  bool timeseries = true;
  bool allow_other_vehicle = false;
};

struct SimulateInputs : JobInputs {
  ResolvedVersion vehicle;
  ResolvedVersion calibration;
  ResolvedCycle cycle;
  double initial_soc_pct = 35.0;
  std::optional<std::string> vehicle_mismatch;
};

struct SimulateResult {
  std::int64_t run_id = 0;
  Json summary;
  std::optional<std::string> vehicle_mismatch;
};

const StructCodec<SimulateRequest>& RequestFields() {
  static const auto* codec = [] {
    auto* c = new StructCodec<SimulateRequest>();
    c->Member("calibration", &SimulateRequest::calibration, ReferenceType(true), Required(),
              "the calibration (name, {name, version}; version may be \"released\")")
        .Member("cycle", &SimulateRequest::cycle, ReferenceType(), Required(),
                "a stored cycle, or the composite eec or eec2 (needs the stored udds, hwfet and us06)")
        .Member("initial_soc_pct", &SimulateRequest::initial_soc_pct,
                codec::OpenIntervalType(0, 100, "expected a number between 0 and 100 (exclusive)"), Optional(),
                "initial SOC in %, inside the battery's window; default 35")
        .Member("timeseries", &SimulateRequest::timeseries, codec::BoolType(), Optional(false),
                "store the per-step time series; default true")
        .Member("vehicle", &SimulateRequest::vehicle, ReferenceType(),
                "the vehicle; default the one the calibration was made for")
        .Member("allow_other_vehicle", &SimulateRequest::allow_other_vehicle, codec::BoolType(), Optional(false),
                kAllowOtherVehicleDoc);
    return c;
  }();
  return *codec;
}

const StructCodec<SimulateInputs>& InputFields() {
  static const auto* codec = [] {
    auto* c = new StructCodec<SimulateInputs>();
    c->Member("vehicle", &SimulateInputs::vehicle, ResolvedVersionType(), Required(), "the vehicle version")
        .Member("calibration", &SimulateInputs::calibration, ResolvedVersionType(), Required(),
                "the calibration version")
        .Member("cycle", &SimulateInputs::cycle, ResolvedCycleType(), Required(), "the cycle version(s)")
        .Member("initial_soc_pct", &SimulateInputs::initial_soc_pct, codec::AtLeastType(0, "expected a number"),
                Required(), "initial SOC, %")
        .Member("vehicle_mismatch", &SimulateInputs::vehicle_mismatch, codec::StringType(),
                "set when the vehicle is not the calibration's own");
    return c;
  }();
  return *codec;
}

const StructCodec<SimulateResult>& ResultFields() {
  static const auto* codec = [] {
    auto* c = new StructCodec<SimulateResult>();
    c->Member("run_id", &SimulateResult::run_id, codec::IntegerType(1, "expected a run id"), Required(),
              "the stored run (GET /api/v1/runs/{id})")
        .Member("summary", &SimulateResult::summary, codec::JsonType(codec::SimulationSummarySchema()), Required(),
                "the run's summary")
        .Member("vehicle_mismatch", &SimulateResult::vehicle_mismatch, codec::StringType(),
                "set when the vehicle is not the calibration's own");
    return c;
  }();
  return *codec;
}

class SimulateRunner final : public TypedJobRunner<SimulateRequest, SimulateInputs, SimulateResult> {
 public:
  std::string_view type() const override { return "simulate"; }
  std::string_view summary() const override {
    return "one drive-cycle simulation of a calibration on a vehicle, stored as a run with its time series";
  }

 protected:
  const StructCodec<SimulateRequest>& RequestCodec() const override { return RequestFields(); }
  const StructCodec<SimulateInputs>& InputsCodec() const override { return InputFields(); }
  const StructCodec<SimulateResult>& ResultCodec() const override { return ResultFields(); }

  Result<SimulateInputs> PrepareTyped(service::Catalog& catalog, storage::Database& db,
                                      const SimulateRequest& request) const override {
    SimulateInputs inputs;
    inputs.initial_soc_pct = request.initial_soc_pct;
    HEVCAL_ASSIGN_OR_RETURN(inputs.calibration, catalog.ResolveCalibration(db, request.calibration, "/calibration"));
    HEVCAL_ASSIGN_OR_RETURN(const RunVehicle vehicle, ResolveRunVehicle(catalog, db, inputs.calibration, request.vehicle,
                                                                        request.allow_other_vehicle));
    inputs.vehicle = vehicle.vehicle;
    if (!vehicle.mismatch.empty()) inputs.vehicle_mismatch = vehicle.mismatch;
    HEVCAL_ASSIGN_OR_RETURN(inputs.cycle, catalog.ResolveCycle(db, request.cycle, "/cycle"));
    HEVCAL_RETURN_IF_ERROR(catalog.CheckSocInWindow(db, inputs.vehicle, inputs.initial_soc_pct, "/initial_soc_pct"));
    return inputs;
  }

  Result<SimulateResult> RunTyped(const JobContext& context, const SimulateRequest& request,
                                  const SimulateInputs& inputs) const override {
    service::Catalog& catalog = context.catalog();
    storage::Database& db = context.db();
    HEVCAL_ASSIGN_OR_RETURN(const auto vehicle, catalog.Vehicle(db, inputs.vehicle.name, inputs.vehicle.version));
    HEVCAL_ASSIGN_OR_RETURN(const auto calibration,
                            catalog.Calibration(db, inputs.calibration.name, inputs.calibration.version));
    HEVCAL_ASSIGN_OR_RETURN(const auto cycle, catalog.Ready(db, inputs.cycle));
    const Calibration& cal = calibration->document.calibration;
    HEVCAL_ASSIGN_OR_RETURN(const Simulator simulator, Simulator::Create(vehicle->model, cal));

    SimulationOptions options;
    options.initial_soc = units::PctToFraction(inputs.initial_soc_pct);
    options.record_timeseries = request.timeseries;
    options.segments = cycle->segments;
    options.cancel = context.cancel_flag();
    options.progress = [&context](double fraction) { context.ReportProgress(0.98 * fraction); };
    HEVCAL_ASSIGN_OR_RETURN(const SimulationResult result, simulator.Run(cycle->cycle, options));

    const codec::RunLabels labels = codec::LabelsFor(*cycle, cal.name, std::string(StrategyName(cal.torque_split.strategy)));
    SimulateResult out;
    out.summary = codec::SimulationSummaryToJson(result, labels);
    out.vehicle_mismatch = inputs.vehicle_mismatch;

    storage::RunRecord run;
    run.job_id = context.job_id();
    run.vehicle_name = inputs.vehicle.name;
    run.vehicle_version = inputs.vehicle.version;
    run.calibration_name = inputs.calibration.name;
    run.calibration_version = inputs.calibration.version;
    run.cycle = cycle->name;
    run.cycle_inputs = codec::ResolvedCycleToJson(inputs.cycle).dump();
    run.initial_soc_pct = inputs.initial_soc_pct;
    run.summary = out.summary.dump();
    run.vehicle_mismatch = inputs.vehicle_mismatch.value_or("");
    run.created_by = context.created_by();
    const std::span<const TimeSeriesRow> rows =
        request.timeseries ? std::span<const TimeSeriesRow>(result.timeseries) : std::span<const TimeSeriesRow>();
    const std::string csv = request.timeseries ? codec::TimeSeriesToCsv(result.timeseries) : std::string();
    HEVCAL_ASSIGN_OR_RETURN(out.run_id, storage::InsertRun(db, run, csv, codec::TimeSeriesColumnsJson(rows).dump()));
    return out;
  }
};

}  // namespace

std::unique_ptr<JobRunner> MakeSimulateRunner() { return std::make_unique<SimulateRunner>(); }

}  // namespace hevcal::jobs
