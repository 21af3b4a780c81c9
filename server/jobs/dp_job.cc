// The "dp" job: the dynamic-programming optimum of a stored cycle (core/dp.h) for a stored
// vehicle version, optionally the gap of a stored calibration to it, and optionally the
// DP-derived schedule (core/dp_schedule.h) stored as the next version of a calibration.
//
// Request: {"type": "dp", "vehicle": REF (optional when "calibration" is given: its source
//           vehicle), "cycle": CYCLE, "initial_soc_pct": 35,
//           "params": {DP params JSON, server/codec/dp_json.h},
//           "calibration": REF (optional: simulated on the same cycle and SOC for its gap
//                               to the optimum; its torque split and shift logic also drive
//                               the derived schedule),
//           "gap_decomposition": false (optional, needs "calibration": the optimum is then
//                                   held to the calibration's end SOC, and its gap split
//                                   into its gears' and its torque split's shares,
//                                   core/comparison.h DecomposeCalibrationGap),
//           "derived_calibration": "NAME" (optional), "note": "..."}
// Inputs:  {"vehicle", "cycle", "calibration"?, "initial_soc_pct"}
// Result:  {"summary": {DP result JSON: the optimal run's summary and "dp"},
//           "timeseries": "/api/v1/jobs/{id}/timeseries" (the optimal trajectory, stored in
//                         dp_timeseries like a run's series),
//           "calibration": {"name", "version", "fuel_g", "final_soc_pct",
//                           "soc_corrected_fuel_g", "gap_to_dp_pct",
//                           "decomposition": {...} (with "gap_decomposition",
//                                                   server/codec/dp_json.h)}  (with "calibration"),
//           "derived": {"calibration": {"name", "version", "sha256", "state", "created"},
//                       "fuel_g", "final_soc_pct", "soc_corrected_fuel_g",
//                       "gap_to_dp_pct"}                                   (with "derived_calibration")
// The derived calibration's source records the vehicle and map versions, the cycle, the
// initial SOC, the job, the DP's params and figures and its gap to the DP
// ("gap_to_dp_pct"); its schedule has no generation params (it was not generated).
// Like the sweep job it runs on the worker's thread (params.threads defaults to 1 here),
// so the worker pool keeps bounding the CPU the jobs take.
#include <chrono>
#include <utility>

#include "core/comparison.h"
#include "core/dp.h"
#include "core/dp_schedule.h"
#include "core/units.h"
#include "server/codec/calibration_json.h"
#include "server/codec/dp_json.h"
#include "server/codec/model_json.h"
#include "server/codec/run_json.h"
#include "server/jobs/job_fields.h"
#include "server/jobs/job_runner.h"
#include "server/storage/run_repository.h"

