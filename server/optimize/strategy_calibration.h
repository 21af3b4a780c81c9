// Automatic calibration of an online strategy for a vehicle (issue 13; `hevcal calibrate`,
// later the `calibrate` job): it generates the candidate schedules, tunes the strategy's
// parameters with NLopt against a multi-cycle, multi-SOC objective under the
// charge-sustaining constraint, lets the search choose the schedule, and reports every run
// against the DP optimum at the same end SOC.
//
// Steps (choices the issue leaves open):
// 1. Charge-sustaining targets. For every tuning run (cycle × initial SOC) the target is
//    soc_target, or the reachable end nearest to it where the cycle cannot bring the
//    battery there (core/comparison.h: the most-discharging and most-charging runs).
// 2. References. Per run, the DP (reference_dp: by default half the report's resolution,
//    0.2 % SOC steps and 21 motor torques, a quarter of its cost; the fuel it finds is a
//    few tenths of a percent above the fine one's, alike for every candidate) held to
//    SOC_N ≥ target − band and ≥ target + band (clipped to the battery window): their
//    fuels F₋, F₊ give the optimum at any end SOC x near the target by linear
//    interpolation, F̂(x) — the DP at the same end SOC without a DP per evaluation.
// 3. Candidate schedules (spec.schedules), each with its own local search:
//      "eq12-2d"  Eq 12 (core/schedule_generator.h), 2-D; the fitness share
//                 weight_efficiency_share is searched too (the "optimized" schedule);
//      "eq12-3d"  Eq 12, SOC-dependent; the share, current_saturation_a, soc_sigma_pct too;
//      "dp-2d"    DP-derived (core/dp_schedule.h) from the votes of every reference DP
//                 trajectory ending at target − band, unscored cells filled from the Eq 12
//                 2-D map; fixed during the search;
//      "dp-3d"    the same with the generation's SOC layers.
//    The DP's gears belong to its own split (load-point shifting, electric driving), which
//    ECMS resembles and the paper's cost function does not; so each schedule is tried with
//    the strategy being calibrated and the search keeps the best.
// 4. Parameters searched (bounds in StrategySearchBounds):
//      adaptive_ecms  equivalence_factor, kp_per_pct, k3_per_pct3, ki_per_pct_s,
//                     start_threshold_gps, stop_threshold_gps, kinetic_energy_share,
//                     integral_band_pct, kp_outside_band_per_pct, feedback_band_pct
//                     (min_engine_on_s is a
//                     driveability requirement, not a tuning knob: kept);
//      ecms           equivalence_factor;
//      cost_function  w2_ic_loss, w3_charge_sustaining, w4_transient, cs_k_norm,
//                     engine_off_cost (W1 is the scale; K_exp stays).
//    Each candidate starts from the strategy's defaults with s0 (ECMS, adaptive ECMS) set by
//    a coarse scan over s_scan_values; then samples_per_candidate points are drawn uniformly
//    over the bounds (log-scaled where flagged; s0 within ±sample_s0_share of the scan's
//    best), from a fixed seed per candidate and CalibrateSpec::seed, and the best of the
//    scan and the samples starts the local search. The samples are what finds the
//    charge-sustaining region: a COBYLA search from the scan alone ended where 2 of the 12
//    demo runs missed the band. The search is path-dependent: the seed moves where it ends
//    more than anything tried on its structure (seeds 0, 1, 2: objective 4.43, 4.67, 4.21 %
//    on the demo vehicle, 3.25, 4.61, 4.49 % on the compact one; half the samples, a single
//    continued candidate or 1 000 evaluations moved it as much, in no consistent
//    direction). The samples alone find little (their best 8–18 % on the compact); the
//    local searches bring it to 3–5 %. So a team can run a few seeds and keep the best
//    (`hevcal compare` on the files).
// 5. Objective of a point: the mean over the runs of the gap (fuel / F̂(final SOC) − 1)·100,
//    plus miss_penalty_pct_per_s per second of trace miss beyond the paper controller's on
//    the same run, plus the shift excess max(0, (shifts per km / the paper's − 1)·100)
//    (driveability: shifts per km over all runs against the paper's controller on its
//    SOC-dependent Eq 12 schedule; 1 % more shifts costs like 1 % of gap). Constraint
//    (COBYLA; the other algorithms get penalty_per_pct per unit of excess): the larger of
//    |final SOC − target| − search_band_share·band over the runs, in % SOC (a tighter band
//    than the report's, so that cycles the search did not see keep inside the real one),
//    and the seconds of trace miss beyond the paper controller's (a second like 1 % SOC: the
//    calibration must drive the trace at least as well). The shifts are priced, not
//    constrained, in the search: with them in the constraint's maximum, the search spent
//    itself on the shifts of a DP-derived schedule (28 % above the paper's) and let the
//    charge go.
// 6. The best evaluation wins, by level: (0) every constraint within the search's band and
//    the shifts within the paper's; (1) the same within the report's band (feasible: the
//    report's constraints hold); (2) charge and trace held, the shifts above the paper's;
//    (3) the rest. Within levels 0–2 the lower objective, within 3 the smaller violation.
// 7. A polish of the winner, in its candidate. A point is taken when it lowers the
//    objective at no worse a level; from level 3, when it is better by step 6's order.
//    a. One pass of coordinate moves: each searched parameter in turn, from the point so
//       far, moved ±0.1 of its bounds' unit range and to either bound.
//    b. The shift logic: min_time_in_gear_s at the whole seconds next to it (rounded up,
//       then +1, +2, −1 s, not below the bound), and the standstill rule
//       (core/shift_schedule.h first_gear_at_standstill) switched, with the clock as found
//       and at those seconds.
//    Why a: COBYLA ends short of points its own objective ranks better. On the demo it ended
//    at a feedback band of 0.33 %; at the band's bound (1 %) the objective is 4.48 against
//    4.57 (sc03 from 35 %: 4.7 % from the DP instead of 5.9). Why "no worse a level" and not
//    step 6's order: on a 10-speed variant a move into level 0 (the search's tighter band)
//    at a higher objective took sc03 from 4.8 to 6.0 %; the polish is for the objective.
//    Why b: with 1-s steps the clock acts in whole seconds, so the objective is flat
//    between them and the local search does not cross to the next one. On the 10-speed
//    variant the search ended at 4.5 s (5 s in effect) with 2 % more shifts per km than
//    the paper's; 6 s meets them but, one gear per decision, leaves the car in 3rd or 4th
//    after short stops (4 s of trace miss per eec2 run); 6 s with the standstill rule holds
//    charge, trace and shifts (tests/sim/online_strategy_test.cc).
//    The report (core/comparison.h RunComparison) runs the result on every tuning run with
//    the exact DP at the same end SOC.
// Budget: step 7 keeps a tenth of what the scans leave, at most 60 (so the default 660 leaves
// the searches 600); of the rest, the scans, then the samples (at most half of what the
// scans leave), then 2/5 of the rest go evenly to a search per candidate; the best continued_searches candidates (2)
// continue from their best points with the rest and half the first step (with no more
// candidates than that, one round has the whole budget). Searches run concurrently, each
// evaluation's runs through RunSweep on the remaining threads; the thread count changes the
// time, never the result (the same spec writes the same calibration on a 1-core and on a
// 16-core machine).
// Restarts (CalibrateSpec::restarts, 2): steps 4 to 7 run once per seed (seed, seed + 1, …),
// each with max_evaluations (the s0 scan is shared and counts in the first), and the best
// end by step 6's order is the result; the report lists each restart's objective and level.
// Because the search is path-dependent (step 4), the best of two is worth its time: on the
// demo, compact and 10-speed vehicles seed 0 was the better of 0 and 1 (the checked-in
// calibrations are unchanged), but on the compact seeds 1 and 2 ended 1.2–1.4 % of objective
// above seed 0, and another vehicle's unlucky seed is as likely.
// The adaptive ECMS's dwells are kept, not searched: min_engine_on_s (5 s, driveability)
// and min_engine_off_s (CalibrateSpec::min_engine_off_s, 1 s: on both test vehicles the
// calibrations found with 1 s are 0.7–0.9 % closer to the DP than with 3 s). So is
// motor_torque_refinements (core/torque_split.h; 0 by default: with 4, seeds 0–2 ended at
// objectives 4.09, 5.19, 4.61 % on the demo, 3.97, 4.68, 3.98 % on the compact, and the
// 10-speed's searches from seeds 0 and 1 above the paper's shifts).
//
// CalibrateStrategy is thread-safe (it only reads its arguments); progress(done, total) is
// called from the worker threads, one call at a time.
#ifndef HEVCAL_SERVER_OPTIMIZE_STRATEGY_CALIBRATION_H_
#define HEVCAL_SERVER_OPTIMIZE_STRATEGY_CALIBRATION_H_

