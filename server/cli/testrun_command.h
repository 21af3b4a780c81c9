// `hevcal testrun` (issue 14): a measured run evaluated offline.
//
//   hevcal testrun --vehicle VEHICLE.json --calibration CALIBRATION.json
//                  [--cycle CYCLE(.csv|.tsv|.json|.txt)|NAME|eec|eec2] --file RUN(.csv|.tsv|.mf4)
//                  [--meta META.json] [--initial-soc-pct P] [--baseline-file RUN2 [--baseline-meta META2.json]]
//                  [--cycles-dir DIR] --out SUMMARY.json
// decodes the file (server/testcell/measured_file.h; the meta of testrun_meta.h maps its
// channels, else they are guessed by name), computes the measured metrics, simulates the
// same vehicle, calibration, cycle and initial SOC (the measured one unless
// --initial-soc-pct, which is also the measured run's start when neither the file nor the
// meta has one), and writes the report of server/testcell/testrun.h. --cycle may be
// left out when the meta names the cycle ("cycle": a name or an inline cycle). With
// --baseline-file the report adds "table2": the baseline run against this one, Table-2
// style, with % differences against the baseline (e.g. stock against a candidate).
// Exit status: 0; 2 with one line "FILE: where: reason" for bad input (the file's line or
// block and channel, the meta's field); 1 when the output cannot be written.
//
// Stateless; thread-safe (apart from the files it touches).
#ifndef HEVCAL_SERVER_CLI_TESTRUN_COMMAND_H_
#define HEVCAL_SERVER_CLI_TESTRUN_COMMAND_H_

#include <ostream>
#include <string>
#include <vector>

namespace hevcal::cli {

int RunTestrun(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int RunTestrun(const std::vector<std::string>& args);

}  // namespace hevcal::cli

#endif  // HEVCAL_SERVER_CLI_TESTRUN_COMMAND_H_
