#include "server/cli/dp_command.h"

#include <algorithm>
#include <chrono>
#include <iostream>
#include <optional>

#include "core/comparison.h"
#include "core/dp.h"
#include "core/dp_schedule.h"
#include "core/units.h"
#include "server/cli/args.h"
#include "server/cli/command.h"
#include "server/cli/run_inputs.h"
#include "server/codec/dp_json.h"
#include "server/codec/model_json.h"
#include "server/codec/schedule_json.h"

namespace hevcal::cli {
namespace {

constexpr std::string_view kWhere = "hevcal dp";
constexpr const char* kUsage =
    "hevcal dp --vehicle VEHICLE.json --cycle CYCLE [--initial-soc-pct 35] [--cycles-dir DIR] "
    "[--params DP_PARAMS.json] [--soc-step-pct 0.1] [--soc-window-pct 15] [--torque-levels 41] "
    "[--shift-penalty-g 0.05] [--start-penalty-g 0.2] [--final-soc-min-pct P] [--min-engine-on-s S] [--threads N] "
    "--out DP.json "
    "[--timeseries TS.csv] [--schedule-out SCHEDULE.json [--soc-dependent-schedule] [--calibration CALIBRATION.json]] "
    "[--gap-decomposition --calibration CALIBRATION.json]";

int Fail(const Status& s, std::ostream& err) { return ReportStatus(s, err); }
int Usage(const std::string& message, std::ostream& err) { return ReportUsage(kWhere, message, err); }

// Applies the number flags over the params file's values.
Status ApplyFlags(const Args& args, codec::DpOptions* o) {
  DpParams& p = o->dp;
  HEVCAL_ASSIGN_OR_RETURN(auto step, args.GetDouble("soc-step-pct"));
  if (step) p.soc_step = units::PctToFraction(*step);
  HEVCAL_ASSIGN_OR_RETURN(auto window, args.GetDouble("soc-window-pct"));
  if (window) p.soc_window = units::PctToFraction(*window);
  HEVCAL_ASSIGN_OR_RETURN(auto levels, args.GetInt("torque-levels"));
  if (levels) p.motor_torque_levels = static_cast<int>(std::clamp<long long>(*levels, -1, 1000000));
  HEVCAL_ASSIGN_OR_RETURN(auto shift, args.GetDouble("shift-penalty-g"));
  if (shift) p.shift_penalty_g = *shift;
  HEVCAL_ASSIGN_OR_RETURN(auto start, args.GetDouble("start-penalty-g"));
  if (start) p.engine_start_penalty_g = *start;
  HEVCAL_ASSIGN_OR_RETURN(auto final_soc, args.GetDouble("final-soc-min-pct"));
  if (final_soc) p.final_soc_min = units::PctToFraction(*final_soc);
  HEVCAL_ASSIGN_OR_RETURN(auto min_on, args.GetDouble("min-engine-on-s"));
  if (min_on) p.min_engine_on_s = *min_on;
  HEVCAL_ASSIGN_OR_RETURN(auto threads, args.GetInt("threads"));
  if (threads) p.threads = static_cast<int>(std::clamp<long long>(*threads, -1, 1024));
  if (args.Has("soc-dependent-schedule") && o->schedule.soc_layers.empty()) {
    o->schedule.soc_layers = SocLayersAround(o->schedule.soc_target);
  }
  return Status::Ok();
}

// The flag a DpParams field error came from, for command-line messages.
std::string FlagFor(const std::string& pointer) {
  if (pointer == "/initial_soc_pct") return "--initial-soc-pct";
  if (pointer == "/soc_step_pct") return "--soc-step-pct";
  if (pointer == "/soc_window_pct") return "--soc-window-pct";
  if (pointer == "/motor_torque_levels") return "--torque-levels";
  if (pointer == "/shift_penalty_g") return "--shift-penalty-g";
  if (pointer == "/engine_start_penalty_g") return "--start-penalty-g";
  if (pointer == "/final_soc_min_pct") return "--final-soc-min-pct";
  if (pointer == "/min_engine_on_s") return "--min-engine-on-s";
  if (pointer == "/threads") return "--threads";
  return pointer;
}

}  // namespace

int RunDpCommand(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err) {
  if (argv.size() == 1 && (argv[0] == "--help" || argv[0] == "-h")) {
    out << kUsage << "\n";
    return kExitOk;
  }
  auto args = Args::Parse(argv,
                          {"vehicle", "cycle", "initial-soc-pct", "cycles-dir", "params", "soc-step-pct",
                           "soc-window-pct", "torque-levels", "shift-penalty-g", "start-penalty-g",
                           "final-soc-min-pct", "min-engine-on-s", "threads", "out", "timeseries", "schedule-out", "calibration"},
                          {"soc-dependent-schedule", "gap-decomposition"});
  if (!args.ok()) return Usage(args.status().message(), err);
  if (!args->positional().empty()) return Usage("unexpected argument " + args->positional().front(), err);
  for (const char* required : {"vehicle", "cycle", "out"}) {
    if (!args->Has(required)) return Usage(std::string("--") + required + " is required (" + kUsage + ")", err);
  }
  auto soc_pct = args->GetDouble("initial-soc-pct");
  if (!soc_pct.ok()) return Usage(soc_pct.status().message(), err);

  auto vehicle = LoadVehicle(*args->Get("vehicle"));
  if (!vehicle.ok()) return Fail(vehicle.status(), err);
  codec::DpOptions opts;
  if (auto path = args->Get("params")) {
    auto j = LoadJson(*path);
    if (!j.ok()) return Fail(j.status(), err);
    auto o = codec::DpOptionsFromJson(*j, **vehicle);
    if (!o.ok()) return Fail(Status(o.status().code(), *path + ": " + o.status().message()), err);
    opts = std::move(o).value();
  }
  if (const Status s = ApplyFlags(*args, &opts); !s.ok()) return Usage(s.message(), err);
  opts.dp.initial_soc = units::PctToFraction(soc_pct->value_or(35.0));
  if (const Status s = ValidateDpParams(opts.dp, **vehicle); !s.ok()) {
    return Usage(s.Pointer().empty() ? s.message() : FlagFor(s.Pointer()) + ": " + s.Reason(), err);
  }
  Calibration online;
  if (auto path = args->Get("calibration")) {
    auto cal = LoadCalibration(*path);
    if (!cal.ok()) return Fail(cal.status(), err);
    online = std::move(cal->calibration);
  }
  const bool decompose = args->Has("gap-decomposition");
  if (decompose && !args->Has("calibration")) return Usage("--gap-decomposition needs --calibration", err);
  if (decompose && args->Has("final-soc-min-pct")) {
    return Usage("--gap-decomposition holds the DP to the calibration's end SOC: drop --final-soc-min-pct", err);
  }
  const std::string cycle_arg = *args->Get("cycle");
  auto cycle = LoadCycle(cycle_arg, args->GetOr("cycles-dir", DefaultCyclesDir()));
  if (!cycle.ok()) return Fail(cycle.status(), err);
  opts.dp.segments = cycle->segments;

  auto pt = Powertrain::Create(*vehicle);
  if (!pt.ok()) return Fail(pt.status(), err);
  // --gap-decomposition: the calibration's run, the DP at its end SOC (the document's)
  // and the DP held to its gears (core/comparison.h).
  const auto t0 = std::chrono::steady_clock::now();
  std::optional<CalibrationGapDecomposition> decomposition;
  Status solved;
  DpResult optimum;
  if (decompose) {
    auto d = DecomposeCalibrationGap(*pt, online, *cycle, opts.dp);
    solved = d.status();
    if (d.ok()) {
      opts.dp.final_soc_min = d->dp.final_soc_min;
      decomposition = std::move(d).value();
    }
  } else if (auto s = SolveDp(*pt, cycle->cycle, opts.dp); s.ok()) {
    optimum = std::move(s).value();
  } else {
    solved = s.status();
  }
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!solved.ok()) {
    // The cycle cannot be followed, or the terminal constraint cannot be met: bad input.
    if (solved.code() == StatusCode::kFailedPrecondition) {
      err << cycle_arg << ": " << solved.message() << "\n";
      return kExitBadInput;
    }
    return Fail(solved, err);
  }
  // The optimum: the decomposition's, at the calibration's end SOC, or the one solved above.
  const DpResult& dp = decomposition ? decomposition->dp : optimum;
  const codec::RunLabels labels{cycle->name, "dp-optimum", "dp", cycle->segment_names, cycle->weights};
  codec::Json doc = codec::DpResultToJson(dp, opts.dp, **vehicle, labels, elapsed_s);