#include <atomic>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/comparison.h"
#include "core/dp.h"
#include "core/schedule_generator.h"
#include "core/simulator.h"
#include "core/status.h"
#include "core/sweep.h"
#include "core/vehicle.h"
#include "server/optimize/local_search.h"

namespace hevcal::optimize {

// One searched parameter (a name of search_parameters.h) with its bounds.
struct StrategyParameter {
  std::string name;
  SearchBounds bounds;
};
// The strategy's parameters and default bounds (step 4): "adaptive_ecms" | "ecms" |
// "cost_function"; empty for an unknown strategy.
std::vector<StrategyParameter> StrategySearchBounds(const std::string& strategy);
// "aecms" → "adaptive_ecms", "cost" → "cost_function", "ecms" → "ecms"; the full names
// map to themselves; anything else to "".
std::string StrategyFromName(const std::string& name);

// The candidate schedules of step 3 by name: "eq12-2d" and "eq12-3d" generated from
// `generation`; "dp-2d" and "dp-3d" derived from `votes` with generation's grids, SOC
// target, hysteresis and (3-D) SOC layers, unscored cells filled from the Eq 12 2-D map.
bool IsCandidateSchedule(const std::string& name);
Result<ShiftSchedule> CandidateSchedule(const Vehicle& vehicle, const std::string& name,
                                        const GenerationParams& generation, std::span<const GearVote> votes,
                                        const std::atomic<bool>* cancel = nullptr);
// The votes of the DP at the target (from soc_target, SOC_N ≥ soc_target; dp's
// resolution) on each cycle, pooled: what the dp-* schedules of `hevcal compare` are
// derived from.
Result<std::vector<GearVote>> TargetDpVotes(const std::shared_ptr<const Vehicle>& vehicle,
                                            const std::vector<ReadyCycle>& cycles, double soc_target,
                                            const DpParams& dp, int threads, const std::atomic<bool>* cancel = nullptr);

// The rows of `hevcal compare` and the compare job: every strategy of `strategies` (names
// of StrategyFromName) on every candidate schedule of `schedules` (CandidateSchedule with
// the default generation params at soc_target), each with the strategy's default
// parameters; labelled strategy / schedule. Field errors at /strategies/i and /schedules/i
// for unknown names; `votes` must be given when a dp-* schedule is asked for
// (SchedulesNeedVotes).
bool SchedulesNeedVotes(const std::vector<std::string>& schedules);
Status CheckStrategiesAndSchedules(const std::vector<std::string>& strategies,
                                   const std::vector<std::string>& schedules);
Result<std::vector<ComparisonEntry>> StrategyScheduleEntries(const Vehicle& vehicle,
                                                             const std::vector<std::string>& strategies,
                                                             const std::vector<std::string>& schedules,
                                                             double soc_target, std::span<const GearVote> votes,
                                                             const std::atomic<bool>* cancel = nullptr);

// DpParams with 0.2 % SOC steps and 21 motor-torque levels (the references' default).
DpParams CoarseDpParams();

// Plain data.
struct CalibrateSpec {
  std::shared_ptr<const Vehicle> vehicle;
  std::string strategy = "adaptive_ecms";
  std::vector<ReadyCycle> cycles;                          // tuning cycles, at least one
  std::vector<double> initial_socs = {0.30, 0.35, 0.40};   // fractions
  double soc_target = 0.35;                                // fraction
  double soc_band = 0.005;                                 // ± fraction
  double search_band_share = 0.7;                          // the search's band, share of soc_band
  std::vector<std::string> schedules = {"eq12-2d", "eq12-3d", "dp-2d"};
  GenerationParams generation;                             // Eq 12 start; its soc_target is set
  TorqueSplitParams torque_split;                          // start; its strategy is replaced
                                                           // by the defaults of `strategy`
  ShiftLogicParams shift_logic;
  double min_engine_off_s = 1.0;                           // the adaptive ECMS's off-dwell, s (kept)
  int motor_torque_refinements = 0;                        // the calibration's (kept; see core/torque_split.h)
  std::vector<double> s_scan_values = {2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0};
  DpParams dp;                                             // the report's DP (default resolution)
  DpParams reference_dp = CoarseDpParams();                // step 2's references
  std::string algorithm = "cobyla";
  int max_evaluations = 660;                               // scans, searches and step 7, all candidates, per restart
  int continued_searches = 2;                              // candidates searched again, ≥ 1
  int samples_per_candidate = 100;                         // random points before the search, ≥ 0
  int seed = 0;                                            // of the samples, ≥ 0 (see step 4)
  int restarts = 2;                                        // steps 4-7 from seeds seed, seed+1, ...; 1..16
  double sample_s0_share = 0.15;                           // their s0 within ± this share of the scan's
  double miss_penalty_pct_per_s = 0.1;
  double penalty_per_pct = 10.0;                           // non-COBYLA algorithms
  double initial_step = 0.15;
  double xtol_rel = 1e-4;
  int threads = 0;                                         // 0 = all cores
  MetricsParams metrics;
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(int done, int total)> progress;
};

Status ValidateCalibrateSpec(const CalibrateSpec& spec);

// One candidate schedule's search.
struct CandidateResult {
  std::string schedule;
  int evaluations = 0;
  double best_objective = 0.0;             // mean estimated gap, %
  double best_constraint = 0.0;            // ≤ 0 feasible
  bool feasible = false;                   // within ±band and the shift limit
  double start_s0 = 0.0;                   // from the scan (ECMS strategies)
  std::string search_result;               // NLopt's
};

// What one tuning run targets and the references of step 2.
struct RunTarget {
  std::string cycle;
  double initial_soc = 0.0;
  double target_soc = 0.0;                 // step 1
  double reachable_soc_lo = 0.0;
  double reachable_soc_hi = 0.0;
  double dp_lo_soc = 0.0;                  // terminal constraints of the references
  double dp_hi_soc = 0.0;
  double dp_lo_fuel_g = 0.0;
  double dp_hi_fuel_g = 0.0;
  // The paper's controller on the same run (the cost function on the Eq 12 3-D schedule):
  // the driveability yardstick of step 5.
  double paper_shifts = 0.0;
  double paper_distance_m = 0.0;
  double paper_trace_miss_s = 0.0;
};

// One restart's end (CalibrateSpec::restarts).
struct RestartResult {
  int seed = 0;
  double objective = 0.0;
  int level = 3;
};

struct CalibrateResult {
  Calibration calibration;                 // name "calibrated"
  std::string schedule;                    // the chosen candidate
  GenerationParams generation;             // its generation params (Eq 12 candidates)
  std::vector<StrategyParameter> parameters;  // what was searched
  std::vector<double> values;              // the chosen values, one per parameter
  double objective = 0.0;
  double constraint = 0.0;
  bool feasible = false;
  int level = 3;                           // step 6's level of the result
  double search_objective = 0.0;           // the searches' best, before step 7
  int search_level = 3;
  double reference_shifts_per_km = 0.0;    // the paper controller's, over the tuning runs
  std::vector<CandidateResult> candidates;  // the winning restart's
  std::vector<RestartResult> restarts;     // every restart's, the winner among them
  int seed = 0;                            // the winner's: with restarts 1 it writes the same
  std::vector<RunTarget> targets;
  ComparisonTable report;                  // the chosen calibration on every tuning run
  int evaluations = 0;
  int dp_solves = 0;
  double elapsed_s = 0.0;
};

Result<CalibrateResult> CalibrateStrategy(const CalibrateSpec& spec);

}  // namespace hevcal::optimize

#endif  // HEVCAL_SERVER_OPTIMIZE_STRATEGY_CALIBRATION_H_
