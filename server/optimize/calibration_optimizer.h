// Automatic calibration of the torque-split weights and the schedule parameters (issue 7):
// where the paper calibrated by "iterative SIL and VIL tests coupled with good engineering
// sense", a derivative-free search (NLopt) minimizes the SOC-corrected fuel of one or more
// cycles × initial SOCs, subject to |ΔSOC| ≤ max_abs_soc_change on every run.
//
// Parameters (JSON names; each can be switched off; defaults in DefaultOptimizeParameters):
//   w1_ev_loss, w2_ic_loss, w3_charge_sustaining, w4_transient   W1..W4 of Eq 3
//   cs_k_norm                                                     K_norm of Eq 8
//   current_saturation_a, soc_sigma_pct                           I_sat, σ of the 3-D schedule
//   weight_efficiency_share                                       W_η / (W_η + W_PL) of Eq 11
//   engine_off_cost                                               (off by default, see below)
// Choices (MODEL.md and the issue leave them open):
// - The cost function's argmin does not change when W1..W4 are multiplied by a common
//   factor (with engine_off_cost = 0), so W1 is off by default and stays the scale; W2..W4
//   are searched on a log scale. Likewise Eq 12 only sees the ratio of the fitness
//   weights: their share W_η/(W_η + W_PL) is searched, their sum kept.
// - K_exp is an odd integer: it is not a search coordinate. Each value of k_exp_values
//   (default: 1, 3, 5 and the start's) gets its own local search from the start point,
//   with an equal share of the evaluations; the best wins. (With K_exp the scale of the CS
//   term changes by orders of magnitude, which a continuous search could not cross.)
// - engine_off_cost (the extra cost of the engine-off candidate, not one of the paper's
//   parameters) is available but off by default. Eq 7 makes the engine-off candidate
//   cost PL_E,at max efficiency, more than any light-load engine point, so with the paper's
//   parameters the rule-based controller hardly ever switches the engine off; a negative
//   engine_off_cost lets it, which is where most of the gap to the DP optimum lies.
// - I_sat and σ only shape a SOC-dependent schedule: they are switched off for a 2-D one.
// - Coordinates are scaled to [0, 1] between their bounds (log bounds for the positive
//   weights, K_norm and σ), so one initial step (initial_step, default 0.15) fits all.
// - Schedule parameters change the schedule: every evaluation regenerates it
//   (GenerateSchedule) before simulating, so the result is a consistent calibration.
// - Objective: Σ over runs of the SOC-corrected fuel (core/dp.h SocCorrectedFuelG), plus
//   miss_penalty_g_per_s per second of trace miss beyond the start calibration's on the
//   same run (a calibration must not save fuel by not driving the trace).
// - Constraint |ΔSOC| ≤ limit: COBYLA ("cobyla", the default) takes it as an inequality
//   constraint (max over runs of |ΔSOC| − limit, in % SOC); the others ("sbplx",
//   "neldermead", "bobyqa") add soc_penalty_g_per_pct per % SOC of excess, summed over the
//   runs. The reported best is the best *feasible* evaluation when one exists. COBYLA is
//   the default because on the demo car it did at least as well as the others in 200
//   evaluations on eec2, kept |ΔSOC| well inside the limit instead of riding the penalty's
//   edge, and (with engine_off_cost on) found the engine-off region that Sbplx missed.
// - Parallelism: the runs of one evaluation go through RunSweep (core/sweep.h, parallel
//   over runs); the local searches (one per K_exp value, each with an equal share of
//   max_evaluations) run concurrently on the remaining threads.
// NLopt's C++ wrapper reports through exceptions; they are caught here, at the library
// boundary, and turned into Status.
//
// OptimizeCalibration is thread-safe (it only reads its arguments); progress(done, total)
// is called from the search threads, one call at a time.
#ifndef HEVCAL_SERVER_OPTIMIZE_CALIBRATION_OPTIMIZER_H_
#define HEVCAL_SERVER_OPTIMIZE_CALIBRATION_OPTIMIZER_H_

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/dp.h"
#include "core/schedule_generator.h"
#include "core/simulator.h"
#include "core/status.h"
#include "core/sweep.h"
#include "core/vehicle.h"

