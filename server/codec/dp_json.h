// JSON codecs for the dynamic-programming optimum (core/dp.h, core/dp_schedule.h): the DP
// params that `hevcal dp --params` and the `dp` job take, and the DP result document.
//
// DP params JSON, every field optional (defaults of DpParams / DpScheduleParams):
//   {"soc_step_pct": 0.1, "soc_window_pct": 15, "motor_torque_levels": 41,
//    "shift_penalty_g": 0.05, "engine_start_penalty_g": 0.2, "final_soc_min_pct": 35,
//    "initial_gear": 1, "max_step_s": 1, "min_engine_on_s": 0, "threads": 0,
//    "schedule": {"soc_dependent": false, "soc_pct": [30, 32, 34, 35, 36, 38, 40],
//                 "soc_target_pct": 35, "hysteresis_kph": 5, "neighbour_weight": 0.5,
//                 "ev_vote_weight": 0, "app_pct": [...], "speed_kph": [...]}}
// final_soc_min_pct absent = the initial SOC (charge sustaining). In "schedule",
// soc_dependent true takes soc_pct as the layers (default the generator's seven);
// app_pct/speed_kph default to the generator's grids. Unknown fields are rejected; values
// are checked by ValidateDpParams / ValidateDpScheduleParams with these pointers.
//
// DP result JSON: the summary JSON of the optimal run (server/codec/run_json.h: fuel_g,
// initial_soc_pct, final_soc_pct, ... at the top level, "segments"/"weighted" for
// composites) with "strategy": "dp" and a "dp" object:
//   {"objective_g", "value_estimate_g", "final_soc_min_pct", "soc_min_pct", "soc_max_pct",
//    "soc_points", "soc_step_pct", "gears", "motor_torque_levels", "shift_penalty_g",
//    "engine_start_penalty_g", "min_engine_on_s", "steps", "candidates", "evaluations", "memory_mib",
//    "threads", "forward_fallback_steps", "soc_corrected_fuel_g", "elapsed_s"}
//
// Gap decomposition JSON (core/comparison.h DecomposeCalibrationGap):
//   {"calibration": NAME, "fuel_g", "final_soc_pct" (the run's), "dp_fuel_g" (the optimum
//    at that end SOC), "gap_pct", "valid": true, "dp_fixed_gears_fuel_g",
//    "schedule_share_pct", "torque_split_share_pct", "fixed_gear_steps",
//    "fixed_gears_ignored"}; not valid: "valid": false and "reason" instead of the last five.
//
// Stateless functions; thread-safe.
#ifndef HEVCAL_SERVER_CODEC_DP_JSON_H_
#define HEVCAL_SERVER_CODEC_DP_JSON_H_

#include <string>

#include <nlohmann/json.hpp>

#include "core/comparison.h"
#include "core/dp.h"
#include "core/dp_schedule.h"
#include "core/status.h"
#include "server/codec/run_json.h"

namespace hevcal::codec {

using Json = nlohmann::json;

struct DpOptions {
  DpParams dp;
  DpScheduleParams schedule;
};
// `pointer` is where the object sits in its document ("" at the root). The initial SOC,
// segments, cancel and progress are not part of the JSON (the caller sets them).
Result<DpOptions> DpOptionsFromJson(const Json& j, const Vehicle& vehicle, const std::string& pointer = "");
Json DpOptionsToJson(const DpOptions& o);

Json DpResultToJson(const DpResult& r, const DpParams& params, const Vehicle& vehicle, const RunLabels& labels,
                    double elapsed_s, const MetricsParams& metrics = {});
// The JSON Schema of the DP result document.
Json DpResultSchema();

Json GapDecompositionToJson(const CalibrationGapDecomposition& d, const std::string& calibration_name);
// One line for a terminal: "eec2 from 35 %: gap to the DP 4.63 % = schedule 1.94 % + torque
// split 2.69 % (…)", or the reason the split was refused.
std::string GapDecompositionLine(const CalibrationGapDecomposition& d, const std::string& cycle_name);
Json GapDecompositionSchema();

}  // namespace hevcal::codec

#endif  // HEVCAL_SERVER_CODEC_DP_JSON_H_
