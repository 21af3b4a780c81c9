// The "compare" job: `hevcal compare` on stored documents (core/comparison.h) — strategies ×
// schedules, and stored calibrations, on cycles × initial SOCs, each row against the DP
// optimum at the same end SOC, as one table.
//
// Request: {"type": "compare", "vehicle": REF, "strategies": ["cost", "ecms", "aecms"]
//           (default), "schedules": ["eq12-2d", "eq12-3d", "dp-2d"] (default; also "dp-3d"),
//           "calibrations": [REF, ...] (optional: stored calibrations with their own schedule
//           and parameters, e.g. a calibrate job's), "allow_other_vehicle": false,
//           "cycles": [CYCLE, ...] (default eec2, udds, hwfet, us06, sc03, nycc),
//           "initial_soc_pct": [30, 35, 40] (default), "dp_cycles": [CYCLE, ...] (the DP
//           runs the dp-* schedules are derived from; default udds, hwfet, us06, eec2),
//           "soc_target_pct": 35, "dp_min_engine_on_s": 0 (the rows' DP held to engine-on
//           events of at least this many seconds, core/dp.h; 0 = free), "threads": 1}
// Inputs:  {"vehicle", "calibrations", "cycles", "dp_cycles", "initial_soc_pct"}
// Result:  {"table": {comparison table JSON, codec/run_json.h: "rows" with strategy,
//           schedule, cycle, initial SOC, fuel, SOC-corrected fuel, final SOC, DP fuel, the
//           gap at the same end SOC, charge sustaining, driveability}, "csv": the same table,
//           "vehicle", "vehicle_mismatch"?}
// Rows: strategies × schedules first (strategy-major within a schedule, as the CLI), then
// one per calibration labelled "<name> v<version>" with schedule "own"; each × cycle ×
// initial SOC. The row count is held to the limit sweep_columns.
#include <utility>

#include "core/comparison.h"
#include "core/limits.h"
#include "core/units.h"
#include "server/codec/calibration_json.h"
#include "server/codec/run_json.h"
#include "server/jobs/job_fields.h"
#include "server/jobs/job_runner.h"
#include "server/optimize/strategy_calibration.h"

