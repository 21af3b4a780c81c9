// The "sweep" job: every calibration × cycle × initial SOC of a request simulated into one
// Table-1 style table with % differences against a reference column (core/sweep.h). It
// runs on one thread, the worker's, so that a sweep occupies one worker and the pool bounds
// the CPU the jobs take.
//
// Request: {"type": "sweep", "vehicle": REF (optional: the vehicle version the first
//           calibration was made for), "allow_other_vehicle": false, "calibrations": [REF, ...], "cycles": [CYCLE, ...],
//           "initial_soc_pct": [30, 35, 40] (or one number; default [35]), "reference": 0}
// Inputs:  {"vehicle", "calibrations": [...], "cycles": [...], "initial_soc_pct": [...], "reference",
//           "vehicle_mismatch"? (job_fields.h ResolveRunVehicle)}
// Result:  {"table": {sweep table JSON, server/codec/run_json.h}, "csv": "..."}
#include "core/limits.h"
#include "core/sweep.h"
#include "core/units.h"
#include "server/codec/run_json.h"
#include "server/jobs/job_fields.h"
#include "server/jobs/job_runner.h"

namespace hevcal::jobs {
namespace {

using codec::Optional;
using codec::Required;
using codec::StructCodec;

struct SweepRequest : JobRequest {
  std::optional<VersionReference> vehicle;
  bool allow_other_vehicle = false;
  std::vector<VersionReference> calibrations;
  std::vector<VersionReference> cycles;
  std::vector<double> initial_soc_pct = {35.0};
  Json reference = 0;  // checked against the number of columns at submit
};

struct SweepInputs : JobInputs {
  ResolvedVersion vehicle;
  std::optional<std::string> vehicle_mismatch;  // each mismatching calibration's, "; " between
  std::vector<ResolvedVersion> calibrations;
  std::vector<ResolvedCycle> cycles;
  std::vector<double> initial_soc_pct;
  std::int64_t reference = 0;
};

struct SweepResult {
  Json table;
  std::string csv;
  ResolvedVersion vehicle;
  std::optional<std::string> vehicle_mismatch;
};

const StructCodec<SweepRequest>& RequestFields() {
  static const auto* codec = [] {
    auto* c = new StructCodec<SweepRequest>();
    c->Member("calibrations", &SweepRequest::calibrations,
              codec::ArrayType(ReferenceType(true), "expected a non-empty array"), Required("expected a non-empty array"),
              "the calibrations, each named once")
        .Member("cycles", &SweepRequest::cycles, codec::ArrayType(ReferenceType(), "expected a non-empty array"),
                Required("expected a non-empty array"), "the cycles (stored, or eec / eec2), each named once")
        .Member("initial_soc_pct", &SweepRequest::initial_soc_pct, SocListType(), Optional(),
                "initial SOCs in %: a number or a list; default [35]")
        .Member("reference", &SweepRequest::reference,
                codec::JsonType(Json{{"type", "integer"}, {"minimum", 0}}), Optional(),
                "the column the differences are against (columns: calibration-major, then cycle, then SOC); default 0")
        .Member("vehicle", &SweepRequest::vehicle, ReferenceType(),
                "the vehicle; default the one the first calibration was made for")
        .Member("allow_other_vehicle", &SweepRequest::allow_other_vehicle, codec::BoolType(), Optional(false),
                std::string(kAllowOtherVehicleDoc) + " (for every calibration of the sweep)");
    return c;
  }();
  return *codec;
}

const StructCodec<SweepInputs>& InputFields() {
  static const auto* codec = [] {
    auto* c = new StructCodec<SweepInputs>();
    c->Member("vehicle", &SweepInputs::vehicle, ResolvedVersionType(), Required(), "the vehicle version")
        .Member("calibrations", &SweepInputs::calibrations, codec::ArrayType(ResolvedVersionType(), "expected versions"),
                Required(), "the calibration versions")
        .Member("cycles", &SweepInputs::cycles, codec::ArrayType(ResolvedCycleType(), "expected cycles"), Required(),
                "the cycle versions")
        .Member("initial_soc_pct", &SweepInputs::initial_soc_pct, SocListType(), Required(), "initial SOCs, %")
        .Member("reference", &SweepInputs::reference, codec::IntegerType(0, "expected a column index"), Required(),
                "the reference column")
        .Member("vehicle_mismatch", &SweepInputs::vehicle_mismatch, codec::StringType(),
                "set when the vehicle is not every calibration's own: each mismatch");
    return c;
  }();
  return *codec;
}

const StructCodec<SweepResult>& ResultFields() {
  static const auto* codec = [] {
    auto* c = new StructCodec<SweepResult>();
    c->Member("table", &SweepResult::table, codec::JsonType(codec::SweepTableSchema()), Required(), "the table")
        .Member("csv", &SweepResult::csv, codec::StringType(), Required(), "the same table as CSV")
        .Member("vehicle", &SweepResult::vehicle, ResolvedVersionType(), Optional(), "the vehicle every column ran on")
        .Member("vehicle_mismatch", &SweepResult::vehicle_mismatch, codec::StringType(),
                "set when that is not every calibration's own vehicle");
    return c;
  }();
  return *codec;
}

class SweepRunner final : public TypedJobRunner<SweepRequest, SweepInputs, SweepResult> {
 public:
  std::string_view type() const override { return "sweep"; }
  std::string_view summary() const override {
    return "every calibration x cycle x initial SOC simulated into one table with % differences";
  }

