#include "server/cli/testrun_command.h"

#include <iostream>

#include "core/units.h"
#include "server/cli/args.h"
#include "server/cli/command.h"
#include "server/cli/run_inputs.h"
#include "server/codec/model_json.h"
#include "server/codec/run_json.h"
#include "server/testcell/testrun.h"

namespace hevcal::cli {
namespace {

constexpr std::string_view kWhere = "hevcal testrun";
constexpr const char* kUsage =
    "hevcal testrun --vehicle VEHICLE.json --calibration CALIBRATION.json [--cycle CYCLE] --file RUN(.csv|.tsv|.mf4) "
    "[--meta META.json] [--initial-soc-pct P] [--baseline-file RUN2 [--baseline-meta META2.json]] [--cycles-dir DIR] "
    "--out SUMMARY.json";

Result<testcell::TestRunMeta> LoadMeta(const std::optional<std::string>& path) {
  if (!path) return testcell::TestRunMeta{};
  HEVCAL_ASSIGN_OR_RETURN(const codec::Json j, LoadJson(*path));
  auto m = testcell::TestRunMetaFromJson(j);
  if (!m.ok()) return InFile(*path, m.status());
  return std::move(m).value();
}

Result<testcell::TestRunCycle> ResolveCycle(const std::optional<std::string>& argument, const testcell::TestRunMeta& meta,
                                            const std::optional<std::string>& meta_path, const std::string& cycles_dir) {
  if (!argument && meta.cycle.is_object()) {
    auto cycle = codec::CycleFromJson(meta.cycle, "cycle");
    if (!cycle.ok()) return InFile(meta_path.value_or("meta"), cycle.status().Prefixed("/cycle"));
    return PlainReadyCycle(std::move(cycle).value());
  }
  const std::string name = argument ? *argument : meta.cycle.is_string() ? meta.cycle.get<std::string>() : "";
  if (name.empty()) return Status::InvalidArgument("give --cycle, or a \"cycle\" in the meta");
  return LoadCycle(name, cycles_dir);
}

}  // namespace

int RunTestrun(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err) {
  if (argv.size() == 1 && (argv[0] == "--help" || argv[0] == "-h")) {
    out << kUsage << "\n";
    return kExitOk;
  }
  auto args = Args::Parse(argv, {"vehicle", "calibration", "cycle", "file", "meta", "initial-soc-pct", "baseline-file",
                                 "baseline-meta", "cycles-dir", "out"});
  if (!args.ok()) return ReportUsage(kWhere, args.status().message(), err);
  if (!args->positional().empty()) return ReportUsage(kWhere, "unexpected argument " + args->positional().front(), err);
  for (const char* required : {"vehicle", "calibration", "file", "out"}) {
    if (!args->Has(required)) return ReportUsage(kWhere, std::string("--") + required + " is required (" + kUsage + ")", err);
  }
  if (args->Has("baseline-meta") && !args->Has("baseline-file")) {
    return ReportUsage(kWhere, "--baseline-meta needs --baseline-file", err);
  }
  auto soc_flag = args->GetDouble("initial-soc-pct");
  if (!soc_flag.ok()) return ReportUsage(kWhere, soc_flag.status().message(), err);

  auto vehicle = LoadVehicle(*args->Get("vehicle"));
  if (!vehicle.ok()) return ReportStatus(vehicle.status(), err);
  auto cal = LoadCalibration(*args->Get("calibration"));
  if (!cal.ok()) return ReportStatus(cal.status(), err);
  auto meta = LoadMeta(args->Get("meta"));
  if (!meta.ok()) return ReportStatus(meta.status(), err);
  auto cycle = ResolveCycle(args->Get("cycle"), *meta, args->Get("meta"), args->GetOr("cycles-dir", DefaultCyclesDir()));
  if (!cycle.ok()) {
    if (cycle.status().message().rfind("give --cycle", 0) == 0) return ReportUsage(kWhere, cycle.status().message(), err);
    return ReportStatus(cycle.status(), err);
  }

  testcell::TestRunInputs inputs;
  inputs.vehicle = *vehicle;
  inputs.calibration = cal->calibration;
  inputs.cycle = std::move(cycle).value();
  inputs.meta = std::move(meta).value();
  if (*soc_flag) {
    inputs.initial_soc = units::PctToFraction(**soc_flag);
    // Also the measured run's start when the file logs no SOC and the meta gives none.
    if (!inputs.meta.initial_soc_pct) inputs.meta.initial_soc_pct = **soc_flag;
  }

  const std::string file = *args->Get("file");
  auto bytes = LoadBytes(file);
  if (!bytes.ok()) return ReportStatus(bytes.status(), err);
  auto report = testcell::EvaluateTestRun(*bytes, inputs);
  if (!report.ok()) {
    if (report.status().Pointer() == "/initial_soc_pct" && *soc_flag) {
      return ReportUsage(kWhere, "--initial-soc-pct: " + report.status().Reason(), err);
    }
    return ReportStatus(InFile(file, report.status()), err);
  }
  codec::Json j = testcell::TestRunReportToJson(*report, inputs);
  j["file"] = file;

  if (auto baseline_file = args->Get("baseline-file")) {
    auto baseline_meta = LoadMeta(args->Get("baseline-meta"));
    if (!baseline_meta.ok()) return ReportStatus(baseline_meta.status(), err);
    testcell::TestRunInputs b = inputs;
    b.meta = std::move(baseline_meta).value();
    b.calibration.reset();
    b.initial_soc.reset();
    auto baseline_bytes = LoadBytes(*baseline_file);
    if (!baseline_bytes.ok()) return ReportStatus(baseline_bytes.status(), err);
    auto baseline = testcell::EvaluateTestRun(*baseline_bytes, b);
    if (!baseline.ok()) return ReportStatus(InFile(*baseline_file, baseline.status()), err);
    const NamedMeasuredRun columns[] = {{"baseline", inputs.cycle.name, &baseline->measured},
                                        {"this run", inputs.cycle.name, &report->measured}};
    j["baseline"] = testcell::MeasuredSummaryToJson(baseline->measured, inputs.cycle, inputs.params.metrics);
    j["baseline"]["file"] = *baseline_file;
    j["table2"] = codec::SweepTableToJson(CompareMeasuredRuns(columns, 0));
  }
  const Status wrote = WriteTextFile(*args->Get("out"), j.dump(1) + "\n");
  if (!wrote.ok()) return ReportStatus(wrote, err);
  return kExitOk;
}

int RunTestrun(const std::vector<std::string>& args) { return RunTestrun(args, std::cout, std::cerr); }

}  // namespace hevcal::cli