namespace hevcal::jobs {
namespace {

using codec::Optional;
using codec::Required;
using codec::StructCodec;

std::vector<VersionReference> Names(std::initializer_list<const char*> names) {
  std::vector<VersionReference> refs;
  for (const char* name : names) refs.push_back(VersionReference{name});
  return refs;
}

// A list of names, possibly empty ("strategies": [] compares stored calibrations only).
codec::ValueType<std::vector<std::string>> NameListType() {
  return {[](const Json& v, const std::string& p, std::vector<std::string>& out) -> Status {
            if (!v.is_array()) return Status::FieldError(p, "expected an array of names");
            std::vector<std::string> names;
            std::vector<FieldIssue> issues;
            for (std::size_t i = 0; i < v.size(); ++i) {
              if (v[i].is_string()) {
                names.push_back(v[i].get<std::string>());
              } else {
                issues.push_back({p + "/" + std::to_string(i), "expected a string"});
              }
            }
            if (!issues.empty()) return Status::FieldErrors(std::move(issues));
            out = std::move(names);
            return Status::Ok();
          },
          [](const std::vector<std::string>& names) { return Json(names); },
          Json{{"type", "array"}, {"items", {{"type", "string"}}}}};
}

struct CompareRequest : JobRequest {
  VersionReference vehicle;
  std::vector<std::string> strategies = {"cost", "ecms", "aecms"};
  std::vector<std::string> schedules = {"eq12-2d", "eq12-3d", "dp-2d"};
  std::vector<VersionReference> calibrations;
  bool allow_other_vehicle = false;
  std::vector<VersionReference> cycles = Names({"eec2", "udds", "hwfet", "us06", "sc03", "nycc"});
  std::vector<double> initial_soc_pct = {30.0, 35.0, 40.0};
  std::vector<VersionReference> dp_cycles = Names({"udds", "hwfet", "us06", "eec2"});
  double soc_target_pct = 35.0;
  double dp_min_engine_on_s = 0.0;
  std::int64_t threads = 1;
};

struct CompareInputs : JobInputs {
  ResolvedVersion vehicle;
  std::vector<ResolvedVersion> calibrations;
  std::vector<ResolvedCycle> cycles;
  std::vector<ResolvedCycle> dp_cycles;  // empty unless a dp-* schedule is compared
  std::vector<double> initial_soc_pct;
  std::optional<std::string> vehicle_mismatch;
};

struct CompareResult {
  Json table;
  std::string csv;
  ResolvedVersion vehicle;
  std::optional<std::string> vehicle_mismatch;
};

const StructCodec<CompareRequest>& RequestFields() {
  static const auto* codec = [] {
    auto* c = new StructCodec<CompareRequest>();
    const auto names = NameListType();
    const auto refs = codec::ArrayType(ReferenceType(), "expected a non-empty array");
    c->Member("vehicle", &CompareRequest::vehicle, ReferenceType(), Required(), "the vehicle every row runs on")
        .Member("strategies", &CompareRequest::strategies, names, Optional(),
                "strategies with their default parameters: cost, ecms, aecms (or the full names); default all three")
        .Member("schedules", &CompareRequest::schedules, names, Optional(),
                "schedules each strategy runs on: eq12-2d, eq12-3d, dp-2d, dp-3d; default the first three")
        .Member("calibrations", &CompareRequest::calibrations,
                codec::ArrayType(ReferenceType(true), "expected a non-empty array of calibrations (or leave it out)"), Optional(),
                "stored calibrations compared with their own schedule and parameters")
        .Member("allow_other_vehicle", &CompareRequest::allow_other_vehicle, codec::BoolType(), Optional(false),
                std::string(kAllowOtherVehicleDoc) + " (for every calibration of the comparison)")
        .Member("cycles", &CompareRequest::cycles, refs, Optional(),
                "the cycles (stored, or eec / eec2); default eec2, udds, hwfet, us06, sc03, nycc")
        .Member("initial_soc_pct", &CompareRequest::initial_soc_pct, SocListType(), Optional(),
                "initial SOCs in %: a number or a list; default [30, 35, 40]")
        .Member("dp_cycles", &CompareRequest::dp_cycles, refs, Optional(),
                "the cycles whose DP optima the dp-* schedules are derived from; default udds, hwfet, us06, eec2")
        .Member("soc_target_pct", &CompareRequest::soc_target_pct,
                codec::OpenIntervalType(0, 100, "expected a number between 0 and 100 (exclusive)"), Optional(),
                "the charge-sustaining target, %; default 35")
        .Member("dp_min_engine_on_s", &CompareRequest::dp_min_engine_on_s,
                codec::ClosedIntervalType(0, kDpMaxMinEngineOnS, "expected a number of seconds from 0 to " + FormatNumber(kDpMaxMinEngineOnS)), Optional(),
                "the rows' DP optimum holds every engine-on event this long (the driveability line); default 0")
        .Member("threads", &CompareRequest::threads, codec::IntegerType(1, "expected a count >= 1"), Optional(),
                "threads of the job; default 1 (the worker's own)");
    return c;
  }();
  return *codec;
}

const StructCodec<CompareInputs>& InputFields() {
  static const auto* codec = [] {
    auto* c = new StructCodec<CompareInputs>();
    const auto cycles = codec::ArrayType(ResolvedCycleType(), "expected cycles");
    c->Member("vehicle", &CompareInputs::vehicle, ResolvedVersionType(), Required(), "the vehicle version")
        .Member("calibrations", &CompareInputs::calibrations,
                codec::ArrayType(ResolvedVersionType(), "expected versions"), Optional(), "the calibration versions")
        .Member("cycles", &CompareInputs::cycles, cycles, Required(), "the cycle versions")
        .Member("dp_cycles", &CompareInputs::dp_cycles, cycles, Optional(),
                "the cycle versions of the dp-* schedules' DP runs")
        .Member("initial_soc_pct", &CompareInputs::initial_soc_pct, SocListType(), Required(), "initial SOCs, %")
        .Member("vehicle_mismatch", &CompareInputs::vehicle_mismatch, codec::StringType(),
                "set when the vehicle is not every calibration's own: each mismatch");
    return c;
  }();
  return *codec;
}

const StructCodec<CompareResult>& ResultFields() {
  static const auto* codec = [] {
    auto* c = new StructCodec<CompareResult>();
    c->Member("table", &CompareResult::table, codec::ObjectType("the comparison table (codec/run_json.h)"), Required(),
              "the table: one row per entry × cycle × initial SOC")
        .Member("csv", &CompareResult::csv, codec::StringType(), Required(), "the same table as CSV")
        .Member("vehicle", &CompareResult::vehicle, ResolvedVersionType(), Required(), "the vehicle every row ran on")
        .Member("vehicle_mismatch", &CompareResult::vehicle_mismatch, codec::StringType(),
                "set when that is not every calibration's own vehicle");
    return c;
  }();
  return *codec;
}

class CompareRunner final : public TypedJobRunner<CompareRequest, CompareInputs, CompareResult> {
 public:
  std::string_view type() const override { return "compare"; }
  std::string_view summary() const override {
    return "strategies x schedules and stored calibrations on cycles x initial SOCs, each against the DP optimum";
  }

