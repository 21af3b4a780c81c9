// Drive-cycle simulation (MODEL.md §5): time-stepped, backward from the trace with a
// forward check, on the shared powertrain step (core/powertrain_step.h) and the online
// torque split (core/torque_split.h).
//
// Each step (dt = the cycle's step; a longer step is split into sub-steps of at most
// max_step_s with the trace interpolated linearly):
// 1. Demand from the driven speed at the step start to the trace's speed at its end (after
//    a miss the driver tries to catch up).
// 2. Pedal: APP = clamp(T_W / T_W,max(v̄), 0, 1) in traction, 0 otherwise (Vehicle::
//    AppForTorque, MODEL.md §2). Shift logic (ShiftLogic of core/shift_schedule.h) at the
//    step's mean speed, the same in every mode: one gear per decision, at least
//    min_time_in_gear_s between two shifts (braking and regeneration included). The
//    schedule is read with the kickdown rule: a gear that cannot deliver the demand with
//    the battery as it is (Powertrain::MaxOutput of gears k-1, k, k+1) is left for the
//    lower gear and not shifted into (at the SOC floor the motor cannot help). The one
//    exception is a forced (protection) shift, one gear at a time, when the engine would
//    leave its speed range in the current gear: up on over-speed in any mode, down on
//    under-speed only when the step needs traction the motor alone cannot give (coasting
//    and braking, an under-speed gear idles the engine decoupled, and in traction the
//    motor may drive alone, so nothing is forced; gear 1 is always allowed below max_rpm:
//    launch slip). Forced shifts count as shifts and in forced_shifts.
// 3. Torque split for the gear; the chosen operating point is completed (battery
//    current, voltage, SOC by coulomb counting, losses).
// 4. When no candidate is feasible in traction the vehicle gets what is available: the
//    engine at what it can give (WOT at most), the motor at the lower of its limit and the
//    battery window, and the end speed solved (fixed point to 1e-9 m/s) so that the motion
//    matches the delivered torque. The step is a trace miss (time, speed error, distance
//    short). When nothing is feasible outside traction (e.g. the accessories drawing from
//    a battery at soc_min while standing), the step runs with the engine state held and
//    is counted in limit_violation_steps.
// 5. Totals, per-segment totals (options.segments) and, when asked, a time-series row.
// 6. After the run: the trace-tolerance excursions of the driven speed at the cycle's
//    points (core/metrics.h, TraceExcursions: the EPA ±2 mph / 1 s band, excursions of
//    2 s or longer make the run invalid), for the run and for each segment, and the J2951
//    ratings when the trace was missed.
//
// The SOC floor: the run may start anywhere in 0..soc_max; at and below soc_min the motor
// may not discharge but every other operating point is available (engine-only driving,
// charging, regeneration, standing with the accessories drawing; core/powertrain_step.h),
// so a run from or below the floor drives the trace while the strategy charges back.
//
// The engine starts off; gear 1 at the start unless options say otherwise. The time series
// has one row per cycle point (row 0: the initial state) when dt ≤ max_step_s, one per
// sub-step otherwise; each row carries the quantities of the step that ends at its time.
// Progress is reported every progress_interval_steps steps and the cancel flag checked
// every 64 steps (a cancelled run returns Status kCancelled).
//
// Simulator is immutable after Create(); safe to share across threads (Run is const and
// keeps its state on the stack). Options' callbacks are called on the calling thread.
#ifndef HEVCAL_CORE_SIMULATOR_H_
#define HEVCAL_CORE_SIMULATOR_H_

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/drive_cycle.h"
#include "core/metrics.h"
#include "core/powertrain_step.h"
#include "core/shift_schedule.h"
#include "core/status.h"
#include "core/torque_split.h"
#include "core/vehicle.h"

namespace hevcal {

// What a controller runs: a shift schedule, its shift-logic parameters and the torque
// split (strategy, weights, parameters). Plain data.
struct Calibration {
  std::string name;
  ShiftSchedule schedule;
  ShiftLogicParams shift_logic;
  TorqueSplitParams torque_split;
};

// A part of the run's timeline attributed to a segment (composite cycles, §5).
struct SegmentSpan {
  double start_s = 0.0;  // on the cycle's time axis
  double end_s = 0.0;
  int segment = 0;       // index into the run's segment totals
};

struct SimulationOptions {
  double initial_soc = 0.35;             // fraction (JSON initial_soc_pct)
  int initial_gear = 1;
  double max_step_s = 1.0;               // longer cycle steps are sub-stepped
  bool record_timeseries = false;        // batch runs keep only the summary
  bool compute_drive_quality = true;     // J2951 ratings (only computed when the trace was missed)
  MetricsParams metrics;
  std::vector<SegmentSpan> segments;     // sorted by start_s, non-overlapping; may be empty
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(double fraction)> progress;  // 0..1
  int progress_interval_steps = 500;
};

struct TraceMiss {
  double time_s = 0.0;                   // end of the missed step
  double target_speed_mps = 0.0;
  double speed_mps = 0.0;
  double speed_error_mps = 0.0;          // target − driven
  double distance_short_m = 0.0;         // target distance − driven distance so far
};

struct TimeSeriesRow {
  double time_s = 0.0;
  double target_speed_mps = 0.0;
  double speed_mps = 0.0;
  double app = 0.0;                      // 0..1
  int gear = 1;
  bool engine_on = false;
  double engine_speed_radps = 0.0;
  double engine_torque_nm = 0.0;
  double fuel_gps = 0.0;
  double motor_speed_radps = 0.0;
  double motor_torque_nm = 0.0;
  double battery_current_a = 0.0;
  double battery_voltage_v = 0.0;
  double soc = 0.0;
  double friction_brake_w = 0.0;
  StepMode mode = StepMode::kStop;
};

struct SimulationResult {
  RunSummary summary;
  RunTotals totals;
  std::vector<RunSummary> segment_summaries;   // one per segment index in options.segments
  std::vector<RunTotals> segment_totals;
  std::vector<TraceMiss> misses;
  std::vector<TimeSeriesRow> timeseries;       // empty unless record_timeseries
};

// The time-series row of a completed step that ends at time_s with the trace at
// target_speed_mps (the simulator's rows, also used by the DP of core/dp.h).
TimeSeriesRow StepRow(double time_s, double target_speed_mps, const StepDemand& d, double app, int gear,
                      const StepOutcome& o);

class Simulator {
 public:
  static Result<Simulator> Create(const Powertrain& powertrain, const Calibration& calibration);
  static Result<Simulator> Create(std::shared_ptr<const Vehicle> vehicle, const Calibration& calibration);
  Simulator() = default;

  Result<SimulationResult> Run(const DriveCycle& cycle, const SimulationOptions& options) const;

  const Powertrain& powertrain() const { return split_.powertrain(); }
  const TorqueSplit& torque_split() const { return split_; }
  const ShiftLookup& shift_lookup() const { return *lookup_; }
  const Calibration& calibration() const { return calibration_; }

 private:
  Calibration calibration_;
  std::shared_ptr<const ShiftLookup> lookup_;
  TorqueSplit split_;
};

}  // namespace hevcal

#endif  // HEVCAL_CORE_SIMULATOR_H_
