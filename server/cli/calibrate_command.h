// `hevcal calibrate` (issue 13): finds, for a vehicle, a calibration of an online strategy
// close to the DP optimum on several cycles and initial SOCs while sustaining charge
// (server/optimize/strategy_calibration.h).
//
//   hevcal calibrate --vehicle VEHICLE.json [--cycles udds,hwfet,us06,eec2]
//                    [--initial-soc-pct 30,35,40] [--strategy aecms|ecms|cost]
//                    [--schedules eq12-2d,eq12-3d,dp-2d] [--soc-target-pct 35]
//                    [--max-evaluations 600] [--algorithm cobyla|sbplx|neldermead|bobyqa]
//                    [--threads N] [--cycles-dir DIR] --out CALIBRATION.json
//                    [--report REPORT.json]
// CALIBRATION.json is a calibration JSON (server/codec/calibration_json.h) named
// "<vehicle>-<strategy>-calibrated": the chosen schedule with its generation params, the
// tuned shift logic and torque split, and "source" (server/optimize/calibrate_json.h);
// `hevcal simulate`, `hevcal compare` and every export take it. REPORT.json is the
// calibrate report (the same header). A one-line summary goes to `out`.
//
// Exit status: 0 on success; 2 on bad input with one line "FILE: /field: reason" (or
// "hevcal calibrate: ..." for the command line) on `err`; 1 when an output cannot be
// written or the calibration fails otherwise.
//
// Stateless; thread-safe (apart from the files it touches).
#ifndef HEVCAL_SERVER_CLI_CALIBRATE_COMMAND_H_
#define HEVCAL_SERVER_CLI_CALIBRATE_COMMAND_H_

#include <ostream>
#include <string>
#include <vector>

namespace hevcal::cli {

int RunCalibrateCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int RunCalibrateCommand(const std::vector<std::string>& args);

}  // namespace hevcal::cli

#endif  // HEVCAL_SERVER_CLI_CALIBRATE_COMMAND_H_