 protected:
  const StructCodec<CompareRequest>& RequestCodec() const override { return RequestFields(); }
  const StructCodec<CompareInputs>& InputsCodec() const override { return InputFields(); }
  const StructCodec<CompareResult>& ResultCodec() const override { return ResultFields(); }

  Result<CompareInputs> PrepareTyped(service::Catalog& catalog, storage::Database& db,
                                     const CompareRequest& request) const override {
    HEVCAL_RETURN_IF_ERROR(optimize::CheckStrategiesAndSchedules(request.strategies, request.schedules));
    const std::size_t entries = request.strategies.size() * request.schedules.size() + request.calibrations.size();
    if (entries == 0) {
      return Status::FieldError("/strategies", "nothing to compare: give strategies and schedules, or calibrations");
    }
    HEVCAL_RETURN_IF_ERROR(CheckLimit("/", &Limits::sweep_columns,
                                      static_cast<double>(entries) * static_cast<double>(request.cycles.size()) *
                                          static_cast<double>(request.initial_soc_pct.size()),
                                      "(strategies × schedules + calibrations) × cycles × initial_soc_pct"));
    if (request.threads > ActiveLimits().job_threads) return ParameterOverLimit("/threads", "job_threads", 1);
    CompareInputs inputs;
    inputs.initial_soc_pct = request.initial_soc_pct;
    HEVCAL_ASSIGN_OR_RETURN(inputs.vehicle, catalog.ResolveVehicle(db, request.vehicle, "/vehicle"));
    HEVCAL_ASSIGN_OR_RETURN(const auto vehicle, catalog.Vehicle(db, inputs.vehicle.name, inputs.vehicle.version));
    std::string mismatches;
    HEVCAL_ASSIGN_OR_RETURN(inputs.calibrations,
                            ResolveCalibrationList(catalog, db, request.calibrations, "/calibrations"));
    for (std::size_t i = 0; i < inputs.calibrations.size(); ++i) {
      HEVCAL_ASSIGN_OR_RETURN(const RunVehicle run,
                              ResolveRunVehicle(catalog, db, inputs.calibrations[i], request.vehicle,
                                                request.allow_other_vehicle, "/calibrations/" + std::to_string(i)));
      if (!run.mismatch.empty()) mismatches += (mismatches.empty() ? "" : "; ") + run.mismatch;
    }
    if (!mismatches.empty()) inputs.vehicle_mismatch = mismatches;
    HEVCAL_ASSIGN_OR_RETURN(inputs.cycles, ResolveCycleList(catalog, db, request.cycles, "/cycles"));
    if (!request.strategies.empty() && optimize::SchedulesNeedVotes(request.schedules)) {
      HEVCAL_ASSIGN_OR_RETURN(inputs.dp_cycles, ResolveCycleList(catalog, db, request.dp_cycles, "/dp_cycles"));
    }
    const BatteryModel& battery = vehicle->model->battery();
    for (std::size_t i = 0; i < inputs.initial_soc_pct.size(); ++i) {
      HEVCAL_RETURN_IF_ERROR(battery.CheckInWindow(units::PctToFraction(inputs.initial_soc_pct[i]),
                                                   "/initial_soc_pct/" + std::to_string(i)));
    }
    HEVCAL_RETURN_IF_ERROR(battery.CheckInWindow(units::PctToFraction(request.soc_target_pct), "/soc_target_pct"));
    return inputs;
  }

