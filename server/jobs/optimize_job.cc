// The "optimize" job: automatic calibration (server/optimize/calibration_optimizer.h) of
// a stored calibration version on stored cycles, the best stored as the next version of a
// calibration with its gap to the DP optimum recorded.
//
// Request: {"type": "optimize", "vehicle": REF (optional: the start calibration's source
//           vehicle), "calibration": REF (the start), "cycles": [CYCLE, ...],
//           "initial_soc_pct": 35 | [30, 35, 40], "options": {optimizer options JSON,
//           server/optimize/optimize_json.h}, "target": "NAME" (default: the start's name),
//           "gap_to_dp": true, "dp_params": {DP params JSON}, "note": "..."}
// Inputs:  {"vehicle", "calibration", "cycles": [...], "initial_soc_pct": [...]}
// Result:  {"calibration": {"name", "version", "sha256", "state", "created"},
//           "soc_corrected_fuel_g", "start_soc_corrected_fuel_g", "improvement_pct",
//           "max_abs_soc_change_pct", "feasible", "evaluations",
//           "dp_soc_corrected_fuel_g", "gap_to_dp_pct", "start_gap_to_dp_pct" (with gap_to_dp),
//           "report": {optimizer report JSON}}
// The new version's source is OptimizedSource (optimize_json.h) plus the vehicle and map
// versions, the start calibration's reference and the job id: the gap to the DP optimum
// ("gap_to_dp_pct") travels with the calibration. Like the sweep job it runs on the
// worker's thread (options.threads defaults to 1 here).
#include <utility>

#include "core/units.h"
#include "server/codec/calibration_json.h"
#include "server/codec/dp_json.h"
#include "server/codec/model_json.h"
#include "server/codec/schedule_json.h"
#include "server/jobs/job_fields.h"
#include "server/jobs/job_runner.h"
#include "server/optimize/optimize_json.h"