 protected:
  const StructCodec<SweepRequest>& RequestCodec() const override { return RequestFields(); }
  const StructCodec<SweepInputs>& InputsCodec() const override { return InputFields(); }
  const StructCodec<SweepResult>& ResultCodec() const override { return ResultFields(); }

  Result<SweepInputs> PrepareTyped(service::Catalog& catalog, storage::Database& db,
                                   const SweepRequest& request) const override {
    // The size first (core/limits.h), before any reference is resolved: the lists hold each
    // version once, so the request's lengths are the columns'.
    HEVCAL_RETURN_IF_ERROR(CheckLimit("/", &Limits::sweep_columns,
                                      static_cast<double>(request.calibrations.size()) *
                                          static_cast<double>(request.cycles.size()) *
                                          static_cast<double>(request.initial_soc_pct.size()),
                                      "calibrations × cycles × initial_soc_pct"));
    SweepInputs inputs;
    inputs.initial_soc_pct = request.initial_soc_pct;
    HEVCAL_ASSIGN_OR_RETURN(inputs.calibrations,
                            ResolveCalibrationList(catalog, db, request.calibrations, "/calibrations"));
    HEVCAL_ASSIGN_OR_RETURN(inputs.cycles, ResolveCycleList(catalog, db, request.cycles, "/cycles"));
    const std::size_t columns = inputs.calibrations.size() * inputs.cycles.size() * inputs.initial_soc_pct.size();
    const Json& reference = request.reference;
    if (!reference.is_number_integer() || reference.get<std::int64_t>() < 0 ||
        reference.get<std::int64_t>() >= static_cast<std::int64_t>(columns)) {
      return Status::FieldError("/reference", "expected a column index 0.." + std::to_string(columns - 1));
    }
    inputs.reference = reference.get<std::int64_t>();
    // The vehicle: the request's, else the first calibration's; every calibration is checked
    // against it (another calibration's own vehicle, or a gear count, that differs is a 400
    // at that calibration unless allow_other_vehicle).
    HEVCAL_ASSIGN_OR_RETURN(const RunVehicle first, ResolveRunVehicle(catalog, db, inputs.calibrations[0], request.vehicle,
                                                                      request.allow_other_vehicle));
    inputs.vehicle = first.vehicle;
    std::string mismatches = first.mismatch;
    for (std::size_t i = 1; i < inputs.calibrations.size(); ++i) {
      VersionReference chosen;
      chosen.name = inputs.vehicle.name;
      chosen.version = inputs.vehicle.version;
      HEVCAL_ASSIGN_OR_RETURN(const RunVehicle other,
                              ResolveRunVehicle(catalog, db, inputs.calibrations[i], chosen, request.allow_other_vehicle,
                                                request.vehicle ? "/vehicle" : "/calibrations/" + std::to_string(i)));
      if (!other.mismatch.empty()) mismatches += (mismatches.empty() ? "" : "; ") + other.mismatch;
    }
    if (!mismatches.empty()) inputs.vehicle_mismatch = mismatches;
    for (std::size_t i = 0; i < inputs.initial_soc_pct.size(); ++i) {
      HEVCAL_RETURN_IF_ERROR(catalog.CheckSocInWindow(db, inputs.vehicle, inputs.initial_soc_pct[i],
                                                      "/initial_soc_pct/" + std::to_string(i)));
    }
    return inputs;
  }

  Result<SweepResult> RunTyped(const JobContext& context, const SweepRequest&,
                               const SweepInputs& inputs) const override {
    service::Catalog& catalog = context.catalog();
    storage::Database& db = context.db();
    HEVCAL_ASSIGN_OR_RETURN(const auto vehicle, catalog.Vehicle(db, inputs.vehicle.name, inputs.vehicle.version));
    SweepSpec spec;
    for (const ResolvedVersion& c : inputs.calibrations) {
      HEVCAL_ASSIGN_OR_RETURN(const auto calibration, catalog.Calibration(db, c.name, c.version));
      spec.calibrations.push_back(calibration->document.calibration);
    }
    HEVCAL_ASSIGN_OR_RETURN(spec.cycles, ReadyCycles(catalog, db, inputs.cycles));
    for (const double soc : inputs.initial_soc_pct) spec.initial_socs.push_back(units::PctToFraction(soc));
    spec.reference_column = static_cast<int>(inputs.reference);
    spec.threads = 1;
    spec.cancel = context.cancel_flag();
    spec.progress = [&context](int done, int total) {
      context.ReportProgress(total > 0 ? 0.99 * done / total : 0.0);
    };
    HEVCAL_ASSIGN_OR_RETURN(const SweepTable table, RunSweep(vehicle->model, spec));
    return SweepResult{codec::SweepTableToJson(table), codec::SweepTableToCsv(table), inputs.vehicle,
                       inputs.vehicle_mismatch};
  }
};

}  // namespace

std::unique_ptr<JobRunner> MakeSweepRunner() { return std::make_unique<SweepRunner>(); }

}  // namespace hevcal::jobs
