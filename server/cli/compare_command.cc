#include "server/cli/compare_command.h"

#include <cmath>
#include <cstdio>
#include <iostream>

#include "core/comparison.h"
#include "core/units.h"
#include "server/cli/args.h"
#include "server/cli/command.h"
#include "server/cli/run_inputs.h"
#include "server/codec/run_json.h"
#include "server/optimize/strategy_calibration.h"

namespace hevcal::cli {
namespace {

constexpr std::string_view kWhere = "hevcal compare";
constexpr const char* kUsage =
    "hevcal compare --vehicle VEHICLE.json [--strategies cost,ecms,aecms] [--schedules eq12-2d,eq12-3d,dp-2d] "
    "[--calibrations NAME=CAL.json[,...]] [--cycles eec2,udds,hwfet,us06,sc03,nycc] [--initial-soc-pct 30,35,40] "
    "[--dp-cycles udds,hwfet,us06,eec2] [--dp-min-engine-on-s S] [--soc-target-pct 35] [--threads N] [--cycles-dir DIR] "
    "[--out TABLE.json] "
    "[--csv TABLE.csv]";

int Fail(const Status& s, std::ostream& err) { return ReportStatus(s, err); }
int Usage(const std::string& message, std::ostream& err) { return ReportUsage(kWhere, message, err); }

std::string Line(const ComparisonRow& r) {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "%-14s %-8s %-6s %4.1f %%: fuel %8.1f g, final SOC %6.2f %% (target %6.2f %%%s), DP %8.1f g, gap "
                "%6.2f %%, %5.2f shifts/km, %3d starts",
                r.strategy.c_str(), r.schedule.c_str(), r.cycle.c_str(), units::FractionToPct(r.initial_soc),
                r.summary.fuel_g, units::FractionToPct(r.summary.final_soc), units::FractionToPct(r.cs_target_soc),
                r.charge_sustaining ? "" : ", missed", r.dp_fuel_g, r.gap_pct, r.summary.shifts_per_km,
                r.summary.engine_starts);
  return buf;
}

}  // namespace

