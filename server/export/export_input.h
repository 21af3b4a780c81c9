// Fills a CalibrationExport from a JSON document, for `hevcal export` and for the HTTP
// layer when all it has is the stored JSON.
//
// Input: a calibration JSON or a schedule JSON (CONTRACT.md; a schedule alone is a
// calibration with default shift-logic and torque-split parameters), read by
// server/codec/calibration_json.h. The export's document is the canonical calibration
// JSON (CalibrationToJson, with the calibration's name), and content_sha256 the SHA-256
// of its bytes (nlohmann's dump(), sorted keys: what storage hashes), so a stored
// calibration and the json export of it give the same hash and bytes.
// Scalars, in this order: the torque-split parameters "ts_*" (e.g.
// "ts_cost_function_w1_ev_loss"), the shift logic "shift_min_time_in_gear_s",
// "shift_kickdown_horizon_s", "shift_upshift_torque_reserve" and
// "shift_first_gear_at_standstill" (0/1), the schedule's generation parameters "gen_*";
// the strategy's name goes into the notes.
//
// Scalars from a parameter object: every number, nested objects flattened with '_'
// ("cost_function": {"w1_ev_loss": 1} → "cost_function_w1_ev_loss"), booleans as 0/1;
// strings and arrays (grids, layer lists) are not scalars and are left out. The unit comes
// from the name's suffix (_pct %, _kph km/h, _mps m/s, _a A, _s s, _nm Nm, _w W, _v V,
// _ohm ohm, _per_nm 1/Nm; otherwise "-").
//
// Free functions; thread-safe.
#ifndef HEVCAL_SERVER_EXPORT_EXPORT_INPUT_H_
#define HEVCAL_SERVER_EXPORT_EXPORT_INPUT_H_

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/status.h"
#include "server/codec/calibration_json.h"
#include "server/export/calibration_export.h"

namespace hevcal::exports {

// `name` is the calibration's name; empty = the document's own "name" (an error when both
// are empty). `version` is its stored version (0 for a file that is not stored). Errors are
// kInvalidArgument with the field's pointer ("/schedule/gear_map/0/3: ...").
Result<CalibrationExport> CalibrationExportFromJson(const nlohmann::json& document, std::string name, int version);
// The same from a document decoded already (a stored version from the service layer's cache).
Result<CalibrationExport> CalibrationExportFromDocument(codec::CalibrationDocument d, std::string name, int version);

// The scalars of a parameter object, in key order (see the file comment).
std::vector<ExportScalar> ScalarsFromParams(const nlohmann::json& params);

}  // namespace hevcal::exports

#endif  // HEVCAL_SERVER_EXPORT_EXPORT_INPUT_H_
