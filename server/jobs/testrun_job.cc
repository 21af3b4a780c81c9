// The "testrun" job (issue 14): a stored test run (measured) against its simulation: the
// same vehicle and cycle versions the run was bound to at upload, the calibration the car
// ran (or another one), from the measured initial SOC (or a given one); the comparison
// (fuel difference, SOC-trace RMSE, gear agreement, shift-count difference, engine-on time,
// per segment for composites) and the Table-2 view, measured against simulated. With a
// `baseline` test run (the stock calibration's, say) also the paper's Table 2 between the
// two measurements: `report.table2` (baseline first, % differences against it) and
// `report.baseline` (its measured summary).
//
// Request: {"type": "testrun", "testrun": "cell3-udds" | {"name","version"},
//           "calibration": REF (optional: the run's own), "initial_soc_pct": 35 (optional),
//           "baseline": "cell3-stock" | {"name","version"} (optional)}
// Inputs:  {"testrun", "calibration" (resolved), "initial_soc_pct" (or absent), "baseline"}
// Result:  {"testrun": {"name","version","sha256"}, "calibration": {...}, "report": the
//           report JSON of server/testcell/testrun.h (measured, simulated, comparison, table
//           [, baseline, table2])}
#include <optional>
#include <utility>

#include "core/run_comparison.h"
#include "core/units.h"
#include "server/codec/run_json.h"
#include "server/jobs/job_fields.h"
#include "server/jobs/job_runner.h"
#include "server/storage/repositories.h"
#include "server/testcell/testrun.h"

namespace hevcal::jobs {
namespace {

using codec::Optional;
using codec::Required;
using codec::StructCodec;

struct TestRunRequest : JobRequest {
  VersionReference testrun;
  std::optional<VersionReference> calibration;
  std::optional<double> initial_soc_pct;
  std::optional<VersionReference> baseline;
};

struct TestRunJobInputs : JobInputs {
  ResolvedVersion testrun;
  ResolvedVersion calibration;
  std::optional<double> initial_soc_pct;
  std::optional<ResolvedVersion> baseline;
};

struct TestRunJobResult {
  ResolvedVersion testrun;
  ResolvedVersion calibration;
  Json report;
};

codec::ValueType<double> SocType() {
  return codec::OpenIntervalType(0, 100, "expected a number between 0 and 100 (exclusive)");
}

const StructCodec<TestRunRequest>& RequestFields() {
  static const auto* codec = [] {
    auto* c = new StructCodec<TestRunRequest>();
    c->Member("testrun", &TestRunRequest::testrun, ReferenceType(), Required(),
              "the stored test run (name or {name, version}; POST /api/v1/testruns/{name})")
        .Member("calibration", &TestRunRequest::calibration, ReferenceType(true),
                "the calibration to simulate; default the one the test run's meta names")
        .Member("initial_soc_pct", &TestRunRequest::initial_soc_pct, SocType(),
                "initial SOC of the simulation in %; default the measured initial SOC")
        .Member("baseline", &TestRunRequest::baseline, ReferenceType(),
                "another stored test run (e.g. the stock calibration's): adds report.table2, the two "
                "measurements Table-2 style with % differences against the baseline");
    return c;
  }();
  return *codec;
}

const StructCodec<TestRunJobInputs>& InputFields() {
  static const auto* codec = [] {
    auto* c = new StructCodec<TestRunJobInputs>();
    c->Member("testrun", &TestRunJobInputs::testrun, ResolvedVersionType(), Required(), "the test-run version")
        .Member("calibration", &TestRunJobInputs::calibration, ResolvedVersionType(), Required(),
                "the calibration version simulated")
        .Member("initial_soc_pct", &TestRunJobInputs::initial_soc_pct, SocType(),
                "initial SOC of the simulation, % (absent: the measured one)")
        .Member("baseline", &TestRunJobInputs::baseline, ResolvedVersionType(), "the baseline test-run version");
    return c;
  }();
  return *codec;
}

Json ReportSchema() {
  return Json{{"type", "object"},
              {"required", {"kind", "measured", "simulated", "comparison", "table"}},
              {"properties",
               {{"kind", {{"const", "testrun_report"}}},
                {"measured", {{"type", "object"}}},
                {"simulated", {{"type", "object"}}},
                {"comparison", {{"type", "object"}}},
                {"table", {{"type", "object"}}},
                {"baseline", {{"type", "object"}}},
                {"table2", {{"type", "object"}}}}}};
}

const StructCodec<TestRunJobResult>& ResultFields() {
  static const auto* codec = [] {
    auto* c = new StructCodec<TestRunJobResult>();
    c->Member("testrun", &TestRunJobResult::testrun, ResolvedVersionType(), Required(), "the test-run version")
        .Member("calibration", &TestRunJobResult::calibration, ResolvedVersionType(), Required(),
                "the calibration version simulated")
        .Member("report", &TestRunJobResult::report, codec::JsonType(ReportSchema()), Required(),
                "measured and simulated summaries, the comparison (whole run and segments) and the Table-2 view");
    return c;
  }();
  return *codec;
}

class TestRunRunner final : public TypedJobRunner<TestRunRequest, TestRunJobInputs, TestRunJobResult> {
 public:
  std::string_view type() const override { return "testrun"; }
  std::string_view summary() const override {
    return "a stored test run against the simulation of the same vehicle, calibration, cycle and initial SOC";
  }

