// JSON codecs for shift schedules (CONTRACT.md "Schedule JSON") and for the generation
// parameters of `hevcal generate --params` (core/schedule_generator.h).
//
// Schedule JSON (units in the names; the struct is SI):
//   {"kind":"shift_schedule", "soc_dependent":false, "gears":8,
//    "app_pct":[0,2,...,100], "speed_kph":[0,3.125,...,131.25], "soc_pct":[35],
//    "gear_map":[[[1,1,2,...]]],          [soc layer][app][speed], gears 1..K
//    "upshift_kph":[[[...]]],             [soc layer][pair k->k+1][app], null = never
//    "downshift_kph":[[[...]]],           [soc layer][pair k+1->k][app], null = never
//    "raw":{"gear_map":..., "upshift_kph":..., "downshift_kph":...},
//                                         optional: the schedule before driveability
//                                         shaping (core/shift_schedule.h RawSchedule: the
//                                         Eq 12 argmax map and the unshaped lines), same
//                                         shapes; generated schedules carry it
//    "params":{...}, "source":{...}}      free objects, kept as given
// Reading: kind, gears, app_pct, speed_kph, soc_pct, gear_map, upshift_kph and
// downshift_kph are required; soc_dependent defaults to (soc_pct has more than one
// layer); raw is optional (documents written before it read as before), and when given
// needs all three members; params and source default to {}; unknown fields are rejected.
// Shapes and ranges are checked by ValidateShiftSchedule, with the same pointers.
// Writing: converted quantities rounded to 12 significant digits (RoundSignificant), so
// pct → fraction → pct and kph → m/s → kph return the numbers written.
//
// Generation params JSON, every field optional (defaults of GenerationParams):
//   app_pct [..] | app_step_pct (with 0..100 %), speed_kph [..] | speed_step_kph and
//   speed_max_kph (grid 0..max), weight_efficiency, weight_power_loss, hysteresis_kph,
//   soc_pct [..] (the 3-D layers), soc_target_pct, current_saturation_a, soc_sigma_pct,
//   shaping {enabled, monotone_in_app, ordered_pairs (booleans, default true),
//   min_gap_kph (default 5), max_island_cells (default 4)} (driveability shaping, see
//   core/schedule_generator.h; params without it, as written before it existed, read
//   with shaping on).
// Unknown fields are rejected; values are checked by ValidateGenerationParams.
// GenerationParamsToJson writes the explicit form (app_pct, speed_kph arrays), which
// GenerationParamsFromJson reads back to the same doubles.
//
// Stateless functions; thread-safe.
#ifndef HEVCAL_SERVER_CODEC_SCHEDULE_JSON_H_
#define HEVCAL_SERVER_CODEC_SCHEDULE_JSON_H_

#include <nlohmann/json.hpp>

#include "core/schedule_generator.h"
#include "core/shift_schedule.h"
#include "core/status.h"

namespace hevcal::codec {

using Json = nlohmann::json;

// A schedule with the free-form objects that travel with it.
struct ScheduleDocument {
  ShiftSchedule schedule;
  Json params = Json::object();
  Json source = Json::object();
};

Json ScheduleToJson(const ShiftSchedule& s, const Json& params = Json::object(),
                    const Json& source = Json::object());
Result<ScheduleDocument> ScheduleDocumentFromJson(const Json& j);
Result<ShiftSchedule> ScheduleFromJson(const Json& j);

Json GenerationParamsToJson(const GenerationParams& p);
Result<GenerationParams> GenerationParamsFromJson(const Json& j);

}  // namespace hevcal::codec

#endif  // HEVCAL_SERVER_CODEC_SCHEDULE_JSON_H_
