// JSON codecs for the component maps, vehicles and drive cycles of CONTRACT.md.
//
// FromJson functions read the contract's field names (units in the names: speed_rpm,
// soc_pct, ...), convert once to the SI specs of core/, and reject missing fields, wrong
// types and unknown fields with JSON-pointer messages. Physical validation (monotonic
// axes, finite values, ranges, shapes) is core's: the *ModelFromJson functions run the
// core factory too, so its messages come out with the same pointers
// ("/engine/fuel_gps/3/7: not finite"). ToJson functions write the contract JSON back,
// rounding converted quantities to 12 significant digits so rpm → rad/s → rpm returns
// the number the user wrote.
//
// Optional fields and their defaults (documented in README "Data formats"):
//   engine: description "", idle_rpm = min_rpm; "fuel" is required (lhv_j_per_g,
//           density_g_per_l and carbon_mass_fraction; name defaults to "fuel"): every fuel
//           figure depends on it, so no fuel is guessed; fuel_gps or efficiency
//   motor:  min_torque_nm = −max_torque_nm, max_rpm = the last speed_rpm breakpoint
//   vehicle: rotating_mass_kg = 3 % of mass_kg, gear_efficiency = all 1,
//           final_drive_efficiency 1, motor_ratio 1, motor_ratio_efficiency 1,
//           aux_power_w 0, air_density 1.2 (only with cd/frontal_area_m2/crr)
//
// Stateless functions; thread-safe.
#ifndef HEVCAL_SERVER_CODEC_MODEL_JSON_H_
#define HEVCAL_SERVER_CODEC_MODEL_JSON_H_

#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/battery.h"
#include "core/drive_cycle.h"
#include "core/engine.h"
#include "core/motor.h"
#include "core/status.h"
#include "core/vehicle.h"
#include "server/codec/cycle_text.h"

namespace hevcal::codec {

using Json = nlohmann::json;

enum class MapKind { kEngine, kMotor, kBattery };
std::optional<MapKind> ParseMapKind(std::string_view name);  // "engine" | "motor" | "battery"
std::string_view MapKindName(MapKind kind);

// 12 significant digits (x = 0 stays 0).
double RoundSignificant(double x, int digits = 12);

Result<EngineSpec> EngineFromJson(const Json& j);
Result<MotorSpec> MotorFromJson(const Json& j);
Result<BatterySpec> BatteryFromJson(const Json& j);
Json EngineToJson(const EngineSpec& s);
Json MotorToJson(const MotorSpec& s);
Json BatteryToJson(const BatterySpec& s);

// Parses and runs the core factory: a map that passes can be simulated.
Status ValidateMap(MapKind kind, const Json& j);

// A map inside a vehicle is either inline (an object with the map's fields) or a
// reference {"name": "...", "version": 3} ("version" optional: the latest) to a stored map.
bool IsMapReference(const Json& j);
// Returns the stored map's JSON. Version absent = the latest.
using MapResolver =
    std::function<Result<Json>(MapKind kind, const std::string& name, std::optional<int> version)>;

// References are resolved through `resolver`; without one a reference is an error
// ("/engine: is a reference to a stored map; inline the map to use it here").
Result<VehicleSpec> VehicleFromJson(const Json& j, const MapResolver& resolver = {});
// The same with references resolved to decoded map specs (the service layer's cache of
// stored versions): `resolver` sets spec.engine, .motor or .battery for `kind`, or returns
// why not (the error is put under "/engine", ...).
using MapSpecResolver = std::function<Status(MapKind kind, const std::string& name, std::optional<int> version,
                                             VehicleSpec& spec)>;
Result<VehicleSpec> VehicleFromJsonWithSpecs(const Json& j, const MapSpecResolver& resolver);
Json VehicleToJson(const VehicleSpec& s);  // maps inline
// VehicleFromJson + Vehicle::Create.
Result<Vehicle> VehicleModelFromJson(const Json& j, const MapResolver& resolver = {});

// Cycles. JSON {"name":..,"time_s":[..],"speed_mps":[..]} (speed_kph or speed_mph
// accepted instead of speed_mps; optional "grade_pct":[..], written back only when the
// cycle has a grade, so cycles without one keep their canonical form).
Result<DriveCycle> CycleFromJson(const Json& j, std::string fallback_name = "cycle");
Json CycleToJson(const DriveCycle& c);
// CSV or TSV through the tolerant importer of server/codec/cycle_text.h (CycleFromTable):
// a header naming a time column (time_s, ...) and a speed column (speed_mps, speed_kph,
// speed_mph, speed [km/h], ...; speed_mps wins when several are present; other columns
// are ignored), or a speed-only column with its step. Blank lines and lines starting
// with '#' are skipped.
Result<DriveCycle> CycleFromCsv(std::string_view text, std::string name, const CycleTextOptions& options = {});
// The EPA dynamometer-schedule text: title line(s), then a header line with
// "Test Time, secs" and "Target Speed, mph" (or km/h), then time/speed pairs separated
// by tabs, spaces or commas.
Result<DriveCycle> CycleFromEpaText(std::string_view text, std::string name);
// Picks JSON, EPA text or CSV by content.
Result<DriveCycle> CycleFromText(std::string_view text, std::string name, const CycleTextOptions& options = {});

}  // namespace hevcal::codec

#endif  // HEVCAL_SERVER_CODEC_MODEL_JSON_H_
