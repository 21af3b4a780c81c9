// The subcommand table and the dispatcher of the `hevcal` binary.
#include <algorithm>
#include <filesystem>
#include <iostream>

#include "server/cli/command.h"
#include "server/storage/migrator.h"

namespace hevcal::cli {

int RunServe(const std::vector<std::string>& args);
int RunMigrate(const std::vector<std::string>& args);
int RunToken(const std::vector<std::string>& args);
int RunImport(const std::vector<std::string>& args);
int RunSeed(const std::vector<std::string>& args);
int RunGenerate(const std::vector<std::string>& args);
int RunExport(const std::vector<std::string>& args);
int RunSimulate(const std::vector<std::string>& args);
int RunSweepCommand(const std::vector<std::string>& args);
int RunDpCommand(const std::vector<std::string>& args);
int RunOptimizeCommand(const std::vector<std::string>& args);
int RunCalibrateCommand(const std::vector<std::string>& args);
int RunCompareCommand(const std::vector<std::string>& args);
int RunSyntheticVehicle(const std::vector<std::string>& args);
int RunTestrun(const std::vector<std::string>& args);
int RunVerify(const std::vector<std::string>& args);
int RunSigningKey(const std::vector<std::string>& args);

namespace {

// One line per subcommand; keep the order of `hevcal help`.
constexpr Command kCommands[] = {
    {"serve", "serve [--config FILE] [--listen HOST:PORT] [--db PATH] [--web DIR] [--workers N] [--job-workers N] [--job-queue-limit N] [--log-level L]",
     "run the HTTP service", RunServe},
    {"migrate", "migrate --db PATH", "create or upgrade a database to this binary's schema", RunMigrate},
    {"token", "token create --db PATH --role viewer|engineer|releaser|admin|vehicle [--name N] | "
              "token list --db PATH | token revoke --db PATH --id N",
     "manage API tokens (create prints the new token)", RunToken},
    {"import", "import DIR --db PATH", "load maps, vehicles and cycles from a folder laid out like ../shared/data",
     RunImport},
    {"seed", "seed --db PATH", "add the built-in demo content (idempotent)", RunSeed},
    {"generate", "generate --vehicle VEHICLE.json [--params PARAMS.json] [--soc-dependent] --out SCHEDULE.json",
     "generate a shift schedule by exhaustive search (2-D, or SOC-dependent 3-D)", RunGenerate},
    {"export",
     "export --calibration CALIBRATION.json --format json|csv|csv-sections|m|h|c|dcm|cdfx|a2l [--out FILE] [--name N] "
     "[--version V] [--profile PROFILE.json] [--precision default|full]",
     "write a calibration as JSON, tidy CSV, MATLAB, a typed C pair, DCM, CDFX or an A2L description", RunExport},
    {"simulate",
     "simulate --vehicle VEHICLE.json --calibration CALIBRATION.json --cycle CYCLE(.csv|.json|.txt)|NAME|eec|eec2 "
     "[--initial-soc-pct 35] [--cycles-dir DIR] --out SUMMARY.json [--timeseries TS.csv]",
     "simulate a drive cycle with a calibration and write the summary (and time series)", RunSimulate},
    {"sweep",
     "sweep --vehicle VEHICLE.json --calibrations [NAME=]CAL.json[,...] --cycles CYCLE[,...] "
     "[--initial-soc-pct 30,35,40] [--reference N|CAL:CYCLE:SOC_PCT] [--threads N] [--cycles-dir DIR] "
     "[--out TABLE.json] [--csv TABLE.csv]",
     "run calibration x cycle x initial SOC in parallel into one table with % differences", RunSweepCommand},
    {"dp",
     "dp --vehicle VEHICLE.json --cycle CYCLE [--initial-soc-pct 35] [--params DP_PARAMS.json] "
     "[--soc-step-pct 0.1] [--soc-window-pct 15] [--torque-levels 41] [--shift-penalty-g G] [--start-penalty-g G] "
     "[--final-soc-min-pct P] [--min-engine-on-s S] [--threads N] [--cycles-dir DIR] --out DP.json [--timeseries TS.csv] "
     "[--schedule-out SCHEDULE.json [--soc-dependent-schedule] [--calibration CALIBRATION.json]]",
     "dynamic-programming optimum of a cycle (the best fuel the model allows) and the DP-derived schedule",
     RunDpCommand},
    {"optimize",
     "optimize --vehicle VEHICLE.json --calibration START.json --cycles CYCLE[,CYCLE...] "
     "[--initial-soc-pct 35[,...]] [--options OPTIONS.json] [--algorithm cobyla|sbplx|neldermead|bobyqa] "
     "[--max-evaluations 200] [--k-exp 3[,...]] [--schedule 2d|3d] [--threads N] [--gap-to-dp] [--cycles-dir DIR] "
     "--out CALIBRATION.json [--report REPORT.json]",
     "tune the torque-split weights and schedule parameters for the least SOC-corrected fuel (NLopt)",
     RunOptimizeCommand},
    {"calibrate",
     "calibrate --vehicle VEHICLE.json [--cycles udds,hwfet,us06,eec2] [--initial-soc-pct 30,35,40] "
     "[--strategy aecms|ecms|cost] [--schedules eq12-2d,eq12-3d,dp-2d] [--soc-target-pct 35] [--max-evaluations 600] "
     "[--algorithm cobyla|sbplx|neldermead|bobyqa] [--threads N] [--cycles-dir DIR] --out CALIBRATION.json "
     "[--report REPORT.json]",
     "find a charge-sustaining calibration of an online strategy close to the DP optimum (schedule and parameters)",
     RunCalibrateCommand},
    {"compare",
     "compare --vehicle VEHICLE.json [--strategies cost,ecms,aecms] [--schedules eq12-2d,eq12-3d,dp-2d] "
     "[--calibrations NAME=CAL.json[,...]] [--cycles eec2,udds,hwfet,us06,sc03,nycc] [--initial-soc-pct 30,35,40] "
     "[--dp-cycles udds,hwfet,us06,eec2] [--soc-target-pct 35] [--threads N] [--cycles-dir DIR] [--out TABLE.json] "
     "[--csv TABLE.csv]",
     "strategies x schedules x cycles x initial SOCs against the DP optimum at the same end SOC, in one table",
     RunCompareCommand},
    {"synthetic-vehicle", "synthetic-vehicle [--preset demo|compact] --out VEHICLE.json",
     "write a vehicle JSON with synthetic maps (the demo, or a compact 6-speed one unlike it)", RunSyntheticVehicle},
    {"testrun",
     "testrun --vehicle VEHICLE.json --calibration CALIBRATION.json [--cycle CYCLE] --file RUN(.csv|.tsv|.mf4) "
     "[--meta META.json] [--initial-soc-pct P] [--baseline-file RUN2 [--baseline-meta META2.json]] [--cycles-dir DIR] "
     "--out SUMMARY.json",
     "measured run (CSV/TSV or MDF4) against its simulation: Table 1 metrics, Eq 18, J2951, comparison", RunTestrun},
    {"verify", "verify --manifest MANIFEST.json --signature MANIFEST.sig --key KEYS.json [FILE...]",
     "check a release manifest's Ed25519 signature and that downloaded files match it (exit 0 or 1)", RunVerify},
    {"signing-key", "signing-key list|rotate|jwks --db PATH",
     "the release signing keys beside a database: list them, rotate to a new one, print the JWKS", RunSigningKey},
};

void PrintUsage(std::ostream& out) {
  out << "usage: hevcal COMMAND [ARGS]\n\ncommands:\n";
  for (const Command& command : kCommands) {
    out << "  " << command.name << "\t" << command.summary << "\n      hevcal " << command.usage << "\n";
  }
}

}  // namespace

std::span<const Command> Commands() { return kCommands; }

int ReportError(const Status& status, std::string_view where) {
  std::cerr << where << ": " << status.message() << std::endl;
  return status.code() == StatusCode::kInvalidArgument || status.code() == StatusCode::kNotFound
             ? kExitBadInput
             : kExitFailure;
}

int ReportStatus(const Status& status, std::ostream& err) {
  err << status.message() << "\n";
  return status.code() == StatusCode::kInvalidArgument || status.code() == StatusCode::kNotFound ? kExitBadInput
                                                                                                  : kExitFailure;
}

int ReportUsage(std::string_view where, std::string_view message, std::ostream& err) {
  err << where << ": " << message << "\n";
  return kExitBadInput;
}

std::vector<std::string> SplitCommaList(const std::string& list) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (start <= list.size()) {
    const size_t end = std::min(list.find(',', start), list.size());
    if (end > start) parts.push_back(list.substr(start, end - start));
    start = end + 1;
  }
  return parts;
}

Result<std::unique_ptr<storage::Database>> OpenMigratedDatabase(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);
    if (ec) return Status::Unavailable("cannot create " + parent.string() + ": " + ec.message());
  }
  HEVCAL_ASSIGN_OR_RETURN(std::unique_ptr<storage::Database> db, storage::Database::Open(path));
  HEVCAL_RETURN_IF_ERROR(storage::Migrate(*db).status());
  return db;
}

int Main(int argc, char** argv) {
  if (argc < 2) {
    PrintUsage(std::cerr);
    return kExitBadInput;
  }
  const std::string name = argv[1];
  if (name == "help" || name == "--help" || name == "-h") {
    PrintUsage(std::cout);
    return kExitOk;
  }
  const std::vector<std::string> args(argv + 2, argv + argc);
  for (const Command& command : kCommands) {
    if (command.name == name) return command.run(args);
  }
  std::cerr << "hevcal: unknown command '" << name << "'\n";
  PrintUsage(std::cerr);
  return kExitBadInput;
}

}  // namespace hevcal::cli
