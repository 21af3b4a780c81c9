#include "server/cli/simulate_command.h"

#include <charconv>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <thread>

#include "core/simulator.h"
#include "core/sweep.h"
#include "core/units.h"
#include "server/cli/args.h"
#include "server/cli/command.h"
#include "server/cli/run_inputs.h"
#include "server/codec/run_json.h"
#include "server/codec/timeseries_mdf4.h"

namespace hevcal::cli {
namespace {

int Fail(const Status& s, std::ostream& err) {
  err << s.message() << "\n";
  return s.code() == StatusCode::kInvalidArgument || s.code() == StatusCode::kNotFound ? kExitBadInput
                                                                                        : kExitFailure;
}

int Usage(std::string_view where, const std::string& message, std::ostream& err) {
  err << where << ": " << message << "\n";
  return kExitBadInput;
}

std::vector<std::string> SplitComma(const std::string& s) {
  std::vector<std::string> parts;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) parts.push_back(item);
  }
  return parts;
}

std::optional<double> ParseDouble(const std::string& s) {
  double v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

// A schedule that does not meet its own driveability shaping (edited by hand, or made
// before shaping existed) still runs, with a warning naming the first failing field.
void WarnIfNotDriveable(std::string_view where, const std::string& path, const codec::CalibrationDocument& cal,
                        const Vehicle& vehicle, std::ostream& err) {
  const Status shaped = codec::CheckScheduleShaping(cal, vehicle);
  if (!shaped.ok()) err << where << ": warning: " << path << ": the schedule is not driveable: " << shaped.message() << "\n";
}

}  // namespace

int RunSimulate(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err) {
  constexpr std::string_view kWhere = "hevcal simulate";
  constexpr const char* kUsage =
      "hevcal simulate --vehicle VEHICLE.json --calibration CALIBRATION.json --cycle CYCLE [--initial-soc-pct 35] "
      "[--cycles-dir DIR] --out SUMMARY.json [--timeseries TS.csv|TS.mf4]";
  if (argv.size() == 1 && (argv[0] == "--help" || argv[0] == "-h")) {
    out << kUsage << "\n";
    return kExitOk;
  }
  auto args = Args::Parse(argv, {"vehicle", "calibration", "cycle", "initial-soc-pct", "cycles-dir", "out", "timeseries"});
  if (!args.ok()) return Usage(kWhere, args.status().message(), err);
  if (!args->positional().empty()) return Usage(kWhere, "unexpected argument " + args->positional().front(), err);
  for (const char* required : {"vehicle", "calibration", "cycle", "out"}) {
    if (!args->Has(required)) return Usage(kWhere, std::string("--") + required + " is required (" + kUsage + ")", err);
  }
  double soc_pct = 35.0;
  if (auto s = args->Get("initial-soc-pct")) {
    const auto v = ParseDouble(*s);
    if (!v) return Usage(kWhere, "--initial-soc-pct: '" + *s + "' is not a number", err);
    soc_pct = *v;
  }
  auto vehicle = LoadVehicle(*args->Get("vehicle"));
  if (!vehicle.ok()) return Fail(vehicle.status(), err);
  const std::string cal_path = *args->Get("calibration");
  auto cal = LoadCalibration(cal_path);
  if (!cal.ok()) return Fail(cal.status(), err);
  auto cycle = LoadCycle(*args->Get("cycle"), args->GetOr("cycles-dir", DefaultCyclesDir()));
  if (!cycle.ok()) return Fail(cycle.status(), err);

  auto sim = Simulator::Create(*vehicle, cal->calibration);
  if (!sim.ok()) return Fail(Status(sim.status().code(), cal_path + ": " + sim.status().message()), err);
  WarnIfNotDriveable(kWhere, cal_path, *cal, **vehicle, err);
  SimulationOptions o;
  o.initial_soc = units::PctToFraction(soc_pct);
  o.segments = cycle->segments;
  o.record_timeseries = args->Has("timeseries");
  auto r = sim->Run(cycle->cycle, o);
  if (!r.ok()) {
    if (r.status().Pointer() == "/initial_soc_pct") return Usage(kWhere, "--initial-soc-pct: " + r.status().Reason(), err);
    return Fail(r.status(), err);
  }
  const codec::RunLabels labels{cycle->name, cal->calibration.name,
                                std::string(StrategyName(cal->calibration.torque_split.strategy)),
                                cycle->segment_names, cycle->weights};
  const Status wrote = WriteTextFile(*args->Get("out"), codec::SimulationSummaryToJson(*r, labels).dump(1) + "\n");
  if (!wrote.ok()) return Fail(wrote, err);
  if (auto ts = args->Get("timeseries")) {
    const std::string ext = std::filesystem::path(*ts).extension().string();
    std::string bytes;
    if (ext == ".mf4" || ext == ".mdf" || ext == ".MF4" || ext == ".MDF") {
      codec::TimeSeriesMdf4Options mo;
      mo.comment = cycle->name + ", " + cal->calibration.name + ", from " + FormatNumber(soc_pct) + " % SOC";
      auto mdf = codec::TimeSeriesToMdf4(r->timeseries, mo);
      if (!mdf.ok()) return Fail(mdf.status(), err);
      bytes = std::move(mdf).value();
    } else {
      bytes = codec::TimeSeriesToCsv(r->timeseries);
    }
    const Status w = WriteTextFile(*ts, bytes);
    if (!w.ok()) return Fail(w, err);
  }
  if (!r->summary.valid) err << kWhere << ": warning: the run is invalid: " << r->summary.invalid_reason << "\n";
  return kExitOk;
}

int RunSimulate(const std::vector<std::string>& args) { return RunSimulate(args, std::cout, std::cerr); }