 protected:
  const StructCodec<TestRunRequest>& RequestCodec() const override { return RequestFields(); }
  const StructCodec<TestRunJobInputs>& InputsCodec() const override { return InputFields(); }
  const StructCodec<TestRunJobResult>& ResultCodec() const override { return ResultFields(); }

  Result<TestRunJobInputs> PrepareTyped(service::Catalog& catalog, storage::Database& db,
                                        const TestRunRequest& request) const override {
    TestRunJobInputs inputs;
    HEVCAL_ASSIGN_OR_RETURN(inputs.testrun, ResolveTestRun(db, request.testrun, "/testrun"));
    if (request.baseline) {
      HEVCAL_ASSIGN_OR_RETURN(inputs.baseline, ResolveTestRun(db, *request.baseline, "/baseline"));
    }
    HEVCAL_ASSIGN_OR_RETURN(const auto run, catalog.TestRun(db, inputs.testrun.name, inputs.testrun.version));
    if (request.calibration) {
      HEVCAL_ASSIGN_OR_RETURN(inputs.calibration, catalog.ResolveCalibration(db, *request.calibration, "/calibration"));
    } else if (run->calibration) {
      inputs.calibration = *run->calibration;
    } else {
      return Status::FieldError("/calibration",
                                "missing, and the test run's meta names no calibration (give the one the car ran)");
    }
    inputs.initial_soc_pct = request.initial_soc_pct;
    if (inputs.initial_soc_pct) {
      HEVCAL_RETURN_IF_ERROR(catalog.CheckSocInWindow(db, run->vehicle, *inputs.initial_soc_pct, "/initial_soc_pct"));
    }
    return inputs;
  }

  Result<TestRunJobResult> RunTyped(const JobContext& context, const TestRunRequest&,
                                    const TestRunJobInputs& inputs) const override {
    service::Catalog& catalog = context.catalog();
    storage::Database& db = context.db();
    HEVCAL_ASSIGN_OR_RETURN(const auto run, catalog.TestRun(db, inputs.testrun.name, inputs.testrun.version));
    HEVCAL_ASSIGN_OR_RETURN(const auto calibration,
                            catalog.Calibration(db, inputs.calibration.name, inputs.calibration.version));
    HEVCAL_ASSIGN_OR_RETURN(testcell::TestRunInputs evaluate, catalog.TestRunInputsFor(db, *run));
    evaluate.calibration = calibration->document.calibration;
    if (inputs.initial_soc_pct) evaluate.initial_soc = units::PctToFraction(*inputs.initial_soc_pct);
    evaluate.control.cancel = context.cancel_flag();
    // Decoding and the measured metrics take the first tenth; the simulation the rest.
    context.ReportProgress(0.1);
    evaluate.control.progress = [&context](double fraction) { context.ReportProgress(0.1 + 0.88 * fraction); };
    HEVCAL_ASSIGN_OR_RETURN(const testcell::TestRunReport report, testcell::EvaluateTestRun(*run->file, evaluate));
    TestRunJobResult out;
    out.testrun = inputs.testrun;
    out.calibration = inputs.calibration;
    out.report = testcell::TestRunReportToJson(report, evaluate);
    out.report["testrun"] = {{"name", inputs.testrun.name}, {"version", inputs.testrun.version}};
    if (inputs.baseline) {
      HEVCAL_ASSIGN_OR_RETURN(const auto base_run, catalog.TestRun(db, inputs.baseline->name, inputs.baseline->version));
      HEVCAL_ASSIGN_OR_RETURN(testcell::TestRunInputs base_inputs, catalog.TestRunInputsFor(db, *base_run));
      base_inputs.calibration.reset();  // its measurement only
      base_inputs.control.cancel = context.cancel_flag();
      HEVCAL_ASSIGN_OR_RETURN(const testcell::TestRunReport base, testcell::EvaluateTestRun(*base_run->file, base_inputs));
      const std::string base_label = inputs.baseline->name + " v" + std::to_string(inputs.baseline->version);
      const std::string this_label = inputs.testrun.name + " v" + std::to_string(inputs.testrun.version);
      const NamedMeasuredRun columns[] = {{base_label, base_inputs.cycle.name, &base.measured},
                                          {this_label, evaluate.cycle.name, &report.measured}};
      out.report["baseline"] = testcell::MeasuredSummaryToJson(base.measured, base_inputs.cycle, base_inputs.params.metrics);
      out.report["baseline"]["testrun"] = {{"name", inputs.baseline->name}, {"version", inputs.baseline->version}};
      out.report["table2"] = codec::SweepTableToJson(CompareMeasuredRuns(columns, 0));
    }
    return out;
  }

 private:
  static Result<ResolvedVersion> ResolveTestRun(storage::Database& db, const VersionReference& ref,
                                                const std::string& pointer) {
    const storage::VersionedRepository& repository = storage::TestRunRepository();
    auto record = ref.version > 0 ? repository.Get(db, "", ref.name, ref.version) : repository.Latest(db, "", ref.name);
    if (!record.ok()) {
      if (record.status().code() == StatusCode::kNotFound) return Status::FieldError(pointer, record.status().message());
      return record.status();
    }
    return ResolvedVersion{record->info.name, record->info.version, record->info.sha256};
  }
};

}  // namespace

std::unique_ptr<JobRunner> MakeTestRunRunner() { return std::make_unique<TestRunRunner>(); }

}  // namespace hevcal::jobs
