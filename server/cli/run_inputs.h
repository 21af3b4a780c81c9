// Loading what `hevcal simulate` and `hevcal sweep` run on: a vehicle JSON, calibration
// JSON (or a schedule JSON, which is a calibration with default torque-split parameters),
// and cycles given as files or by name.
//
// A cycle argument is either a file (.csv, .tsv, .json or EPA .txt; the name is the file's
// stem), a built-in composite (`eec`, `eec2`, resolved from the cycles `udds`, `hwfet`
// and `us06`), or the name of a cycle file in the cycles folder (`udds` → DIR/udds.csv,
// .json, .txt or .tsv, the first that exists). The cycles folder is --cycles-dir when given,
// else $HEVCAL_CYCLES_DIR, else ../shared/data/cycles next to the repository the binary
// was built in (the binary is REPO/BUILD/hevcal, so EXE_DIR/../../shared/data/cycles).
//
// Errors are Status values whose message starts with the file they concern
// ("vehicle.json: /gear_ratios/2: must be > 0") so that the commands print them as one
// line and exit 2.
//
// Free functions; thread-compatible.
#ifndef HEVCAL_SERVER_CLI_RUN_INPUTS_H_
#define HEVCAL_SERVER_CLI_RUN_INPUTS_H_

#include <memory>
#include <string>
#include <vector>

#include "core/composite_cycle.h"
#include "core/simulator.h"
#include "core/sweep.h"
#include "core/status.h"
#include "core/vehicle.h"
#include "server/codec/calibration_json.h"

namespace hevcal::cli {

// The default cycles folder (see the file comment); empty when none can be found.
std::string DefaultCyclesDir();

// `s` with its message prefixed by the file it concerns ("vehicle.json: /mass_kg: ...").
Status InFile(const std::string& path, const Status& s);

// A file's bytes; kNotFound "PATH: cannot be read".
Result<std::string> LoadBytes(const std::string& path);
// A JSON file; errors start with the path ("params.json: /a/1: invalid JSON ...").
Result<codec::Json> LoadJson(const std::string& path);
Result<std::shared_ptr<const Vehicle>> LoadVehicle(const std::string& path);
Result<codec::CalibrationDocument> LoadCalibration(const std::string& path);

// A cycle ready to run (core/composite_cycle.h): the trace, and for composites the segments.
Result<ReadyCycle> LoadCycle(const std::string& argument, const std::string& cycles_dir);
// Every cycle of a comma list ("eec2,udds,my.csv"), as comparisons and calibrations take
// them; names must be unique ("cycle 'udds' given twice").
Result<std::vector<ReadyCycle>> LoadCycles(const std::string& list, const std::string& cycles_dir);

// Writes `text` to `path`; kUnavailable "PATH: cannot be written" on failure.
Status WriteTextFile(const std::string& path, const std::string& text);

}  // namespace hevcal::cli

#endif  // HEVCAL_SERVER_CLI_RUN_INPUTS_H_