namespace hevcal::jobs {
namespace {

using codec::Optional;
using codec::Required;
using codec::StructCodec;

struct DpRequest : JobRequest {
  std::optional<VersionReference> vehicle;
  bool allow_other_vehicle = false;
  VersionReference cycle;
  std::vector<double> initial_soc_pct = {35.0};  // exactly one
  std::optional<Json> params;                    // read with the vehicle at submit
  std::optional<VersionReference> calibration;
  std::optional<std::string> derived_calibration;
  bool gap_decomposition = false;
  std::string note;
};

struct DpInputs : JobInputs {
  ResolvedVersion vehicle;
  std::optional<std::string> vehicle_mismatch;
  ResolvedCycle cycle;
  std::optional<ResolvedVersion> calibration;
  double initial_soc_pct = 35.0;
};

struct DpJobResult {
  Json summary;
  std::string timeseries;  // the optimal trajectory's series: /api/v1/jobs/{id}/timeseries
  std::optional<Json> calibration;
  std::optional<Json> derived;
};

Json GapFiguresSchema() {
  return Json{{"type", "object"},
              {"required", {"fuel_g", "final_soc_pct", "soc_corrected_fuel_g", "gap_to_dp_pct"}},
              {"properties",
               {{"name", {{"type", "string"}}},
                {"version", {{"type", "integer"}}},
                {"fuel_g", {{"type", "number"}}},
                {"final_soc_pct", {{"type", "number"}}},
                {"soc_corrected_fuel_g", {{"type", "number"}}},
                {"vehicle_fuel_economy_mpgge", {{"type", "number"}}},
                {"gap_to_dp_pct", {{"type", "number"}}},
                {"decomposition", codec::GapDecompositionSchema()},
                {"calibration", StoredCalibrationCodec().Schema()}}}};
}

const StructCodec<DpRequest>& RequestFields() {
  static const auto* codec = [] {
    auto* c = new StructCodec<DpRequest>();
    c->Member("cycle", &DpRequest::cycle, ReferenceType(), Required(), "a stored cycle, or eec / eec2")
        .Add({"initial_soc_pct",
              "initial SOC in %; default 35",
              Optional(),
              Json{{"type", "number"}, {"exclusiveMinimum", 0}, {"exclusiveMaximum", 100}},
              [](const Json& v, const std::string& p, DpRequest& out) -> Status {
                std::vector<double> list;
                HEVCAL_RETURN_IF_ERROR(SocListType().read(v, p, list));
                if (list.size() != 1) return Status::FieldError(p, "expected one number");
                out.initial_soc_pct = std::move(list);
                return Status::Ok();
              },
              [](const DpRequest& in) -> std::optional<Json> { return Json(in.initial_soc_pct.front()); }})
        .Member("derived_calibration", &DpRequest::derived_calibration, NameType("expected a calibration name"),
                "store the DP-derived schedule as the next version of this calibration")
        .Member("note", &DpRequest::note, codec::StringType(), Optional(false), "a note for the derived version")
        .Member("calibration", &DpRequest::calibration, ReferenceType(true),
                "a calibration to compare with the optimum (its torque split also drives the derived schedule)")
        .Member("vehicle", &DpRequest::vehicle, ReferenceType(),
                "the vehicle; default the one the calibration was made for")
        .Member("allow_other_vehicle", &DpRequest::allow_other_vehicle, codec::BoolType(), Optional(false),
                kAllowOtherVehicleDoc)
        .Member("gap_decomposition", &DpRequest::gap_decomposition, codec::BoolType(), Optional(false),
                "split the calibration's gap into its gears' share and its torque split's (needs calibration; "
                "the optimum is then held to the calibration's end SOC)")
        .Member("params", &DpRequest::params,
                codec::ObjectType("DP params (server/codec/dp_json.h): soc_step_pct, soc_window_pct, "
                                  "motor_torque_levels, shift_penalty_g, engine_start_penalty_g, final_soc_min_pct, "
                                  "initial_gear, max_step_s, min_engine_on_s, threads, schedule"),
                "DP params; checked against the vehicle at submit");
    return c;
  }();
  return *codec;
}

const StructCodec<DpInputs>& InputFields() {
  static const auto* codec = [] {
    auto* c = new StructCodec<DpInputs>();
    c->Member("initial_soc_pct", &DpInputs::initial_soc_pct, codec::AtLeastType(0, "expected a number"), Required(),
              "initial SOC, %")
        .Member("calibration", &DpInputs::calibration, ResolvedVersionType(), "the calibration version")
        .Member("vehicle", &DpInputs::vehicle, ResolvedVersionType(), Required(), "the vehicle version")
        .Member("vehicle_mismatch", &DpInputs::vehicle_mismatch, codec::StringType(),
                "set when the vehicle is not the calibration's own")
        .Member("cycle", &DpInputs::cycle, ResolvedCycleType(), Required(), "the cycle version(s)");
    return c;
  }();
  return *codec;
}

const StructCodec<DpJobResult>& ResultFields() {
  static const auto* codec = [] {
    auto* c = new StructCodec<DpJobResult>();
    c->Member("summary", &DpJobResult::summary, codec::JsonType(codec::DpResultSchema()), Required(),
              "the optimal run's summary with \"dp\"")
        .Member("timeseries", &DpJobResult::timeseries, codec::StringType(), Required(),
                "the optimal trajectory's time series (/api/v1/jobs/{id}/timeseries; operating points: "
                "/api/v1/jobs/{id}/plots/operating-points.svg)")
        .Member("calibration", &DpJobResult::calibration, codec::JsonType(GapFiguresSchema()),
                "the calibration's figures and gap to the optimum")
        .Member("derived", &DpJobResult::derived, codec::JsonType(GapFiguresSchema()),
                "the DP-derived schedule's figures and its stored version");
    return c;
  }();
  return *codec;
}

// Fuel figures of a run against the optimum.
Json GapFigures(const RunSummary& s, const Vehicle& vehicle, double dp_corrected_g) {
  const double corrected = SocCorrectedFuelG(s, vehicle);
  return Json{{"fuel_g", codec::RoundSignificant(s.fuel_g)},
              {"final_soc_pct", codec::RoundSignificant(units::FractionToPct(s.final_soc))},
              {"soc_corrected_fuel_g", codec::RoundSignificant(corrected)},
              {"vehicle_fuel_economy_mpgge", codec::RoundSignificant(s.vehicle_fuel_economy_mpgge)},
              {"gap_to_dp_pct", codec::RoundSignificant(GapToOptimumPct(corrected, dp_corrected_g))}};
}

Result<SimulationResult> Simulate(const std::shared_ptr<const Vehicle>& vehicle, const Calibration& calibration,
                                  const ReadyCycle& cycle, double initial_soc, const JobContext& context) {
  HEVCAL_ASSIGN_OR_RETURN(const Simulator sim, Simulator::Create(vehicle, calibration));
  SimulationOptions o;
  o.initial_soc = initial_soc;
  o.segments = cycle.segments;
  o.cancel = context.cancel_flag();
  return sim.Run(cycle.cycle, o);
}

// The request's DP params for `vehicle` (threads default to 1: the worker's thread).
Result<codec::DpOptions> Options(const DpRequest& request, const Vehicle& vehicle) {
  codec::DpOptions options;
  options.dp.threads = 1;
  if (request.params) {
    HEVCAL_ASSIGN_OR_RETURN(options, codec::DpOptionsFromJson(*request.params, vehicle, "/params"));
    if (!request.params->contains("threads")) options.dp.threads = 1;
  }
  return options;
}

class DpRunner final : public TypedJobRunner<DpRequest, DpInputs, DpJobResult> {
 public:
  std::string_view type() const override { return "dp"; }
  std::string_view summary() const override {
    return "the dynamic-programming optimum of a cycle, a calibration's gap to it, and the DP-derived schedule";
  }

