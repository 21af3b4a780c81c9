// Dynamic-programming optimum of a drive cycle (MODEL.md §7, the paper's proposal after
// Shen et al.): the least fuel the vehicle model can drive the trace with, so that every
// calibration can be reported as a gap to the best possible.
//
// Problem. Time = the cycle's steps (sub-stepped like the simulator: at most max_step_s,
// trace interpolated linearly); the vehicle follows the trace exactly. State before step t:
// SOC (on a grid), the gear and the engine state of step t−1 (with min_engine_on_s, also
// how long the engine has been on; below). Control for step t: the gear
// (hold, one up, one down), the engine on or off, the motor torque on a grid. Stage cost:
// fuel mass ṁ_f·dt + shift_penalty_g per gear change + engine_start_penalty_g per off→on.
// Every operating point is evaluated by the shared powertrain step
// (core/powertrain_step.h: Mechanical for the control, Battery/BatteryPowerFeasible/SocAfter
// for the battery), the same physics as the simulator; infeasible = ∞.
//
// Controls per step and gear, as the online torque split sees them (MODEL.md §4):
// - traction, engine on: motor_torque_levels torques evenly spaced between the motor's
//   limits at ω_m plus T_m = 0; the engine torque follows from the torque balance and
//   must lie in [0, WOT]; the gear must be speed-valid (V_S);
// - traction, engine off: the motor alone meets the demand (one torque);
// - braking and coasting: the motor torques of the grid that absorb no more than the
//   demand, the largest regeneration the motor's limit allows, and 0; the friction brakes
//   take the rest; engine on (T_E = 0, burning the map's fuel) or off;
// - standstill: T_m = 0, engine idling or off.
// Choices MODEL.md leaves open:
// - Gears in use must be speed-valid whenever the vehicle moves, engine on or off (the
//   simulator's protection shifts enforce the same), so the gear trajectory is one a
//   transmission can follow; at standstill every gear is allowed.
// - The initial state is initial_gear with the engine off (as the simulator starts).
// - The engine on/off dwell and the minimum time in gear of the rule-based controller are
//   not constraints by default; the shift and start penalties price chattering instead.
//   Defaults 0.05 g per shift and 0.2 g per start (roughly the fuel of a start).
// - min_engine_on_s > 0 makes the driveability line a constraint: every engine-on event
//   (start to stop) lasts at least that long, in time (sub-steps summed), with the
//   metrics' tolerance (an event is short below min_engine_on_s − 1e-9 s, core/metrics.h);
//   an event still running when the cycle ends is not held to it, as the metrics do not
//   count it. The engine state then has 2 + L values per gear: off, on and L steps into an
//   event that is still shorter than the minimum (L the most steps any such event can
//   span: 4 for 5 s at 1-s steps), and on and free to stop; a start enters the first
//   locked state (or the free one when its step alone is long enough), a locked state
//   moves to the next or to free and cannot stop. Memory and time grow by about (2 + L)/2
//   (eec2 on the demo: 213 MB, 1.6 s instead of 74 MB, 0.5 s). It prices the line at the
//   optimum: on the demo's eec2 from 35 % the held optimum burns 0.35 % more, with no
//   engine-on event under 5 s where the free one has 54.
//
// SOC grid and boundaries. Points soc_step apart (default 0.1 %), anchored at the initial
// SOC (which is a grid point), over [SOC_0 − soc_window, SOC_0 + soc_window] (default
// ±15 %: 301 points) clipped to the battery's window; soc_window = 0 takes the
// battery's whole window. The window's bottom is min(soc_min, SOC_0) less what the
// accessories draw over the cycle: the SOC floor forbids the motor to discharge, not the
// accessories (core/powertrain_step.h), so a run at the floor dips below it while
// standing and must charge back. The initial SOC may be anywhere in 0..soc_max. The
// value function is linear in SOC between grid points; a step whose SOC would leave the
// grid is infeasible (the window edges are hard limits, like the battery's own limits,
// which Battery() enforces through the current window).
// Infinite values are stored as kDpInfeasibleG (1e30); anything above 1e20 is infeasible.
// Terminal constraint SOC_N ≥ final_soc_min (default the initial SOC: charge
// sustaining), handled by the boundary-line method: for every step and state the lowest
// feasible SOC is computed exactly (backward: the SOC from which the control that charges
// most ends exactly at the next step's boundary, s = b' + I(s)·dt/C by fixed-point
// iteration) together with the value there, and in the grid cell holding the boundary
// the value is interpolated between the boundary point and the first grid point above it.
// (Plain infinite-cost interpolation would move the boundary up to the next grid point at
// every step that must discharge, so a coarse grid would declare the cycle infeasible
// and a fine one would end well above the constraint.) Above the boundary an infeasible
// grid neighbour makes the cell infeasible (conservative; only the window's top is
// there). A boundary that falls at or below the grid's lowest point is that point, whose
// grid value is computed like any other — when the control that reaches it is feasible at
// that point (the most-charging candidate may exceed the charge current limit at every
// SOC; then the next one is tried). A point within 1e-9 of a grid step from a grid
// point snaps to it.
//
// Fixed gears (a diagnostic: how much of an online calibration's gap to the optimum is its
// shift schedule's, how much its torque split's). fixed_gears names steps by their end time
// (the time of the time-series sample that carries the step, within 1e-6 s) and the gear
// the trajectory must use there; on such a step only that gear's controls are candidates,
// the engine on or off and any motor torque, and steps not named stay free. A named gear
// that is not speed-valid at its step (the simulator may hold one the rule above forbids,
// e.g. rolling off electrically in a high gear), one in which no control of the DP meets
// the trace, or (soc given) none is within the battery's limits at that SOC (the simulator
// drove it with the motor exactly at the battery's current limit, a torque off the DP's
// grid), and a time that names no step leave the DP free there and count in
// DpResult::fixed_gears_ignored. Gear changes stay one gear per step: a fixed gear whose
// free neighbour step offers no usable gear within one of it is released too, until
// nothing changes (ReleaseUnreachableFixedGears). (On the compact test vehicle's us06 the
// run holds gear 4 at 80 km/h only with that battery-limited torque; the fixed gear 5 of
// the next step would otherwise make the whole problem infeasible.)
// EngineOnGears lists a simulated run's gear on every step it ran the engine, the steps
// where the gear costs fuel, with the run's SOC: the DP fixed to them is the best any
// torque split can do with that run's gears (`hevcal dp --gap-decomposition`).
//
// Algorithm (backward, then forward). For each step t from the last down, with
// Q_t(s, g', e') = min over T_m [fuel(t, g', T_m, e')·dt + V_{t+1}(SOC'(s, P_batt), g', e')]
// V_t(s, g, e) = min over g' ∈ {g−1, g, g+1}, e' [Q_t(s, g', e') + penalties(g→g', e→e')]
// (e' over the states e may move to: off or the engine-on state that follows e).
// The mechanical part of every candidate (fuel, battery terminal power) does not depend
// on SOC and is computed once per step before the backward pass (in parallel over steps);
// only the battery current and so SOC' is evaluated per grid point. The backward pass
// splits the SOC grid between `threads` std::threads (one barrier per step; the first
// also computes the step's boundaries, a few battery evaluations per state). The forward
// pass starts at the exact initial SOC and, each step, takes the control that minimizes
// stage cost + the interpolated V_{t+1} at the exact SOC it reaches, and evaluates it with
// Powertrain::Complete — so the reported fuel, SOC and energy balance are those of the
// physical model, not of the grid. Should no control be finite at the exact SOC (possible
// only through interpolation), the forward pass takes the feasible control that ends at
// the highest SOC and counts the step in forward_fallback_steps.
//
// Errors: a step where no control of any gear meets the trace (the DP needs a trace the
// vehicle can follow) → kFailedPrecondition naming the step; no control sequence meeting
// the terminal constraint within the window → kFailedPrecondition; bad params →
// kInvalidArgument with the DP params JSON field; cancelled → kCancelled. Progress
// (0..1) is reported from the calling thread; the cancel flag is polled every 16 steps.
//
// Memory: the value function of every step is kept for the forward pass, as float:
// (steps + 1) · (2 + L)·K · soc_points · 4 bytes (eec, 301 points, 8 gears, L = 0: 36 MB), plus the
// candidates (24 bytes each, ≈ 50 per step) and the boundaries (16 bytes per step and
// state). Before anything is allocated, EstimateDp bounds the run from the params, the
// vehicle and the cycle's times (upper bounds: every gear's full torque grid counted), and
// CheckDpSize refuses it (kResourceExhausted naming the limit, core/limits.h) over
// dp_soc_points, dp_memory_mib or dp_evaluations_millions; `threads` is 0..job_threads.
//
// SolveDp is thread-safe (it only reads its arguments); it starts and joins its own
// threads (core/parallel.h: when the OS refuses some, it runs on those it got).
#ifndef HEVCAL_CORE_DP_H_
#define HEVCAL_CORE_DP_H_

