// Calibrations against the optimum (issue 13): every entry (a strategy with its
// parameters on a schedule) × cycle × initial SOC is simulated and set against the DP
// optimum (core/dp.h) held to the same end SOC, with the charge-sustaining check and the
// driveability figures, one row per run. The table of `hevcal compare`, of the calibrate
// report and of README.md's golden tables.
//
// Per row:
// - the run's summary (fuel, final SOC, shifts, engine starts, trace misses, ...) and its
//   SOC-corrected fuel (core/dp.h SocCorrectedFuelG);
// - the DP at the same end SOC: SolveDp with the spec's resolution (and its
//   min_engine_on_s: the optimum that keeps the driveability line) from the run's initial
//   SOC, terminal constraint SOC_N ≥ the run's final SOC, SOC window = the larger distance
//   from the initial SOC to the final SOC or the target, plus dp_window_margin (the
//   battery's whole window when that one has no solution, or when the optimal trajectory
//   comes within kNarrowedWindowEdge (1 % SOC) of an edge of that window that is not the
//   battery's own:
//   a small pack may need to swing further, and an optimum along the window's edge is the
//   window's, not the model's; TouchesNarrowedWindow); gap =
//   (fuel / DP fuel − 1)·100. Runs with the same cycle, initial and final SOC share one DP.
//   A DP that fails (e.g. a trace the vehicle cannot follow) leaves NaN and its message in
//   dp_error; the table is still returned;
// - charge sustaining. The target is soc_target; where the cycle cannot bring the battery
//   there from the initial SOC, the reachable end nearest to it. Reachable ends are those
//   of extreme runs: ECMS with s = 0 (battery energy free: every step that the motor alone
//   can drive is electric, otherwise the motor assists at its limit — the most a
//   controller can discharge) and with s = kMaxChargeEquivalenceFactor (battery energy
//   dear: the engine charges whenever it may, as hard as it may), each with no dwell, on
//   the entry's schedule and on the lowest-gear schedule (the lowest gear that does not
//   over-speed: the engine at its highest allowed speed and power, so a schedule that keeps
//   the engine slow cannot hide a reachable target); the lowest and the highest end over
//   those runs. cs_target = clamp(target, lowest end, highest end); charge_sustaining =
//   |final − cs_target| ≤ soc_band. (An engineer's reading of "final SOC at the target":
//   a controller cannot be asked to end where no controller can end; e.g. 40 % on the
//   1.9 km NYCC: all-electric driving ends near 37.5 % on the demo vehicle.)
//
// Work: the simulations run through RunSweep (parallel); then every distinct DP, each on
// one thread, `threads` at a time. Progress(done, total) counts simulations and DPs; the
// cancel flag is polled between tasks and by each run.
//
// RunComparison is thread-safe (it only reads its arguments).
#ifndef HEVCAL_CORE_COMPARISON_H_
#define HEVCAL_CORE_COMPARISON_H_

#include <atomic>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/dp.h"
#include "core/metrics.h"
#include "core/simulator.h"
#include "core/status.h"
#include "core/sweep.h"
#include "core/vehicle.h"