 protected:
  const StructCodec<DpRequest>& RequestCodec() const override { return RequestFields(); }
  const StructCodec<DpInputs>& InputsCodec() const override { return InputFields(); }
  const StructCodec<DpJobResult>& ResultCodec() const override { return ResultFields(); }

  Result<DpInputs> PrepareTyped(service::Catalog& catalog, storage::Database& db,
                                const DpRequest& request) const override {
    DpInputs inputs;
    inputs.initial_soc_pct = request.initial_soc_pct.front();
    if (request.calibration) {
      HEVCAL_ASSIGN_OR_RETURN(inputs.calibration, catalog.ResolveCalibration(db, *request.calibration, "/calibration"));
    } else if (request.gap_decomposition) {
      return Status::FieldError("/calibration", "missing (gap_decomposition splits a calibration's gap)");
    }
    if (request.gap_decomposition && request.params && request.params->is_object() &&
        request.params->contains("final_soc_min_pct")) {
      return Status::FieldError("/params/final_soc_min_pct",
                                "gap_decomposition holds the optimum to the calibration's end SOC: drop it");
    }
    if (inputs.calibration) {
      HEVCAL_ASSIGN_OR_RETURN(const RunVehicle vehicle, ResolveRunVehicle(catalog, db, *inputs.calibration,
                                                                          request.vehicle, request.allow_other_vehicle));
      inputs.vehicle = vehicle.vehicle;
      if (!vehicle.mismatch.empty()) inputs.vehicle_mismatch = vehicle.mismatch;
    } else if (request.vehicle) {
      HEVCAL_ASSIGN_OR_RETURN(inputs.vehicle, catalog.ResolveVehicle(db, *request.vehicle, "/vehicle"));
    } else {
      return Status::FieldError("/vehicle", "missing (give a vehicle or a calibration)");
    }
    HEVCAL_ASSIGN_OR_RETURN(inputs.cycle, catalog.ResolveCycle(db, request.cycle, "/cycle"));
    // The params are checked against the resolved vehicle now, so that a bad one is a 400.
    HEVCAL_ASSIGN_OR_RETURN(const auto decoded, catalog.Vehicle(db, inputs.vehicle.name, inputs.vehicle.version));
    HEVCAL_ASSIGN_OR_RETURN(codec::DpOptions options, Options(request, *decoded->model));
    DpParams check;
    check.initial_soc = units::PctToFraction(inputs.initial_soc_pct);
    HEVCAL_RETURN_IF_ERROR(ValidateDpParams(check, *decoded->model));
    // The run's size (SOC grid, memory, work; core/limits.h) too, before it is queued.
    options.dp.initial_soc = check.initial_soc;
    HEVCAL_ASSIGN_OR_RETURN(const auto cycle, catalog.Ready(db, inputs.cycle));
    HEVCAL_RETURN_IF_ERROR(CheckDpSize(*decoded->model, cycle->cycle, options.dp).Prefixed("/params"));
    return inputs;
  }

