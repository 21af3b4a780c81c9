// The "calibrate" job: `hevcal calibrate` on stored documents (server/optimize/
// strategy_calibration.h) — for a stored vehicle version, the schedule and the online
// strategy's parameters tuned against the DP optimum on stored cycles, the result stored as
// the next draft version of a named calibration with the report in its source.
//
// Request: {"type": "calibrate", "vehicle": REF, "cycles": [CYCLE, ...] (default udds,
//           hwfet, us06, eec2), "initial_soc_pct": [30, 35, 40] (default), "strategy":
//           "aecms" | "ecms" | "cost" (or the full names; default aecms), "schedules":
//           ["eq12-2d", "eq12-3d", "dp-2d"] (default; also "dp-3d"), "soc_target_pct": 35,
//           "min_engine_off_s": 1, "motor_torque_refinements": 0, "seed": 0, "restarts": 2,
//           "max_evaluations": 660, "algorithm": "cobyla", "threads": 1,
//           "target": "NAME" (default "<vehicle>-<strategy>-calibrated"), "note": "..."}
// Inputs:  {"vehicle", "cycles": [...], "initial_soc_pct": [...]}
// Result:  {"calibration": {"name", "version", "sha256", "state", "created"}, "strategy",
//           "schedule", "feasible", "evaluations", "dp_solves", "summary": {"runs",
//           "charge_sustaining_runs", "mean_gap_same_end_soc_pct", "max_gap_same_end_soc_pct",
//           "shifts_per_km"}, "report": {calibrate report JSON, optimize/calibrate_json.h}}
// The new version's source is CalibratedSource (kind "calibrated") plus the vehicle and map
// versions, the cycles, the job id and "report" (the whole report: per cycle × initial SOC
// fuel, SOC-corrected fuel, final SOC, the gap to the DP at the same end SOC and the
// driveability metrics). Like the sweep job it runs on the worker's thread unless the
// request asks for more (threads ≤ the limit job_threads).
#include <algorithm>
#include <utility>

#include "core/limits.h"
#include "core/units.h"
#include "server/codec/calibration_json.h"
#include "server/codec/schedule_json.h"
#include "server/jobs/job_fields.h"
#include "server/jobs/job_runner.h"
#include "server/optimize/calibrate_json.h"
#include "server/optimize/strategy_calibration.h"

namespace hevcal::jobs {
namespace {

using codec::Optional;
using codec::Required;
using codec::StructCodec;

struct CalibrateRequest : JobRequest {
  VersionReference vehicle;
  std::vector<VersionReference> cycles = DefaultCycles();
  std::vector<double> initial_soc_pct = {30.0, 35.0, 40.0};
  std::string strategy = "aecms";
  std::vector<std::string> schedules = {"eq12-2d", "eq12-3d", "dp-2d"};
  double soc_target_pct = 35.0;
  double min_engine_off_s = optimize::CalibrateSpec{}.min_engine_off_s;
  std::int64_t motor_torque_refinements = optimize::CalibrateSpec{}.motor_torque_refinements;
  std::int64_t seed = optimize::CalibrateSpec{}.seed;
  std::int64_t restarts = optimize::CalibrateSpec{}.restarts;
  std::int64_t max_evaluations = 660;
  std::string algorithm = "cobyla";
  std::int64_t threads = 1;
  std::optional<std::string> target;
  std::string note;

