// JSON codec for hand edits of a calibration's schedule (core/schedule_edit.h), the body of
// POST /api/v1/calibrations/{name}/versions/{v}/edits, and the record of applied edits
// that the new version's source keeps.
//
// Edit request JSON:
//   {"edits": [EDIT, ...],            1 .. kMaxEdits, applied in order
//    "note": "..."}                   optional: the new version's note
// EDIT, one of
//   {"kind": "shift_point", "soc_pct": 35, "direction": "up" | "down", "pair": "2-3",
//    "app_pct": 40, "speed_kph": 52}  speed_kph null = never
//   {"kind": "gear_cells", "soc_pct": 35, "app_pct": [30, 50], "speed_kph": [40, 60],
//    "gear": 4}
// - soc_pct names the SOC layer (one of the schedule's soc_pct, to 1e-6); required when
//   the schedule has several layers, optional for a 2-D one.
// - pair is written in the direction's order, as the diff writes it: "2-3" for the 2→3
//   upshift, "3-2" for the 3→2 downshift.
// - A shift point's app_pct is a point of the APP grid (to 1e-6). A cell range's app_pct
//   and speed_kph are [from, to] (from ≤ to; a single number is [x, x]) and take every
//   grid value within them (to 1e-6), at least one.
// Unknown fields are rejected; every field error of every edit is reported at once, at
// "/edits/{i}/{field}".
//
// Applied edits JSON (the array "edits" of a version's source.edit), each the edit as it
// was applied, on the grid values it covered:
//   {"kind": "shift_point", "soc_pct", "direction", "pair", "app_pct",
//    "old_speed_kph": 50 | null, "speed_kph": 52 | null,
//    "gear_cells_changed": 1, "lines_changed": [LINE, ...]}
//   {"kind": "gear_cells", "soc_pct", "app_pct": [30, 50], "speed_kph": [40, 62.5],
//    "gear": 4, "old_gears": [[3, 3, ...], ...] ([app][speed] over the range),
//    "gear_cells_changed": 7, "lines_changed": [LINE, ...]}
//   LINE = {"direction", "pair", "app_pct", "old_speed_kph", "speed_kph"}: a line value the
//   edit moved to keep the map and the lines consistent.
//
// Stateless functions; thread-safe.
#ifndef HEVCAL_SERVER_CODEC_SCHEDULE_EDIT_JSON_H_
#define HEVCAL_SERVER_CODEC_SCHEDULE_EDIT_JSON_H_

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/schedule_edit.h"
#include "core/shift_schedule.h"
#include "core/status.h"

namespace hevcal::codec {

using Json = nlohmann::json;

inline constexpr std::size_t kMaxEdits = 1000;

struct EditRequest {
  std::vector<ScheduleEdit> edits;
  std::string note;
};

// Reads an edit request against the schedule it edits (its layers and grids).
Result<EditRequest> EditRequestFromJson(const Json& j, const ShiftSchedule& schedule);

// The applied-edits array (see above); `schedule` is the one the edits were applied to.
Json AppliedEditsToJson(const std::vector<ScheduleEdit>& edits, const std::vector<AppliedEdit>& applied,
                        const ShiftSchedule& schedule);

// The request body's JSON Schema (for the OpenAPI document).
Json EditRequestSchema();

}  // namespace hevcal::codec

#endif  // HEVCAL_SERVER_CODEC_SCHEDULE_EDIT_JSON_H_
