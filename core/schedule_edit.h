// Hand edits of a shift schedule (issue 12 item 6): an engineer moves one point of a shift
// line or sets a range of gear-map cells to a gear, and the edited schedule must keep the
// driveability shaping properties of core/schedule_generator.h.
//
// How an edit maps onto the stored representation (core/shift_schedule.h). The gear map
// and the upshift lines of a shaped schedule say the same thing: gear(APP_j, v_i) =
// 1 + #{k : UP_k(APP_j) ≤ v_i}. An edit keeps them saying it:
// - kShiftPoint on an upshift line UP_k(APP_j): the point takes the new speed (NaN =
//   never) and every cell of row j whose count changes (UP_k ≤ v_i before and not after,
//   or the other way) goes one gear down or up. Making a point never makes the pair's
//   downshift at that APP never too; giving a never point a speed gives a never downshift
//   the speed − shaping.min_gap. Nothing else moves.
// - kShiftPoint on a downshift line DN_k(APP_j): that one value; the gear map does not
//   depend on downshifts.
// - kGearCells: the cells of the range take the gear. For each pair k whose crossing in
//   an edited row moved (the first speed index from which the row is ≥ k+1), UP_k(APP_j)
//   becomes the grid speed of the new crossing (NaN when the row never reaches k+1), and
//   DN_k keeps its distance below it (speed − min_gap when it was never). A row must stay
//   non-decreasing in speed (a row that falls cannot be a set of lines): otherwise the
//   edit is refused at its "gear".
// Edits apply in order, each on the result of the ones before. Then the shaping
// properties (FindShapingViolations with the calibration's ShapingParams; engine speeds
// when the vehicle is known) are checked on the result, and every violation that involves
// a value some edit changed (itself or as a consequence) is an issue at that edit's field:
// "/edits/{i}/speed_kph" for a shift point, "/edits/{i}/gear" for cells, its reason naming
// the line, pair and APP ("upshift 2→3 at 40 % APP would fall below the 38 % APP point
// (52 km/h): 45 km/h"). Violations the schedule had before, among values no edit touched,
// are not the edits' business and do not refuse them. Every issue is reported at once.
//
// Other field errors (pointers relative to the edit request, JSON names): an edit's layer
// outside the schedule at "/edits/{i}/soc_pct", a pair outside 1..K-1 at ".../pair", an
// APP index outside the grid or an empty/inverted range at ".../app_pct", a speed that is
// not finite, below 0 or above 500 km/h at ".../speed_kph" (NaN = never is allowed for a
// shift point), a cell range outside the grid at ".../speed_kph", a gear outside 1..K at
// ".../gear"; no edits at "/edits".
//
// Free functions on value types; thread-safe.
#ifndef HEVCAL_CORE_SCHEDULE_EDIT_H_
#define HEVCAL_CORE_SCHEDULE_EDIT_H_

#include <cstddef>
#include <vector>

#include "core/schedule_generator.h"
#include "core/shift_schedule.h"
#include "core/status.h"
#include "core/vehicle.h"

namespace hevcal {

// One edit, in grid indices (server/codec/schedule_edit_json.h reads the JSON's % and
// km/h). Plain data.
struct ScheduleEdit {
  enum class Kind { kShiftPoint, kGearCells };
  Kind kind = Kind::kShiftPoint;
  size_t layer = 0;  // SOC layer index
  // kShiftPoint: the point of pair k ↔ k+1 (k = pair, 1..K-1) at APP index `app`.
  bool upshift = true;
  int pair = 1;
  size_t app = 0;
  double speed_mps = 0.0;  // the new value; NaN = never
  // kGearCells: the cells [app_first..app_last] × [speed_first..speed_last] (inclusive).
  size_t app_first = 0;
  size_t app_last = 0;
  size_t speed_first = 0;
  size_t speed_last = 0;
  int gear = 1;
};

// A shift-line value an edit moved.
struct LineChange {
  bool upshift = true;
  size_t pair_index = 0;  // k-1
  size_t app = 0;
  double old_mps = 0.0;  // NaN = never
  double new_mps = 0.0;
};

// What one edit changed (for the new version's source). Plain data.
struct AppliedEdit {
  double old_speed_mps = 0.0;              // kShiftPoint: the point's value before (NaN = never)
  std::vector<std::vector<int>> old_gears; // kGearCells: the range's gears before, [app][speed]
  std::vector<LineChange> lines;           // line values that moved as a consequence
  int cells_changed = 0;                   // gear-map cells whose gear changed
};

struct EditedSchedule {
  ShiftSchedule schedule;
  std::vector<AppliedEdit> applied;  // one per edit, in order
};

// Applies `edits` to `base` (a schedule that passed ValidateShiftSchedule) and checks the
// result as the header says. `vehicle` may be null (engine speeds are then not checked);
// when given its gear count must be the schedule's (else a field error at "/gears").
// `base.raw` is kept as it is.
Result<EditedSchedule> ApplyScheduleEdits(const ShiftSchedule& base, const std::vector<ScheduleEdit>& edits,
                                          const Vehicle* vehicle, const ShapingParams& shaping);

}  // namespace hevcal

#endif  // HEVCAL_CORE_SCHEDULE_EDIT_H_