  if (decomposition) {
    doc["gap_decomposition"] = codec::GapDecompositionToJson(*decomposition, online.name);
    out << codec::GapDecompositionLine(*decomposition, cycle->name) << "\n";
  }

  if (auto sched_path = args->Get("schedule-out")) {
    auto schedule = DpDerivedSchedule(**vehicle, dp.votes, opts.schedule);
    if (!schedule.ok()) return Fail(schedule.status().WithContext(std::string(kWhere)), err);
    online.name = "dp-derived";
    online.schedule = *schedule;
    auto sim = Simulator::Create(*vehicle, online);
    if (!sim.ok()) return Fail(sim.status().WithContext("dp-derived calibration"), err);
    SimulationOptions so;
    so.initial_soc = opts.dp.initial_soc;
    so.segments = cycle->segments;
    auto run = sim->Run(cycle->cycle, so);
    if (!run.ok()) return Fail(run.status(), err);
    const double dp_corrected = SocCorrectedFuelG(dp.run.summary, **vehicle);
    const double corrected = SocCorrectedFuelG(run->summary, **vehicle);
    doc["derived_schedule"] = {
        {"fuel_g", codec::RoundSignificant(run->summary.fuel_g)},
        {"final_soc_pct", codec::RoundSignificant(units::FractionToPct(run->summary.final_soc))},
        {"vehicle_fuel_economy_mpgge", codec::RoundSignificant(run->summary.vehicle_fuel_economy_mpgge)},
        {"soc_corrected_fuel_g", codec::RoundSignificant(corrected)},
        {"gap_to_dp_pct", codec::RoundSignificant(GapToOptimumPct(corrected, dp_corrected))},
        {"trace_miss_steps", run->summary.trace_miss_steps}};
    const codec::Json source = {{"kind", "dp_derived"},
                                {"vehicle", (*vehicle)->spec().name},
                                {"cycle", cycle->name},
                                {"initial_soc_pct", codec::RoundSignificant(units::FractionToPct(opts.dp.initial_soc))},
                                {"dp_fuel_g", codec::RoundSignificant(dp.run.summary.fuel_g)},
                                {"dp_params", codec::DpOptionsToJson(opts)}};
    const Status w = WriteTextFile(*sched_path, codec::ScheduleToJson(*schedule, codec::Json::object(), source).dump(1) + "\n");
    if (!w.ok()) return Fail(w, err);
  }
  const Status wrote = WriteTextFile(*args->Get("out"), doc.dump(1) + "\n");
  if (!wrote.ok()) return Fail(wrote, err);
  if (auto ts = args->Get("timeseries")) {
    const Status w = WriteTextFile(*ts, codec::TimeSeriesToCsv(dp.run.timeseries));
    if (!w.ok()) return Fail(w, err);
  }
  return kExitOk;
}

int RunDpCommand(const std::vector<std::string>& args) { return RunDpCommand(args, std::cout, std::cerr); }

}  // namespace hevcal::cli
