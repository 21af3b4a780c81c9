// Release-gate evidence: runs a calibration on its vehicle over a checklist of (cycle,
// initial SOC) cases and checks every run against documented limits, so that a release
// can say what was verified (issue 12; the service layer stores the report and gates the
// release on it).
//
// Checks per case (each with the measured value, the threshold and a sentence):
// - charge_sustaining: the battery energy between the final SOC and the calibration's
//   target, |SOC_f − SOC_target|·Ah·V_nom, is at most charge_sustaining_fraction of the
//   run's fuel energy. Default 1 %: SAE J1711 (2010)'s validity criterion for a
//   charge-sustaining test, net energy change of the battery within 1 % of the fuel
//   energy (FACTS.md §6), taken against the target rather than the initial SOC so that
//   the runs from 30 and 40 % must come back. J1711-2023 corrects results to NEC = 0 with
//   an S-factor and allows about ±2 %; set 0.02 for that reading. On eec2 with the demo
//   car 1 % of the fuel energy is about 2 % SOC; on udds about 0.7 %.
// - trace: RunSummary::valid (no excursion from the EPA ±2 mph / 1 s trace tolerance of
//   2 s or longer and no step outside a battery limit, core/metrics.h); measured = the
//   longest excursion, threshold = max_excursion_s.
// - hunting: hunting events (a shift reversed within 3 s, core/metrics.h) per 100 km at
//   most max_hunting_per_100km. Default 30 per 100 km, about one every 3 km: no standard
//   sets a number; it is an eighth of what the unshaped schedules and the old shift logic
//   did on the tour's eec2 run (168 in 70 km, 240 per 100 km), and the shaped schedules of
//   the demo vehicle stay below it on every case of the default checklist (the highest,
//   us06, has 3 in 12.9 km: a cycle that short cannot show less than 7.8 per 100 km but
//   zero). Short cycles make the figure coarse; the checklist's eec2 cases weigh most.
// - energy_balance: |energy_balance_error_pct| ≤ max_energy_balance_error_pct (0.5 %,
//   MODEL.md §5).
// - gap_to_dp (only with compute_dp_gap, reported, never gated): the SOC-corrected fuel
//   of the run against the DP optimum of the same case (core/dp.h); the DP takes about a
//   second per eec on two cores, so it is off by default.
// A case passes when its gated checks pass; the report passes when every case does.
//
// Cycles are resolved by name: the built-in composites (eec, eec2) from stored cycles,
// anything else through `lookup`. A case without an initial SOC starts at the
// calibration's soc_target. Cases run one after another on the calling thread (six runs
// of the default checklist take a few milliseconds; see tests/bench/validation_bench.cc).
//
// RunValidation is thread-safe (it only reads its arguments).
#ifndef HEVCAL_CORE_VALIDATION_H_
#define HEVCAL_CORE_VALIDATION_H_

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/composite_cycle.h"
#include "core/dp.h"
#include "core/metrics.h"
#include "core/simulator.h"
#include "core/status.h"

namespace hevcal {

struct ValidationCase {
  std::string cycle;                        // "eec2", "udds", ...
  std::optional<double> initial_soc;        // fraction; nullopt = the calibration's target
};

// The default checklist: eec2 from 30, 35 and 40 %, then udds, hwfet and us06 from the
// target.
std::vector<ValidationCase> DefaultChecklist();

// Plain data; every default documented in the header comment.
struct ValidationParams {
  std::vector<ValidationCase> checklist = DefaultChecklist();
  double charge_sustaining_fraction = 0.01;  // of the run's fuel energy (SAE J1711-2010)
  double max_hunting_per_100km = 30.0;
  double max_energy_balance_error_pct = 0.5;
  bool compute_dp_gap = false;               // the DP optimum per case (slow)
  DpParams dp;                               // its grid and penalties; initial_soc and
                                             // segments are set per case
  MetricsParams metrics;                     // trace tolerance, hunting window, ...
  bool record_timeseries = false;            // keep each run's time series (to store it)
  const std::atomic<bool>* cancel = nullptr;
};

// Field errors name the params field ("/checklist/2/initial_soc_pct: ...").
Status ValidateValidationParams(const ValidationParams& p);

struct ValidationCheck {
  std::string name;          // charge_sustaining | trace | hunting | energy_balance | gap_to_dp
  bool gated = true;         // false: reported, never fails the case
  bool passed = true;
  double measured = 0.0;
  double threshold = 0.0;
  std::string unit;          // of measured and threshold
  std::string detail;        // one sentence with the numbers
};

struct ValidationCaseResult {
  std::string cycle;
  double initial_soc = 0.0;
  RunSummary summary;
  SimulationResult run;                      // the whole run (summary included); its time
                                             // series with record_timeseries
  std::vector<ValidationCheck> checks;
  bool passed = true;
  std::optional<double> dp_fuel_g;           // with compute_dp_gap
  std::optional<double> gap_to_dp_pct;
};

struct ValidationReport {
  bool passed = true;
  std::vector<ValidationCaseResult> cases;
  std::vector<std::string> failures;        // "udds from 35 %: charge_sustaining: ..."
};

Result<ValidationReport> RunValidation(const Powertrain& powertrain, const Calibration& calibration,
                                       const ValidationParams& params, const CycleLookup& lookup);

}  // namespace hevcal

#endif  // HEVCAL_CORE_VALIDATION_H_