  static std::vector<VersionReference> DefaultCycles() {
    std::vector<VersionReference> cycles;
    for (const char* name : {"udds", "hwfet", "us06", "eec2"}) cycles.push_back(VersionReference{name});
    return cycles;
  }
};

struct CalibrateInputs : JobInputs {
  ResolvedVersion vehicle;
  std::vector<ResolvedCycle> cycles;
  std::vector<double> initial_soc_pct;
};

struct CalibrateSummary {
  std::int64_t runs = 0;
  std::int64_t charge_sustaining_runs = 0;
  double mean_gap_same_end_soc_pct = 0.0;
  double max_gap_same_end_soc_pct = 0.0;
  double shifts_per_km = 0.0;
};

struct CalibrateJobResult {
  StoredCalibration calibration;
  std::string strategy;
  std::string schedule;
  bool feasible = false;
  std::int64_t evaluations = 0;
  std::int64_t dp_solves = 0;
  CalibrateSummary summary;
  Json report;
};

const StructCodec<CalibrateRequest>& RequestFields() {
  static const auto* codec = [] {
    auto* c = new StructCodec<CalibrateRequest>();
    c->Member("vehicle", &CalibrateRequest::vehicle, ReferenceType(), Required(), "the vehicle to calibrate for")
        .Member("cycles", &CalibrateRequest::cycles, codec::ArrayType(ReferenceType(), "expected a non-empty array"),
                Optional(), "the tuning cycles (stored, or eec / eec2); default udds, hwfet, us06, eec2")
        .Member("initial_soc_pct", &CalibrateRequest::initial_soc_pct, SocListType(), Optional(),
                "initial SOCs in %: a number or a list; default [30, 35, 40]")
        .Member("strategy", &CalibrateRequest::strategy, codec::StringType(), Optional(),
                "the strategy whose parameters are tuned: aecms (adaptive ECMS), ecms or cost (the paper's cost "
                "function), or the full names adaptive_ecms, cost_function; default aecms")
        .Member("schedules", &CalibrateRequest::schedules,
                codec::ArrayType(codec::StringType(), "expected a non-empty array"), Optional(),
                "the candidate schedules the search chooses from: eq12-2d, eq12-3d, dp-2d, dp-3d; default the first "
                "three")
        .Member("soc_target_pct", &CalibrateRequest::soc_target_pct,
                codec::OpenIntervalType(0, 100, "expected a number between 0 and 100 (exclusive)"), Optional(),
                "the charge-sustaining target, %; default 35")
        .Member("min_engine_off_s", &CalibrateRequest::min_engine_off_s,
                codec::AtLeastType(0, "expected a number of seconds >= 0"), Optional(),
                "the adaptive ECMS's engine-off dwell written into the calibration (kept, not searched), s; default 1")
        .Member("motor_torque_refinements", &CalibrateRequest::motor_torque_refinements,
                codec::IntegerType(0, "expected a count >= 0"), Optional(),
                "halvings of the motor-torque spacing around each step's best engine-on candidate, written into the "
                "calibration (kept, not searched); default 0")
        .Member("seed", &CalibrateRequest::seed, codec::IntegerType(0, "expected a count >= 0"), Optional(),
                "the seed of the random points each candidate's search starts from: the search is path-dependent, "
                "so another seed may find a better calibration; default 0")
        .Member("restarts", &CalibrateRequest::restarts, codec::IntegerType(1, "expected a count >= 1"), Optional(),
                "searches from the seeds seed, seed+1, ..., each with max_evaluations, the best kept; default 2")
        .Member("max_evaluations", &CalibrateRequest::max_evaluations, codec::IntegerType(1, "expected a count >= 1"),
                Optional(), "evaluations of the scans, searches and final polish over all candidates, per restart; default 660")
        .Member("algorithm", &CalibrateRequest::algorithm, codec::StringType(), Optional(),
                "NLopt's local algorithm: cobyla (default), sbplx, neldermead or bobyqa")
        .Member("threads", &CalibrateRequest::threads, codec::IntegerType(1, "expected a count >= 1"), Optional(),
                "threads of the job; default 1 (the worker's own)")
        .Member("target", &CalibrateRequest::target, NameType("expected a calibration name"),
                "the calibration the result is stored as (its next version); default <vehicle>-<strategy>-calibrated")
        .Member("note", &CalibrateRequest::note, codec::StringType(), Optional(false), "a note for the new version");
    return c;
  }();
  return *codec;
}

const StructCodec<CalibrateInputs>& InputFields() {
  static const auto* codec = [] {
    auto* c = new StructCodec<CalibrateInputs>();
    c->Member("vehicle", &CalibrateInputs::vehicle, ResolvedVersionType(), Required(), "the vehicle version")
        .Member("cycles", &CalibrateInputs::cycles, codec::ArrayType(ResolvedCycleType(), "expected cycles"),
                Required(), "the cycle versions")
        .Member("initial_soc_pct", &CalibrateInputs::initial_soc_pct, SocListType(), Required(), "initial SOCs, %");
    return c;
  }();
  return *codec;
}

const StructCodec<CalibrateSummary>& SummaryFields() {
  static const auto* codec = [] {
    auto* c = new StructCodec<CalibrateSummary>();
    c->Member("runs", &CalibrateSummary::runs, codec::IntegerType(0, "expected a count"), Required(),
              "tuning runs (cycles × initial SOCs)")
        .Member("charge_sustaining_runs", &CalibrateSummary::charge_sustaining_runs,
                codec::IntegerType(0, "expected a count"), Required(), "runs ending within the band of their target")
        .Member("mean_gap_same_end_soc_pct", &CalibrateSummary::mean_gap_same_end_soc_pct, codec::NumberType(),
                Required(), "mean gap to the DP optimum at the same end SOC, %")
        .Member("max_gap_same_end_soc_pct", &CalibrateSummary::max_gap_same_end_soc_pct, codec::NumberType(),
                Required(), "largest gap to the DP optimum at the same end SOC, %")
        .Member("shifts_per_km", &CalibrateSummary::shifts_per_km, codec::NumberType(), Required(),
                "shifts per km over all runs");
    return c;
  }();
  return *codec;
}

const StructCodec<CalibrateJobResult>& ResultFields() {
  static const auto* codec = [] {
    auto* c = new StructCodec<CalibrateJobResult>();
    c->Member("calibration", &CalibrateJobResult::calibration, codec::StructType(StoredCalibrationCodec()),
              Required(), "the stored calibration")
        .Member("strategy", &CalibrateJobResult::strategy, codec::StringType(), Required(), "the strategy tuned")
        .Member("schedule", &CalibrateJobResult::schedule, codec::StringType(), Required(),
                "the candidate schedule the search chose")
        .Member("feasible", &CalibrateJobResult::feasible, codec::BoolType(), Required(),
                "the constraints hold: charge sustaining within the band, trace and shift count")
        .Member("evaluations", &CalibrateJobResult::evaluations, codec::IntegerType(0, "expected a count"), Required(),
                "evaluations made")
        .Member("dp_solves", &CalibrateJobResult::dp_solves, codec::IntegerType(0, "expected a count"), Required(),
                "DP runs made (references and report)")
        .Member("summary", &CalibrateJobResult::summary, codec::StructType(SummaryFields()), Required(),
                "the chosen calibration over the tuning runs")
        .Member("report", &CalibrateJobResult::report, codec::ObjectType("the calibrate report (kind calibrate_report)"),
                Required(), "the report, as `hevcal calibrate --report` writes it");
    return c;
  }();
  return *codec;
}

// The spec without its vehicle and cycles; field errors with the request's pointers.
Result<optimize::CalibrateSpec> SpecOf(const CalibrateRequest& request) {
  optimize::CalibrateSpec spec;
  spec.strategy = optimize::StrategyFromName(request.strategy);
  if (spec.strategy.empty()) {
    return Status::FieldError("/strategy", "must be aecms, ecms or cost (or adaptive_ecms, cost_function), got \"" +
                                               request.strategy + "\"");
  }
  spec.initial_socs.clear();
  for (const double pct : request.initial_soc_pct) spec.initial_socs.push_back(units::PctToFraction(pct));
  spec.soc_target = units::PctToFraction(request.soc_target_pct);
  spec.schedules = request.schedules;
  spec.min_engine_off_s = request.min_engine_off_s;
  spec.motor_torque_refinements = static_cast<int>(std::min<std::int64_t>(request.motor_torque_refinements, 1000));
  spec.seed = static_cast<int>(std::min<std::int64_t>(request.seed, std::int64_t{1} << 30));
  spec.restarts = static_cast<int>(std::min<std::int64_t>(request.restarts, 1000));
  // Both bounds against the limits before the narrowing (a 64-bit count from outside).
  if (request.max_evaluations > ActiveLimits().optimizer_evaluations) {
    return ParameterOverLimit("/max_evaluations", "optimizer_evaluations", 1);
  }
  if (request.threads > ActiveLimits().job_threads) return ParameterOverLimit("/threads", "job_threads", 1);
  spec.max_evaluations = static_cast<int>(request.max_evaluations);
  spec.algorithm = request.algorithm;
  spec.threads = static_cast<int>(request.threads);
  return spec;
}

class CalibrateRunner final : public TypedJobRunner<CalibrateRequest, CalibrateInputs, CalibrateJobResult> {
 public:
  std::string_view type() const override { return "calibrate"; }
  std::string_view summary() const override {
    return "an online strategy calibrated for a vehicle against the DP optimum, stored as a new version";
  }

