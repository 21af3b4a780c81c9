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

// Shift-logic parameters (JSON: the calibration's "shift_logic" object). Plain data.
struct ShiftLogicParams {
  double min_time_in_gear_s = 2.0;      // least time between two shifts (s); only a
                                        // forced (protection) shift may come sooner, and
                                        // is counted [min_time_in_gear_s]
  double kickdown_horizon_s = 10.0;     // the kickdown counts on the battery discharge it
                                        // could sustain this long (s, ≥ 0; see Simulator)
                                        // [kickdown_horizon_s]
  double upshift_torque_reserve = 0.2;  // an upshift in traction needs the next gear to
                                        // deliver the demand with this margin (fraction,
                                        // ≥ 0) [upshift_torque_reserve]
  bool first_gear_at_standstill = false;  // at standstill, gear 1 at once whatever the
                                          // clock (false: MODEL.md, one gear per
                                          // decision) [first_gear_at_standstill]
};
// Field errors use the JSON names ("/min_time_in_gear_s: must be >= 0").
Status ValidateShiftLogicParams(const ShiftLogicParams& p);

// The vehicle speeds (m/s) between which a gear keeps the engine within [min_rpm, max_rpm]
// (gear 1 from 0: launch slip). See Vehicle::GearSpeedWindows().
struct GearSpeedWindow {
  double min_mps = 0.0;
  double max_mps = 0.0;
};

// One window per gear (index k-1): from the speed of min_rpm (0 for gear 1) to the speed
// of max_rpm, consistent with Vehicle::EngineSpeedValid.
std::vector<GearSpeedWindow> GearSpeedWindows(const Vehicle& vehicle);

// What the current gear k and its neighbours can deliver in a step, for the kickdown rule
// of ShiftLogic (torques at the transmission output shaft, N·m: the engine at WOT when
// speed-valid plus the motor within the battery's window, Powertrain::MaxOutput). With
// `known` false the rule is off.
struct TorqueReach {
  bool known = false;
  double demand_nm = 0.0;   // what the step needs
  double lower_nm = 0.0;    // gear k-1 (0 when k = 1)
  double current_nm = 0.0;  // gear k
  double higher_nm = 0.0;   // gear k+1 (0 when k = K)
};

// What one step tells the shift logic.
struct ShiftInput {
  double v_mps = 0.0;        // the step's mean speed
  double app = 0.0;          // pedal, 0..1 (0 outside traction)
  double soc = 0.0;          // fraction, at the step's start
  double dt_s = 0.0;         // the clock advances by this
  bool traction = false;     // the step needs positive torque
  bool braking = false;      // decelerating without traction (braking or coasting down)
  TorqueReach reach;         // what the gears around the current one can deliver
};

// One decision of the shift logic.
struct ShiftDecision {
  int gear = 1;          // the gear of this step
  int from = 1;          // the gear of the step before
  bool forced = false;   // a protection shift (see ShiftLogic)
  int shifts() const { return gear != from ? 1 : 0; }
};

// The shift-logic state machine of MODEL.md §3, the same in every mode (traction, EV,
// charging, regeneration, braking, standstill). Each step (Update):
// 1. The clock (time since the last shift) advances by dt.
// 2. Standstill, with first_gear_at_standstill only: a step that does not move (mean speed
//    0, no traction) in a gear above 1 shifts to gear 1 at once, whatever the clock (the
//    metrics count the gears it drops), and the clock restarts. This is what a transmission
//    controller does when the vehicle stops in a higher gear. Without it, with one gear per
//    decision and a long min_time_in_gear_s, a short stop after a hard stop can leave the
//    vehicle in gear 3 or 4 for the next launch: the engine is below its speed range there,
//    the motor alone falls behind a hard launch, and protection then walks down one gear a
//    step (on a 10-speed demo variant with a 6-s clock, 4 s of trace miss per eec2 run).
//    Off by default: MODEL.md §3 has one gear per decision and the clock between shifts.
//    `hevcal calibrate` tries it (server/optimize/strategy_calibration.h, step 7).
// 3. Protection, only when the engine would leave its speed range in the current gear k
//    at the step's mean speed v: an upshift when v > max(k) (over-speed), a downshift
//    when k > 1, v < min(k) and the step needs traction that the motor alone cannot give
//    (the engine is needed and could not run coupled; with TorqueReach unknown, whenever
//    the step needs traction). Outside traction (coasting, braking, standing) an
//    under-speed gear is kept: the launch device opens and an engine that is on idles
//    decoupled (core/powertrain_step.h), so nothing is forced; in traction the motor
//    drives alone while the schedule catches up. A forced shift ignores the clock, is
//    one gear, restarts the clock and is reported (ShiftDecision::forced; the run summary
//    counts it in forced_shifts). With a shaped schedule (core/schedule_generator.h)
//    whose lines keep both gears of each pair inside their windows, forced shifts happen
//    only when the clock holds a gear the speed has already left.
// 4. Otherwise, once the clock has reached min_time_in_gear_s:
//    a. Kickdown (MODEL.md is silent; what a transmission controller does): in traction,
//       when gear k cannot deliver the demand (TorqueReach) and gear k-1 can deliver more
//       and is not above its window at v, downshift. The schedule assumes the motor's
//       full torque (MODEL.md §3's V_T); at the SOC floor or a current limit the battery
//       cannot give it, and without this rule the vehicle would fall behind the trace.
//    b. The schedule: upshift when v > UP_k(APP, SOC), gear k+1 is not below its window
//       at v, the vehicle is not braking (lifting off the pedal at speed reads the APP-0
//       lines, which would upshift only to downshift again as the vehicle slows) and, in
//       traction, gear k+1 can deliver the demand with upshift_torque_reserve to spare;
//       else downshift when v < DN_{k-1}(APP, SOC) and gear k-1 is not above its window
//       at v (so the schedule never picks a gear that protection or the kickdown would
//       leave again).
// One gear per decision, except the standstill drop of step 2. Thread-compatible.
class ShiftLogic {
 public:
  // `windows` has one entry per gear (index k-1).
  ShiftLogic(const ShiftLookup* lookup, ShiftLogicParams params, std::vector<GearSpeedWindow> windows,
             int initial_gear = 1);

  // Advances the clock by in.dt_s and decides the gear of the step.
  ShiftDecision Update(const ShiftInput& in);
  // Undoes the last Update's shift: the gear is the step before's and its clock runs on as
  // if no shift had been decided (the adaptive ECMS's shift gate, core/adaptive_ecms.h).
  void Hold();
  int gear() const { return gear_; }
  double time_in_gear_s() const { return time_in_gear_s_; }

 private:
  void Shift(int gear);

  const ShiftLookup* lookup_;
  ShiftLogicParams params_;
  std::vector<GearSpeedWindow> windows_;
  int gear_;
  double time_in_gear_s_;
  int held_gear_;               // the gear and clock of the last Update without its shift
  double held_time_in_gear_s_;
};

}  // namespace hevcal

#endif  // HEVCAL_CORE_SHIFT_SCHEDULE_H_
