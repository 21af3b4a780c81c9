#include "server/cli/calibrate_command.h"

#include <algorithm>
#include <cstdio>
#include <iostream>

#include "core/units.h"
#include "server/cli/args.h"
#include "server/cli/command.h"
#include "server/cli/run_inputs.h"
#include "server/codec/calibration_json.h"
#include "server/codec/schedule_json.h"
#include "server/optimize/calibrate_json.h"
#include "server/optimize/strategy_calibration.h"

namespace hevcal::cli {
namespace {

constexpr std::string_view kWhere = "hevcal calibrate";
constexpr const char* kUsage =
    "hevcal calibrate --vehicle VEHICLE.json [--cycles udds,hwfet,us06,eec2] [--initial-soc-pct 30,35,40] "
    "[--strategy aecms|ecms|cost] [--schedules eq12-2d,eq12-3d,dp-2d] [--soc-target-pct 35] "
    "[--min-engine-off-s 1] [--motor-torque-refinements 0] [--seed 0] [--restarts 2] [--max-evaluations 660] [--algorithm cobyla|sbplx|neldermead|bobyqa] [--threads N] [--cycles-dir DIR] "
    "--out CALIBRATION.json [--report REPORT.json]";

int Fail(const Status& s, std::ostream& err) { return ReportStatus(s, err); }
int Usage(const std::string& message, std::ostream& err) { return ReportUsage(kWhere, message, err); }

// The command-line flag a spec field error came from.
std::string FlagFor(const std::string& pointer) {
  if (pointer.rfind("/initial_soc_pct", 0) == 0) return "--initial-soc-pct";
  if (pointer.rfind("/schedules", 0) == 0) return "--schedules";
  if (pointer == "/soc_target_pct") return "--soc-target-pct";
  if (pointer == "/max_evaluations") return "--max-evaluations";
  if (pointer == "/min_engine_off_s") return "--min-engine-off-s";
  if (pointer == "/motor_torque_refinements") return "--motor-torque-refinements";
  if (pointer == "/seed") return "--seed";
  if (pointer == "/restarts") return "--restarts";
  if (pointer == "/algorithm") return "--algorithm";
  if (pointer == "/threads") return "--threads";
  if (pointer == "/strategy") return "--strategy";
  return pointer;
}

Status ApplyFlags(const Args& args, optimize::CalibrateSpec* spec) {
  if (auto s = args.Get("strategy")) {
    spec->strategy = optimize::StrategyFromName(*s);
    if (spec->strategy.empty()) return Status::InvalidArgument("--strategy: must be aecms, ecms or cost, got '" + *s + "'");
  }
  HEVCAL_ASSIGN_OR_RETURN(std::vector<double> socs, args.GetNumberList("initial-soc-pct", {30, 35, 40}));
  spec->initial_socs.clear();
  for (double pct : socs) spec->initial_socs.push_back(units::PctToFraction(pct));
  HEVCAL_ASSIGN_OR_RETURN(auto target, args.GetDouble("soc-target-pct"));
  if (target) spec->soc_target = units::PctToFraction(*target);
  if (auto s = args.Get("schedules")) spec->schedules = SplitCommaList(*s);
  HEVCAL_ASSIGN_OR_RETURN(auto off, args.GetDouble("min-engine-off-s"));
  if (off) spec->min_engine_off_s = *off;
  HEVCAL_ASSIGN_OR_RETURN(auto refinements, args.GetInt("motor-torque-refinements"));
  if (refinements) spec->motor_torque_refinements = static_cast<int>(std::clamp<long long>(*refinements, -1, 1000));
  HEVCAL_ASSIGN_OR_RETURN(auto seed, args.GetInt("seed"));
  if (seed) spec->seed = static_cast<int>(std::clamp<long long>(*seed, -1, 1 << 30));
  HEVCAL_ASSIGN_OR_RETURN(auto restarts, args.GetInt("restarts"));
  if (restarts) spec->restarts = static_cast<int>(std::clamp<long long>(*restarts, -1, 1000));
  HEVCAL_ASSIGN_OR_RETURN(auto evals, args.GetInt("max-evaluations"));
  if (evals) spec->max_evaluations = static_cast<int>(std::clamp<long long>(*evals, -1, 10000000));
  if (auto a = args.Get("algorithm")) spec->algorithm = *a;
  HEVCAL_ASSIGN_OR_RETURN(auto threads, args.GetInt("threads"));
  if (threads) spec->threads = static_cast<int>(std::clamp<long long>(*threads, -1, 1024));
  return Status::Ok();
}

std::string Summary(const optimize::CalibrateResult& r, const optimize::CalibrateSpec& spec) {
  const optimize::ReportSummary s = optimize::SummarizeReport(r.report);
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "calibrate: %s on %s, %d evaluations and %d DP solves in %.1f s; gap to the DP at the same end SOC "
                "mean %.2f %%, max %.2f %%; charge sustaining on %d of %d runs; %.2f shifts/km (paper's %.2f)%s",
                spec.strategy.c_str(), r.schedule.c_str(), r.evaluations, r.dp_solves, r.elapsed_s, s.mean_gap_pct,
                s.max_gap_pct, s.charge_sustaining_runs, s.runs, s.shifts_per_km, r.reference_shifts_per_km,
                r.feasible ? "" : " (constraints not met)");
  return buf;
}

}  // namespace