 protected:
  const StructCodec<CalibrateRequest>& RequestCodec() const override { return RequestFields(); }
  const StructCodec<CalibrateInputs>& InputsCodec() const override { return InputFields(); }
  const StructCodec<CalibrateJobResult>& ResultCodec() const override { return ResultFields(); }

  Result<CalibrateInputs> PrepareTyped(service::Catalog& catalog, storage::Database& db,
                                       const CalibrateRequest& request) const override {
    CalibrateInputs inputs;
    inputs.initial_soc_pct = request.initial_soc_pct;
    HEVCAL_ASSIGN_OR_RETURN(inputs.vehicle, catalog.ResolveVehicle(db, request.vehicle, "/vehicle"));
    HEVCAL_ASSIGN_OR_RETURN(inputs.cycles, ResolveCycleList(catalog, db, request.cycles, "/cycles"));
    // Everything that can be checked without running is checked now (a 400, not a failed job).
    HEVCAL_ASSIGN_OR_RETURN(optimize::CalibrateSpec spec, SpecOf(request));
    HEVCAL_ASSIGN_OR_RETURN(const auto vehicle, catalog.Vehicle(db, inputs.vehicle.name, inputs.vehicle.version));
    spec.vehicle = vehicle->model;
    spec.cycles.resize(inputs.cycles.size());  // shapes only; laid out on the worker
    HEVCAL_RETURN_IF_ERROR(optimize::ValidateCalibrateSpec(spec));
    return inputs;
  }

