#include "server/cli/optimize_command.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "core/units.h"
#include "server/cli/args.h"
#include "server/cli/command.h"
#include "server/cli/run_inputs.h"
#include "server/codec/calibration_json.h"
#include "server/codec/schedule_json.h"
#include "server/optimize/optimize_json.h"

namespace hevcal::cli {
namespace {

constexpr std::string_view kWhere = "hevcal optimize";
constexpr const char* kUsage =
    "hevcal optimize --vehicle VEHICLE.json --calibration START.json --cycles CYCLE[,CYCLE...] "
    "[--initial-soc-pct 35[,...]] [--options OPTIONS.json] [--algorithm cobyla|sbplx|neldermead|bobyqa] "
    "[--max-evaluations 200] [--k-exp 3[,...]] [--schedule 2d|3d] [--threads N] [--gap-to-dp] [--cycles-dir DIR] "
    "--out CALIBRATION.json [--report REPORT.json]";

int Fail(const Status& s, std::ostream& err) { return ReportStatus(s, err); }
int Usage(const std::string& message, std::ostream& err) { return ReportUsage(kWhere, message, err); }

// A comma list of numbers ("--initial-soc-pct 30,35,40").
Result<std::vector<double>> NumberList(const Args& args, std::string_view flag, std::vector<double> fallback) {
  const auto value = args.Get(flag);
  if (!value) return fallback;
  std::vector<double> out;
  for (const std::string& item : SplitCommaList(*value)) {
    double v = 0;
    const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (ec != std::errc() || end != item.data() + item.size() || !std::isfinite(v)) {
      return Status::InvalidArgument("--" + std::string(flag) + ": '" + item + "' is not a number");
    }
    out.push_back(v);
  }
  if (out.empty()) return Status::InvalidArgument("--" + std::string(flag) + ": needs at least one value");
  return out;
}

// The flags over the options file.
Status ApplyFlags(const Args& args, optimize::OptimizeSpec* spec) {
  if (auto a = args.Get("algorithm")) spec->algorithm = *a;
  HEVCAL_ASSIGN_OR_RETURN(auto evals, args.GetInt("max-evaluations"));
  if (evals) spec->max_evaluations = static_cast<int>(std::clamp<long long>(*evals, -1, 10000000));
  HEVCAL_ASSIGN_OR_RETURN(auto threads, args.GetInt("threads"));
  if (threads) spec->threads = static_cast<int>(std::clamp<long long>(*threads, -1, 1024));
  if (args.Has("k-exp")) {
    HEVCAL_ASSIGN_OR_RETURN(std::vector<double> ks, NumberList(args, "k-exp", {}));
    spec->k_exp_values.clear();
    for (double k : ks) {
      if (k != static_cast<int>(k)) return Status::InvalidArgument("--k-exp: values must be odd integers");
      spec->k_exp_values.push_back(static_cast<int>(k));
    }
  }
  if (auto s = args.Get("schedule")) {
    if (*s != "2d" && *s != "3d") return Status::InvalidArgument("--schedule: must be 2d or 3d");
    spec->soc_dependent = *s == "3d";
  }
  return Status::Ok();
}

std::string Summary(const optimize::OptimizeResult& r, std::optional<double> dp) {
  char buf[512];
  const double start = r.start_evaluation.corrected_fuel_g;
  const double best = r.best_evaluation.corrected_fuel_g;
  std::snprintf(buf, sizeof buf,
                "optimize: %d evaluations in %.1f s; SOC-corrected fuel %.1f g -> %.1f g (%+.2f %%), max |dSOC| %.2f %%%s",
                r.evaluations, r.elapsed_s, start, best, start > 0 ? (best - start) / start * 100.0 : 0.0,
                units::FractionToPct(r.best_evaluation.max_abs_soc_change),
                r.best_evaluation.feasible ? "" : " (constraint not met)");
  std::string line = buf;
  if (dp) {
    std::snprintf(buf, sizeof buf, "; gap to the DP optimum %.2f %% -> %.2f %%", GapToOptimumPct(start, *dp),
                  GapToOptimumPct(best, *dp));
    line += buf;
  }
  return line;
}

}  // namespace

int RunOptimizeCommand(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err) {
  if (argv.size() == 1 && (argv[0] == "--help" || argv[0] == "-h")) {
    out << kUsage << "\n";
    return kExitOk;
  }
  auto args = Args::Parse(argv,
                          {"vehicle", "calibration", "cycles", "initial-soc-pct", "options", "algorithm",
                           "max-evaluations", "k-exp", "schedule", "threads", "cycles-dir", "out", "report"},
                          {"gap-to-dp"});
  if (!args.ok()) return Usage(args.status().message(), err);
  if (!args->positional().empty()) return Usage("unexpected argument " + args->positional().front(), err);
  for (const char* required : {"vehicle", "calibration", "cycles", "out"}) {
    if (!args->Has(required)) return Usage(std::string("--") + required + " is required (" + kUsage + ")", err);
  }
  auto socs = NumberList(*args, "initial-soc-pct", {35.0});
  if (!socs.ok()) return Usage(socs.status().message(), err);

  optimize::OptimizeSpec spec;
  auto vehicle = LoadVehicle(*args->Get("vehicle"));
  if (!vehicle.ok()) return Fail(vehicle.status(), err);
  spec.vehicle = *vehicle;
  const std::string cal_path = *args->Get("calibration");
  auto start = LoadCalibration(cal_path);
  if (!start.ok()) return Fail(start.status(), err);
  if (const Status s = optimize::ApplyStartCalibration(*start, &spec); !s.ok()) {
    return Fail(Status(s.code(), cal_path + ": " + s.message()), err);
  }
  if (auto path = args->Get("options")) {
    auto j = LoadJson(*path);
    if (!j.ok()) return Fail(j.status(), err);
    if (const Status s = optimize::OptimizeOptionsFromJson(*j, &spec); !s.ok()) {
      return Fail(Status(s.code(), *path + ": " + s.message()), err);
    }
  }
  if (const Status s = ApplyFlags(*args, &spec); !s.ok()) return Usage(s.message(), err);
  for (double pct : *socs) spec.initial_socs.push_back(units::PctToFraction(pct));
  spec.initial_socs.erase(spec.initial_socs.begin());  // the default 35 % the spec starts with
  const std::string cycles_dir = args->GetOr("cycles-dir", DefaultCyclesDir());
  for (const std::string& name : SplitCommaList(*args->Get("cycles"))) {
    auto c = LoadCycle(name, cycles_dir);
    if (!c.ok()) return Fail(c.status(), err);
    spec.cycles.push_back(std::move(c).value());
  }
  if (const Status s = optimize::ValidateOptimizeSpec(spec); !s.ok()) {
    if (s.Pointer().rfind("/torque_split", 0) == 0 || s.Pointer().rfind("/generation", 0) == 0) {
      return Fail(Status(s.code(), cal_path + ": " + s.message()), err);
    }
    return Usage(s.message(), err);
  }
  auto r = optimize::OptimizeCalibration(spec);
  if (!r.ok()) return Fail(r.status(), err);
  std::optional<double> dp;
  if (args->Has("gap-to-dp")) {
    auto d = optimize::DpOptimumCorrectedFuelG(spec.vehicle, spec.cycles, spec.initial_socs);
    if (!d.ok()) return Fail(d.status(), err);
    dp = *d;
  }
  Calibration best = r->best;
  best.name = (start->calibration.name.empty() ? std::string("calibration") : start->calibration.name) + "-optimized";
  const codec::Json doc = codec::CalibrationToJson(best, optimize::OptimizedSource(*r, spec, start->source, dp),
                                                   codec::GenerationParamsToJson(r->best_generation));
  if (const Status w = WriteTextFile(*args->Get("out"), doc.dump(1) + "\n"); !w.ok()) return Fail(w, err);
  if (auto report = args->Get("report")) {
    codec::Json rep = optimize::OptimizeReportToJson(*r, spec);
    if (dp) {
      rep["dp_soc_corrected_fuel_g"] = *dp;
      rep["gap_to_dp_pct"] = GapToOptimumPct(r->best_evaluation.corrected_fuel_g, *dp);
      rep["start_gap_to_dp_pct"] = GapToOptimumPct(r->start_evaluation.corrected_fuel_g, *dp);
    }
    if (const Status w = WriteTextFile(*report, rep.dump(1) + "\n"); !w.ok()) return Fail(w, err);
  }
  out << Summary(*r, dp) << "\n";
  return kExitOk;
}

int RunOptimizeCommand(const std::vector<std::string>& args) { return RunOptimizeCommand(args, std::cout, std::cerr); }

}  // namespace hevcal::cli
