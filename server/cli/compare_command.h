// `hevcal compare` (issue 13): strategies × schedules × cycles × initial SOCs against the
// DP optimum at the same end SOC, in one table (core/comparison.h).
//
//   hevcal compare --vehicle VEHICLE.json [--strategies cost,ecms,aecms]
//                  [--schedules eq12-2d,eq12-3d,dp-2d] [--calibrations NAME=CAL.json[,...]]
//                  [--cycles eec2,udds,hwfet,us06,sc03,nycc] [--initial-soc-pct 30,35,40]
//                  [--dp-cycles udds,hwfet,us06,eec2] [--soc-target-pct 35] [--threads N]
//                  [--cycles-dir DIR] [--out TABLE.json] [--csv TABLE.csv]
// Entries: every built-in strategy with its default parameters (cost = the paper's cost
// function, ecms = Eq 1–2, aecms = the adaptive ECMS of core/adaptive_ecms.h) on every
// schedule (eq12-2d/eq12-3d generated with default parameters; dp-2d/dp-3d derived from
// the DP at the target on --dp-cycles, which should not be the cycles under test if the
// schedule is to be judged on cycles it has not seen), then every calibration file as it
// is (strategy label = NAME, or the file's stem; schedule label "own"). --strategies "" or
// --schedules "" leave the built-in entries out. The table goes to --out (JSON) and/or
// --csv (server/codec/run_json.h); a line per row to `out`.
//
// Exit status: 0 on success; 2 on bad input with one line "FILE: /field: reason" (or
// "hevcal compare: ..." for the command line) on `err`; 1 when an output cannot be
// written or a run fails otherwise.
//
// Stateless; thread-safe (apart from the files it touches).
#ifndef HEVCAL_SERVER_CLI_COMPARE_COMMAND_H_
#define HEVCAL_SERVER_CLI_COMPARE_COMMAND_H_

#include <ostream>
#include <string>
#include <vector>

namespace hevcal::cli {

int RunCompareCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int RunCompareCommand(const std::vector<std::string>& args);

}  // namespace hevcal::cli

#endif  // HEVCAL_SERVER_CLI_COMPARE_COMMAND_H_
