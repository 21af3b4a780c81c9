// Decoding a measured-run file (CSV/TSV through codec/delimited_text.h, or ASAM MDF4
// through mdf4/mdf4_reader.h) into a core MeasuredRun: channels picked by the meta's
// mapping (or guessed by name), units converted to SI, invalid and empty samples dropped.
//
// - Format: meta "format", else MDF4 when the bytes start with an MDF identification,
//   else delimited text.
// - Time: CSV/TSV: one column (channels.time, else guessed: time, time_s, t, zeit, ...),
//   seconds unless its unit says otherwise; it must be filled and strictly increasing.
//   MDF4: every channel uses its group's time master (channels.time, when given, must name
//   a master); masters must strictly increase.
// - Units: meta "units" > the file's unit (CSV header or units row; MDF CN/CC unit) > the
//   unit the channel name carries (speed_kph, fuel_gps, ...) > a default (app and soc: %;
//   time: s) > refused ("no unit"). The unit must be of the signal's quantity; fuel rate
//   takes mass flows (g/s, kg/h, ...) or volume flows (L/h, mL/s, gal/h, with the fuel's
//   density); gear takes no unit.
// - Plausibility, after conversion (refused with the value in the file's unit, which hints
//   at a wrong unit): speed −2…150 m/s, app −5…150 %, engine speed −50…1500 rad/s, motor
//   speed ±3000 rad/s, torques ±5000 N·m, fuel rate −1…100 g/s, battery current ±5000 A,
//   voltage 0…2000 V, SOC −5…105 %, modal emissions −1…1000 g/s.
// - Guessing (a signal the mapping does not name): the first file channel whose name,
//   lower-cased with spaces, '-' and '.' as '_', and with or without its unit suffix
//   (_kph, _rpm, ...) equals one of the signal's aliases, in alias order (e.g. speed:
//   speed, vehicle_speed, veh_spd, vehspd, vspd, velocity, ...; hevcal's own time-series
//   names all match).
// Errors name the file position and the channel: "line 12, channel 'VehSpd' (speed): 520
// km/h is outside −7.2–540 km/h (check the unit)", "record 7 of DGBLOCK at 0x1a8: time
// master 't' does not increase", "/channels/speed: no column named 'VehSpd' (...)".
//
// Free functions; thread-safe.
#ifndef HEVCAL_SERVER_TESTCELL_MEASURED_FILE_H_
#define HEVCAL_SERVER_TESTCELL_MEASURED_FILE_H_

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/measured_run.h"
#include "core/status.h"
#include "server/testcell/testrun_meta.h"

namespace hevcal::testcell {

// kInvalidArgument when `unit` is not a unit of the quantity `key` ("time" or a signal
// name) is measured in.
Status CheckUnitFor(std::string_view key, std::string_view unit);

struct FileChannelInfo {
  std::string name;
  std::string unit;
};

// What fed one signal.
struct ChannelUse {
  std::string key;        // "time" or the signal name
  std::string channel;    // the file's channel name
  std::string unit;       // the unit it was read in
  bool guessed = false;
  size_t samples = 0;
};

struct DecodedFile {
  MeasuredRun run;
  std::string format;                   // "csv" | "mf4"
  std::vector<ChannelUse> used;
  std::vector<FileChannelInfo> channels;  // every channel of the file
};

struct DecodeOptions {
  double fuel_density_g_per_l = 781.0;  // volume flows of fuel → g/s
};

Result<DecodedFile> DecodeMeasuredFile(std::string_view bytes, const TestRunMeta& meta,
                                       const DecodeOptions& options = {});

// The channel each key (time and the signals) would be guessed as; keys without a match
// are absent.
std::map<std::string, std::string> GuessChannels(const std::vector<FileChannelInfo>& channels);

}  // namespace hevcal::testcell

#endif  // HEVCAL_SERVER_TESTCELL_MEASURED_FILE_H_