namespace hevcal::optimize {

// One search coordinate. Values are in the JSON units of its name (soc_sigma_pct in %).
struct OptimizeParameter {
  std::string name;
  bool enabled = true;
  double lo = 0.0;
  double hi = 1.0;
  bool log_scale = false;
};
// The nine parameters above with their default bounds:
//   w1_ev_loss [0.05, 20] log, off; w2_ic_loss [0.05, 20] log; w3_charge_sustaining
//   [0.05, 50] log; w4_transient [0.001, 2] log; cs_k_norm [2, 200] log;
//   current_saturation_a [0, 150]; soc_sigma_pct [0.5, 10] log; weight_efficiency_share
//   [0, 1]; engine_off_cost [-2, 1], off.
std::vector<OptimizeParameter> DefaultOptimizeParameters();

// Plain data.
struct OptimizeSpec {
  std::shared_ptr<const Vehicle> vehicle;
  Calibration start;                       // cost-function strategy; its schedule is regenerated
  GenerationParams generation;             // the start's generation parameters
  bool soc_dependent = true;               // regenerate a 3-D (true) or 2-D schedule
  std::vector<ReadyCycle> cycles;          // at least one
  std::vector<double> initial_socs = {0.35};
  std::vector<OptimizeParameter> parameters = DefaultOptimizeParameters();
  std::vector<int> k_exp_values;           // odd, 1..15; empty = 1, 3, 5 and the start's
  std::string algorithm = "cobyla";        // cobyla | sbplx | neldermead | bobyqa
  int max_evaluations = 200;               // over all searches, the start included
  double max_abs_soc_change = 0.005;       // fraction (0.5 % SOC)
  double soc_penalty_g_per_pct = 1000.0;   // penalty algorithms, per % SOC of excess
  double miss_penalty_g_per_s = 10.0;      // per second of trace miss beyond the start's
  double initial_step = 0.15;              // in the [0, 1]-scaled coordinates
  double xtol_rel = 1e-4;
  int threads = 0;                         // 0 = all cores
  MetricsParams metrics;
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(int done, int total)> progress;
};

struct RunFigures {
  std::string cycle;
  double initial_soc = 0.0;
  double fuel_g = 0.0;
  double final_soc = 0.0;
  double corrected_fuel_g = 0.0;
  double mpgge = 0.0;
  double trace_miss_time_s = 0.0;
};

struct Evaluation {
  int index = 0;                           // 0 = the start
  int k_exp = 3;
  std::vector<double> values;              // one per spec parameter (disabled ones too)
  double objective = 0.0;                  // what the search minimized
  double corrected_fuel_g = 0.0;           // Σ over runs
  double max_abs_soc_change = 0.0;         // fraction
  bool feasible = false;
};

struct OptimizeResult {
  Calibration best;                        // regenerated schedule + tuned torque split
  GenerationParams best_generation;
  Evaluation start_evaluation;
  Evaluation best_evaluation;
  std::vector<RunFigures> start_runs;
  std::vector<RunFigures> best_runs;
  std::vector<Evaluation> history;         // in evaluation order
  std::vector<std::string> search_results; // NLopt's result per search ("XTOL_REACHED", ...)
  int evaluations = 0;
  double elapsed_s = 0.0;
};

Status ValidateOptimizeSpec(const OptimizeSpec& spec);
Result<OptimizeResult> OptimizeCalibration(const OptimizeSpec& spec);

// The calibration and generation parameters a point stands for (values in JSON units, one
// per spec.parameters entry; disabled ones are ignored and keep the start's value).
struct CalibrationPoint {
  Calibration calibration;                 // schedule not yet regenerated
  GenerationParams generation;
};
CalibrationPoint ApplyParameters(const OptimizeSpec& spec, const std::vector<double>& values, int k_exp);
// The start's values of spec.parameters.
std::vector<double> StartValues(const OptimizeSpec& spec);

// The gap to the optimum: the DP (core/dp.h, `base` params with each run's initial SOC and
// segments) on every cycle × initial SOC, its SOC-corrected fuel summed over the runs in
// the optimizer's order. Compare with Evaluation::corrected_fuel_g (GapToOptimumPct).
Result<double> DpOptimumCorrectedFuelG(const std::shared_ptr<const Vehicle>& vehicle,
                                       const std::vector<ReadyCycle>& cycles, const std::vector<double>& initial_socs,
                                       const DpParams& base = {});

}  // namespace hevcal::optimize

#endif  // HEVCAL_SERVER_OPTIMIZE_CALIBRATION_OPTIMIZER_H_
