// Shift schedules (MODEL.md §3): the data a generator produces and a controller runs, the
// run-time lookup that interpolates shift speeds in APP and SOC, and the shift-logic state
// machine.
//
// Layout (the schedule JSON of CONTRACT.md in SI):
//   gear_map[layer][app][speed]         gear numbers 1..K
//   upshift_mps[layer][k-1][app]        speed of the shift k → k+1 (k = 1..K-1)
//   downshift_mps[layer][k-1][app]      speed of the shift k+1 → k
// A shift that never happens on the grid is NaN (JSON null). At run time NaN reads as
// +∞ for both lines: never upshift into a gear that is not scheduled at this APP, and
// always leave it if one is in it. A 2-D (SOC-independent) schedule has one layer.
#ifndef HEVCAL_CORE_SHIFT_SCHEDULE_H_
#define HEVCAL_CORE_SHIFT_SCHEDULE_H_

#include <optional>
#include <vector>

#include "core/status.h"
#include "core/table.h"
#include "core/vehicle.h"

namespace hevcal {

// What the generator produced before driveability shaping (core/schedule_generator.h),
// kept with a shaped schedule so that reports and diffs can show what shaping changed:
// gear_map is the raw Eq 12 argmax map (before rows are made monotone), the lines those
// of the monotone rows (MODEL.md §3 without shaping). Same layout and units as the
// schedule's own fields. Plain data.
struct RawSchedule {
  std::vector<std::vector<std::vector<int>>> gear_map;
  std::vector<std::vector<std::vector<double>>> upshift_mps;
  std::vector<std::vector<std::vector<double>>> downshift_mps;
};

// Plain data. Thread-compatible.
struct ShiftSchedule {
  bool soc_dependent = false;
  int gears = 0;
  std::vector<double> app;        // pedal, fractions 0..1, increasing (JSON app_pct)
  std::vector<double> speed_mps;  // increasing (JSON speed_kph)
  std::vector<double> soc;        // one per layer, fractions, increasing (JSON soc_pct)
  std::vector<std::vector<std::vector<int>>> gear_map;
  std::vector<std::vector<std::vector<double>>> upshift_mps;
  std::vector<std::vector<std::vector<double>>> downshift_mps;
  std::optional<RawSchedule> raw;  // generated schedules only (JSON "raw")
};

// Shapes, ranges and axes (the raw schedule's too, under "/raw/..."). Messages use the
// JSON names ("/gear_map/0/3/7: gear 9 is outside 1..8").
Status ValidateShiftSchedule(const ShiftSchedule& s);

// Run-time lookup of shift speeds, linear in APP and in SOC, clamped at the edges.
// Immutable after Create(); safe to share across threads.
class ShiftLookup {
 public:
  static Result<ShiftLookup> Create(ShiftSchedule schedule);
  ShiftLookup() = default;

  int gears() const { return schedule_.gears; }
  // Speed (m/s) above which gear k shifts up to k+1 (k = 1..K-1); +∞ when never.
  double UpshiftSpeed(int k, double app, double soc) const { return Lookup(schedule_.upshift_mps, k, app, soc); }
  // Speed (m/s) below which gear k+1 shifts down to k (k = 1..K-1); +∞ when it always does.
  double DownshiftSpeed(int k, double app, double soc) const { return Lookup(schedule_.downshift_mps, k, app, soc); }
  // The gear map's gear at the nearest grid cell (for plots and reports, not for control).
  int MapGear(double app, double v, double soc) const;
  const ShiftSchedule& schedule() const { return schedule_; }

 private:
  double Lookup(const std::vector<std::vector<std::vector<double>>>& lines, int k, double app,
                double soc) const;

  ShiftSchedule schedule_;
  Axis app_axis_;
  Axis soc_axis_;
};

struct ShiftLogicParams {
  double min_time_in_gear_s = 2.0;  // least time between two shifts (s)
};

// The shift-logic state machine: upshift when v > UP_k(APP, SOC), downshift when
// v < DN_k(APP, SOC), one gear per decision, at least min_time_in_gear_s between shifts.
// Thread-compatible.
class ShiftLogic {
 public:
  ShiftLogic(const ShiftLookup* lookup, ShiftLogicParams params, int initial_gear = 1);

  // Advances the clock by dt and decides; returns the gear to use for this step.
  int Update(double v, double app, double soc, double dt);
  // Imposes a gear (a protection shift by the caller, e.g. engine over-speed); restarts
  // the time-in-gear clock.
  void Force(int gear);
  int gear() const { return gear_; }
  double time_in_gear_s() const { return time_in_gear_s_; }

 private:
  const ShiftLookup* lookup_;
  ShiftLogicParams params_;
  int gear_;
  double time_in_gear_s_;
};

}  // namespace hevcal

#endif  // HEVCAL_CORE_SHIFT_SCHEDULE_H_
