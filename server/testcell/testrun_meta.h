// The metadata of a measured run (issue 14): what the car ran, how the file's channels map
// onto hevcal's signals, and the test's circumstances. JSON, all fields optional, unknown
// fields refused:
//   {"calibration": "ux-3d" | {"name","version"},   the calibration the car ran
//    "vehicle": "p3-camaro-demo" | {"name","version"},
//    "cycle": "eec2" | {"name","time_s":[..],"speed_mps":[..]},
//    "initial_soc_pct": 35,          needed when SOC is not logged (then from the current)
//    "time_offset_s": 12.5,          the file's time at the cycle's t = 0 (default: its first sample)
//    "channels": {"time": "t", "speed": "VehSpd", "soc": null, ...},
//                                     signal → file channel; unmapped signals are guessed
//                                     by name, null stops the guess
//    "units": {"speed": "km/h", ...},  overrides the file's units
//    "emissions_g": {"hc": 2.6, "co": 18.1, "co2": 8978.2},   bag totals (Eq 18)
//    "test_cell", "date", "driver", "notes": strings,
//    "ambient": {"temperature_c", "pressure_kpa", "relative_humidity_pct"},
//    "format": "csv" | "mf4"}          overrides the detection by content
// Signals: time and the names of core/measured_run.h (speed, app, gear, engine_speed,
// engine_torque, fuel_rate, motor_speed, motor_torque, battery_current, battery_voltage,
// soc, hc, co, co2). Errors are field errors ("/channels/sped: unknown signal ...").
//
// Value types and free functions; thread-safe.
#ifndef HEVCAL_SERVER_TESTCELL_TESTRUN_META_H_
#define HEVCAL_SERVER_TESTCELL_TESTRUN_META_H_

#include <map>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/measured_run.h"
#include "core/status.h"

namespace hevcal::testcell {

using Json = nlohmann::json;

// The mapping key of the time channel.
inline constexpr std::string_view kTimeKey = "time";

struct Ambient {
  std::optional<double> temperature_c;
  std::optional<double> pressure_kpa;
  std::optional<double> relative_humidity_pct;
};

struct TestRunMeta {
  Json calibration;                  // null when absent; a name or {"name","version"}
  Json vehicle;
  Json cycle;                        // a name or an inline cycle
  std::optional<double> initial_soc_pct;
  std::optional<double> time_offset_s;
  // key ("time" or a signal name) → file channel; an empty string = do not guess it.
  std::map<std::string, std::string> channels;
  std::map<std::string, std::string> units;
  std::optional<EmissionTotals> emissions_g;
  std::string test_cell;
  std::string date;
  std::string driver;
  std::string notes;
  Ambient ambient;
  std::string format;                // "" (detect), "csv" or "mf4"
};

Result<TestRunMeta> TestRunMetaFromJson(const Json& j);
Json TestRunMetaToJson(const TestRunMeta& m);

}  // namespace hevcal::testcell

#endif  // HEVCAL_SERVER_TESTCELL_TESTRUN_META_H_