namespace hevcal::jobs {
namespace {

using codec::Optional;
using codec::Required;
using codec::StructCodec;

struct OptimizeRequest : JobRequest {
  std::optional<VersionReference> vehicle;
  bool allow_other_vehicle = false;
  VersionReference calibration;
  std::vector<VersionReference> cycles;
  std::vector<double> initial_soc_pct = {35.0};
  std::optional<Json> options;  // read with the start calibration at submit
  std::optional<std::string> target;
  bool gap_to_dp = true;
  std::optional<Json> dp_params;  // read with the vehicle at submit
  std::string note;
};

struct OptimizeInputs : JobInputs {
  ResolvedVersion vehicle;
  std::optional<std::string> vehicle_mismatch;
  ResolvedVersion calibration;
  std::vector<ResolvedCycle> cycles;
  std::vector<double> initial_soc_pct;
};

struct OptimizeJobResult {
  StoredCalibration calibration;
  Json soc_corrected_fuel_g;
  Json start_soc_corrected_fuel_g;
  double improvement_pct = 0.0;
  Json max_abs_soc_change_pct;
  bool feasible = false;
  std::int64_t evaluations = 0;
  std::optional<Json> dp_soc_corrected_fuel_g;
  std::optional<Json> gap_to_dp_pct;
  std::optional<Json> start_gap_to_dp_pct;
  Json report;
};

const StructCodec<OptimizeRequest>& RequestFields() {
  static const auto* codec = [] {
    auto* c = new StructCodec<OptimizeRequest>();
    c->Member("calibration", &OptimizeRequest::calibration, ReferenceType(true), Required(), "the start calibration")
        .Member("cycles", &OptimizeRequest::cycles, codec::ArrayType(ReferenceType(), "expected a non-empty array"),
                Required("expected a non-empty array"), "the cycles (stored, or eec / eec2)")
        .Member("initial_soc_pct", &OptimizeRequest::initial_soc_pct, SocListType(), Optional(),
                "initial SOCs in %: a number or a list; default [35]")
        .Member("target", &OptimizeRequest::target, NameType("expected a calibration name"),
                "the calibration the best is stored as (its next version); default the start's name")
        .Member("gap_to_dp", &OptimizeRequest::gap_to_dp, codec::BoolType(), Optional(false),
                "also compute the DP optimum and the gap to it; default true")
        .Member("note", &OptimizeRequest::note, codec::StringType(), Optional(false), "a note for the new version")
        .Member("vehicle", &OptimizeRequest::vehicle, ReferenceType(),
                "the vehicle; default the one the start calibration was made for")
        .Member("allow_other_vehicle", &OptimizeRequest::allow_other_vehicle, codec::BoolType(), Optional(false),
                kAllowOtherVehicleDoc)
        .Member("options", &OptimizeRequest::options,
                codec::ObjectType("optimizer options (server/optimize/optimize_json.h): algorithm, max_evaluations, "
                                  "max_abs_soc_change_pct, k_exp_values, soc_dependent, parameters, ..."),
                "optimizer options; checked with the start calibration at submit")
        .Member("dp_params", &OptimizeRequest::dp_params, codec::ObjectType("DP params (server/codec/dp_json.h)"),
                "DP params for the gap to the optimum");
    return c;
  }();
  return *codec;
}

const StructCodec<OptimizeInputs>& InputFields() {
  static const auto* codec = [] {
    auto* c = new StructCodec<OptimizeInputs>();
    c->Member("initial_soc_pct", &OptimizeInputs::initial_soc_pct, SocListType(), Required(), "initial SOCs, %")
        .Member("calibration", &OptimizeInputs::calibration, ResolvedVersionType(), Required(), "the start version")
        .Member("vehicle", &OptimizeInputs::vehicle, ResolvedVersionType(), Required(), "the vehicle version")
        .Member("vehicle_mismatch", &OptimizeInputs::vehicle_mismatch, codec::StringType(),
                "set when the vehicle is not the start calibration's own")
        .Member("cycles", &OptimizeInputs::cycles, codec::ArrayType(ResolvedCycleType(), "expected cycles"), Required(),
                "the cycle versions");
    return c;
  }();
  return *codec;
}

const StructCodec<OptimizeJobResult>& ResultFields() {
  static const auto* codec = [] {
    const Json number{{"type", "number"}};
    auto* c = new StructCodec<OptimizeJobResult>();
    c->Member("calibration", &OptimizeJobResult::calibration, codec::StructType(StoredCalibrationCodec()), Required(),
              "the stored best calibration")
        .Member("soc_corrected_fuel_g", &OptimizeJobResult::soc_corrected_fuel_g, codec::JsonType(number), Required(),
                "the best's SOC-corrected fuel over every run, g")
        .Member("start_soc_corrected_fuel_g", &OptimizeJobResult::start_soc_corrected_fuel_g, codec::JsonType(number),
                Required(), "the start's, g")
        .Member("improvement_pct", &OptimizeJobResult::improvement_pct, codec::NumberType(), Required(),
                "(start - best) / start, %")
        .Member("max_abs_soc_change_pct", &OptimizeJobResult::max_abs_soc_change_pct, codec::JsonType(number),
                Required(), "the best's largest |final - initial SOC| over the runs, %")
        .Member("feasible", &OptimizeJobResult::feasible, codec::BoolType(), Required(),
                "the best keeps |SOC change| within the limit on every run")
        .Member("evaluations", &OptimizeJobResult::evaluations, codec::IntegerType(0, "expected a count"), Required(),
                "calibrations evaluated")
        .Member("dp_soc_corrected_fuel_g", &OptimizeJobResult::dp_soc_corrected_fuel_g, codec::JsonType(number),
                "the DP optimum's SOC-corrected fuel, g (with gap_to_dp)")
        .Member("gap_to_dp_pct", &OptimizeJobResult::gap_to_dp_pct, codec::JsonType(number),
                "the best's gap to the optimum, % (with gap_to_dp)")
        .Member("start_gap_to_dp_pct", &OptimizeJobResult::start_gap_to_dp_pct, codec::JsonType(number),
                "the start's gap to the optimum, % (with gap_to_dp)")
        .Member("report", &OptimizeJobResult::report, codec::JsonType(optimize::OptimizeReportSchema()), Required(),
                "the optimizer's report");
    return c;
  }();
  return *codec;
}

// The spec without its vehicle, start and cycles: options, flags of the request.
Status ReadOptions(const OptimizeRequest& request, optimize::OptimizeSpec* spec) {
  spec->threads = 1;
  if (request.options) {
    HEVCAL_RETURN_IF_ERROR(optimize::OptimizeOptionsFromJson(*request.options, spec, "/options"));
    if (!request.options->contains("threads")) spec->threads = 1;
  }
  return Status::Ok();
}

// Where an error of the spec's validation points in the request.
Status InRequest(const Status& valid) {
  for (const char* start : {"/torque_split", "/generation"}) {
    if (valid.Pointer().starts_with(start)) return valid.Prefixed("/calibration");
  }
  if (valid.Pointer().starts_with("/initial_soc_pct")) return valid;
  return valid.Prefixed("/options");
}

class OptimizeRunner final : public TypedJobRunner<OptimizeRequest, OptimizeInputs, OptimizeJobResult> {
 public:
  std::string_view type() const override { return "optimize"; }
  std::string_view summary() const override {
    return "automatic calibration of a stored calibration on cycles, the best stored as a new version";
  }