int RunCalibrateCommand(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err) {
  if (argv.size() == 1 && (argv[0] == "--help" || argv[0] == "-h")) {
    out << kUsage << "\n";
    return kExitOk;
  }
  auto args = Args::Parse(argv, {"vehicle", "cycles", "initial-soc-pct", "strategy", "schedules", "soc-target-pct",
                                 "min-engine-off-s", "motor-torque-refinements", "seed", "restarts", "max-evaluations", "algorithm", "threads", "cycles-dir", "out", "report"});
  if (!args.ok()) return Usage(args.status().message(), err);
  if (!args->positional().empty()) return Usage("unexpected argument " + args->positional().front(), err);
  for (const char* required : {"vehicle", "out"}) {
    if (!args->Has(required)) return Usage(std::string("--") + required + " is required (" + kUsage + ")", err);
  }
  optimize::CalibrateSpec spec;
  if (const Status s = ApplyFlags(*args, &spec); !s.ok()) return Usage(s.message(), err);
  auto vehicle = LoadVehicle(*args->Get("vehicle"));
  if (!vehicle.ok()) return Fail(vehicle.status(), err);
  spec.vehicle = *vehicle;
  auto cycles = LoadCycles(args->GetOr("cycles", "udds,hwfet,us06,eec2"), args->GetOr("cycles-dir", DefaultCyclesDir()));
  if (!cycles.ok()) return Fail(cycles.status(), err);
  spec.cycles = std::move(cycles).value();
  if (const Status s = optimize::ValidateCalibrateSpec(spec); !s.ok()) {
    return Usage(s.Pointer().empty() ? s.message() : FlagFor(s.Pointer()) + ": " + s.Reason(), err);
  }
  auto r = optimize::CalibrateStrategy(spec);
  if (!r.ok()) return Fail(r.status(), err);
  Calibration cal = r->calibration;
  cal.name = (*vehicle)->spec().name + "-" + spec.strategy + "-calibrated";
  const codec::Json doc = codec::CalibrationToJson(cal, optimize::CalibratedSource(*r, spec, (*vehicle)->spec().name),
                                                   codec::GenerationParamsToJson(r->generation));
  if (const Status w = WriteTextFile(*args->Get("out"), doc.dump(1) + "\n"); !w.ok()) return Fail(w, err);
  if (auto report = args->Get("report")) {
    const Status w = WriteTextFile(*report, optimize::CalibrateReportToJson(*r, spec).dump(1) + "\n");
    if (!w.ok()) return Fail(w, err);
  }
  out << Summary(*r, spec) << "\n";
  return kExitOk;
}

int RunCalibrateCommand(const std::vector<std::string>& args) { return RunCalibrateCommand(args, std::cout, std::cerr); }

}  // namespace hevcal::cli