  Result<CalibrateJobResult> RunTyped(const JobContext& context, const CalibrateRequest& request,
                                      const CalibrateInputs& inputs) const override {
    service::Catalog& catalog = context.catalog();
    storage::Database& db = context.db();
    HEVCAL_ASSIGN_OR_RETURN(optimize::CalibrateSpec spec, SpecOf(request));
    HEVCAL_ASSIGN_OR_RETURN(const auto vehicle, catalog.Vehicle(db, inputs.vehicle.name, inputs.vehicle.version));
    spec.vehicle = vehicle->model;
    HEVCAL_ASSIGN_OR_RETURN(spec.cycles, ReadyCycles(catalog, db, inputs.cycles));
    Json cycles = Json::array();
    for (const ResolvedCycle& c : inputs.cycles) cycles.push_back(codec::ResolvedCycleToJson(c));
    spec.cancel = context.cancel_flag();
    spec.progress = [&context](int done, int total) {
      context.ReportProgress(total > 0 ? 0.99 * done / total : 0.0);
    };
    HEVCAL_ASSIGN_OR_RETURN(const optimize::CalibrateResult r, optimize::CalibrateStrategy(spec));

    Calibration calibration = r.calibration;
    calibration.name = request.target.value_or(inputs.vehicle.name + "-" + spec.strategy + "-calibrated");
    Json source = optimize::CalibratedSource(r, spec, inputs.vehicle.name);
    const Json maps = vehicle->MapsJson();
    for (const auto& [kind, map] : maps.items()) source[kind] = map;
    source["vehicle"] = codec::ResolvedVersionToJson(inputs.vehicle);
    source["cycles"] = std::move(cycles);
    source["job_id"] = context.job_id();
    const Json report = optimize::CalibrateReportToJson(r, spec);
    source["report"] = report;
    const Json document =
        codec::CalibrationToJson(calibration, source, codec::GenerationParamsToJson(r.generation));
    CalibrateJobResult result;
    HEVCAL_ASSIGN_OR_RETURN(result.calibration, PutJobCalibration(catalog, db, context.job_id(), context.created_by(),
                                                                  calibration.name, document, request.note));
    const optimize::ReportSummary s = optimize::SummarizeReport(r.report);
    result.strategy = spec.strategy;
    result.schedule = r.schedule;
    result.feasible = r.feasible;
    result.evaluations = r.evaluations;
    result.dp_solves = r.dp_solves;
    result.summary.runs = s.runs;
    result.summary.charge_sustaining_runs = s.charge_sustaining_runs;
    result.summary.mean_gap_same_end_soc_pct = codec::RoundSignificant(s.mean_gap_pct);
    result.summary.max_gap_same_end_soc_pct = codec::RoundSignificant(s.max_gap_pct);
    result.summary.shifts_per_km = codec::RoundSignificant(s.shifts_per_km);
    result.report = report;
    return result;
  }
};

}  // namespace

std::unique_ptr<JobRunner> MakeCalibrateRunner() { return std::make_unique<CalibrateRunner>(); }

}  // namespace hevcal::jobs