  Result<DpJobResult> RunTyped(const JobContext& context, const DpRequest& request,
                               const DpInputs& inputs) const override {
    service::Catalog& catalog = context.catalog();
    storage::Database& db = context.db();
    HEVCAL_ASSIGN_OR_RETURN(const auto vehicle, catalog.Vehicle(db, inputs.vehicle.name, inputs.vehicle.version));
    HEVCAL_ASSIGN_OR_RETURN(const auto cycle, catalog.Ready(db, inputs.cycle));
    const Vehicle& model = *vehicle->model;
    HEVCAL_ASSIGN_OR_RETURN(codec::DpOptions options, Options(request, model));
    const double soc_pct = inputs.initial_soc_pct;
    options.dp.initial_soc = units::PctToFraction(soc_pct);
    options.dp.segments = cycle->segments;
    options.dp.cancel = context.cancel_flag();
    const bool more = inputs.calibration || request.derived_calibration;
    const double dp_share = more ? 0.8 : 0.99;
    options.dp.progress = [&context, dp_share](double f) { context.ReportProgress(dp_share * f); };

    const auto t0 = std::chrono::steady_clock::now();
    HEVCAL_ASSIGN_OR_RETURN(const Powertrain powertrain, Powertrain::Create(vehicle->model));
    Calibration online;
    if (inputs.calibration) {
      HEVCAL_ASSIGN_OR_RETURN(const auto calibration,
                              catalog.Calibration(db, inputs.calibration->name, inputs.calibration->version));
      online = calibration->document.calibration;
    }
    // With gap_decomposition the optimum is the one at the calibration's end SOC.
    std::optional<CalibrationGapDecomposition> decomposition;
    if (request.gap_decomposition) {
      HEVCAL_ASSIGN_OR_RETURN(decomposition, DecomposeCalibrationGap(powertrain, online, *cycle, options.dp));
      options.dp.final_soc_min = decomposition->dp.final_soc_min;
    }
    DpResult solved;
    if (!decomposition) {
      HEVCAL_ASSIGN_OR_RETURN(solved, SolveDp(powertrain, cycle->cycle, options.dp));
    }
    const DpResult& dp = decomposition ? decomposition->dp : solved;
    const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    DpJobResult result;
    result.summary = codec::DpResultToJson(dp, options.dp, model, codec::LabelsFor(*cycle, "dp-optimum", "dp"), elapsed_s);
    const double dp_corrected = SocCorrectedFuelG(dp.run.summary, model);

    if (inputs.calibration) {
      RunSummary summary;
      if (decomposition) {
        summary = decomposition->run.summary;
      } else {
        HEVCAL_ASSIGN_OR_RETURN(const SimulationResult run,
                                Simulate(vehicle->model, online, *cycle, options.dp.initial_soc, context));
        summary = run.summary;
      }
      Json figures = GapFigures(summary, model, dp_corrected);
      figures["name"] = inputs.calibration->name;
      figures["version"] = inputs.calibration->version;
      if (decomposition) figures["decomposition"] = codec::GapDecompositionToJson(*decomposition, inputs.calibration->name);
      result.calibration = std::move(figures);
      context.ReportProgress(0.9);
    }
    if (request.derived_calibration) {
      HEVCAL_ASSIGN_OR_RETURN(const ShiftSchedule schedule, DpDerivedSchedule(model, dp.votes, options.schedule));
      Calibration derived = online;
      derived.name = *request.derived_calibration;
      derived.schedule = schedule;
      HEVCAL_ASSIGN_OR_RETURN(const SimulationResult run,
                              Simulate(vehicle->model, derived, *cycle, options.dp.initial_soc, context));
      Json figures = GapFigures(run.summary, model, dp_corrected);
      Json source = vehicle->MapsJson();
      source["kind"] = "dp_derived";
      source["vehicle"] = codec::ResolvedVersionToJson(inputs.vehicle);
      source["cycle"] = codec::ResolvedCycleToJson(inputs.cycle);
      source["initial_soc_pct"] = soc_pct;
      source["job_id"] = context.job_id();
      if (inputs.calibration) source["torque_split_from"] = codec::ResolvedVersionToJson(*inputs.calibration);
      source["dp_fuel_g"] = codec::RoundSignificant(dp.run.summary.fuel_g);
      source["dp_soc_corrected_fuel_g"] = codec::RoundSignificant(dp_corrected);
      source["gap_to_dp_pct"] = figures["gap_to_dp_pct"];
      source["dp_params"] = codec::DpOptionsToJson(options);
      const Json document = codec::CalibrationToJson(derived, source);
      HEVCAL_ASSIGN_OR_RETURN(const StoredCalibration stored,
                              PutJobCalibration(catalog, db, context.job_id(), context.created_by(), derived.name,
                                                document, request.note));
      figures["calibration"] = StoredCalibrationCodec().Write(stored);
      result.derived = std::move(figures);
    }
    // The optimum's time series, kept like a run's (issue 17: its operating points on the
    // maps), once everything else succeeded.
    HEVCAL_RETURN_IF_ERROR(storage::PutDpTimeSeries(db, context.job_id(), codec::TimeSeriesToCsv(dp.run.timeseries),
                                                    codec::TimeSeriesColumnsJson(dp.run.timeseries).dump()));
    result.timeseries = "/api/v1/jobs/" + std::to_string(context.job_id()) + "/timeseries";
    return result;
  }
};

}  // namespace

std::unique_ptr<JobRunner> MakeDpRunner() { return std::make_unique<DpRunner>(); }

}  // namespace hevcal::jobs
