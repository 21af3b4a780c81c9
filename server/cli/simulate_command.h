// `hevcal simulate` and `hevcal sweep` (CONTRACT.md).
//
//   hevcal simulate --vehicle VEHICLE.json --calibration CALIBRATION.json
//                   --cycle CYCLE(.csv|.json|.txt)|NAME|eec|eec2 [--initial-soc-pct 35]
//                   [--cycles-dir DIR] --out SUMMARY.json [--timeseries TS.csv|TS.mf4]
// writes the summary JSON of server/codec/run_json.h (for eec/eec2 with the per-segment
// and weighted results) and, when asked, the time series: CSV, or ASAM MDF 4.10 when the
// file ends in .mf4 or .mdf (server/codec/timeseries_mdf4.h).
//
//   hevcal sweep --vehicle VEHICLE.json --calibrations [NAME=]CAL.json[,[NAME=]CAL.json...]
//                --cycles CYCLE[,CYCLE...] [--initial-soc-pct 30,35,40]
//                [--reference N|CALIBRATION:CYCLE:SOC_PCT] [--threads N]
//                [--cycles-dir DIR] [--out TABLE.json] [--csv TABLE.csv]
// runs every calibration × cycle × initial SOC on all cores (or --threads) and writes the
// table (server/codec/run_json.h) as JSON and/or CSV (at least one of --out, --csv).
// Calibration names default to the calibration's "name", else the file stem; columns are
// ordered calibration-major, then cycle, then SOC; --reference (default column 0) picks
// the column the % differences are taken against.
//
// Cycle arguments and the cycles folder: server/cli/run_inputs.h (default: $HEVCAL_CYCLES_DIR,
// else ../shared/data/cycles beside the repository the binary was built in).
// Exit status: 0 on success; 2 on bad input with one line "FILE: /field: reason" (or
// "hevcal simulate: ..." for the command line) on `err`; 1 when an output cannot be
// written or a run fails for another reason.
//
// Stateless; thread-safe (apart from the files it touches).
#ifndef HEVCAL_SERVER_CLI_SIMULATE_COMMAND_H_
#define HEVCAL_SERVER_CLI_SIMULATE_COMMAND_H_

#include <ostream>
#include <string>
#include <vector>

namespace hevcal::cli {

int RunSimulate(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int RunSimulate(const std::vector<std::string>& args);
int RunSweepCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int RunSweepCommand(const std::vector<std::string>& args);

}  // namespace hevcal::cli

#endif  // HEVCAL_SERVER_CLI_SIMULATE_COMMAND_H_