namespace hevcal {

inline constexpr double kMaxChargeEquivalenceFactor = 20.0;
inline constexpr double kDefaultDpWindowMargin = 0.04;

// One strategy on one schedule. Plain data.
struct ComparisonEntry {
  std::string strategy;        // label, e.g. "adaptive_ecms", "calibrated"
  std::string schedule;        // label, e.g. "eq12-3d", "dp-2d"
  Calibration calibration;
};

// Plain data.
struct ComparisonSpec {
  std::vector<ComparisonEntry> entries;     // at least one
  std::vector<ReadyCycle> cycles;           // at least one, names unique
  std::vector<double> initial_socs;         // fractions, at least one
  double soc_target = 0.35;                 // fraction
  double soc_band = 0.005;                  // ± fraction for charge_sustaining
  DpParams dp;                              // resolution and penalties; initial SOC, terminal
                                            // constraint, window, segments and threads are
                                            // set per row
  double dp_window_margin = kDefaultDpWindowMargin;  // fraction
  int threads = 0;                          // 0 = all cores
  MetricsParams metrics;
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(int done, int total)> progress;
};

struct ComparisonRow {
  std::string strategy;
  std::string schedule;
  std::string cycle;
  double initial_soc = 0.0;
  RunSummary summary;
  double soc_corrected_fuel_g = 0.0;
  double dp_fuel_g = 0.0;                   // NaN when the DP failed
  double dp_final_soc = 0.0;
  double gap_pct = 0.0;                     // at the same end SOC; NaN when the DP failed,
                                            // 0 when both burn (next to) nothing
  double gap_g = 0.0;                       // fuel − DP fuel
  std::string dp_error;
  double reachable_soc_lo = 0.0;            // end SOC of the most-discharging run
  double reachable_soc_hi = 0.0;            // end SOC of the most-charging run
  double cs_target_soc = 0.0;
  bool charge_sustaining = false;
};

// The table's numeric columns in report units, one list for every writer (JSON, CSV, the
// README's tables): name (units in the name), label, and the value of a row.
struct ComparisonColumn {
  std::string_view name;
  std::string_view label;
  double (*value)(const ComparisonRow&);
};
std::span<const ComparisonColumn> ComparisonColumns();

// Where a calibration's gap to the DP comes from (`hevcal dp --gap-decomposition`, the dp
// job's "gap_decomposition"): `calibration` simulated on `cycle` from dp.initial_soc; the
// DP of `dp` (resolution, window, penalties) held to SOC_N ≥ the run's end SOC (clipped to
// the battery's window); and the same DP held to the run's engine-on gears too (core/dp.h,
// fixed gears, EngineOnGears): gap = schedule's share + torque split's (DecomposeGap). The
// run is itself a control sequence of the held problem, so the held DP may not burn more
// than the run beyond kGapDecompositionTolerance of the optimum's fuel (its grid's
// rounding); where it does, or finds no solution, the split is refused with the reason.
// dp.progress sees the two DPs as halves; dp.cancel also stops the run.
inline constexpr double kGapDecompositionTolerance = 0.005;
struct CalibrationGapDecomposition {
  SimulationResult run;            // the calibration's, with its time series
  DpResult dp;                     // the optimum at the run's end SOC
  DpResult held;                   // held to the run's gears (when valid)
  bool valid = false;
  std::string reason;              // why not valid
  GapDecomposition gap;            // gap_pct always, the shares when valid
};
Result<CalibrationGapDecomposition> DecomposeCalibrationGap(const Powertrain& powertrain,
                                                            const Calibration& calibration, const ReadyCycle& cycle,
                                                            const DpParams& dp);

struct ComparisonTable {
  std::vector<ComparisonRow> rows;          // entry-major, then cycle, then initial SOC
  int dp_solves = 0;
  double dp_min_engine_on_s = 0.0;          // the rows' DP held to it (spec.dp; 0 = free)
};

Result<ComparisonTable> RunComparison(const std::shared_ptr<const Vehicle>& vehicle, const ComparisonSpec& spec);

// The reachable end SOCs of the header's extreme runs of `calibration` (its schedule and
// shift logic, and the lowest-gear schedule), one per cycle × initial SOC, cycle-major
// (RunSweep's order).
struct ReachableEnds {
  double lo = 0.0;
  double hi = 0.0;
};
Result<std::vector<ReachableEnds>> ReachableEndSocs(const std::shared_ptr<const Vehicle>& vehicle,
                                                    const Calibration& calibration,
                                                    const std::vector<ReadyCycle>& cycles,
                                                    const std::vector<double>& initial_socs, int threads,
                                                    const std::atomic<bool>* cancel = nullptr);

// The DP at the same end SOC for one run (the per-row DP above), exposed for callers that
// compare single runs: SolveDp from initial_soc with SOC_N ≥ final_soc.
// TouchesNarrowedWindow: whether r's trajectory comes within kNarrowedWindowEdge (at least
// two soc_steps) of an edge of its grid that lies inside the battery's window (the
// header's widening rule).
inline constexpr double kNarrowedWindowEdge = 0.01;
bool TouchesNarrowedWindow(const DpResult& r, const BatteryModel& battery, double soc_step);
Result<DpResult> SolveDpAtEndSoc(const Powertrain& powertrain, const ReadyCycle& cycle, const DpParams& base,
                                 double initial_soc, double final_soc, double soc_target, double window_margin);

}  // namespace hevcal

#endif  // HEVCAL_CORE_COMPARISON_H_
