// The export checkers shared by the export tests and the API tests (tests/api links the
// hevcal_export_checks library): a strict KONSERVIERUNG_FORMAT 2.0 reader with checks of
// every block against a schedule, the CDFX (ASAM CDF 2.0) element checks through pugixml,
// the typed .h/.c pair compiled by the C and C++ compilers (-pedantic -Wall -Wextra -Werror) into
// a program that prints every array, and the .m export evaluated by GNU Octave; each output
// is compared with the schedule JSON of the calibration. Failures are gtest failures
// (ParseDcm throws std::runtime_error naming the line).
//
// Free functions; thread-compatible (the compiler and Octave runs use scratch folders
// under the build tree, one per `scratch` name).
#ifndef HEVCAL_TESTS_EXPORT_EXPORT_CHECKS_H_
#define HEVCAL_TESTS_EXPORT_EXPORT_CHECKS_H_

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "core/shift_schedule.h"
#include "server/export/calibration_export.h"

namespace hevcal::exports::testing {

struct DcmBlock {
  // FESTWERT | KENNLINIE | KENNFELD | STUETZSTELLENVERTEILUNG | GRUPPENKENNLINIE | GRUPPENKENNFELD
  std::string kind;
  std::string name;
  size_t nx = 0, ny = 0;
  std::map<std::string, std::string> strings;  // LANGNAME, FUNKTION, EINHEIT_X/Y/W, SSTX/SSTY (group axes)
  std::vector<double> st_x, st_y;
  std::vector<std::vector<double>> wert;  // one row per ST/Y (one row for a curve or value)
};

struct DcmFile {
  std::vector<std::string> functions;
  std::map<std::string, DcmBlock> blocks;
};

// Throws std::runtime_error naming the line on anything it does not expect.
DcmFile ParseDcm(const std::string& text);
// Checks every block of `s` in the parsed file: the gear map and shift lines of each layer
// (suffix "_Soc<pct>" for 3-D schedules; `suffix_of_layer0` is the first layer's), and that
// there are exactly `param_count` parameter blocks besides them.
void CheckDcmSchedule(const DcmFile& f, const ShiftSchedule& s, const std::string& suffix_of_layer0,
                      size_t param_count);

// Parses `xml` and checks the CDF 2.0 structure: one VALUE per parameter of `c`, one MAP and
// 2(K-1) CURVEs per SOC layer, axes and values equal to c.schedule.
void CheckCdfx(const std::string& xml, const CalibrationExport& c);

// Compiles `header` and `source` (the h and c exports of `c` through `profile`) with a main
// that prints every array in physical units, as C99 (cc -std=c99) or as C++17 (c++
// -std=c++17), -pedantic -Wall -Wextra -Werror, links and runs it; returns the output lines.
std::vector<std::string> CompileAndRunC(const std::string& header, const std::string& source, const CalibrationExport& c,
                                        const std::string& scratch, bool cplusplus = false,
                                        const codec::LabelProfile& profile = codec::DefaultLabelProfile());
// Compares those lines with the schedule JSON of c.schedule, c's name, version, hash and
// params, to `tolerance` (the profile's quantization; parameters exactly at the default 1e-6).
void CheckCHeaderOutput(const std::vector<std::string>& lines, const CalibrationExport& c, double tolerance = 1e-6);

// Octave functions that print a calibration struct as tagged lines (dump_cal(tag, hevcal)).
extern const char* const kOctaveDriverFunctions;
// Runs every script (tag -> .m bytes) through one Octave start; returns the tagged lines.
std::vector<std::string> RunOctaveScripts(const std::map<std::string, std::string>& scripts,
                                          const std::string& scratch);
// Checks the lines tagged `tag` against the schedule JSON of `c`.
void CheckOctaveOutput(const std::vector<std::string>& lines, const std::string& tag, const CalibrationExport& c);
// The number on the line "<tag> <what> <number>".
double OctaveTagged(const std::vector<std::string>& lines, const std::string& tag, const std::string& what);

}  // namespace hevcal::exports::testing

#endif  // HEVCAL_TESTS_EXPORT_EXPORT_CHECKS_H_