int RunCompareCommand(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err) {
  if (argv.size() == 1 && (argv[0] == "--help" || argv[0] == "-h")) {
    out << kUsage << "\n";
    return kExitOk;
  }
  auto args = Args::Parse(argv, {"vehicle", "strategies", "schedules", "calibrations", "cycles", "initial-soc-pct",
                                 "dp-cycles", "dp-min-engine-on-s", "soc-target-pct", "threads", "cycles-dir", "out", "csv"});
  if (!args.ok()) return Usage(args.status().message(), err);
  if (!args->positional().empty()) return Usage("unexpected argument " + args->positional().front(), err);
  if (!args->Has("vehicle")) return Usage(std::string("--vehicle is required (") + kUsage + ")", err);
  if (!args->Has("out") && !args->Has("csv")) return Usage("give --out TABLE.json and/or --csv TABLE.csv", err);

  ComparisonSpec spec;
  auto socs = args->GetNumberList("initial-soc-pct", {30, 35, 40});
  if (!socs.ok()) return Usage(socs.status().message(), err);
  for (double pct : *socs) spec.initial_socs.push_back(units::PctToFraction(pct));
  auto target = args->GetDouble("soc-target-pct");
  if (!target.ok()) return Usage(target.status().message(), err);
  if (*target) spec.soc_target = units::PctToFraction(**target);
  auto threads = args->GetInt("threads");
  if (!threads.ok()) return Usage(threads.status().message(), err);
  if (*threads) {
    if (**threads < 1 || **threads > 256) return Usage("--threads must be from 1 to 256", err);
    spec.threads = static_cast<int>(**threads);
  }
  auto min_on = args->GetDouble("dp-min-engine-on-s");
  if (!min_on.ok()) return Usage(min_on.status().message(), err);
  if (*min_on && !(**min_on >= 0 && **min_on <= kDpMaxMinEngineOnS)) {
    return Usage("--dp-min-engine-on-s must be from 0 to " + FormatNumber(kDpMaxMinEngineOnS), err);
  }
  const std::vector<std::string> strategies = SplitCommaList(args->GetOr("strategies", "cost,ecms,aecms"));
  const std::vector<std::string> schedules = SplitCommaList(args->GetOr("schedules", "eq12-2d,eq12-3d,dp-2d"));
  if (const Status s = optimize::CheckStrategiesAndSchedules(strategies, schedules); !s.ok()) {
    const std::string& pointer = s.Pointer();
    return Usage((pointer.rfind("/strategies", 0) == 0 ? "--strategies: " : "--schedules: ") + s.Reason(), err);
  }
  const bool need_votes = optimize::SchedulesNeedVotes(schedules);

  auto vehicle = LoadVehicle(*args->Get("vehicle"));
  if (!vehicle.ok()) return Fail(vehicle.status(), err);
  const std::string cycles_dir = args->GetOr("cycles-dir", DefaultCyclesDir());
  auto cycles = LoadCycles(args->GetOr("cycles", "eec2,udds,hwfet,us06,sc03,nycc"), cycles_dir);
  if (!cycles.ok()) return Fail(cycles.status(), err);
  spec.cycles = std::move(cycles).value();
  for (size_t i = 0; i < spec.initial_socs.size(); ++i) {
    const Status s = (*vehicle)->battery().CheckInWindow(spec.initial_socs[i], "/initial_soc_pct");
    if (!s.ok()) return Usage("--initial-soc-pct: " + s.Reason(), err);
  }

  std::vector<GearVote> votes;
  if (need_votes && !strategies.empty()) {
    auto dp_cycles = LoadCycles(args->GetOr("dp-cycles", "udds,hwfet,us06,eec2"), cycles_dir);
    if (!dp_cycles.ok()) return Fail(dp_cycles.status(), err);
    auto v = optimize::TargetDpVotes(*vehicle, *dp_cycles, spec.soc_target, spec.dp, spec.threads);
    if (!v.ok()) return Fail(v.status(), err);
    votes = std::move(v).value();
  }
  // The rows' optimum keeps the driveability line when asked; the dp-* schedules' votes
  // above come from the free one, as in calibrate.
  if (*min_on) spec.dp.min_engine_on_s = **min_on;
  auto entries = optimize::StrategyScheduleEntries(**vehicle, strategies, schedules, spec.soc_target, votes);
  if (!entries.ok()) return Fail(entries.status().WithContext(std::string(kWhere)), err);
  spec.entries = std::move(entries).value();
  for (const std::string& item : SplitCommaList(args->GetOr("calibrations", ""))) {
    const size_t eq = item.find('=');
    const std::string path = eq == std::string::npos ? item : item.substr(eq + 1);
    auto cal = LoadCalibration(path);
    if (!cal.ok()) return Fail(cal.status(), err);
    ComparisonEntry e;
    e.strategy = eq == std::string::npos ? cal->calibration.name : item.substr(0, eq);
    e.schedule = "own";
    e.calibration = std::move(cal->calibration);
    spec.entries.push_back(std::move(e));
  }
  if (spec.entries.empty()) return Usage("nothing to compare: give --strategies and --schedules or --calibrations", err);

  auto table = RunComparison(*vehicle, spec);
  if (!table.ok()) return Fail(table.status(), err);
  if (auto p = args->Get("out")) {
    const Status w =
        WriteTextFile(*p, codec::ComparisonTableToJson(*table, spec.soc_target, spec.soc_band).dump(1) + "\n");
    if (!w.ok()) return Fail(w, err);
  }
  if (auto p = args->Get("csv")) {
    const Status w = WriteTextFile(*p, codec::ComparisonTableToCsv(*table));
    if (!w.ok()) return Fail(w, err);
  }
  for (const ComparisonRow& r : table->rows) out << Line(r) << "\n";
  return kExitOk;
}

int RunCompareCommand(const std::vector<std::string>& args) { return RunCompareCommand(args, std::cout, std::cerr); }

}  // namespace hevcal::cli