  Result<CompareResult> RunTyped(const JobContext& context, const CompareRequest& request,
                                 const CompareInputs& inputs) const override {
    service::Catalog& catalog = context.catalog();
    storage::Database& db = context.db();
    HEVCAL_ASSIGN_OR_RETURN(const auto vehicle, catalog.Vehicle(db, inputs.vehicle.name, inputs.vehicle.version));
    ComparisonSpec spec;
    spec.soc_target = units::PctToFraction(request.soc_target_pct);
    for (const double pct : inputs.initial_soc_pct) spec.initial_socs.push_back(units::PctToFraction(pct));
    spec.threads = static_cast<int>(request.threads);
    spec.cancel = context.cancel_flag();
    HEVCAL_ASSIGN_OR_RETURN(spec.cycles, ReadyCycles(catalog, db, inputs.cycles));
    // The DP votes of the dp-* schedules take about a tenth of the work; the rows the rest.
    std::vector<GearVote> votes;
    if (!inputs.dp_cycles.empty()) {
      HEVCAL_ASSIGN_OR_RETURN(const std::vector<ReadyCycle> dp_cycles, ReadyCycles(catalog, db, inputs.dp_cycles));
      HEVCAL_ASSIGN_OR_RETURN(votes, optimize::TargetDpVotes(vehicle->model, dp_cycles, spec.soc_target, spec.dp,
                                                             spec.threads, spec.cancel));
    }
    context.ReportProgress(inputs.dp_cycles.empty() ? 0.0 : 0.1);
    spec.dp.min_engine_on_s = request.dp_min_engine_on_s;
    HEVCAL_ASSIGN_OR_RETURN(spec.entries,
                            optimize::StrategyScheduleEntries(*vehicle->model, request.strategies, request.schedules,
                                                              spec.soc_target, votes, spec.cancel));
    for (const ResolvedVersion& c : inputs.calibrations) {
      HEVCAL_ASSIGN_OR_RETURN(const auto stored, catalog.Calibration(db, c.name, c.version));
      ComparisonEntry e;
      e.strategy = c.name + " v" + std::to_string(c.version);
      e.schedule = "own";
      e.calibration = stored->document.calibration;
      spec.entries.push_back(std::move(e));
    }
    const double start = inputs.dp_cycles.empty() ? 0.0 : 0.1;
    spec.progress = [&context, start](int done, int total) {
      context.ReportProgress(total > 0 ? start + (0.99 - start) * done / total : start);
    };
    HEVCAL_ASSIGN_OR_RETURN(const ComparisonTable table, RunComparison(vehicle->model, spec));
    CompareResult result;
    result.table = codec::ComparisonTableToJson(table, spec.soc_target, spec.soc_band);
    result.csv = codec::ComparisonTableToCsv(table);
    result.vehicle = inputs.vehicle;
    result.vehicle_mismatch = inputs.vehicle_mismatch;
    return result;
  }
};

}  // namespace

std::unique_ptr<JobRunner> MakeCompareRunner() { return std::make_unique<CompareRunner>(); }

}  // namespace hevcal::jobs