#include <atomic>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "core/drive_cycle.h"
#include "core/metrics.h"
#include "core/powertrain_step.h"
#include "core/simulator.h"
#include "core/status.h"

namespace hevcal {

inline constexpr double kDpInfeasibleG = 1e30;
inline constexpr double kDpMaxMinEngineOnS = 60.0;  // the largest DpParams::min_engine_on_s

// A gear the trajectory must use on the step that ends at t_end_s (see the header).
struct FixedGear {
  double t_end_s = 0.0;
  int gear = 1;
  double soc = std::numeric_limits<double>::quiet_NaN();  // the run's at the step's start, if known
};

// DP parameters (JSON names of the dp params object in brackets). Plain data.
struct DpParams {
  double initial_soc = 0.35;             // fraction [initial_soc_pct]
  double soc_step = 0.001;               // SOC grid step, fraction, > 0 [soc_step_pct], 0.1 %
  double soc_window = 0.15;              // half-width around the initial SOC, fraction, ≥ 0;
                                         // 0 = the battery's window [soc_window_pct], 15 %
  int motor_torque_levels = 41;          // motor torques between the limits, 2..401 [motor_torque_levels]
  double shift_penalty_g = 0.05;         // per gear change, g of fuel, ≥ 0 [shift_penalty_g]
  double engine_start_penalty_g = 0.2;   // per engine start, g of fuel, ≥ 0 [engine_start_penalty_g]
  std::optional<double> final_soc_min;   // terminal SOC_N ≥ this, fraction; default the
                                         // initial SOC [final_soc_min_pct]
  int initial_gear = 1;                  // [initial_gear]
  double max_step_s = 1.0;               // longer cycle steps are sub-stepped [max_step_s]
  double min_engine_on_s = 0.0;          // every engine-on event lasts this long, s,
                                         // 0..kDpMaxMinEngineOnS;
                                         // 0 = no such constraint [min_engine_on_s]
  int threads = 0;                       // threads, 0..job_threads (core/limits.h); 0 = all cores
  MetricsParams metrics;
  std::vector<SegmentSpan> segments;     // composites, as SimulationOptions::segments
  std::vector<FixedGear> fixed_gears;    // by increasing time; empty = every gear free
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(double fraction)> progress;
};

// Field errors use the JSON names above ("/soc_step_pct: must be > 0").
Status ValidateDpParams(const DpParams& p, const Vehicle& vehicle);

// The size of a DP run, known before it allocates: SOC grid points, (sub-)steps, memory
// and backward-pass evaluations (upper bounds). Doubles, so that absurd params cannot
// overflow. Expects params that pass ValidateDpParams.
struct DpEstimate {
  double soc_points = 0.0;
  double steps = 0.0;
  double memory_bytes = 0.0;
  double evaluations = 0.0;
};
DpEstimate EstimateDp(const Vehicle& vehicle, const DriveCycle& cycle, const DpParams& params);
// ValidateDpParams, then the estimate against the limits dp_soc_points, dp_memory_mib and
// dp_evaluations_millions (kResourceExhausted at /soc_step_pct, or /soc_window_pct when
// the window is the battery's). SolveDp runs it first; job requests run it at submit.
Status CheckDpSize(const Vehicle& vehicle, const DriveCycle& cycle, const DpParams& params);

// One step of the optimal trajectory as a vote for the DP-derived shift map.
struct GearVote {
  double app = 0.0;          // inverse pedal map at the step (0 when not in traction)
  double speed_mps = 0.0;    // the step's mean speed (what the shift logic reads)
  double soc = 0.0;          // at the step's start
  int gear = 1;
  bool engine_on = false;
  double dt_s = 0.0;
};

struct DpResult {
  // The optimal trajectory evaluated forward through the shared step: summary (fuel_g is
  // the optimum), totals, per-segment results, time series (one row per step, row 0 the
  // initial state). No trace misses: the DP follows the trace.
  SimulationResult run;
  std::vector<GearVote> votes;     // one per moving step
  double objective_g = 0.0;        // fuel + shift and start penalties along the trajectory
  double value_estimate_g = 0.0;   // V_0 at the initial state, interpolated on the grid
  double final_soc_min = 0.0;      // the terminal constraint applied
  // Grid and cost figures.
  double soc_lo = 0.0;
  double soc_hi = 0.0;
  int soc_points = 0;
  int steps = 0;
  long long candidates = 0;        // mechanical operating points over all steps
  long long evaluations = 0;       // (candidate, SOC point) pairs of the backward pass
  long long memory_bytes = 0;      // value function + candidates
  int forward_fallback_steps = 0;
  int fixed_gear_steps = 0;        // steps held to a fixed gear
  int fixed_gears_ignored = 0;     // fixed gears not applied (see the header)
  int threads = 1;
};

Result<DpResult> SolveDp(const Powertrain& powertrain, const DriveCycle& cycle, const DpParams& params);

// The steps' fixed gears (0 = free) with those released that cannot hold: a gear that is
// not usable(t, gear) on its own step, and then, until nothing changes, one whose free
// neighbour step offers no usable gear within one of it (one gear change per step; of two
// fixed neighbours more than one gear apart, the earlier is released). usable(t, h) must
// be false for h outside 1..K. SolveDp's pass; exposed for its test.
std::vector<int> ReleaseUnreachableFixedGears(std::vector<int> fixed, const std::function<bool(size_t, int)>& usable);

// The gear of every step of `run` (its time series) that ran the engine, as fixed gears.
std::vector<FixedGear> EngineOnGears(const SimulationResult& run);

// Comparing runs with the optimum. The SOC-corrected fuel (g) is the fuel whose energy
// equals the run's Eq 16 consumption, (EC_fuel,corr + EC_ESS)·distance / LHV, i.e. fuel_g
// plus (1 + c)·(SOC_i − SOC_f)·Ah·V_nom / LHV; it is inversely proportional to the
// SOC-corrected mpgge. The gap to the optimum is (corrected / optimum corrected − 1)·100 %.
double SocCorrectedFuelG(const RunSummary& summary, const Vehicle& vehicle);
double GapToOptimumPct(double corrected_fuel_g, double optimum_corrected_fuel_g);

// A run's gap to the DP at its end SOC split between its gears and its torque split: the
// DP held to the run's engine-on gears (EngineOnGears) burns fixed_gears_dp_fuel_g, the
// free DP dp_fuel_g, both ending at the run's final SOC. gap = schedule + torque split, in
// % of the free DP's fuel: schedule = (fixed / free − 1)·100 (what the gears cost even
// with the best split), torque split = (run − fixed) / free · 100.
struct GapDecomposition {
  double gap_pct = 0.0;
  double schedule_share_pct = 0.0;
  double torque_split_share_pct = 0.0;
};
GapDecomposition DecomposeGap(double run_fuel_g, double fixed_gears_dp_fuel_g, double dp_fuel_g);

}  // namespace hevcal

#endif  // HEVCAL_CORE_DP_H_
