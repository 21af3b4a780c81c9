// JSON codecs for the torque-split parameters and for calibrations (CONTRACT.md
// "Calibration JSON").
//
// Torque-split params JSON (every field optional; defaults of core/torque_split.h):
//   {"strategy": "cost_function" | "ecms" | "adaptive_ecms",   default "cost_function"
//    "soc_target_pct": 35, "motor_torque_candidates": 41, "motor_torque_refinements": 0,
//    "min_engine_state_s": 3,
//    "cost_function": {"w1_ev_loss": 1, "w2_ic_loss": 1, "w3_charge_sustaining": 2,
//                      "w4_transient": 0.05, "cs_k_norm": 20, "cs_k_exp": 3,
//                      "trns_k_sat_nm": 50, "trns_k_norm_per_nm": 0.02,
//                      "engine_off_cost": 0},
//    "ecms": {"equivalence_factor": 4.25, "soc_min_pct": 30, "soc_max_pct": 40,
//             "penalty_exponent": 3},
//    "adaptive_ecms": {"equivalence_factor": 3.5, "kp_per_pct": 1, "k3_per_pct3": 0,
//                      "ki_per_pct_s": 0.0005, "s_min": 0, "s_max": 10,
//                      "start_threshold_gps": 0.1, "stop_threshold_gps": 0.05,
//                      "min_engine_on_s": 5, "min_engine_off_s": 3,
//                      "kinetic_energy_share": 0.5, "integral_band_pct": 1,
//                      "shift_gate_margin_gps": 0.03}}       (optional: no gate without it)
//                                                                (core/adaptive_ecms.h)
// Only the object of the chosen strategy may be given. Writing emits every field of the
// chosen strategy (shift_gate_margin_gps only when there is a gate). Documents written before "adaptive_ecms" existed read unchanged; an
// "adaptive_ecms" object without "min_engine_off_s" takes "min_engine_state_s" for it (the
// off-dwell it had before the field existed).
//
// Calibration JSON:
//   {"kind": "calibration", "name": "...",             name optional ("" by default)
//    "schedule": {schedule JSON, server/codec/schedule_json.h},
//    "shift_logic": {"min_time_in_gear_s": 2,          optional; every field optional
//                    "kickdown_horizon_s": 10,         (core/shift_schedule.h)
//                    "upshift_torque_reserve": 0.2,
//                    "first_gear_at_standstill": false},
//    "torque_split": {torque-split params JSON},       optional
//    "source": {...}}                                  optional free object: the versions
//                                                      of the vehicle and maps it came from
// A schedule JSON ("kind": "shift_schedule") is accepted as a calibration with default
// shift-logic and torque-split parameters; its "source" becomes the calibration's.
// Unknown fields are rejected; pointers are absolute ("/torque_split/cost_function/cs_k_exp").
//
// Stateless functions; thread-safe.
#ifndef HEVCAL_SERVER_CODEC_CALIBRATION_JSON_H_
#define HEVCAL_SERVER_CODEC_CALIBRATION_JSON_H_

#include <string>

#include <nlohmann/json.hpp>

#include "core/schedule_generator.h"
#include "core/simulator.h"
#include "core/status.h"
#include "core/torque_split.h"

namespace hevcal::codec {

using Json = nlohmann::json;

Json TorqueSplitParamsToJson(const TorqueSplitParams& p);
// The calibration's "shift_logic" object: every ShiftLogicParams field.
Json ShiftLogicParamsToJson(const ShiftLogicParams& p);
// The "adaptive_ecms" object alone (also the calibrate report's parameter echo).
Json AdaptiveEcmsParamsToJson(const AdaptiveEcmsParams& p);
// `pointer` is where the object sits in its document ("" at the root).
Result<TorqueSplitParams> TorqueSplitParamsFromJson(const Json& j, const std::string& pointer = "");

struct CalibrationDocument {
  Calibration calibration;
  Json schedule_params = Json::object();  // the schedule's generation "params"
  Json source = Json::object();
};

Json CalibrationToJson(const Calibration& c, const Json& source = Json::object(),
                       const Json& schedule_params = Json::object());
Result<CalibrationDocument> CalibrationDocumentFromJson(const Json& j);

// The driveability shaping a calibration's schedule was made with: the "shaping" object of
// its generation params (server/codec/schedule_json.h); the defaults (shaping on) when the
// params have none or are not generation params (a schedule written by hand).
ShapingParams ScheduleShapingParams(const CalibrationDocument& d);
// CheckShapedSchedule (core/schedule_generator.h) of the calibration's schedule on
// `vehicle` with ScheduleShapingParams; OK when that shaping is switched off. The first
// failure names the layer, pair and APP under "/schedule" ("/schedule/upshift_kph/3/0/12:
// upshift 1→2 falls from ...").
Status CheckScheduleShaping(const CalibrationDocument& d, const Vehicle& vehicle);

}  // namespace hevcal::codec

#endif  // HEVCAL_SERVER_CODEC_CALIBRATION_JSON_H_