 protected:
  const StructCodec<OptimizeRequest>& RequestCodec() const override { return RequestFields(); }
  const StructCodec<OptimizeInputs>& InputsCodec() const override { return InputFields(); }
  const StructCodec<OptimizeJobResult>& ResultCodec() const override { return ResultFields(); }

  Result<OptimizeInputs> PrepareTyped(service::Catalog& catalog, storage::Database& db,
                                      const OptimizeRequest& request) const override {
    OptimizeInputs inputs;
    inputs.initial_soc_pct = request.initial_soc_pct;
    HEVCAL_ASSIGN_OR_RETURN(inputs.calibration, catalog.ResolveCalibration(db, request.calibration, "/calibration"));
    HEVCAL_ASSIGN_OR_RETURN(const RunVehicle vehicle, ResolveRunVehicle(catalog, db, inputs.calibration, request.vehicle,
                                                                        request.allow_other_vehicle));
    inputs.vehicle = vehicle.vehicle;
    if (!vehicle.mismatch.empty()) inputs.vehicle_mismatch = vehicle.mismatch;
    for (std::size_t i = 0; i < request.cycles.size(); ++i) {
      HEVCAL_ASSIGN_OR_RETURN(ResolvedCycle resolved,
                              catalog.ResolveCycle(db, request.cycles[i], "/cycles/" + std::to_string(i)));
      inputs.cycles.push_back(std::move(resolved));
    }
    // Everything that can be checked without running is checked now (a 400, not a failed job).
    HEVCAL_ASSIGN_OR_RETURN(const auto decoded, catalog.Vehicle(db, inputs.vehicle.name, inputs.vehicle.version));
    HEVCAL_ASSIGN_OR_RETURN(const auto start, catalog.Calibration(db, inputs.calibration.name, inputs.calibration.version));
    optimize::OptimizeSpec spec;
    spec.vehicle = decoded->model;
    HEVCAL_RETURN_IF_ERROR(optimize::ApplyStartCalibration(start->document, &spec).Prefixed("/calibration"));
    HEVCAL_RETURN_IF_ERROR(ReadOptions(request, &spec));
    spec.initial_socs.clear();
    for (const double soc : inputs.initial_soc_pct) spec.initial_socs.push_back(units::PctToFraction(soc));
    spec.cycles.resize(inputs.cycles.size());  // shapes only; laid out on the worker
    const Status valid = optimize::ValidateOptimizeSpec(spec);
    if (!valid.ok()) return InRequest(valid);
    if (request.dp_params) {
      HEVCAL_RETURN_IF_ERROR(codec::DpOptionsFromJson(*request.dp_params, *decoded->model, "/dp_params").status());
    }
    return inputs;
  }