int RunSweepCommand(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err) {
  constexpr std::string_view kWhere = "hevcal sweep";
  constexpr const char* kUsage =
      "hevcal sweep --vehicle VEHICLE.json --calibrations [NAME=]CAL.json[,...] --cycles CYCLE[,...] "
      "[--initial-soc-pct 30,35,40] [--reference N|CALIBRATION:CYCLE:SOC_PCT] [--threads N] [--cycles-dir DIR] "
      "[--out TABLE.json] [--csv TABLE.csv]";
  if (argv.size() == 1 && (argv[0] == "--help" || argv[0] == "-h")) {
    out << kUsage << "\n";
    return kExitOk;
  }
  auto args = Args::Parse(argv, {"vehicle", "calibrations", "cycles", "initial-soc-pct", "reference", "threads",
                                 "cycles-dir", "out", "csv"});
  if (!args.ok()) return Usage(kWhere, args.status().message(), err);
  if (!args->positional().empty()) return Usage(kWhere, "unexpected argument " + args->positional().front(), err);
  for (const char* required : {"vehicle", "calibrations", "cycles"}) {
    if (!args->Has(required)) return Usage(kWhere, std::string("--") + required + " is required (" + kUsage + ")", err);
  }
  if (!args->Has("out") && !args->Has("csv")) return Usage(kWhere, "give --out TABLE.json and/or --csv TABLE.csv", err);

  SweepSpec spec;
  for (const std::string& s : SplitComma(args->GetOr("initial-soc-pct", "35"))) {
    const auto v = ParseDouble(s);
    if (!v) return Usage(kWhere, "--initial-soc-pct: '" + s + "' is not a number", err);
    spec.initial_socs.push_back(units::PctToFraction(*v));
  }
  if (spec.initial_socs.empty()) return Usage(kWhere, "--initial-soc-pct needs at least one value", err);
  auto threads = args->GetInt("threads");
  if (!threads.ok()) return Usage(kWhere, threads.status().message(), err);
  if (*threads) {
    if (**threads < 1 || **threads > 256) return Usage(kWhere, "--threads must be from 1 to 256", err);
    spec.threads = static_cast<int>(**threads);
  }
  auto vehicle = LoadVehicle(*args->Get("vehicle"));
  if (!vehicle.ok()) return Fail(vehicle.status(), err);
  for (const std::string& item : SplitComma(*args->Get("calibrations"))) {
    const size_t eq = item.find('=');
    const std::string path = eq == std::string::npos ? item : item.substr(eq + 1);
    auto cal = LoadCalibration(path);
    if (!cal.ok()) return Fail(cal.status(), err);
    if (eq != std::string::npos) cal->calibration.name = item.substr(0, eq);
    if (cal->calibration.schedule.gears == (*vehicle)->gear_count()) WarnIfNotDriveable(kWhere, path, *cal, **vehicle, err);
    spec.calibrations.push_back(std::move(cal->calibration));
  }
  const std::string cycles_dir = args->GetOr("cycles-dir", DefaultCyclesDir());
  for (const std::string& item : SplitComma(*args->Get("cycles"))) {
    auto c = LoadCycle(item, cycles_dir);
    if (!c.ok()) return Fail(c.status(), err);
    spec.cycles.push_back(std::move(c).value());
  }
  if (auto ref = args->Get("reference")) {
    const std::vector<std::string> parts = [&] {
      std::vector<std::string> p;
      std::stringstream in(*ref);
      std::string item;
      while (std::getline(in, item, ':')) p.push_back(item);
      return p;
    }();
    const size_t per_cal = spec.cycles.size() * spec.initial_socs.size();
    int column = -1;
    if (parts.size() == 1) {
      const auto v = ParseDouble(parts[0]);
      if (v && *v >= 0 && *v == static_cast<int>(*v)) column = static_cast<int>(*v);
    } else if (parts.size() == 3) {
      const auto soc = ParseDouble(parts[2]);
      for (size_t ci = 0; ci < spec.calibrations.size(); ++ci) {
        for (size_t yi = 0; yi < spec.cycles.size(); ++yi) {
          for (size_t si = 0; si < spec.initial_socs.size(); ++si) {
            if (spec.calibrations[ci].name == parts[0] && spec.cycles[yi].name == parts[1] && soc &&
                std::abs(spec.initial_socs[si] * 100.0 - *soc) < 1e-9) {
              column = static_cast<int>(ci * per_cal + yi * spec.initial_socs.size() + si);
            }
          }
        }
      }
    }
    if (column < 0 || static_cast<size_t>(column) >= per_cal * spec.calibrations.size()) {
      return Usage(kWhere, "--reference '" + *ref + "' names no column (give an index or CALIBRATION:CYCLE:SOC_PCT)", err);
    }
    spec.reference_column = column;
  }
  auto table = RunSweep(*vehicle, spec);
  if (!table.ok()) return Fail(table.status(), err);
  if (auto p = args->Get("out")) {
    const Status w = WriteTextFile(*p, codec::SweepTableToJson(*table).dump(1) + "\n");
    if (!w.ok()) return Fail(w, err);
  }
  if (auto p = args->Get("csv")) {
    const Status w = WriteTextFile(*p, codec::SweepTableToCsv(*table));
    if (!w.ok()) return Fail(w, err);
  }
  for (const SweepColumn& c : table->columns) {
    if (!c.valid()) err << kWhere << ": warning: " << c.Label() << " is invalid: " << c.summary.invalid_reason << "\n";
  }
  return kExitOk;
}

int RunSweepCommand(const std::vector<std::string>& args) { return RunSweepCommand(args, std::cout, std::cerr); }

}  // namespace hevcal::cli