  Result<OptimizeJobResult> RunTyped(const JobContext& context, const OptimizeRequest& request,
                                     const OptimizeInputs& inputs) const override {
    service::Catalog& catalog = context.catalog();
    storage::Database& db = context.db();
    HEVCAL_ASSIGN_OR_RETURN(const auto vehicle, catalog.Vehicle(db, inputs.vehicle.name, inputs.vehicle.version));
    HEVCAL_ASSIGN_OR_RETURN(const auto start, catalog.Calibration(db, inputs.calibration.name, inputs.calibration.version));
    optimize::OptimizeSpec spec;
    spec.vehicle = vehicle->model;
    HEVCAL_RETURN_IF_ERROR(optimize::ApplyStartCalibration(start->document, &spec));
    HEVCAL_RETURN_IF_ERROR(ReadOptions(request, &spec));
    spec.initial_socs.clear();
    for (const double soc : inputs.initial_soc_pct) spec.initial_socs.push_back(units::PctToFraction(soc));
    HEVCAL_ASSIGN_OR_RETURN(spec.cycles, ReadyCycles(catalog, db, inputs.cycles));
    const bool gap = request.gap_to_dp;
    const double search_share = gap ? 0.8 : 0.99;
    spec.cancel = context.cancel_flag();
    spec.progress = [&context, search_share](int done, int total) {
      context.ReportProgress(total > 0 ? search_share * done / total : 0.0);
    };
    HEVCAL_ASSIGN_OR_RETURN(const optimize::OptimizeResult r, optimize::OptimizeCalibration(spec));

    std::optional<double> dp;
    if (gap) {
      DpParams base;
      base.threads = spec.threads;
      if (request.dp_params) {
        HEVCAL_ASSIGN_OR_RETURN(const codec::DpOptions o,
                                codec::DpOptionsFromJson(*request.dp_params, *vehicle->model, "/dp_params"));
        base = o.dp;
        if (!request.dp_params->contains("threads")) base.threads = spec.threads;
      }
      base.cancel = context.cancel_flag();
      HEVCAL_ASSIGN_OR_RETURN(dp, optimize::DpOptimumCorrectedFuelG(spec.vehicle, spec.cycles, spec.initial_socs, base));
    }
    Calibration best = r.best;
    best.name = request.target.value_or(inputs.calibration.name);
    Json source = optimize::OptimizedSource(r, spec, start->document.source, dp);
    const Json maps = vehicle->MapsJson();
    for (const auto& [kind, map] : maps.items()) source[kind] = map;
    source["vehicle"] = codec::ResolvedVersionToJson(inputs.vehicle);
    source["start"] = codec::ResolvedVersionToJson(inputs.calibration);
    source["job_id"] = context.job_id();
    const Json document = codec::CalibrationToJson(best, source, codec::GenerationParamsToJson(r.best_generation));
    OptimizeJobResult result;
    HEVCAL_ASSIGN_OR_RETURN(result.calibration, PutJobCalibration(catalog, db, context.job_id(), context.created_by(),
                                                                  best.name, document, request.note));
    const double start_fuel = r.start_evaluation.corrected_fuel_g;
    result.soc_corrected_fuel_g = source["soc_corrected_fuel_g"];
    result.start_soc_corrected_fuel_g = source["start_soc_corrected_fuel_g"];
    result.improvement_pct = codec::RoundSignificant(
        start_fuel > 0 ? (start_fuel - r.best_evaluation.corrected_fuel_g) / start_fuel * 100.0 : 0.0);
    result.max_abs_soc_change_pct = source["max_abs_soc_change_pct"];
    result.feasible = r.best_evaluation.feasible;
    result.evaluations = r.evaluations;
    result.report = optimize::OptimizeReportToJson(r, spec);
    if (dp) {
      result.dp_soc_corrected_fuel_g = source["dp_soc_corrected_fuel_g"];
      result.gap_to_dp_pct = source["gap_to_dp_pct"];
      result.start_gap_to_dp_pct = source["start_gap_to_dp_pct"];
    }
    return result;
  }
};

}  // namespace

std::unique_ptr<JobRunner> MakeOptimizeRunner() { return std::make_unique<OptimizeRunner>(); }

}  // namespace hevcal::jobs
